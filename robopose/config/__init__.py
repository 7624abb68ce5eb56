"""Files → model types: arm configs (YAML, URDF) and animations, with located errors."""

from robopose.config.arm_dump import dump_arm
from robopose.config.arm_file import load_arm, parse_arm
from robopose.config.arm_save import save_arm
from robopose.config.urdf import load_urdf, parse_urdf

__all__ = ["dump_arm", "load_arm", "load_urdf", "parse_arm", "parse_urdf", "save_arm"]
