"""``robopose ik CONFIG [--target EFFECTOR=X,Y,Z ...]``: solve inverse kinematics on an arm."""

from __future__ import annotations

import argparse
import math

from robopose.cli.paths import positive
from robopose.errors import RoboposeError


class TargetError(RoboposeError):
    """A ``--target`` argument that is not ``EFFECTOR=X,Y,Z``."""


def parse_target(text: str, option: str = "--target",
                 form: str = "EFFECTOR=X,Y,Z in metres") -> tuple[str, tuple[float, float, float]]:
    """``"tip=0.2,0,0.1"`` → ``("tip", (0.2, 0.0, 0.1))`` (for ``option``, whose values are
    ``form``); the three numbers must be finite."""
    name, sep, values = text.partition("=")
    try:
        x, y, z = (float(v) for v in values.split(","))
    except ValueError:
        raise TargetError(f"{option} {text!r}: expected {form}") from None
    if not sep or not name or not all(math.isfinite(v) for v in (x, y, z)):
        raise TargetError(f"{option} {text!r}: expected {form}")
    return name, (x, y, z)


def _targets(args: argparse.Namespace, points: dict[str, tuple[float, float, float]]) -> dict:
    """The solver's targets: each point, with the direction or orientation asked for it."""
    from robopose.solver import Target

    directions = dict(parse_target(t, "--direction", "EFFECTOR=X,Y,Z (a direction)")
                      for t in args.direction)
    rpys = dict(parse_target(t, "--rpy", "EFFECTOR=ROLL,PITCH,YAW in radians") for t in args.rpy)
    for name in (*directions, *rpys):
        if name not in points:
            raise TargetError(f"--direction/--rpy {name}: give its point too (--target {name}=X,Y,Z)")
        if name in directions and name in rpys:
            raise TargetError(f"{name}: give --direction or --rpy, not both")
    return {name: Target(point, direction=directions.get(name), rpy=rpys.get(name))
            if name in directions or name in rpys else point for name, point in points.items()}


def _aims(target) -> bool:
    return getattr(target, "direction", None) is not None or \
        getattr(target, "rotation", None) is not None


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "ik",
        help="solve inverse kinematics for effector targets",
        description="Move effectors to target points with the CCD solver and print the joint "
        "values. Without --target, a demo: the targets are where the arm's 'home' pose puts "
        "its effectors, solved from the zero pose (the config must name a 'home' pose). Exit 1 "
        "when a target is not reached.",
    )
    parser.add_argument("config", help="arm config file (.yaml or .urdf)")
    parser.add_argument("--target", action="append", default=[], metavar="EFFECTOR=X,Y,Z",
                        help="a target point [m] for an effector; repeat for several")
    parser.add_argument("--direction", action="append", default=[], metavar="EFFECTOR=X,Y,Z",
                        help="the world direction the effector's axis should point along (0,0,-1: "
                        "down), beside its --target")
    parser.add_argument("--rpy", action="append", default=[], metavar="EFFECTOR=R,P,Y",
                        help="the effector frame's whole orientation [rad], beside its --target")
    parser.add_argument("--from", dest="start", default=None, metavar="POSE",
                        help="start from this named pose (default: the zero pose)")
    parser.add_argument("--tol", type=positive("metres"), default=None, metavar="M",
                        help="tolerance [m] (default: the solver's)")
    parser.add_argument("--steps", type=int, default=None, metavar="N",
                        help="run only N plain CCD sweeps instead of solving to convergence")
    return parser


def run(args: argparse.Namespace) -> int:
    from robopose.config import load_arm
    from robopose.model import forward
    from robopose.solver import SolveOptions, solve, step

    arm = load_arm(args.config)
    tree = arm.tree
    start = arm.named_pose(args.start) if args.start else tree.zero_pose()
    if args.target:
        targets = _targets(args, dict(parse_target(t) for t in args.target))
    elif args.direction or args.rpy:
        raise TargetError("--direction and --rpy go with a --target for the same effector")
    elif "home" not in dict(arm.poses):
        # The default home is the zero pose, where the solve would start: nothing to show.
        raise TargetError(f"{args.config} has no 'home' pose for the demo; give "
                          f"--target EFFECTOR=X,Y,Z (effectors: {', '.join(tree.effector_names)})")
    else:
        home = forward(tree, arm.named_pose("home"))
        targets = {name: (float(home[name][0]), float(home[name][1]), float(home[name][2]))
                   for name in tree.effector_names}
        print("demo: targets are where the 'home' pose puts the effectors")
    for name in targets:
        tree.effector(name)  # an unknown name raises with the list of effectors
    if args.steps is not None:
        if args.steps < 1:
            raise TargetError("--steps must be at least 1")
        pose = start
        for _ in range(args.steps):
            result = step(tree, pose, targets, SolveOptions(tolerance=args.tol))
            pose = result.pose
        result = result._replace(iterations=args.steps)
    else:
        result = solve(tree, start, targets, SolveOptions(tolerance=args.tol))
    reached = forward(tree, result.pose)
    width = max(len(n) for n in tree.names)
    print(f"{arm.name}: {'converged' if result.converged else 'NOT converged'} after "
          f"{result.iterations} iterations")
    for name, target in targets.items():
        got = ", ".join(f"{v:+.4f}" for v in reached[name])
        want = ", ".join(f"{v:+.4f}" for v in getattr(target, "position", target))
        angle = result.angle_errors.get(name)
        turned = "" if angle is None or not _aims(target) else f", {math.degrees(angle):.3f}° off"
        print(f"  {name}: target ({want}) m, reached ({got}) m, error "
              f"{result.errors[name] * 1000:.3f} mm{turned}")
    for name, part in result.missed:
        print(f"  {name}: its {part.value} is not reached; the pose is the best weighted "
              "compromise")
    for joint in tree.joints:
        if joint.movable:
            value = result.pose[joint.name]
            shown = f"{math.degrees(value):+8.2f}°" if joint.kind.value == "revolute" else \
                f"{value * 1000:+8.2f} mm"
            print(f"  {joint.name:<{width}} {value:+.5f} {joint.kind.unit}  ({shown})")
    return 0 if result.converged else 1
