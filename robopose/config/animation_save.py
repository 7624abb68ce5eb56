"""Saving an animation into its file without rewriting what the user wrote.

``save_animation(animation, path)`` (:mod:`robopose.config.animation_file`) comes here, for
the editor's save, a retimed copy written over an existing file and a pose captured into an
animation's library. Into an existing animation file, the animation's data is reconciled
with the file (:func:`~robopose.config.roundtrip.reconcile`): every key frame, pose and
setting the animation the file loads as agrees on is written as the file states it (a
default left out, ``interpolation: smooth`` or ``loop: 1``, stays out; ``1.50`` stays
``1.50``). A library pose renamed (the same values under a new name, or a new name at the
same place) is renamed where it is defined; the key frames that use it get the new name. A
renamed marker (the same time under a new name) has its name changed in place, its time as
written. The result is merged into the file's text and checked to load back as the animation before the
file is replaced.

The file's ``version:`` is the lowest that holds the animation, but never lower than the file
says: a version-1 file is rewritten as version 2 only when a key tangent, a path or a marker
is saved into it, so it stays loadable by the robopose that wrote it until a new feature is
used; a version-2 file stays version 2 when its tangents, paths and markers are removed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from robopose.config.animation_file import (
    animation_to_data,
    dump_animation,
    parse_animation,
    required_version,
)
from robopose.config.roundtrip import reconcile, renamed_entries, write_merged
from robopose.config.source import Document
from robopose.config.yaml_text import YamlText
from robopose.errors import ConfigError, ModelError
from robopose.model import Arm
from robopose.motion import Animation


def animation_file_data(animation: Animation, doc: YamlText) -> tuple[Any, dict[str, str]]:
    """The data the animation file ``doc`` should hold to describe ``animation``, reconciled
    with what the file says, and the library renames to make in place."""
    try:
        old_animation = parse_animation(Document(doc.text, doc.file), Arm("check", animation.tree))
    except ConfigError:  # not an animation of this arm (any more): merged by value
        return animation_to_data(animation), {}
    stated = doc.data["version"]  # parsed, so one this robopose reads
    new = animation_to_data(animation, max(stated, required_version(animation)))
    old = animation_to_data(old_animation, stated)
    renames = renamed_entries(old["poses"], new["poses"])
    renames.update(_marker_renames(old, new, renames))
    return reconcile(new, old, doc.data, renames), renames


def _marker_renames(old: dict, new: dict, pose_renames: dict[str, str]) -> dict[str, str]:
    """Markers renamed between the file's data and the new data. The merge applies renames
    to every mapping, so one whose names are also pose names is left out: the marker is then
    written anew, which loads the same."""
    poses = {*old["poses"], *new["poses"], *pose_renames, *pose_renames.values()}
    renames = renamed_entries(old.get("markers", {}), new.get("markers", {}))
    return {a: b for a, b in renames.items() if a not in poses and b not in poses}


def save_animation(animation: Animation, path: str | Path) -> Animation:
    """Write ``animation`` to ``path`` atomically and return it as read back, ``source`` set.

    A new file gets the full layout; an existing one is edited in place as the module says.
    The text is parsed back before the file is replaced, so a file that could not be read
    again is never written; an existing file that does not parse is refused at its line.
    """
    path = Path(path)
    fresh = dump_animation(animation)
    arm = Arm("check", animation.tree)
    try:
        back = parse_animation(Document(fresh, str(path)), arm)
    except ConfigError as exc:  # an internal inconsistency, not a user's mistake
        raise ModelError(f"animation would not read back: {exc}") from None
    expected = animation_to_data(back)

    def verify(text: str) -> None:
        if animation_to_data(parse_animation(Document(text, str(path)), arm)) != expected:
            raise ValueError("the merged text does not load back as the animation")

    text = write_merged(path, fresh, lambda doc: animation_file_data(animation, doc), verify)
    return back if text == fresh else parse_animation(Document(text, str(path)), arm)
