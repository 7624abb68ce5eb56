"""How to call a command when an animation was given where an arm config goes, or the reverse.

The loaders say which kind of file they got (:class:`~robopose.errors.WrongFileKind`); this
module turns that into the command line that would have worked, from the command's own
positional arguments."""

from __future__ import annotations

import argparse
import os

from robopose.errors import WrongFileKind


def advice(command: str, args: argparse.Namespace, exc: WrongFileKind) -> str:
    """One sentence saying how to call ``command`` (parsed into ``args``) with the files the
    right way round."""
    takes_animation = "animation" in vars(args)
    given = exc.file or "FILE"
    if exc.expected == "arm config":
        arm = os.path.normpath(exc.arm) if exc.arm else "CONFIG"
        if takes_animation:
            return (f"robopose {command} takes the arm config first, then the animation: "
                    f"robopose {command} {arm} {given}")
        return (f"robopose {command} takes an arm config, not an animation"
                + (f"; this animation's arm is {arm}" if exc.arm else ""))
    if takes_animation:
        return (f"robopose {command} takes the arm config first, then an animation (a file with "
                f"'keyframes'): robopose {command} {given} ANIMATION")
    return f"robopose {command} takes no animation"


def message(command: str, args: argparse.Namespace, exc: WrongFileKind) -> str:
    """The loader's located error and the advice, as one line."""
    return f"{exc}; {advice(command, args, exc)}"
