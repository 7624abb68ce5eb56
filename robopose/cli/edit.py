"""``robopose edit [CONFIG]``: pose an arm in the pygame editor."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

# A copy of configs/openmanipulator_x.yaml that ships inside the package (configs/ does not), so
# `robopose edit` without a config works from any directory; tests keep the two identical.
BUNDLED = Path(__file__).resolve().parent / "openmanipulator_x.yaml"
VIEWS = ("front", "side", "top", "iso", "perspective")


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "edit",
        help="pose an arm with the mouse: joints, targets and the IK solver",
        description="Open the editor on CONFIG (default: the bundled OpenMANIPULATOR-X). Drag "
        "joints, double-click to place targets the solver follows, keep poses in the arm's pose "
        "library, edit the structure, save the config (Ctrl+S); key the poses on the timeline, "
        "check and retime the motion, and play it live on the simulated bus or the real arm "
        "(F11: hardware panel, Esc: stop). Press H in the window for every "
        "key. With --frames N it runs N frames without a visible window (unless --window) and "
        "--screenshot saves the last one.",
    )
    parser.add_argument("config", nargs="?", default=None,
                        help="arm config (.yaml or .urdf); an animation alone opens with the arm "
                        "it names")
    parser.add_argument("animation_file", nargs="?", default=None, type=Path, metavar="animation",
                        help="animation to open on the timeline (as --animation)")
    parser.add_argument("--size", default="1280x800", help="window size WxH (default 1280x800)")
    parser.add_argument("--view", choices=VIEWS, default=None, help="initial view")
    parser.add_argument("--frames", type=int, default=None, metavar="N",
                        help="run N frames, then exit")
    parser.add_argument("--screenshot", type=Path, default=None, metavar="PNG",
                        help="save the last frame to this file")
    parser.add_argument("--window", action="store_true",
                        help="with --frames: use the real display instead of a hidden one")
    parser.add_argument("--save-as", type=Path, default=None, metavar="YAML",
                        help="where Ctrl+S writes (default: the config, or ./NAME.yaml for the "
                        "bundled arm or a URDF)")
    from robopose.cli.edit_panels import add_panel_options

    add_panel_options(parser)
    return parser


class ConfigStorage:
    """The editor's file access, through the config layer."""

    def save_arm(self, arm, path):
        from robopose.config import save_arm

        return save_arm(arm, path)

    def dump_arm(self, arm) -> str:
        from robopose.config import dump_arm

        return dump_arm(arm)

    def parse_arm(self, text: str):
        from robopose.config import parse_arm
        from robopose.config.source import Document

        return parse_arm(Document(text, "<recovery>"))

    def dump_animation(self, animation) -> str:
        from robopose.config.animation_file import dump_animation

        return dump_animation(animation)

    def parse_animation(self, text: str, arm):
        from robopose.config.animation_file import parse_animation
        from robopose.config.source import Document

        return parse_animation(Document(text, "<recovery>"), arm)


def save_path(config: Path | None, explicit: Path | None) -> Path:
    """Where Ctrl+S writes: never over the bundled config or a URDF file."""
    if explicit is not None:
        return explicit
    if config is None:
        return Path.cwd() / BUNDLED.name
    if config.suffix.lower() == ".urdf":
        return Path.cwd() / f"{config.stem}.yaml"
    return config


def no_display() -> bool:
    """True on Linux when neither X11 nor Wayland is reachable and no SDL driver is chosen.

    SDL then falls back to its offscreen driver: the editor would run with no window to see,
    and without --frames it would never end."""
    if not sys.platform.startswith("linux") or os.environ.get("SDL_VIDEODRIVER"):
        return False
    return not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class ConnectFailed(Exception):
    """The connection asked for at start (``--connect``, ``--live``) did not come up."""


def require_connected(state) -> None:
    """Raise :class:`ConnectFailed` unless the hardware panel is connected, saying why not."""
    from robopose.ui.hardware.state import LinkStatus

    hardware = state.hardware
    if hardware.status is not LinkStatus.CONNECTED:
        detail = "; ".join(hardware.check)
        detail = detail[:1].lower() + detail[1:] if detail else (
            f"cannot connect to {hardware.port}: {hardware.message}")
        raise ConnectFailed(detail)


def connect_watch(args: argparse.Namespace):
    """A ``before_frame`` hook that ends the run with :class:`ConnectFailed` when the connect
    requested at start failed (the first frame carries the request out)."""

    def check(frame: int, state) -> None:
        if frame == 1:
            require_connected(state)

    return check if args.connect or args.live else None


def _arm_and_animation(args: argparse.Namespace):
    """The arm to open and the animation (or None): ``CONFIG [ANIMATION]``, ``--animation``,
    or an animation alone, opened with the arm it names."""
    from robopose.config import load_arm
    from robopose.errors import RoboposeError, WrongFileKind

    if args.animation_file is not None and args.animation is not None:
        raise RoboposeError("give the animation once: as the second argument or --animation")
    animation = args.animation_file if args.animation_file is not None else args.animation
    config = Path(args.config) if args.config else None
    try:
        return config, load_arm(config or BUNDLED), animation
    except WrongFileKind as exc:
        if exc.expected != "arm config" or exc.arm is None or animation is not None:
            raise
        return Path(exc.arm), load_arm(exc.arm), config


def run(args: argparse.Namespace) -> int:
    from robopose.errors import RoboposeError

    headless = args.frames is not None and not args.window
    if not headless and no_display():
        raise RoboposeError("no display to open the window on (DISPLAY is not set); run it in a "
                            "desktop session, or give --frames N for a headless run")
    if headless:
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

    from robopose.ui.app import run as run_editor
    from robopose.ui.draw.camera import ViewPreset
    from robopose.ui.draw.render import parse_size
    from robopose.ui.editor.recovery import recovery_path
    from robopose.ui.state import Layout, initial_state

    if args.frames is not None and args.frames < 1:
        raise RoboposeError(f"--frames must be at least 1, got {args.frames}")
    config, arm, args.animation = _arm_and_animation(args)
    if args.play and args.animation is None:
        raise RoboposeError("--play needs an animation (CONFIG ANIMATION or --animation FILE)")
    width, height = parse_size(args.size)
    if width < 640 or height < 400:
        raise RoboposeError(f"the editor needs at least 640x400, got {width}x{height}")
    target = save_path(config, args.save_as)
    state = initial_state(arm, target, Layout(width, height),
                          ViewPreset.parse(args.view) if args.view else None)
    from dataclasses import replace

    state = replace(state, recovery=recovery_path(target, arm.name))
    from robopose.cli.edit_panels import with_panels

    state, runtime = with_panels(state, arm, args)
    from robopose.solver.backend import warm_up

    # the compiled solver, when installed, loads before the window opens, not on the first drag
    warm_up(lambda: print("robopose edit: compiling the solver, once after installing (about half a "
                          "minute)...", file=sys.stderr, flush=True))
    try:
        result = run_editor(state, storage=ConfigStorage(), max_frames=args.frames,
                            screenshot=args.screenshot, runner=runtime,
                            before_frame=connect_watch(args))
        if (args.connect or args.live) and result.frames == 1:  # the hook never saw frame 1
            require_connected(result.state)
    except ConnectFailed as exc:  # as robopose play: one line, exit 1
        print(f"robopose edit: {exc}", file=sys.stderr)
        return 1
    if args.screenshot is not None:
        print(f"wrote {args.screenshot} after {result.frames} frames")
    return 0
