"""``robopose check CONFIG``: load and validate an arm config, print a summary."""

from __future__ import annotations

import argparse
import math
from dataclasses import replace

from robopose.cli import options
from robopose.cli.paths import require_folder
from robopose.model import Arm


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "check",
        help="validate an arm config (and an animation against it)",
        description="Load and validate an arm config (YAML or URDF) and print a summary of its "
        "joints, limits, effectors and servo map. Exit 0 when valid, 2 with the located error.",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    parser.add_argument("animation", nargs="?",
                        help="animation file to pre-flight against the arm: joint limits and servo "
                        "velocity/acceleration caps (exit 1 when something exceeds them)")
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ",
                        help="sample rate of the pre-flight, the driver's streaming rate (default 100, "
                        f"at most {options.MAX_RATE_HZ:g})")
    parser.add_argument("--retime", metavar="OUT",
                        help="also write a copy of the animation to OUT with the offending segments "
                        "stretched until it fits (the exit status still describes the original)")
    return parser


def _limits(lower: float, upper: float, unit: str) -> str:
    if not (math.isfinite(lower) and math.isfinite(upper)):
        return "continuous"
    return f"[{lower:+.4g}, {upper:+.4g}] {unit}"


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def summary(arm: Arm) -> str:
    """A human-readable description of the arm: joints, effectors, servos, bus."""
    tree = arm.tree
    lines = [f"{arm.name}: {_count(len(tree), 'joint')}, {_count(len(tree.effectors), 'effector')}, "
             f"{_count(len(arm.servos), 'servo')}"]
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
        frame = "" if eff.axis is None else ", axis (" + ", ".join(f"{v:.4g}" for v in eff.axis) + ")"
        if eff.rpy is not None:
            frame += ", rpy (" + ", ".join(f"{v:.4g}" for v in eff.rpy) + ") rad"
        lines.append(f"  {eff.name} on {eff.joint} at ({point}) m{frame}")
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

    options.rate(args.rate)
    arm = load_arm(args.config)
    print(summary(arm))
    for warning in arm.collision.warnings if arm.collision is not None else ():
        print(f"warning: {warning}")
    from robopose.cli.collision_report import print_pose_collisions
    collided = print_pose_collisions(arm)
    if args.animation:
        return max(_preflight(arm, args), collided)
    if not collided:
        print("ok")
    return collided


def _preflight(arm: Arm, args: argparse.Namespace) -> int:
    """Check the animation against ``arm``: 0 when it fits, 1 when a limit or cap is exceeded."""
    import os
    from pathlib import Path

    from robopose.config.animation_file import load_animation
    from robopose.config.animation_save import save_animation
    from robopose.motion import check, retime
    from robopose.motion.bounds import MAX_CHECK_SAMPLES
    from robopose.motion.cartesian import PathError

    if args.retime:
        require_folder(args.retime, "--retime")
    animation = load_animation(args.animation, arm)
    named = animation.resolved_arm_path
    if arm.source is not None and named.resolve() != Path(arm.source).resolve():
        print(f"note: the animation names the arm {named}; checking it against {args.config}")
    options.count(animation.duration, args.rate, MAX_CHECK_SAMPLES, "--rate", "pre-flight samples")
    try:
        report = check(arm, animation, args.rate)
    except PathError as exc:  # a straight line the arm cannot follow: found, not a bad file
        print(f"pre-flight: {exc}")
        return 1
    print(report.format())
    from robopose.cli.collision_report import print_motion_collisions
    if all(e.finite for e in report.excesses):
        collided = print_motion_collisions(arm, animation, args.rate)
    else:  # it fails anyway, and poses past any float's range have no geometry to check
        collided = 0
        print("collisions: not checked (the motion is not finite)")
    if args.retime:
        out = Path(args.retime)
        result = retime(arm, animation, args.rate)
        fixed = result.applied_to(animation)  # markers move with the stretched motion
        if not named.is_absolute():
            fixed = replace(fixed, arm_path=Path(os.path.relpath(named, out.parent or ".")))
        save_animation(fixed, out)
        for s in result.stretched:
            print(f"retime: segment {s.segment} (key frames {s.segment}→{s.segment + 1}) "
                  f"{s.old:.3f} s → {s.new:.3f} s")
        print(f"retimed copy written to {out}" + ("" if result.ok else "; it still exceeds what "
              "time cannot fix:\n" + "\n".join(f"  {e.describe()}" for e in result.report.excesses)))
    return 0 if report.ok and not collided else 1
