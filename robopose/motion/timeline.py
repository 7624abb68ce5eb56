"""The immutable timeline that holds key frames (:mod:`robopose.motion.keyframe`).

A key frame sits at ``time`` [s] and names a pose: a (possibly masked) :class:`PartialPose`
or the name of a pose in the timeline's :class:`PoseLibrary`. It holds that pose for
``hold`` [s], then moves to the next key frame along its ``interpolation``, arriving at the
next key's time. Where that interpolation is smooth (a cubic), the key's tangents
(:mod:`robopose.motion.tangents`) may set the curve's slope at the key per joint. Every edit
returns a new timeline, so an editor's undo is a stack of them.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace

import numpy as np

from robopose.errors import ModelError
from robopose.model import JointTree, Pose
from robopose.motion.bounds import MAX_SAMPLES, MAX_TIME, sample_count
from robopose.motion.interpolation import Interpolation
from robopose.motion.keyframe import MIN_SEGMENT, Keyframe, KeyTangent, reshaped
from robopose.motion.poses import PartialPose, PoseLibrary, as_partial
from robopose.motion.tangents import Tangent, TangentMap, TangentMode, as_mode
from robopose.motion.tracks import KeySpec, Tracks

__all__ = ["MIN_SEGMENT", "KeyTangent", "Keyframe", "Timeline", "uniform_times"]

class Timeline:
    """An immutable, time-ordered sequence of key frames over one joint tree.

    Joints that a key frame leaves out are interpolated from the key frames that set them
    (each joint has its own track); a joint no key frame sets stays at the tree's zero pose.
    Followers (mimic joints) have no keys: every sample sets them from their leaders.
    """

    __slots__ = ("_keys", "_library", "_resolved", "_tracks", "_tree")

    def __init__(self, tree: JointTree, keys: Iterable[Keyframe] = (),
                 library: PoseLibrary | Mapping | None = None) -> None:
        self._tree = tree
        if library is None:
            library = PoseLibrary(tree)
        elif not isinstance(library, PoseLibrary):
            library = PoseLibrary(tree, library)
        elif library.tree != tree:
            raise ModelError("the pose library belongs to another joint tree")
        self._library = library
        keys = tuple(keys)
        resolved = []
        for i, key in enumerate(keys):
            if not isinstance(key, Keyframe):
                raise ModelError(f"key frame {i}: expected a Keyframe, got {type(key).__name__}")
            if isinstance(key.pose, str):
                resolved.append(library[key.pose])
            else:
                resolved.append(as_partial(tree, key.pose))
            if not key.departure <= MAX_TIME:
                raise ModelError(f"key frame {i} at {key.time:g} s: time + hold {key.departure:g} s "
                                 f"is past the longest timeline, {MAX_TIME:g} s")
            if i and key.time <= keys[i - 1].departure + MIN_SEGMENT * 0.5:
                prev = keys[i - 1]
                raise ModelError(
                    f"key frame {i} at {key.time:g} s must come after key frame {i - 1}'s "
                    f"time {prev.time:g} s + hold {prev.hold:g} s"
                )
        self._keys = tuple(replace(k, tangents=k.tangents.only(p)) if k.tangents else k
                           for k, p in zip(keys, resolved))
        self._resolved = tuple(resolved)
        self._tracks: Tracks | None = None

    # -- reading -------------------------------------------------------------------------

    @property
    def tree(self) -> JointTree:
        return self._tree

    @property
    def library(self) -> PoseLibrary:
        return self._library

    @property
    def keys(self) -> tuple[Keyframe, ...]:
        return self._keys

    def __len__(self) -> int:
        return len(self._keys)

    def __getitem__(self, index: int) -> Keyframe:
        return self._keys[index]

    def resolved(self, index: int) -> PartialPose:
        """Key frame ``index``'s pose with a library reference looked up."""
        return self._resolved[index]

    @property
    def duration(self) -> float:
        """From 0 to the end of the last key frame's hold [s]."""
        return self._keys[-1].departure if self._keys else 0.0

    @property
    def segment_durations(self) -> tuple[float, ...]:
        """Motion time between each key frame's departure and the next key [s]."""
        return tuple(b.time - a.departure for a, b in zip(self._keys, self._keys[1:]))

    def segment_at(self, t: float) -> int:
        """The index of the key frame whose hold or following segment contains ``t`` [s]."""
        if math.isnan(t):
            raise ModelError("a time must be a number of seconds, got nan")
        times = [k.time for k in self._keys]
        return max(int(np.searchsorted(times, t, side="right")) - 1, 0) if times else -1

    @property
    def unset_joints(self) -> tuple[str, ...]:
        """Independent joints that no key frame sets (they stay at the zero pose)."""
        used = {n for p in self._resolved for n in p}
        return tuple(n for n in self._tree.independent if n not in used)

    # -- sampling ------------------------------------------------------------------------

    @property
    def tracks(self) -> Tracks:
        """The compiled per-joint curves (built once, on first use)."""
        if self._tracks is None:
            specs = [KeySpec(k.time, k.hold, k.interpolation, p, k.tangents)
                     for k, p in zip(self._keys, self._resolved)]
            self._tracks = Tracks.build(self._tree, specs)
        return self._tracks

    def sample(self, t: float) -> Pose:
        """The pose at time ``t`` [s]; before 0 and after the end the ends are held."""
        return Pose(self._tree.names, self.tracks.sample_one(float(t)), tree=self._tree)

    def sample_many(self, times: Sequence[float] | np.ndarray, derivative: int = 0) -> np.ndarray:
        """Joint values at ``times`` [s], shape (T, N) in tree order; ``derivative`` 1 gives
        the velocities [unit/s] and 2 the accelerations [unit/s²] of the curves instead.

        Derivatives are exact (the segment cubics differentiated, not differences): at a key
        they are the right-sided ones (the segment that leaves it), zero before a joint's
        first key and from its last, and zero on a step segment (a step's jump has no finite
        velocity; :func:`~robopose.motion.check`'s differences of streamed samples show it).
        A follower's are its leader's times the mimic multiplier.
        """
        return self.tracks.sample(np.asarray(times, dtype=float), derivative)

    def sample_derivatives(self, times: Sequence[float] | np.ndarray
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Values [unit], velocities [unit/s] and accelerations [unit/s²] at ``times`` [s],
        each (T, N) in tree order (see :meth:`sample_many`)."""
        t = np.asarray(times, dtype=float)
        return self.tracks.sample(t), self.tracks.sample(t, 1), self.tracks.sample(t, 2)

    def sample_uniform(self, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
        """Samples every ``1/rate_hz`` s from 0 through the duration: ``(times, q)`` with
        shapes (T,) and (T, N)."""
        times = uniform_times(self.duration, rate_hz)
        return times, self.tracks.sample(times)

    # -- tangents ------------------------------------------------------------------------

    def tangents(self, index: int, joint: str) -> KeyTangent:
        """Joint ``joint``'s tangent at key frame ``index``: its mode (``AUTO_CLAMPED`` when
        none is stored) and the slopes [unit/s] the curve actually has there, for every mode —
        the auto-clamped and vector ones computed — so a graph view can draw the handles.

        ``in_slope`` is the end slope of the segment arriving at the key, ``out_slope`` the
        start slope of the one leaving it after its hold. A side whose segment is not smooth
        reports that segment's slope (linear: its secant; step, ease: 0), a side with no
        segment (before the joint's first key, after its last) 0. Raises ModelError for a key
        or joint that does not exist, a follower, or a key that does not set the joint.
        """
        self._check_keyed(index, joint)
        track = self.tracks.tracks[self._tree.index(joint)]
        slope_in, slope_out = track.slopes_at(index)
        return KeyTangent(self._keys[index].tangents.mode(joint), slope_in, slope_out)

    def joint_keys(self, joint: str) -> tuple[int, ...]:
        """The indices of the key frames that set ``joint`` (its track's keys, in time order;
        none for a follower or a joint no key sets)."""
        if joint not in self._tree:
            raise ModelError(f"unknown joint {joint!r}; the arm's joints: {', '.join(self._tree.names)}")
        return tuple(i for i, pose in enumerate(self._resolved) if joint in pose)

    def shaped_sides(self, index: int, joint: str) -> tuple[bool, bool]:
        """Whether joint ``joint``'s tangent at key frame ``index`` shapes the segment arriving
        at the key and the one leaving it: True where that segment is smooth (a graph view
        draws editable handles there). Raises as :meth:`tangents` does."""
        self._check_keyed(index, joint)
        track = self.tracks.tracks[self._tree.index(joint)]
        arrival, departure = track.key_knots[index]
        smooth = Interpolation.SMOOTH
        arriving = arrival > 0 and self._keys[int(track.first_key[arrival - 1])].interpolation is smooth
        leaving = departure < len(track.shapes) and self._keys[index].interpolation is smooth
        return arriving, leaving

    def with_tangent(self, index: int, joint: str, mode: TangentMode | str,
                     in_slope: float | None = None, out_slope: float | None = None) -> Timeline:
        """A timeline with joint ``joint``'s tangent at key frame ``index`` set.

        * ``AUTO_CLAMPED`` (removes the stored tangent) and ``VECTOR``: no slopes;
        * ``FREE``: ``in_slope`` and ``out_slope`` [unit/s]; one left None keeps the slope the
          curve has on that side now (so switching to free changes nothing until a handle moves);
        * ``ALIGNED``: one slope for both sides, given as ``in_slope`` or ``out_slope`` (both:
          they must be equal; a graph view passes the side whose handle is dragged); neither
          takes the mean of the current slopes of the sides that have a segment.

        Slopes are finite numbers; anything else, a key that does not set the joint, or slopes
        given to a mode that takes none is a ModelError. The tangent shapes only the smooth
        segments next to the key; it is kept (and saved) when they are not smooth.
        """
        self._check_keyed(index, joint)
        mode = as_mode(mode)
        if mode is TangentMode.FREE and (in_slope is None or out_slope is None):
            now = self.tangents(index, joint)
            in_slope = now.in_slope if in_slope is None else in_slope
            out_slope = now.out_slope if out_slope is None else out_slope
        elif mode is TangentMode.ALIGNED and in_slope is None and out_slope is None:
            now = self.tangents(index, joint)
            track = self.tracks.tracks[self._tree.index(joint)]
            arrival, departure = track.key_knots[index]
            sides = [now.in_slope] if arrival > 0 else []
            sides += [now.out_slope] if departure < len(track.shapes) else []
            in_slope = sum(sides) / len(sides) if sides else 0.0
        tangent = Tangent(mode, in_slope, out_slope)
        return self._replace(index, tangents=self._keys[index].tangents.with_tangent(joint, tangent))

    def _check_keyed(self, index: int, joint: str) -> None:
        self._check_index(index)
        if joint not in self._tree:
            raise ModelError(f"unknown joint {joint!r}; the arm's joints: {', '.join(self._tree.names)}")
        leader = self._tree.leader_of(joint)
        if leader is not None:
            raise ModelError(f"joint {joint!r} follows {leader!r} (a mimic joint) and has no keys "
                             f"(set tangents on {leader!r})")
        if joint not in self._resolved[index]:
            raise ModelError(f"key frame {index} at {self._keys[index].time:g} s does not set "
                             f"joint {joint!r}, so it has no tangent for it")

    # -- sampled keys --------------------------------------------------------------------

    def keyframe_at(self, t: float, interpolation: Interpolation = Interpolation.SMOOTH) -> Keyframe:
        """A key frame at ``t`` [s] holding the full interpolated pose there."""
        return Keyframe(t, PartialPose.from_pose(self._tree, self.sample(t)), interpolation)

    # -- edits ---------------------------------------------------------------------------

    def _with(self, keys: Iterable[Keyframe], library: PoseLibrary | None = None) -> Timeline:
        return Timeline(self._tree, keys, self._library if library is None else library)

    def add(self, key: Keyframe) -> Timeline:
        """A timeline with ``key`` inserted at its time."""
        return self._with(sorted((*self._keys, key), key=lambda k: k.time))

    def add_pose(self, time: float, pose: PartialPose | Pose | Mapping[str, float] | str,
                 interpolation: Interpolation = Interpolation.SMOOTH, hold: float = 0.0) -> Timeline:
        """A timeline with a key frame for ``pose`` (a pose or a library name) at ``time`` [s]."""
        if not isinstance(pose, str):
            pose = as_partial(self._tree, pose)
        return self.add(Keyframe(time, pose, interpolation, hold))

    def add_sampled(self, t: float, interpolation: Interpolation = Interpolation.SMOOTH) -> Timeline:
        """A timeline with a key frame made from the interpolated pose at ``t`` [s]."""
        return self.add(self.keyframe_at(t, interpolation))

    def delete(self, index: int) -> Timeline:
        self._check_index(index)
        return self._with(k for i, k in enumerate(self._keys) if i != index)

    def move(self, index: int, time: float) -> Timeline:
        """Key frame ``index`` moved to ``time`` [s]; the others stay where they are."""
        self._check_index(index)
        keys = list(self._keys)
        keys[index] = replace(keys[index], time=time)
        return self._with(sorted(keys, key=lambda k: k.time))

    def set_pose(self, index: int, pose: PartialPose | Pose | Mapping[str, float] | str) -> Timeline:
        self._check_index(index)
        if not isinstance(pose, str):
            pose = as_partial(self._tree, pose)
        return self._replace(index, pose=pose)

    def set_interpolation(self, index: int, interpolation: Interpolation) -> Timeline:
        self._check_index(index)
        return self._replace(index, interpolation=Interpolation(interpolation))

    def set_hold(self, index: int, hold: float) -> Timeline:
        """Key frame ``index`` holding for ``hold`` [s]; later key frames shift by the change,
        so every motion segment keeps its duration."""
        self._check_index(index)
        shift = float(hold) - self._keys[index].hold
        keys = [
            replace(k, hold=hold) if i == index else (replace(k, time=k.time + shift) if i > index else k)
            for i, k in enumerate(self._keys)
        ]
        return self._with(keys)

    def set_segment_duration(self, index: int, duration: float) -> Timeline:
        """The motion from key frame ``index`` to the next lasting ``duration`` [s]; later key
        frames shift by the change."""
        durations = list(self.segment_durations)
        if not 0 <= index < len(durations):
            raise ModelError(f"segment {index} does not exist; segments: 0..{len(durations) - 1}")
        durations[index] = duration
        return self.with_segment_durations(durations)

    def with_segment_durations(self, durations: Sequence[float], keep_shapes: bool = False) -> Timeline:
        """Key times rebuilt from the first key's time, the holds and these motion durations [s].

        Tangent slopes [unit/s] stay as they are, as a key dragged in time keeps its handles;
        with ``keep_shapes`` each is scaled with the motion on its side (old / new duration),
        so every segment keeps its shape, only slower or faster (the retime does this). An
        aligned tangent between two segments stretched differently takes the smaller factor."""
        if len(durations) != max(len(self._keys) - 1, 0):
            raise ModelError(f"expected {len(self._keys) - 1} segment durations, got {len(durations)}")
        if not self._keys:
            return self
        keys = [self._keys[0]]
        for key, d in zip(self._keys[1:], durations):
            if not (math.isfinite(d) and d >= MIN_SEGMENT):
                raise ModelError(f"a segment lasts at least {MIN_SEGMENT:g} s, got {d!r}")
            keys.append(replace(key, time=keys[-1].departure + float(d)))
        return self._with(reshaped(self._keys, self._resolved, keys) if keep_shapes else keys)

    def scaled(self, factor: float) -> Timeline:
        """Every time and hold multiplied by ``factor`` (> 1 plays slower), and every tangent
        slope divided by it: the same curves, played slower or faster."""
        if not (math.isfinite(factor) and factor > 0):
            raise ModelError(f"time scale must be a positive number, got {factor!r}")
        return self._with(replace(k, time=k.time * factor, hold=k.hold * factor,
                                  tangents=TangentMap({j: t.scaled(1 / factor, 1 / factor)
                                                       for j, t in k.tangents.items()}))
                          for k in self._keys)

    def with_library(self, library: PoseLibrary) -> Timeline:
        """The same key frames over another library (references are looked up again)."""
        return self._with(self._keys, library)

    def _replace(self, index: int, **changes) -> Timeline:
        return self._with(replace(k, **changes) if i == index else k for i, k in enumerate(self._keys))

    def _check_index(self, index: int) -> None:
        if not 0 <= index < len(self._keys):
            raise ModelError(f"key frame {index} does not exist; the timeline has {len(self._keys)}")

    # -- identity ------------------------------------------------------------------------

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Timeline):
            return NotImplemented
        return self._tree == other._tree and self._keys == other._keys and self._library == other._library

    def __hash__(self) -> int:
        return hash((self._keys, self._library))

    def __repr__(self) -> str:
        joints = ", ".join(self._tree.names)
        return f"Timeline({len(self._keys)} key frames, {self.duration:g} s, joints: {joints})"


def uniform_times(duration: float, rate_hz: float) -> np.ndarray:
    """``0, 1/rate, 2/rate, …`` up to ``duration`` [s] (inclusive when it falls on the grid).

    At most :data:`~robopose.motion.bounds.MAX_SAMPLES` samples; more is a ModelError, raised
    before anything is allocated."""
    count = sample_count(duration, rate_hz, MAX_SAMPLES, "sampling") + 1
    return np.arange(count) / rate_hz
