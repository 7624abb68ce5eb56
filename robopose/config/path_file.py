"""A key frame's ``path:`` in animation files: the segment after it as a straight line.

::

    keyframes:
    - time: 1.0
      pose: above_pick
      interpolation: ease            # the time law along the line: linear, or smooth/ease
      path: {line: end_effector}     # from here to the next key, this effector's point
    - time: 2.5                      # moves on the straight line
      pose: at_pick

``turn:`` says what of the effector's orientation the line holds to: ``free`` (the point
only), ``direction`` (its axis turns at a constant rate between the keys' axes), ``frame``
(its whole frame, a slerp) or ``pitch`` (its axis's angles to the arm's plane through the base
joint's axis, which turns with the point: what a yaw-and-pitch arm can hold on any line).
Without it: the effector's frame decides (``frame`` for an effector with an ``rpy``,
``direction`` for one with only an ``axis``, else ``free``).

``path`` is optional and needs file version 2 (an older robopose then says the file is newer
than it reads, instead of refusing an unknown key). Each entry is checked at its line: the
effector exists, the key has a next key to run to, its interpolation is not ``step``, and a
``pitch`` has a base joint that turns.
Whether the arm can follow the line is not a load matter: the pre-flight says, with the time
and the place (:class:`~robopose.motion.cartesian.PathError`).
"""

from __future__ import annotations

from robopose.config.source import Node
from robopose.errors import ModelError
from robopose.model import JointTree
from robopose.motion.cartesian import LinePath, StraightPaths
from robopose.motion.turns import Turn, base_axis

PATHS_VERSION = 2  # the first file version with key paths
_KINDS = ("line",)
_TURNS = tuple(t.value for t in Turn)


def parse_paths(tree: JointTree, keyframes: Node | None, version: int) -> StraightPaths:
    """The ``path:`` entries of the ``keyframes:`` list, by segment (the index of their key)."""
    items = keyframes.list() if keyframes is not None else []
    paths = {}
    for i, item in enumerate(items):
        node = item.get("path")
        if node is None:
            continue
        if version < PATHS_VERSION:
            raise node.error(f"key paths need version {PATHS_VERSION}; this file says version "
                             f"{version} (write version: {PATHS_VERSION})")
        if not isinstance(node.value, dict):
            raise node.error(f"expected a mapping such as {{line: {_example(tree)}}}, got {node.value!r}")
        node.mapping(required=_KINDS, optional=("turn",))
        effector_node = node["line"]
        effector = effector_node.as_str()
        if effector not in tree.effector_names:
            raise effector_node.error(f"unknown effector {effector!r}; the arm's effectors: "
                                      f"{', '.join(tree.effector_names) or '(none)'}")
        if i == len(items) - 1:
            raise node.error("the last key frame has no segment after it to run on a line")
        if item.has("interpolation") and item["interpolation"].value == "step":
            raise node.error("a straight line cannot follow a step key frame (it jumps); "
                             "use linear, smooth or ease")
        turn = Turn(node["turn"].as_str(_TURNS)) if node.has("turn") else None
        if turn is Turn.PITCH:
            try:
                base_axis(tree, effector)
            except ModelError as exc:
                raise node["turn"].error(str(exc)) from None
        paths[i] = LinePath(effector, turn)
    return StraightPaths.of(paths)


def _example(tree: JointTree) -> str:
    return tree.effector_names[0] if tree.effector_names else "end_effector"


def path_data(path: LinePath) -> dict:
    """A path in the file layout: ``{line: EFFECTOR}``, with ``turn:`` where one was given."""
    data = {"line": path.effector}
    if path.turn is not None:
        data["turn"] = path.turn.value
    return data


def add_path_data(keys: list[dict], paths: StraightPaths) -> None:
    """Put each path's entry on the key that starts its segment (``keys`` as written)."""
    for segment, path in paths.items():
        keys[segment]["path"] = path_data(path)
