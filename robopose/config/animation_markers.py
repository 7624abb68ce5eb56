"""An animation file's ``markers:``: named times on its time axis, name → time [s].

::

    version: 2
    arm: ../configs/openmanipulator_x.yaml
    markers: {raise: 0.9, lower: 8.1}     # or one per line: ``raise: 0.9`` under ``markers:``

``markers`` is optional and needs file version 2, like key tangents and paths (an older
robopose then says the file is newer than it reads, instead of refusing an unknown key). Each
entry is checked at its line: a name (YAML refuses a name given twice) and a time that is a
finite number of seconds in [0, 1e7]. The file's order does not matter: the animation holds
its markers in time order.
"""

from __future__ import annotations

from robopose.config.limits import MAX_ANIMATION_TIME
from robopose.config.source import Node
from robopose.motion.markers import Marker, ordered_markers

MARKERS_VERSION = 2  # the first file version with markers


def parse_markers(node: Node | None, version: int) -> tuple[Marker, ...]:
    """The ``markers:`` mapping (None: the file has none) as markers in time order."""
    if node is None:
        return ()
    if version < MARKERS_VERSION:
        raise node.error(f"markers need version {MARKERS_VERSION}; this file says version "
                         f"{version} (write version: {MARKERS_VERSION})")
    if not isinstance(node.value, dict):
        got = "a list" if isinstance(node.value, list) else repr(node.value)
        raise node.error(f"expected a mapping of marker names to times [s], such as "
                         f"{{raise: 0.9, lower: 8.1}}, got {got}")
    markers = []
    for name, value in node.items():
        if not name.strip():
            raise value.error("a marker needs a name")
        markers.append(Marker(value.as_float(minimum=0.0, maximum=MAX_ANIMATION_TIME), name))
    return ordered_markers(markers)


def markers_data(markers: tuple[Marker, ...]) -> dict[str, float]:
    """Markers in the file layout: name → time [s], in time order."""
    return {m.name: m.time for m in markers}
