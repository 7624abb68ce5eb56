"""The runner: carries out the effects the state queued, and feeds every outcome back as a
command through :func:`robopose.ui.spine.apply`.

The state never does I/O; :class:`Runner` holds every imperative part the editor has — the arm
files (:class:`Storage`), the animation files (:class:`AnimationStorage`), a render job and the
hardware session (the bus) — and, once per frame (:meth:`Runner.frame`), with the frame's clock
time: advances the playhead by the time that passed (at the driver's ticks while live), carries
out the queued effects in order (a stop first), renders a few frames, and lets the hardware
session carry out the bus effects and tick. Outcomes come back as commands: ``Saved`` /
``Failed`` for the arm, ``Opened`` / ``SavedAnimation`` / ``FileFailed`` / ``RenderProgress``
for the timeline, ``Copied`` / ``Pasted`` for the clipboard, ``HardwareReport`` /
``CapturedPose`` for the bus.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Protocol

from robopose.config.files import read_text
from robopose.errors import RoboposeError
from robopose.model import Arm
from robopose.motion import Animation
from robopose.ui import commands as c
from robopose.ui import effects as fx
from robopose.ui.clipboard import Clipboard, MemoryClipboard
from robopose.ui.document import Document
from robopose.ui.draw.render import RenderSettings
from robopose.ui.editor import recovery
from robopose.ui.hardware.calibration_files import write_calibration
from robopose.ui.hardware.calibration_state import CalibrationMeasured
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.spine import apply, on_timeline
from robopose.ui.state import EditorState
from robopose.ui.timeline import commands as tc
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.files import AnimationStorage, write_recent
from robopose.ui.timeline.render_job import RenderJob

RENDER_FRAMES_PER_FRAME = 2
MAX_FRAME_DT = 0.25  # [s] a longer pause (a file dialog, a stall) does not jump the playhead

# What the status line calls each kind of file work when it fails.
_WHAT = {fx.WriteArm: "save", fx.WriteRecovery: "autosave", fx.DeleteRecovery: "discard",
         fx.ReadAnimation: "open", fx.WriteAnimation: "save", fx.WriteRecent: "remember",
         fx.RenderAnimation: "render", fx.WriteCalibration: "calibrate"}


class Storage(Protocol):
    """How arms (and, for the recovery file, animations) are written and read:
    ``robopose.config`` provides these."""

    def save_arm(self, arm: Arm, path: Path) -> Arm: ...

    def dump_arm(self, arm: Arm) -> str: ...

    def parse_arm(self, text: str) -> Arm: ...

    def dump_animation(self, animation: Animation) -> str: ...

    def parse_animation(self, text: str, arm: Arm) -> Animation: ...


class Runner:
    """The editor's I/O; every part is optional (tests leave some out): without ``storage``
    saving says so, without ``animations`` animation files do, without ``hardware`` the bus;
    without ``clipboard`` copies stay inside the editor."""

    def __init__(self, hardware: HardwareSession | None = None,
                 animations: AnimationStorage | None = None,
                 render_settings: RenderSettings | None = None,
                 storage: Storage | None = None,
                 clipboard: Clipboard | None = None) -> None:
        self.hardware = hardware
        self.animations = animations
        self.render_settings = render_settings
        self.storage = storage
        self.clipboard: Clipboard = clipboard if clipboard is not None else MemoryClipboard()
        self.render: RenderJob | None = None
        self._last: float | None = None

    # -- the frame -------------------------------------------------------------------------

    def frame(self, state: EditorState, now: float) -> EditorState:
        """``state`` after this frame's I/O; ``now`` [s] is the loop's clock (``Tick``: the
        autosave's)."""
        state = apply(state, c.Tick(now))
        dt = 0.0 if self._last is None else min(max(now - self._last, 0.0), MAX_FRAME_DT)
        self._last = now
        if self.hardware is not None:  # live: the playback keeps to the driver's ticks
            dt = self.hardware.playback_step(state.hardware, dt)
        if state.timeline.playback.playing:
            state = apply(state, tc.Advance(dt))
        state = self.carry_out(state)
        if self.render is not None:
            state = self._render_step(state)
        bus = tuple(e for e in state.effects if isinstance(e, fx.BUS_EFFECTS))
        state = replace(state, effects=tuple(e for e in state.effects
                                             if not isinstance(e, fx.BUS_EFFECTS)))
        if self.hardware is not None:
            state = self._bus(state, self.hardware, bus, now)
        elif bus:
            state = apply(state, c.Failed("the bus is not available here"))
        return state

    def carry_out(self, state: EditorState) -> EditorState:
        """Do the queued file work, in order, and apply each outcome (which may queue more);
        bus effects stay queued for the frame's hardware step (it needs the frame's pose)."""
        while any(not isinstance(e, fx.BUS_EFFECTS) for e in state.effects):
            queued = state.effects
            bus = tuple(e for e in queued if isinstance(e, fx.BUS_EFFECTS))
            state = replace(state, effects=bus)
            for effect in queued:
                if isinstance(effect, (fx.CopyText, fx.ReadClipboard)):
                    state = self._clipboard(state, effect)
                elif not isinstance(effect, fx.BUS_EFFECTS):
                    state = self._file(state, effect)
        return state

    def _clipboard(self, state: EditorState, effect: fx.ClipboardEffect) -> EditorState:
        match effect:
            case fx.CopyText(text, what):
                return apply(state, c.Copied(what, self.clipboard.put(text)))
            case fx.ReadClipboard():
                return apply(state, c.Pasted(self.clipboard.get()))

    # -- files -----------------------------------------------------------------------------

    def _file(self, state: EditorState, effect: fx.FileEffect) -> EditorState:
        try:
            return self._do_file(state, effect)
        except (RoboposeError, OSError) as exc:
            message = f"{_WHAT[type(effect)]} failed: {exc}"
            if isinstance(effect, (fx.WriteArm, fx.WriteRecovery, fx.DeleteRecovery)):
                return apply(state, c.Failed(message))
            return apply(state, tf.FileFailed(message))

    def _do_file(self, state: EditorState, effect: fx.FileEffect) -> EditorState:
        match effect:
            case fx.WriteArm(arm, path):
                if self.storage is None:
                    raise RoboposeError("saving is not available here")
                written = self.storage.save_arm(arm, path)
                return apply(state, c.Saved(Document(written, state.doc.pose, state.doc.targets)))
            case fx.WriteRecovery(path, doc, animation):
                if self.storage is not None:
                    text = recovery.encode(doc, self.storage.dump_arm, animation,
                                           self.storage.dump_animation)
                    recovery.write_atomic(path, text)
                return state
            case fx.DeleteRecovery(path):
                path.unlink(missing_ok=True)
                return state
            case fx.WriteRecent(path, recent):
                write_recent(path, recent)
                return state
            case fx.WriteCalibration():
                return apply(state, write_calibration(effect))
            case fx.RenderAnimation(animation, folder):
                if self.render is None:
                    self.render = RenderJob(animation, folder, self.render_settings)
                return state
        files = self.animations
        if files is None:
            raise RoboposeError("animation files are not available here")
        match effect:
            case fx.ReadAnimation(path):
                animation = files.load_animation(path, state.timeline.arm)
                return apply(state, tf.Opened(animation, path))
            case fx.WriteAnimation(animation, path):
                if not path.parent.is_dir():  # a typo should not make folders
                    raise RoboposeError(f"no folder {path.parent}")
                return apply(state, tf.SavedAnimation(files.save_animation(animation, path)))
        raise TypeError(f"not a file effect: {effect!r}")

    def _render_step(self, state: EditorState) -> EditorState:
        job = self.render
        assert job is not None
        try:
            done, total = job.step(RENDER_FRAMES_PER_FRAME)
        except (RoboposeError, OSError) as exc:
            self.render = None
            return apply(state, tf.FileFailed(f"render failed: {exc}"))
        state = apply(state, tf.RenderProgress(done, total))
        if job.finished:
            self.render = None
            done_message = f"rendered {total} frames to {job.folder}"
            state = on_timeline(state, replace(state.timeline, message=done_message))
        return state

    # -- the bus ---------------------------------------------------------------------------

    def _bus(self, state: EditorState, session: HardwareSession, bus: tuple[fx.BusEffect, ...],
             now: float) -> EditorState:
        h = session.run(replace(state.hardware, effects=bus), state.doc.pose, now,
                        state.timeline.animation, state.doc.arm)
        captured, measured = h.captured, h.calibration.result
        h = replace(h, calibration=replace(h.calibration, result=None))
        state = apply(state, c.HardwareReport(replace(h, captured=None)))
        if captured is not None:
            state = apply(state, c.CapturedPose(captured.pose, captured.target))
        if measured is not None:
            state = apply(state, CalibrationMeasured(measured))
        return state

    # -- start and end ---------------------------------------------------------------------

    def offer_recovery(self, state: EditorState) -> EditorState:
        """At start: when a readable recovery file exists, ask whether to restore it (a damaged
        animation in it is left out, with a note; the document is still offered)."""
        path, storage = state.recovery, self.storage
        if path is None or storage is None or not path.exists():
            return state
        try:
            text = read_text(path)
            doc = recovery.decode(text, storage.parse_arm, str(path))
        except (RoboposeError, OSError) as exc:
            return replace(state, message=f"ignored the recovery file: {exc}")
        animation: Animation | None
        try:
            animation = recovery.decode_animation(text, doc.arm, storage.parse_animation,
                                                  str(path))
        except RoboposeError as exc:
            animation, state = None, replace(state, message=f"left out of the recovery: {exc}")
        if doc == state.doc and (animation is None or animation == state.timeline.animation):
            return state
        return apply(state, c.OfferRestore(doc, animation))

    def close(self) -> None:
        if self.hardware is not None:
            self.hardware.close()
