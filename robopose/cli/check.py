"""``robopose check CONFIG``: load and validate an arm config, print a summary."""

from __future__ import annotations

import argparse
import math

from robopose.model import Arm


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "check",
        help="validate an arm config (and an animation against it)",
        description="Load and validate an arm config (YAML or URDF) and print a summary of its "
        "joints, limits, effectors and servo map. Exit 0 when valid, 2 with the located error.",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    return parser


def _limits(lower: float, upper: float, unit: str) -> str:
    if not (math.isfinite(lower) and math.isfinite(upper)):
        return "continuous"
    return f"[{lower:+.4g}, {upper:+.4g}] {unit}"


def summary(arm: Arm) -> str:
    """A human-readable description of the arm: joints, effectors, servos, bus."""
    tree = arm.tree
    lines = [f"{arm.name}: {len(tree)} joints, {len(tree.effectors)} effectors, "
             f"{len(arm.servos)} servos"]
    lines.append("joints:")
    width = max(len(n) for n in tree.names)
    for joint in tree.joints:
        parent = joint.parent or "(base)"
        limits = _limits(joint.lower, joint.upper, joint.kind.unit) if joint.movable else "-"
        axis = " ".join(f"{v:+.3g}" for v in joint.axis)
        lines.append(f"  {joint.name:<{width}}  {joint.kind.value:<9}  parent {parent:<{width}}  "
                     f"axis ({axis})  {limits}")
    lines.append("effectors:")
    for eff in tree.effectors:
        point = ", ".join(f"{v:.4g}" for v in eff.point)
        lines.append(f"  {eff.name} on {eff.joint} at ({point}) m")
    if arm.servos:
        lines.append("servos:")
        for s in sorted(arm.servos, key=lambda s: s.id):
            unit = tree.joint(s.joint).kind.unit
            accel = f", accel ≤ {s.max_acceleration:g} {unit}/s²" if s.max_acceleration else ""
            lines.append(
                f"  id {s.id:>3}  {s.model:<10}  → {s.joint:<{width}}  direction {s.direction:+d}  "
                f"offset {s.offset:+.4g} rad  speed ≤ {s.velocity_cap:.3g} {unit}/s{accel}"
            )
    unservoed = [n for n, j in zip(tree.names, tree.joints) if j.movable and arm.servo(n) is None]
    if unservoed:
        lines.append(f"joints without a servo: {', '.join(unservoed)}")
    port = arm.bus.port or "simulated bus"
    lines.append(f"bus: {port}, {arm.bus.baudrate} bit/s, protocol {arm.bus.protocol}")
    if arm.mirror:
        pairs = ", ".join(f"{m.left}↔{m.right} ({m.sign:+d})" for m in arm.mirror)
        lines.append(f"mirror: {pairs}")
    if arm.poses:
        lines.append(f"poses: {', '.join(name for name, _ in arm.poses)}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from robopose.config import load_arm

    arm = load_arm(args.config)
    print(summary(arm))
    print("ok")
    return 0
