"""Wiring of the editor's timeline and hardware panels for ``robopose edit``: the simulated
bus behind ``sim://``, animation files through the config layer, the recent-files list."""

from __future__ import annotations

import argparse
import itertools
import os
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the ui is imported inside the functions, on the edit path only
    from robopose.model import Arm, Pose
    from robopose.motion import Animation
    from robopose.ui.hardware.ports import PortLease
    from robopose.ui.runner import Runner
    from robopose.ui.state import EditorState

_names = itertools.count()


def add_panel_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--animation", type=Path, default=None, metavar="YAML",
                        help="open this animation file on the timeline")
    parser.add_argument("--port", default=None, metavar="PORT",
                        help="the hardware panel's port: sim:// (the simulated bus, default "
                        "unless the config names one), /dev/ttyUSB0, a pty, ...")
    parser.add_argument("--connect", action="store_true",
                        help="connect to the port at start (the hardware panel opens)")
    parser.add_argument("--live", action="store_true",
                        help="connect at start and go live: the arm follows the screen")
    parser.add_argument("--play", action="store_true",
                        help="with --animation: start playing it on the screen")


class SimPorts:
    """``sim://`` → a simulated bus for ``arm`` in real time, its servos at ``start`` (default:
    the ``rest`` pose), registered under a fresh name for as long as the editor holds it."""

    def __init__(self, arm: Arm, start: Pose | None = None) -> None:
        self.arm = arm
        self.start = start

    def __call__(self, port: str) -> PortLease:
        from robopose.ui.hardware.ports import PortLease
        from robopose.ui.hardware.state import SIM_PORT

        if port != SIM_PORT:
            return PortLease(port)
        import robopose.sim as sim

        start = self.start if self.start is not None else self.arm.named_pose("rest")
        values = start.clip(self.arm.tree).as_dict()
        bus = sim.SimBus.from_arm(self.arm, joint_values=values, clock=sim.RealClock())
        name = f"edit-{os.getpid()}-{next(_names)}"
        url = sim.register(name, bus)
        return PortLease(url, 1.0, lambda: sim.unregister(name))  # no USB adapter: 1 ms


class AnimationFiles:
    """The timeline's file access, through the config layer."""

    def load_animation(self, path: Path, arm: Arm) -> Animation:
        from robopose.config.animation_file import load_animation

        return load_animation(path, arm)

    def save_animation(self, animation: Animation, path: Path) -> Animation:
        from robopose.config.animation_save import save_animation

        return save_animation(animation, path)


def with_panels(state: EditorState, arm: Arm,
                args: argparse.Namespace) -> tuple[EditorState, Runner]:
    """``state`` with the panels set up from the arguments, and the runner that serves them
    (its arm storage is left for the caller)."""
    from dataclasses import replace

    from robopose.drivers import open_live_follower
    from robopose.errors import RoboposeError
    from robopose.ui import effects as fx
    from robopose.ui.hardware.ports import follow_ports
    from robopose.ui.hardware.session import HardwareSession
    from robopose.ui.hardware.state import SIM_PORT, HardwareState, SidePage
    from robopose.ui.runner import Runner
    from robopose.ui.spine import apply
    from robopose.ui.state import framed
    from robopose.ui.system_clipboard import SystemClipboard
    from robopose.ui.timeline import commands as tc
    from robopose.ui.timeline.files import OpenFile, read_recent, recent_path

    recent_file = recent_path()
    timeline = replace(state.timeline, recent=read_recent(recent_file), recent_file=recent_file)
    port = args.port or arm.bus.port or SIM_PORT
    effects: list[fx.Effect] = [fx.ListPorts()]
    if args.connect or args.live:
        effects.append(fx.Connect(port))
    if args.live:
        effects.append(fx.Live(True))
    hardware = HardwareState(port=port, ports=(SIM_PORT,) if port == SIM_PORT else (SIM_PORT, port))
    side = SidePage.HARDWARE if args.connect or args.live else state.side
    state = replace(state, timeline=timeline, hardware=hardware, side=side,
                    effects=(*state.effects, *effects))
    connect = follow_ports(open_live_follower, SimPorts(arm))  # the ui never builds a bus
    runner = Runner(HardwareSession(arm, connect), AnimationFiles(), clipboard=SystemClipboard())
    if args.animation is not None:
        state = runner.carry_out(apply(state, OpenFile(args.animation)))
        timeline = state.timeline
        if timeline.path is None:  # the file did not open: say why, as the loader put it
            raise RoboposeError(timeline.message)
        motion = timeline.timeline
        poses = [motion.sample(motion.duration * k / 16) for k in range(17)]
        state = replace(state, message=timeline.message,
                        camera=framed(state.camera, state.tree, poses))
        if args.play:
            state = apply(state, tc.TogglePlay())
    return state, runner
