"""A YAML config's ``xacro_args:`` (the arguments of its ``urdf:`` xacro file), checked.

    urdf: px100.urdf.xacro
    xacro_args: {robot_model: px100, use_gripper: true}

Values are scalars, passed to xacro as text (``true``/``false`` for booleans, as a launch
file writes them). ``--xacro-arg NAME:=VALUE`` on the command line wins over them.
"""

from __future__ import annotations

from pathlib import Path

from robopose.config.source import Node
from robopose.config.xacro_expand import is_xacro


def _text(node: Node) -> str:
    value = node.value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (str, int, float)):
        return str(value)
    raise node.error(f"a xacro argument is a string, number or true/false, got "
                     f"{type(value).__name__}")


def xacro_arguments(root: Node, urdf_path: Path) -> dict[str, str] | None:
    """The config's ``xacro_args`` for ``urdf_path`` (None when it gives none)."""
    node = root.get("xacro_args")
    if node is None:
        return None
    if not is_xacro(urdf_path):
        raise node.error(f"xacro_args apply to a .xacro urdf:, and {urdf_path.name!r} is not one")
    return {name: _text(value) for name, value in node.items()}
