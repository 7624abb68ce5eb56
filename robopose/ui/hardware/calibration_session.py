"""The hardware panel's calibration bus work: the guided steps, adopt and clear.

:class:`Calibrator` belongs to the :class:`~robopose.ui.hardware.session.HardwareSession` and
carries out its :class:`~robopose.ui.effects.Calibrate` effects with the drivers' own code —
:class:`~robopose.drivers.calibration.CalibrationSession` on the connected link's bus for the
guided steps, :func:`~robopose.drivers.calibration_frames.adopt` / ``clear`` for the servos'
registers — and samples the range step once per frame. Nothing here writes a file: a finished
calibration is left in the panel's ``result`` for the editor to write. Once the servos or the
config's calibration changed, the connection (which drives the arm as it was) is closed; the
editor connects again with the arm as reloaded.

Adopt and clear also work while not connected: the connect check refuses servos whose
registers the config did not record, which is what they are for. The port is then opened with
no servo checked (the connector on an arm without servos), only for the register work.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Protocol

import numpy as np

from robopose.drivers import ArmLink, FollowOptions
from robopose.drivers.calibration import CalibrationError, CalibrationSession, Step, positive_sense
from robopose.drivers.calibration_frames import SpecChange, adopt, clear
from robopose.drivers.servo_bus import ServoBus
from robopose.errors import BusError
from robopose.model import Arm
from robopose.ui import effects as fx
from robopose.ui.hardware.calibration_state import (
    CalibrationPanel,
    CalibrationResult,
    CalStep,
    Span,
    idle,
)
from robopose.ui.hardware.ports import Connection, Connector
from robopose.ui.hardware.state import HardwareState, LinkStatus, ServoRow

_STEPS = {Step.ZERO: CalStep.ZERO, Step.RANGE: CalStep.RANGE, Step.DIRECTION: CalStep.DIRECTION}


def result_of(changes: list[SpecChange], what: str) -> CalibrationResult:
    """The config keys ``servos.JOINT.KEY`` to write for ``changes``, and what changed in words."""
    values = tuple((("servos", c.joint, key), value)
                   for c in changes for key, value in c.values().items())
    lines = tuple(line for c in changes if c.changed for line in c.describe())
    return CalibrationResult(values, lines, what)


def open_bare(connect: Connector, arm: Arm, port: str) -> Connection:
    """``port`` opened through ``connect`` with no servo checked (register work only)."""
    return connect(replace(arm, servos=(), mirror=()), port, FollowOptions())


class BusOwner(Protocol):
    """What the calibration needs of the hardware session: its link (None: not connected),
    the arm it drives, its connector, and closing its connection."""

    @property
    def link(self) -> ArmLink | None: ...

    arm: Arm
    connect: Connector | None

    def close(self) -> None: ...


class Calibrator:
    """The calibration work of ``session`` (its connection, its arm, its connector)."""

    def __init__(self, session: BusOwner) -> None:
        self.session = session
        self.steps: CalibrationSession | None = None
        self._torque: dict[str, bool] = {}  # the panel's torque dots before the steps

    # -- effects ---------------------------------------------------------------------------

    def do(self, state: HardwareState, effect: fx.Calibrate) -> HardwareState:
        """Carry out ``effect``; a bus error ends the steps (torque restored) and is shown
        (a joint that did not move is not an error: its step stays)."""
        try:
            match effect.action:
                case fx.CalibrationAction.BEGIN:
                    return self._begin(state, effect.margin)
                case fx.CalibrationAction.NEXT:
                    return self._next(state, effect.margin)
                case fx.CalibrationAction.CANCEL:
                    return self._cancel(state)
                case fx.CalibrationAction.ADOPT | fx.CalibrationAction.CLEAR:
                    return self._registers(state, effect.action)
        except (BusError, CalibrationError, OSError) as exc:  # OSError: a port that will not open
            problems = self.close()
            return replace(state, calibration=idle(state.calibration),
                           servos=self._restored(state), message="calibration stopped: "
                           + "; ".join([str(exc).splitlines()[0], *problems]))
        raise TypeError(f"not a calibration action: {effect.action!r}")

    def _begin(self, state: HardwareState, margin: float) -> HardwareState:
        link = self.session.link
        if link is None or state.live or state.playing:
            return replace(state, calibration=idle(state.calibration),
                           message="calibrate: connect first (F10), not live or playing")
        self.close()
        arm = self.session.arm
        steps = CalibrationSession(arm, link.bus, margin)
        self._torque = {r.joint: r.torque for r in state.servos}
        self.steps = steps
        steps.begin()
        senses = tuple((s.joint, positive_sense(arm.tree.joint(s.joint))) for s in steps.specs)
        panel = CalibrationPanel(CalStep.ZERO, state.calibration.margin_text, len(steps.specs),
                                 arm.name, senses=senses)
        rows = tuple(replace(r, torque=False) for r in state.servos)
        return replace(state, calibration=panel, servos=rows,
                       message=f"calibrating: torque is off on {len(steps.specs)} servo(s)")

    def _next(self, state: HardwareState, margin: float) -> HardwareState:
        steps, panel = self.steps, state.calibration
        if steps is None:
            return replace(state, calibration=idle(panel), message="no calibration going")
        try:
            if steps.step is Step.ZERO:
                steps.capture_zero()
            elif steps.step is Step.RANGE:
                steps.margin = margin
                steps.finish_range()
            elif steps.step is Step.DIRECTION:
                steps.capture_direction()
                return self._finished(state, steps)
        except CalibrationError as exc:  # the step stays; the person does it again
            return replace(state, calibration=replace(panel, error=str(exc)), message=str(exc))
        panel = replace(panel, step=_STEPS[steps.step], error="")
        return replace(state, calibration=self._spans(panel, steps) if steps.step is Step.RANGE
                       else panel, message=panel.step.value.split(":")[0])

    def _finished(self, state: HardwareState, steps: CalibrationSession) -> HardwareState:
        changes = steps.result()
        unmoved = list(steps.unmoved)
        problems = self.close()
        notes = [f"did not move, direction kept: {', '.join(unmoved)}"] if unmoved else []
        result = result_of(changes, what="calibration")
        result = replace(result, lines=(*result.lines, *notes))
        state = replace(state, servos=self._restored(state))
        state = self._disconnected(state)
        return replace(state, calibration=replace(idle(state.calibration), step=CalStep.WRITING,
                                                  result=result),
                       message="; ".join(["calibration measured", *notes, *problems]))

    def _cancel(self, state: HardwareState) -> HardwareState:
        problems = self.close()
        return replace(state, calibration=idle(state.calibration), servos=self._restored(state),
                       message="; ".join(["calibration cancelled: torque as it was, nothing "
                                          "written", *problems]))

    def _registers(self, state: HardwareState, action: fx.CalibrationAction) -> HardwareState:
        """Adopt or clear the servos' calibration registers, on the link or a bare port."""
        if state.live or state.playing:
            return replace(state, calibration=idle(state.calibration),
                           message="stop live mode and playback first")
        self.close()
        work: Callable[[Arm, ServoBus], list[SpecChange]] = (
            adopt if action is fx.CalibrationAction.ADOPT else clear)
        what = ("adopted servo calibration" if action is fx.CalibrationAction.ADOPT
                else "cleared servo calibration")
        arm, link = self.session.arm, self.session.link
        if link is not None:
            changes = work(arm, link.bus)
            state = self._disconnected(state)
        else:
            if self.session.connect is None:
                return replace(state, calibration=idle(state.calibration), message="no bus here")
            bare = open_bare(self.session.connect, arm, state.port)
            try:
                changes = work(arm, bare.follower.link.bus)
            finally:
                bare.close()
        result = result_of(changes, what=what)
        return replace(state, calibration=replace(idle(state.calibration), step=CalStep.WRITING,
                                                  result=result), message=f"{what}: measured")

    # -- the frame -------------------------------------------------------------------------

    def tick(self, state: HardwareState) -> HardwareState:
        """Once per frame: sample the range step (the live bars); a panel whose steps ended
        under it (a lost port) goes idle."""
        steps, panel = self.steps, state.calibration
        if steps is None:
            live_step = panel.step in (CalStep.ZERO, CalStep.RANGE, CalStep.DIRECTION)
            return replace(state, calibration=idle(panel)) if live_step else state
        if steps.step is not Step.RANGE:
            return state
        try:
            now = steps.sample()
        except (BusError, CalibrationError, OSError) as exc:  # OSError: a port that will not open
            problems = self.close()
            return replace(state, calibration=idle(panel), servos=self._restored(state),
                           message="; ".join([f"calibration stopped: {exc}", *problems]))
        return replace(state, calibration=self._spans(panel, steps, now))

    def _spans(self, panel: CalibrationPanel, steps: CalibrationSession,
               now: np.ndarray | None = None) -> CalibrationPanel:
        zero = steps.zero
        if zero is None:
            return panel
        extremes = steps.range_ticks()
        spans = []
        for k, spec in enumerate(steps.specs):
            step = spec.servo_model.rad_per_tick
            lo, hi = extremes[spec.joint]
            at = int(now[k]) if now is not None else int(zero[k])
            spans.append(Span(spec.joint, (lo - int(zero[k])) * step, (hi - int(zero[k])) * step,
                              (at - int(zero[k])) * step))
        return replace(panel, spans=tuple(spans))

    # -- helpers ---------------------------------------------------------------------------

    def _restored(self, state: HardwareState) -> tuple[ServoRow, ...]:
        """The torque dots as they were before the steps."""
        return tuple(replace(r, torque=self._torque.get(r.joint, r.torque)) for r in state.servos)

    def _disconnected(self, state: HardwareState) -> HardwareState:
        """The connection closed: it drives the calibration it connected with."""
        self.session.close()
        return replace(state, status=LinkStatus.DISCONNECTED, live=False, settling=False,
                       servos=(), measured=None, commanded=None, taught=(), playing=False)

    def close(self) -> list[str]:
        """End the steps, torque back where it was on; the servos it could not restore."""
        steps, self.steps = self.steps, None
        return steps.close() if steps is not None else []

