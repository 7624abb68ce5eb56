"""The timeline panel's state: an animation being edited, the playhead, playback, pre-flight marks.

Plain frozen data over :mod:`robopose.motion`, no pygame. :mod:`robopose.ui.timeline.edit` turns
one state into the next; :mod:`robopose.ui.timeline.view` draws it. Every edit of the animation
goes through :func:`edited`, which keeps the undo stack and recomputes the pre-flight marks, so
no edit can skip either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import Enum
from pathlib import Path
from typing import Any

from robopose.errors import ModelError, RoboposeError
from robopose.model import Arm, Pose
from robopose.motion import (
    Animation,
    Interpolation,
    Keyframe,
    Marker,
    PartialPose,
    PathError,
    PathFailure,
    PoseLibrary,
    PreflightReport,
    Quantity,
    Timeline,
    check,
)
from robopose.motion.collision_check import CollisionReport, check_collisions
from robopose.ui.editor.collisions import checker_for
from robopose.ui.effects import FileEffect
from robopose.ui.timeline.dope_state import SheetState
from robopose.ui.timeline.played import line_failure, played_pose
from robopose.ui.timeline.transport import Transport

HISTORY_LIMIT = 200  # undo steps kept
MIN_SPAN = 2.0  # [s] the shortest stretch of time the strip shows
SPEEDS = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0)  # playback speed factors offered
MARK_RATE_HZ = 100.0  # [Hz] the pre-flight grid (the rate the driver streams at)


class Focus(Enum):
    """Which undo stack the editor's undo and redo work on: the panel edited last."""

    EDITOR = "editor"
    TIMELINE = "timeline"


class TimelineDragKind(Enum):
    KEY = "key"  # retiming a key frame
    PLAYHEAD = "playhead"  # scrubbing


@dataclass(frozen=True)
class TimelineDrag:
    """A drag on the strip: what moves, the time under the pointer at the start [s], the
    animation before it (one undo step for the whole drag) and the strip's span then [s]."""

    kind: TimelineDragKind
    grab: float
    before: Animation
    span: float
    index: int | None = None
    key_time: float = 0.0  # [s] the dragged key's time at the start


@dataclass(frozen=True)
class Mark:
    """A pre-flight problem placed on the strip: ``segment`` (key index it follows), the stretch
    [``start``, ``end``] s, the joint and what it exceeds (``quantity`` None: a collision, and
    ``joint`` the first link of the pair), and a short label."""

    segment: int
    start: float
    end: float
    joint: str
    quantity: Quantity | None
    label: str
    detail: str
    line: bool = False  # a straight-line segment the arm cannot follow (``quantity`` None)

    @property
    def collision(self) -> bool:
        return self.quantity is None and not self.line


class TimelineQuestion(Enum):
    """Yes/no prompts of the timeline panel."""

    DISCARD_FOR_OPEN = "Discard the unsaved animation changes and open another file?"
    DISCARD_FOR_NEW = "Discard the unsaved animation changes and start a new one?"


@dataclass(frozen=True)
class Playback:
    """Whether the playhead runs, and at which ``speed`` factor (2: twice as fast)."""

    playing: bool = False
    speed: float = 1.0


@dataclass(frozen=True)
class TimelineState:
    """Everything the timeline panel knows at one moment.

    ``arm_file`` is the arm config's path on disk (absolute), so a saved animation can name it
    relative to its own folder; ``saved`` is the animation as last read or written.
    """

    arm: Arm
    animation: Animation
    saved: Animation
    path: Path | None = None
    arm_file: Path | None = None
    playhead: float = 0.0  # [s]
    playback: Playback = field(default_factory=Playback)
    selected: int | None = None  # key frame index
    drag: TimelineDrag | None = None
    undo: tuple[Animation, ...] = ()
    redo: tuple[Animation, ...] = ()
    onion: bool = True
    new_interpolation: Interpolation = Interpolation.SMOOTH
    marks: tuple[Mark, ...] = ()
    report: PreflightReport | None = None
    recent: tuple[Path, ...] = ()
    recent_file: Path | None = None
    question: TimelineQuestion | None = None
    pending_open: Path | None = None
    effects: tuple[FileEffect, ...] = ()  # file work for the runner, gathered by the spine
    message: str = ""
    render_progress: tuple[int, int] | None = None  # (frames done, total) while rendering
    sheet: SheetState = field(default_factory=SheetState)
    transport: Transport = field(default_factory=Transport)

    @property
    def timeline(self) -> Timeline:
        return self.animation.timeline

    @property
    def markers(self) -> tuple[Marker, ...]:
        """The animation's markers, in time order."""
        return self.animation.markers

    @property
    def dirty(self) -> bool:
        return self.animation != self.saved

    @property
    def duration(self) -> float:
        return self.animation.duration

    @property
    def repeats(self) -> bool:
        return self.animation.loop.repeats

    @property
    def sheet_shown(self) -> bool:
        """Whether the dope sheet is on screen (by default: while the animation has key
        frames or a file)."""
        return self.sheet.is_shown(len(self.timeline) > 0 or self.path is not None)

    def pose_at_playhead(self) -> Pose | None:
        """The interpolated pose under the playhead, or None without key frames."""
        if not len(self.timeline):
            return None
        return played_pose(self.animation, self.playhead)

    def onion_poses(self) -> tuple[Pose, ...]:
        """The previous and next key poses around the playhead (for faint ghosts)."""
        if not self.onion or not len(self.timeline):
            return ()
        keys = self.timeline.keys
        before = [k for k in keys if k.time < self.playhead - 1e-9]
        after = [k for k in keys if k.time > self.playhead + 1e-9]
        times = ([before[-1].time] if before else []) + ([after[0].time] if after else [])
        return tuple(played_pose(self.animation, t) for t in times)

    def span(self) -> float:
        """The stretch of time the strip shows [s], from 0."""
        if self.drag is not None:
            return self.drag.span
        end = max(self.duration, self.playhead)
        return max(MIN_SPAN, end * 1.1 + 0.25)


def new_animation(arm: Arm, arm_path: Path | str = "arm.yaml") -> Animation:
    """An empty animation for ``arm`` (played once)."""
    return Animation(Path(arm_path), Timeline(arm.tree))


def marks_of(report: PreflightReport, timeline: Timeline) -> tuple[Mark, ...]:
    """The report's excesses placed on the strip, each with the joint named."""
    out = []
    for e in report.excesses:
        segment = timeline.segment_at(e.time)
        if e.quantity is Quantity.POSITION:
            label = f"{e.joint} past its limit"
        else:
            label = f"{e.joint} {e.quantity.value} {e.ratio:.1f}x cap"
        out.append(Mark(segment, e.start, e.end, e.joint, e.quantity, label, e.describe()))
    return tuple(out)


def collision_marks(report: CollisionReport, timeline: Timeline) -> tuple[Mark, ...]:
    """The collision pre-flight's contact spans placed on the strip, each with its pair."""
    out = []
    for span in report.spans:
        c = span.contact
        out.append(Mark(timeline.segment_at(span.start), span.start, span.end, c.first, None,
                        f"{c.first} hits {c.second}", span.describe()))
    return tuple(out)


def line_mark(failure: PathError, timeline: Timeline) -> Mark:
    """A straight line the arm cannot follow placed on the strip: its segment, from where it
    fails to the segment's end."""
    end = timeline[failure.segment + 1].time
    joint = failure.joint or failure.effector
    what = "flips" if failure.failure is PathFailure.DISCONTINUOUS else "leaves the reach"
    return Mark(failure.segment, failure.time, max(end, failure.time), joint, None,
                f"line of {failure.effector} {what}", str(failure), line=True)


def preflight(arm: Arm, animation: Animation) -> tuple[PreflightReport | None, tuple[Mark, ...]]:
    """The pre-flight report and marks of ``animation`` on ``arm`` (none without two keys):
    the limit and cap excesses, then, for an arm with collision geometry, the contacts; for a
    straight-line segment the arm cannot follow, no report and that line's mark alone."""
    if len(animation.timeline) < 2 or animation.tree.names != arm.tree.names:
        return None, ()
    failure = line_failure(animation)
    if failure is not None:  # no motion to check past it: the line is what to fix first
        return None, (line_mark(failure, animation.timeline),)
    report = check(arm, animation, MARK_RATE_HZ)
    marks = marks_of(report, animation.timeline)
    if arm.collision is not None:
        marks += collision_marks(_contacts(arm, animation), animation.timeline)
    return report, marks


_last_contacts: list = []  # [(arm, animation, report)]: a drag that did not move a key, undo


def _contacts(arm: Arm, animation: Animation) -> CollisionReport:
    """The collision pre-flight of ``animation`` (about 12 ms for 10 s of the OMX), reused
    while the animation is unchanged (a key dragged without leaving its snap step)."""
    for seen_arm, seen, report in _last_contacts:
        if seen_arm is arm and seen == animation:
            return report
    report = check_collisions(arm, animation, MARK_RATE_HZ, checker=checker_for(arm))
    _last_contacts[:] = [(arm, animation, report), *_last_contacts[:1]]
    return report


def with_animation(state: TimelineState, animation: Animation, check: bool = True,
                   **changes: Any) -> TimelineState:
    """``state`` showing ``animation`` (marks recomputed unless not ``check``: then the last
    ones stand until the next check; selection and playhead kept in range)."""
    report, marks = preflight(state.arm, animation) if check else (state.report, state.marks)
    n = len(animation.timeline)
    selected = changes.pop("selected", state.selected)
    if selected is not None and not 0 <= selected < n:
        selected = n - 1 if n else None
    sheet = changes.pop("sheet", state.sheet)
    if sheet.selection:
        timeline = animation.timeline
        kept = frozenset((i, j) for i, j in sheet.selection
                         if i < n and j in timeline.resolved(i))
        if kept != sheet.selection:
            sheet = replace(sheet, selection=kept)
    return replace(state, animation=animation, report=report, marks=marks, selected=selected,
                   sheet=sheet, **changes)


def edited(state: TimelineState, animation: Animation, message: str,
           before: Animation | None = None, **changes: Any) -> TimelineState:
    """``state`` after an edit to ``animation``: one undo step back to ``before`` (default:
    the current animation); nothing is recorded when the animation did not change."""
    before = state.animation if before is None else before
    if animation == before:
        return with_animation(state, animation, message=message, **changes)
    undo = (*state.undo, before)[-HISTORY_LIMIT:]
    return with_animation(state, animation, undo=undo, redo=(), message=message, **changes)


def initial_timeline(arm: Arm, animation: Animation | None = None, path: Path | None = None,
                     arm_file: Path | None = None, recent: tuple[Path, ...] = (),
                     recent_file: Path | None = None) -> TimelineState:
    """A timeline panel for ``arm``, on ``animation`` (default: a new, empty one)."""
    if animation is None:
        animation = new_animation(arm, arm_file.name if arm_file is not None else "arm.yaml")
    if animation.tree.names != arm.tree.names:
        raise ModelError(f"the animation's joints ({', '.join(animation.tree.names)}) are not "
                         f"the arm's ({', '.join(arm.tree.names)})")
    state = TimelineState(arm=arm, animation=animation, saved=animation, path=path,
                          arm_file=arm_file, recent=recent, recent_file=recent_file)
    return with_animation(state, animation)


def snap(t: float, step: float = 0.05) -> float:
    """``t`` [s] rounded to the nearest ``step`` [s], never below 0."""
    return max(0.0, round(t / step) * step) if step > 0 else max(0.0, t)


def clamp_playhead(state: TimelineState, t: float) -> float:
    """``t`` [s] within what the strip shows: past the last key is allowed (that is where the
    next key goes); the strip widens as the playhead reaches its right end."""
    return min(max(0.0, float(t)), state.span()) if math.isfinite(t) else 0.0


def _carry(arm: Arm, pose: PartialPose) -> dict[str, float]:
    """``pose``'s values for ``arm``'s tree: joints that are gone are dropped, and a joint that
    became a follower (mimic) hands its value to its leader where the pose does not set the
    leader itself (followers are never keyed)."""
    tree = arm.tree
    kept = {n: v for n, v in pose.items() if n in tree and n not in tree.followers}
    for name, value in pose.items():
        leader = tree.leader_of(name) if name in tree else None
        if leader is not None and leader not in kept:
            kept[leader] = tree.leader_value(name, value)
    return kept


def rebase(ts: TimelineState, arm: Arm) -> TimelineState:
    """``ts`` over ``arm``: key poses keep the joints that still exist (new joints are left to
    interpolate from the keys that set them); undo history of the old structure is dropped."""
    if ts.animation.tree == arm.tree:
        return with_animation(replace(ts, arm=arm), ts.animation)
    try:
        library = PoseLibrary(arm.tree, {n: v for n, p in ts.timeline.library.items()
                                         if (v := _carry(arm, p))})
        keys = []
        for i, key in enumerate(ts.timeline.keys):
            values = _carry(arm, ts.timeline.resolved(i))
            if isinstance(key.pose, str) and key.pose in library:
                keys.append(replace(key, pose=key.pose))
            elif values:
                keys.append(replace(key, pose=PartialPose(arm.tree, values)))
        timeline = Timeline(arm.tree, [k for k in keys if isinstance(k, Keyframe)], library)
    except RoboposeError as exc:
        timeline = Timeline(arm.tree)
        message = f"the animation could not follow the new structure ({exc}); it is empty now"
    else:
        message = "the animation follows the new joint structure"
    animation = ts.animation.with_timeline(timeline)
    saved = ts.saved.with_timeline(Timeline(arm.tree)) if ts.saved.tree != arm.tree else ts.saved
    return with_animation(replace(ts, arm=arm, undo=(), redo=(), drag=None, saved=saved),
                          animation, message=message)
