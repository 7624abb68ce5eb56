"""Shared pieces of the timeline and hardware tests: the bundled OpenMANIPULATOR-X."""

from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OMX_FILE = ROOT / "configs" / "openmanipulator_x.yaml"


@lru_cache(maxsize=1)
def omx_arm():
    from robopose.config import load_arm

    return load_arm(OMX_FILE)
