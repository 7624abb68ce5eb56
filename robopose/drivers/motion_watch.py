"""Watching the measured motion while streaming: a servo that stopped following its goals, or
one that moves faster than its cap, over a window of ticks rather than a single one.

Both checks look at Present Position over the last ``window`` [s] (100 ms by default), each
servo against the newest sample it answered at least a window ago:

- **stopped following**: over the whole window the servo stayed farther than ``tolerance``
  from its goal (three capped steps plus three ticks: normal tracking trails by about one
  step), its goal moved by more than that, and it moved toward the goal by less than a quarter
  of what its cap allows in that time. A servo that trails but moves (catching up at its
  profile speed) is following; one that is frozen, blocked, or refuses its goals (a tripped Bus
  Watchdog) while its goal runs on is not. A goal that stands still far from the servo (a
  gripper squeezing an object) is not a fault, and neither is any shortfall of a servo in
  current-based position mode (``yields``): it is meant to stop where its current limit holds it
  (a gripper closing on an object while its goal closes on).
- **too fast**: it moved more than ``speed_cap · dt`` plus two capped steps (its goals may
  lead it by that much) and three ticks of quantisation in ``dt`` ≥ the window.

Units: [rad or m] for positions, [s] for times, per servo in link order.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

WINDOW_S = 0.1  # [s] the span each check looks over
PROGRESS_SHARE = 0.25  # a following servo moves at least this share of its cap toward the goal


@dataclass(frozen=True)
class Finding:
    """Servo ``index`` (link order) misbehaves: ``kind`` is "not following" or "too fast"."""

    index: int
    kind: str
    detail: str


class MotionWatch:
    """Checks each sample of the measured positions (see the module docstring)."""

    def __init__(self, velocity_cap: np.ndarray, speed_cap: np.ndarray, joint_per_tick: np.ndarray,
                 rate_hz: float, window_s: float = WINDOW_S, yields: np.ndarray | None = None) -> None:
        self.velocity_cap = np.asarray(velocity_cap, float)
        # Servos whose current limit may stop them short of a moving goal, by design.
        self.yields = (np.zeros(self.velocity_cap.size, bool) if yields is None
                       else np.asarray(yields, bool))
        self.speed_cap = np.asarray(speed_cap, float)
        period = 1.0 / rate_hz
        self.window = max(window_s, 3.0 * period)
        quantum = 3.0 * np.asarray(joint_per_tick, float)
        self.tolerance = 3.0 * self.velocity_cap * period + quantum
        self.slack = 2.0 * self.velocity_cap * period + quantum
        self._rows: deque[tuple[float, np.ndarray, np.ndarray, np.ndarray, float, np.ndarray]] = deque(
            maxlen=4 * int(np.ceil(self.window * rate_hz)) + 8)

    def reset(self) -> None:
        """Forget the history (after a start or a lead-in from the measured position)."""
        self._rows.clear()

    def observe(self, t: float, present: np.ndarray, goal: np.ndarray,
                answered: np.ndarray, t_end: float | None = None) -> Finding | None:
        """Record the positions measured between ``t`` and ``t_end`` [s] (the read's start and
        end; ``answered``: which servos replied) against the goal in force; the first
        misbehaving servo, or ``None``. Each check takes the span between two readings the
        way that favours the servo, so a read delayed by the OS never makes a false fault."""
        t_end = t if t_end is None else t_end
        far = np.abs(goal - present) > self.tolerance
        self._rows.append((t, present.copy(), answered.copy(), far | ~answered, t_end, goal.copy()))
        rows = self._rows
        if len(rows) < 2 or t - rows[0][4] < self.window:
            return None
        times = np.fromiter((r[4] for r in rows), float, len(rows))  # when each read ended
        starts = np.fromiter((r[0] for r in rows), float, len(rows))
        old = times <= t - self.window
        if not old.any():
            return None
        seen = np.array([r[2] for r in rows])  # [rows, servos]
        eligible = seen & old[:, None]
        have = eligible.any(axis=0) & answered
        if not have.any():
            return None
        base = len(rows) - 1 - np.argmax(eligible[::-1], axis=0)  # newest eligible row per servo
        idx = np.arange(present.size)
        positions = np.array([r[1] for r in rows])
        start = positions[base, idx]
        dt = t - times[base]  # the shortest span the two readings may be apart
        longest = t_end - starts[base]
        moved = present - start
        fast = have & (np.abs(moved) > self.speed_cap * longest + self.slack)
        if fast.any():
            k = int(np.flatnonzero(fast)[0])
            speed = abs(moved[k]) / longest[k]
            return Finding(k, "too fast", f"moved {abs(moved[k]):.4g} in {longest[k] * 1e3:.0f} ms "
                           f"({speed:.3g}/s) against a cap of {self.velocity_cap[k]:.3g}/s")
        far_rows = np.array([r[3] for r in rows])
        after = np.arange(len(rows))[:, None] >= base[None, :]
        far_all = np.all(far_rows | ~after, axis=0)
        toward = moved * np.sign(goal - start)
        # Asked to move: a goal that stands still far away (a gripper squeezing an object) is
        # not a refusal; the watchdog check covers a servo that refuses while nothing moves.
        asked = np.abs(goal - np.array([r[5] for r in rows])[base, idx]) > self.tolerance
        stuck = have & far_all & asked & ~self.yields & (toward < PROGRESS_SHARE * self.velocity_cap * dt)
        if stuck.any():
            k = int(np.flatnonzero(stuck)[0])
            return Finding(k, "not following", f"Present Position stayed {abs(goal[k] - present[k]):.4g} "
                           f"from the goal and moved {toward[k]:+.4g} toward it in "
                           f"{dt[k] * 1e3:.0f} ms; it stopped following its goals")
        return None
