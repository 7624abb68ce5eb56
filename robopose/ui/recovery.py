"""The recovery file: the editor's unsaved document, written now and then, offered on restart.

It is YAML holding the arm config text (as the config writer produces it), the current pose and
the targets. How an arm becomes text and back is passed in (``dump``, ``parse``), so this module
does not depend on the config layer.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import yaml

from robopose.errors import ConfigError, RoboposeError
from robopose.model import Arm
from robopose.ui.state import Document, Target

RECOVERY_VERSION = 1


def recovery_path(config: Path | None, name: str) -> Path:
    """Where the recovery file of a config goes: beside it, or in the user's cache folder."""
    if config is not None:
        return config.with_name(f".{config.stem}.recovery.yaml")
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "robopose"
    return cache / f"{name}.recovery.yaml"


def encode(doc: Document, dump: Callable[[Arm], str]) -> str:
    """The document as recovery-file text."""
    data = {
        "version": RECOVERY_VERSION,
        "arm": dump(doc.arm),
        "pose": {n: float(v) for n, v in doc.pose.items()},
        "targets": [
            {"effector": t.effector, "position": [float(v) for v in t.position],
             "weight": float(t.weight)}
            for t in doc.targets
        ],
    }
    return yaml.safe_dump(data, sort_keys=False, width=100)


def decode(text: str, parse: Callable[[str], Arm], file: str = "<recovery>") -> Document:
    """A document from recovery-file text; a damaged file raises :class:`ConfigError`."""
    try:
        data = yaml.safe_load(text)
        if not isinstance(data, dict) or data.get("version") != RECOVERY_VERSION:
            raise ConfigError("not a robopose recovery file", file=file)
        arm = parse(str(data["arm"]))
        pose = arm.tree.pose({k: float(v) for k, v in data.get("pose", {}).items()
                              if k in arm.tree})
        targets = tuple(
            Target(str(t["effector"]), tuple(float(v) for v in t["position"]),
                   float(t.get("weight", 1.0)))
            for t in data.get("targets", [])
            if t["effector"] in arm.tree.effector_names
        )
    except RoboposeError:
        raise
    except (yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        raise ConfigError(f"damaged recovery file: {exc}", file=file) from None
    return Document(arm, pose.clip(arm.tree), targets)


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
