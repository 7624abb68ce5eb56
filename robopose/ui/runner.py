"""What the timeline and hardware panels do once per frame, outside the pure state.

:class:`PanelRuntime` holds the imperative parts — the hardware session (bus I/O), the
animation storage (file I/O) and a render job — and :meth:`PanelRuntime.frame` runs them with
the frame's clock time: the playhead advances by the time that passed, file effects are done,
a few frames are rendered, the hardware session streams or polls, and a captured pose lands in
the library or on the timeline.
"""

from __future__ import annotations

from dataclasses import replace

from robopose.errors import RoboposeError
from robopose.ui.draw.render import RenderSettings
from robopose.ui.editor import editing
from robopose.ui.hardware.session import HardwareSession
from robopose.ui.hardware.state import CaptureTarget
from robopose.ui.spine import _timeline
from robopose.ui.timeline import edit as te
from robopose.ui.timeline import files as tf
from robopose.ui.timeline.render_job import RenderJob
from robopose.ui.timeline.state import FileEffectKind

RENDER_FRAMES_PER_FRAME = 2
MAX_FRAME_DT = 0.25  # [s] a longer pause (a file dialog, a stall) does not jump the playhead


class PanelRuntime:
    """The panels' I/O for the editor loop; every part is optional (tests leave some out)."""

    def __init__(self, hardware: HardwareSession | None = None,
                 storage: tf.AnimationStorage | None = None,
                 render_settings: RenderSettings | None = None) -> None:
        self.hardware = hardware
        self.storage = storage
        self.render_settings = render_settings
        self.render: RenderJob | None = None
        self._last: float | None = None

    def frame(self, state, now: float):
        """``state`` after this frame's panel work; ``now`` [s] is the loop's clock."""
        dt = 0.0 if self._last is None else min(max(now - self._last, 0.0), MAX_FRAME_DT)
        self._last = now
        if self.hardware is not None:  # live: the playback keeps to the driver's ticks
            dt = self.hardware.playback_step(state.hardware, dt)
        if state.timeline.playback.playing:
            state = _timeline(state, te.apply_timeline(state.timeline, te.Advance(dt)),
                              edit_focus=False)
        if state.timeline.effects:
            state = self._files(state)
        if self.render is not None:
            state = self._render_step(state)
        if self.hardware is not None:
            state = self._hardware(state, now)
        return state

    def _files(self, state):
        ts = tf.perform_files(state.timeline, self.storage)
        for effect in ts.effects:  # what is left is rendering
            if effect.kind is FileEffectKind.RENDER and self.render is None:
                try:
                    self.render = RenderJob(effect.animation, effect.path, self.render_settings)
                except (RoboposeError, OSError) as exc:
                    ts = te.apply_timeline(ts, tf.FileFailed(f"render failed: {exc}"))
        return _timeline(state, replace(ts, effects=()), edit_focus=False)

    def _render_step(self, state):
        try:
            done, total = self.render.step(RENDER_FRAMES_PER_FRAME)
        except (RoboposeError, OSError) as exc:
            self.render = None
            return _timeline(state, te.apply_timeline(state.timeline,
                                                      tf.FileFailed(f"render failed: {exc}")))
        if self.render.finished:
            folder = self.render.folder
            self.render = None
            ts = te.apply_timeline(state.timeline, tf.RenderProgress(done, total))
            return _timeline(state, replace(ts, message=f"rendered {total} frames to {folder}"))
        return replace(state, timeline=te.apply_timeline(state.timeline,
                                                         tf.RenderProgress(done, total)))

    def _hardware(self, state, now: float):
        before = state.hardware
        h = self.hardware.run(before, state.doc.pose, now, state.timeline.animation,
                              state.doc.arm)
        captured, h = h.captured, replace(h, captured=None)
        state = replace(state, hardware=h)
        if h.message != before.message and h.message:
            state = replace(state, message=h.message)
        if captured is None:
            return state
        if captured.target is CaptureTarget.KEY:
            return _timeline(state, te.apply_timeline(state.timeline, te.AddKey(captured.pose)))
        names = {n for n, _ in state.library}
        name = next(f"captured_{k}" for k in range(1, len(names) + 2)
                    if f"captured_{k}" not in names)
        held = replace(state, doc=replace(state.doc, pose=captured.pose))
        return editing.save_pose(held, name)

    def close(self) -> None:
        if self.hardware is not None:
            self.hardware.close()
