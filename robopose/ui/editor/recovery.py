"""The recovery file: the editor's unsaved work, written now and then, offered on restart.

It is YAML holding the arm config text (as the config writer produces it), the current pose and
the targets, and, when the animation on the timeline has unsaved edits, the animation file text
with the file it belongs to. How an arm or an animation becomes text and back is passed in
(``dump``, ``parse``, ...); the file itself is read with the config layer's bounded YAML loader
and written with its atomic writer (fsynced, through symbolic links, stale temporaries
removed), like every other file robopose saves. Files written before animations were kept have
no ``animation`` entry and still read.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import yaml

from robopose.config.atomic import write_text_atomic
from robopose.config.bounded_yaml import load_yaml
from robopose.errors import ConfigError, RoboposeError
from robopose.model import Arm
from robopose.motion import Animation
from robopose.ui.document import Document, Target
from robopose.ui.draw.camera import point3

RECOVERY_VERSION = 1


def recovery_path(config: Path | None, name: str) -> Path:
    """Where the recovery file of a config goes: beside it, or in the user's cache folder."""
    if config is not None:
        return config.with_name(f".{config.stem}.recovery.yaml")
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "robopose"
    return cache / f"{name}.recovery.yaml"


def encode(doc: Document, dump: Callable[[Arm], str], animation: Animation | None = None,
           dump_animation: Callable[[Animation], str] | None = None) -> str:
    """The document, and ``animation`` if given (its ``source`` is the file it belongs to, if
    any), as recovery-file text."""
    data: dict = {
        "version": RECOVERY_VERSION,
        "arm": dump(doc.arm),
        "pose": {n: float(v) for n, v in doc.pose.items()},
        "targets": [
            {"effector": t.effector, "position": [float(v) for v in t.position],
             "weight": float(t.weight)}
            for t in doc.targets
        ],
    }
    if animation is not None:
        if dump_animation is None:
            raise ValueError("an animation needs dump_animation to be written")
        source = animation.source
        data["animation"] = {"file": str(source) if source is not None else None,
                             "text": dump_animation(animation)}
    return yaml.safe_dump(data, sort_keys=False, width=100)


def decode(text: str, parse: Callable[[str], Arm], file: str = "<recovery>") -> Document:
    """A document from recovery-file text; a damaged file raises :class:`ConfigError`."""
    try:
        data = load_yaml(text, file)
        if not isinstance(data, dict) or data.get("version") != RECOVERY_VERSION:
            raise ConfigError("not a robopose recovery file", file=file)
        arm = parse(str(data["arm"]))
        pose = arm.tree.pose({k: float(v) for k, v in data.get("pose", {}).items()
                              if k in arm.tree})
        targets = tuple(
            Target(str(t["effector"]), point3(t["position"]),
                   float(t.get("weight", 1.0)))
            for t in data.get("targets", [])
            if t["effector"] in arm.tree.effector_names
        )
    except ConfigError:
        raise
    except RoboposeError as exc:  # e.g. a pose value that is not finite
        raise ConfigError(f"damaged recovery file: {exc}", file=file) from None
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise ConfigError(f"damaged recovery file: {exc}", file=file) from None
    return Document(arm, pose.clip(arm.tree), targets)


def decode_animation(text: str, arm: Arm, parse: Callable[[str, Arm], Animation],
                     file: str = "<recovery>") -> Animation | None:
    """The unsaved animation in recovery-file text, for ``arm`` (the recovered one), with
    ``source`` set to the file it belongs to; None when the file keeps no animation. A damaged
    entry raises :class:`ConfigError`."""
    data = load_yaml(text, file)  # a file that is no YAML at all: a located ConfigError
    try:
        entry = data.get("animation") if isinstance(data, dict) else None
        if entry is None:
            return None
        animation = parse(str(entry["text"]), arm)
        source = entry.get("file")
    except RoboposeError as exc:
        raise ConfigError(f"damaged animation in the recovery file: {exc}", file=file) from None
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise ConfigError(f"damaged animation in the recovery file: {exc}", file=file) from None
    return replace(animation, source=Path(source) if source else None)


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically and durably (creating its folder), with the one
    writer every save uses: :func:`robopose.config.atomic.write_text_atomic`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, text)
