"""Pre-flight collision check: does a motion drive the arm into itself or its world?

Every sample at ``rate_hz`` is checked, and so is the motion between samples: no point of a
link moves farther between two samples than a bound from the joints' steps (each joint's step
times the farthest any point of the link's shapes can be from that joint, summed down the
chain; a prismatic step moves its subtree by the step itself). Two bodies close in by at most
the sum of their bounds, so an interval whose clearances at both ends add up to more than that
cannot hold a contact; any other interval is halved, sampling the motion itself at the middle,
until it is cleared or a contact is found. The bound assumes each joint moves one way within a
sample, which holds for every interpolation at any rate a driver streams at.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robopose.collision import CollisionChecker, Contact
from robopose.errors import ModelError
from robopose.model import Arm, JointKind, JointTree
from robopose.motion.animation import Animation
from robopose.motion.bounds import MAX_SAMPLES, sample_count
from robopose.motion.preflight import DEFAULT_RATE_HZ
from robopose.motion.timeline import Timeline

MIN_STEP = 1e-6  # [s] intervals are not halved below this; what is left is reported as contact


@dataclass(frozen=True)
class CollisionSpan:
    """One stretch [``start``, ``end``] s in contact; ``contact`` is the deepest pair at ``time``."""

    start: float
    end: float
    time: float
    contact: Contact

    @property
    def depth(self) -> float:
        """How far the shapes overlap at ``time`` [m] (0: touching)."""
        return max(-self.contact.distance, 0.0)

    def describe(self) -> str:
        c = self.contact
        span = f"{self.start:.3f} s" if self.end == self.start else f"{self.start:.3f}–{self.end:.3f} s"
        return (f"{c.first} hits {c.second} at {self.start:.3f} s (in contact {span}; deepest at "
                f"{self.time:.3f} s: {c.describe()})")


@dataclass(frozen=True)
class CollisionReport:
    """The result of :func:`check_collisions`: contact spans, the least clearance and when."""

    duration: float
    rate_hz: float
    spans: tuple[CollisionSpan, ...]
    clearance: float  # [m] the least clearance over every sample checked
    clearance_time: float  # [s]
    samples: int  # poses checked, subdivisions included

    @property
    def ok(self) -> bool:
        return not self.spans

    @property
    def first(self) -> CollisionSpan | None:
        return self.spans[0] if self.spans else None

    def format(self) -> str:
        head = (f"collisions: {self.duration:.3f} s at {self.rate_hz:g} Hz and between samples "
                f"({self.samples} poses)")
        if self.ok:
            return (f"{head}\nok: no contact; least clearance {self.clearance * 1000:.1f} mm at "
                    f"{self.clearance_time:.3f} s")
        lines = [head, f"{len(self.spans)} contact(s):"]
        lines.extend(f"  {s.describe()}" for s in self.spans)
        return "\n".join(lines)


def motion_bounds(tree: JointTree, checker: CollisionChecker) -> np.ndarray:
    """``W`` (N, N+1): a link ``L``'s points move at most ``Σ_j W[j, L] |Δq_j|`` [m].

    For a revolute joint ``j`` above ``L``, the farthest any point of ``L``'s shapes can be from
    ``j``'s origin: the origins' offsets down the chain, prismatic travel, and the shape's own
    reach from its link's origin; 1 for a prismatic joint; 0 for joints not above ``L``.
    """
    shapes = checker.shapes
    extent = np.zeros(len(tree) + 1)
    for link, a, b, r in zip(shapes.capsule_link, shapes.capsule_start, shapes.capsule_end,
                             shapes.capsule_radius):
        extent[link] = max(extent[link], np.linalg.norm(a) + r, np.linalg.norm(b) + r)
    for link, pose, half in zip(shapes.box_link, shapes.box_pose, shapes.box_half):
        extent[link] = max(extent[link], np.linalg.norm(pose[:3, 3]) + np.linalg.norm(half))
    weights = np.zeros((len(tree), len(tree) + 1))
    for link in range(1, len(tree) + 1):
        reach, i = extent[link], link - 1
        while i >= 0:  # walk up from the link's own joint, adding each offset passed
            joint = tree.joints[i]
            if joint.kind is JointKind.REVOLUTE:
                weights[i, link] = reach
            elif joint.kind is JointKind.PRISMATIC:
                weights[i, link] = 1.0
                reach += max(abs(joint.lower), abs(joint.upper))
            reach += float(np.linalg.norm(joint.origin_xyz))
            i = int(tree.parent_indices[i])
    return weights


def _closing(weights: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Bound on how much any pair can close in over each step ``dq`` (K, N): the two largest
    link displacements added (a world body does not move)."""
    move = np.abs(dq) @ weights
    if move.shape[1] < 2:
        return move.max(axis=1, initial=0.0)
    top = -np.partition(-move, 1, axis=1)[:, :2]
    return top.sum(axis=1)


def pair_closing(weights: np.ndarray, bodies: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Bound [m] on how much each pair (M, 2 body indices) can close in over each step ``dq``
    (K, N), as (K, M): the two bodies' own link moves added (a world body does not move)."""
    move = np.concatenate([np.abs(dq) @ weights, np.zeros((len(dq), 1))], axis=1)
    links = weights.shape[1]
    first, second = (np.where(bodies[:, k] < links, bodies[:, k], links) for k in (0, 1))
    return move[:, first] + move[:, second]


CHUNK_STEPS = 1 << 14  # sample intervals checked at once: memory stays bounded for any length


def check_collisions(arm: Arm, motion: Timeline | Animation, rate_hz: float = DEFAULT_RATE_HZ,
                     margin: float = 0.0, checker: CollisionChecker | None = None) -> CollisionReport:
    """Check ``motion`` for contacts closer than ``margin`` [m] (0: touching or overlapping).

    The sample grid is taken ``CHUNK_STEPS`` intervals at a time, so a day-long motion holds
    one chunk's samples and pair distances, not the whole grid's. In each, intervals are
    cleared first with the least clearance of all pairs, then pair by pair (each pair closes
    in by at most its own two links' bounds; bounding spheres first, exact distances where
    they do not suffice), and halved only where some pair is not cleared.
    """
    if arm.collision is None:
        raise ModelError(f"arm {arm.name!r} has no collision geometry (no collision: section)")
    timeline = motion  # sampled through the animation: its straight-line segments included
    if not (math.isfinite(rate_hz) and rate_hz > 0):
        raise ModelError(f"check rate must be a positive number of Hz, got {rate_hz!r}")
    checker = checker or CollisionChecker(arm.tree, arm.collision)
    weights = motion_bounds(arm.tree, checker)
    duration = timeline.duration
    # Counted before anything is allocated (an absurd rate or duration is a ModelError).
    steps = max(sample_count(duration, rate_hz, MAX_SAMPLES, "collision pre-flight",
                             ceil=True), 1)
    runs = _Runs()
    least, least_t, count = math.inf, 0.0, 0
    for s0 in range(0, steps, CHUNK_STEPS):
        s1 = min(s0 + CHUNK_STEPS, steps)
        # the same times as one linspace over the whole grid, the last exactly the duration
        times = np.arange(s0, s1 + 1) * (duration / steps)
        times[-1] = duration if s1 == steps else times[-1]
        t, c = _check_chunk(timeline, checker, weights, times, margin)
        if s0:  # the chunk's first sample is the previous chunk's last
            t, c = t[1:], c[1:]
        k = int(np.argmin(c))
        if c[k] < least:
            least, least_t = float(c[k]), float(t[k])
        count += len(t)
        runs.add(t, c)
    spans = _spans(timeline, checker, runs.finish(), margin)
    return CollisionReport(duration, float(rate_hz), spans, least + margin, least_t, count)


def _check_chunk(timeline, checker, weights, times, margin) -> tuple[np.ndarray, np.ndarray]:
    """Every pose checked over the grid ``times`` (samples and in between), in time order:
    their times and least clearances (0 for an interval that could not be cleared)."""
    q = timeline.sample_many(times)
    clear = checker.clearance(q) - margin
    seen_t, seen_c = [times], [clear]
    lo, hi = np.arange(len(times) - 1), np.arange(1, len(times))
    suspect = (clear[lo] > 0) & (clear[hi] > 0) & (clear[lo] + clear[hi] <= _closing(weights, q[hi] - q[lo]))
    lo, hi = lo[suspect], hi[suspect]
    ends = np.unique(np.concatenate([lo, hi]))
    # Lower bounds clear most (interval, pair) entries; exact distances only where they fail.
    at_ends = checker.pair_lower_bounds(q[ends]) - margin
    at_lo, at_hi = np.searchsorted(ends, lo), np.searchsorted(ends, hi)
    lo_p, hi_p = at_ends[at_lo], at_ends[at_hi]
    closing = pair_closing(weights, checker.pair_bodies, q[hi] - q[lo])
    k, m = np.nonzero((lo_p <= 0) | (hi_p <= 0) | (lo_p + hi_p <= closing))
    need = np.zeros(at_ends.shape, dtype=bool)
    need[at_lo[k], m] = need[at_hi[k], m] = True
    pose, pair = np.nonzero(need)
    at_ends[pose, pair] = checker.pair_distances_at(q[ends], pose, pair) - margin
    lo_p, hi_p = at_ends[at_lo], at_ends[at_hi]
    lo_t, hi_t, lo_q, hi_q = times[lo], times[hi], q[lo], q[hi]
    while len(lo_t):
        closing = pair_closing(weights, checker.pair_bodies, hi_q - lo_q)
        open_ = ((lo_p > 0) & (hi_p > 0) & (lo_p + hi_p <= closing)).any(axis=1)
        tiny = open_ & (hi_t - lo_t < MIN_STEP)
        if tiny.any():  # cannot be ruled out: count the interval as touching
            seen_t.append(0.5 * (lo_t[tiny] + hi_t[tiny]))
            seen_c.append(np.zeros(int(tiny.sum())))
        keep = open_ & ~tiny
        lo_t, hi_t, lo_q, hi_q, lo_p, hi_p = (a[keep] for a in (lo_t, hi_t, lo_q, hi_q, lo_p, hi_p))
        if not len(lo_t):
            break
        mid_t = 0.5 * (lo_t + hi_t)
        mid_q = timeline.sample_many(mid_t)
        mid_p = checker.pair_distances(mid_q) - margin
        seen_t.append(mid_t)
        seen_c.append(mid_p.min(axis=1, initial=np.inf))
        lo_t, hi_t = np.concatenate([lo_t, mid_t]), np.concatenate([mid_t, hi_t])
        lo_q, hi_q = np.concatenate([lo_q, mid_q]), np.concatenate([mid_q, hi_q])
        lo_p, hi_p = np.concatenate([lo_p, mid_p]), np.concatenate([mid_p, hi_p])
    all_t, all_c = np.concatenate(seen_t), np.concatenate(seen_c)
    order = np.argsort(all_t, kind="stable")
    return all_t[order], all_c[order]


class _Runs:
    """Runs of touching poses (clearance ≤ 0), fed in time order chunk by chunk; each kept
    as five times: the clear pose before it (None at the motion's start), its first and last
    touching poses, the clear pose after it (None at the end), and its deepest pose."""

    def __init__(self) -> None:
        self.done: list[tuple] = []
        self.open: list | None = None  # [before, first, last, deepest time, its clearance]
        self.last_t: float | None = None

    def add(self, t: np.ndarray, c: np.ndarray) -> None:
        if not len(t):
            return
        hit = c <= 0
        before = np.concatenate([[self.open is not None], hit[:-1]])
        after = np.concatenate([hit[1:], [False]])
        starts = np.flatnonzero(hit & ~before).tolist()
        stops = np.flatnonzero(hit & ~after).tolist()
        if self.open is not None:
            if hit[0]:
                starts.insert(0, 0)  # the open run goes on into this chunk
            else:
                self._close(float(t[0]))
        for a, b in zip(starts, stops):
            deep = a + int(np.argmin(c[a:b + 1]))
            if self.open is None:
                self.open = [float(t[a - 1]) if a else self.last_t, float(t[a]), float(t[b]),
                             float(t[deep]), float(c[deep])]
            else:
                self.open[2] = float(t[b])
                if c[deep] < self.open[4]:
                    self.open[3:] = [float(t[deep]), float(c[deep])]
            if b < len(t) - 1:
                self._close(float(t[b + 1]))
        self.last_t = float(t[-1])

    def _close(self, after: float | None) -> None:
        if self.open is None:  # nothing to close
            return
        before, first, last, deep_t, _ = self.open
        self.done.append((before, first, last, after, deep_t))
        self.open = None

    def finish(self) -> list[tuple]:
        if self.open is not None:
            self._close(None)
        return self.done


def _spans(timeline, checker, runs: list[tuple], margin: float) -> tuple[CollisionSpan, ...]:
    """Each run of touching poses as a span, its ends found to ``ONSET_STEPS`` halvings of the
    interval to the clear pose beside it, with its deepest pair."""
    if not runs:
        return ()
    before, first, last, after, deep = (np.array([np.nan if v is None else v for v in col])
                                        for col in zip(*runs))
    # A run's start lies between the clear pose before it and its first touching one, its
    # end between its last touching pose and the clear one after it.
    clear_t = np.concatenate([np.where(np.isnan(before), first, before),
                              np.where(np.isnan(after), last, after)])
    found = _edges(timeline, checker, clear_t, np.concatenate([first, last]), margin)
    starts, ends = found[:len(runs)], found[len(runs):]
    out = []
    for start, end, t in zip(starts, ends, deep):
        pose = timeline.sample_many(np.array([t]))[0]
        contacts = checker.contacts(pose, margin=margin + 1e-12) or checker.contacts(pose)
        out.append(CollisionSpan(float(start), float(end), float(t), contacts[0]))
    return tuple(out)


ONSET_STEPS = 12  # halvings of a sample interval: 10 ms / 4096 at 100 Hz


def _edges(timeline, checker, clear_t: np.ndarray, hit_t: np.ndarray, margin: float) -> np.ndarray:
    """For each pair of times, the time nearest ``clear_t`` known to touch, by halving."""
    clear_t, hit_t = clear_t.astype(float), hit_t.astype(float)
    if not len(clear_t):
        return hit_t
    for _ in range(ONSET_STEPS):
        mid = 0.5 * (clear_t + hit_t)
        touching = checker.clearance(timeline.sample_many(mid)) - margin <= 0
        hit_t = np.where(touching, mid, hit_t)
        clear_t = np.where(touching, clear_t, mid)
    return hit_t
