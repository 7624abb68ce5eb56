"""Where things sit on the timeline strip [px], for drawing and for hit-testing (no pygame)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

STRIP_HEIGHT = 150  # [px] the timeline strip under the viewport
KEY_HIT_PX = 8.0  # [px] how close a press must be to a key marker to grab it


class StripZone(Enum):
    NONE = "none"
    HEADER = "header"
    RULER = "ruler"
    LANE = "lane"
    MARKS = "marks"


@dataclass(frozen=True)
class StripLayout:
    """The strip's rectangle (``x``, ``y``, ``width``, ``height``) [px] and its rows."""

    x: int
    y: int
    width: int
    height: int
    left: int = 64  # [px] room for row labels
    right: int = 18

    HEADER = 26
    RULER = 20
    LANE = 46

    @property
    def axis_x0(self) -> int:
        return self.x + self.left

    @property
    def axis_width(self) -> int:
        return max(self.width - self.left - self.right, 10)

    @property
    def ruler_y(self) -> int:
        return self.y + self.HEADER

    @property
    def lane_y(self) -> int:
        return self.ruler_y + self.RULER

    @property
    def lane_mid(self) -> int:
        return self.lane_y + self.LANE // 2

    @property
    def marks_y(self) -> int:
        return self.lane_y + self.LANE

    def contains(self, px: float, py: float) -> bool:
        return self.x <= px < self.x + self.width and self.y <= py < self.y + self.height

    def zone(self, px: float, py: float) -> StripZone:
        if not self.contains(px, py):
            return StripZone.NONE
        if py < self.ruler_y:
            return StripZone.HEADER
        if py < self.lane_y:
            return StripZone.RULER
        if py < self.marks_y:
            return StripZone.LANE
        return StripZone.MARKS

    def time_to_x(self, t: float, span: float) -> float:
        """Screen x [px] of time ``t`` [s] when the strip shows ``[0, span]`` s."""
        return self.axis_x0 + t / max(span, 1e-9) * self.axis_width

    def x_to_time(self, px: float, span: float) -> float:
        return max(0.0, (px - self.axis_x0) / self.axis_width * span)


def strip_for(viewport: tuple[int, int, int, int], height: int = STRIP_HEIGHT) -> StripLayout:
    """The strip along the bottom of ``viewport`` (x, y, width, height) [px]."""
    vx, vy, vw, vh = viewport
    h = min(height, max(vh // 2, 60))
    return StripLayout(vx, vy + vh - h, vw, h)


def key_at(layout: StripLayout, times: list[float], span: float, px: float, py: float) -> int | None:
    """The index of the key marker nearest ``(px, py)`` within :data:`KEY_HIT_PX`, if any."""
    if layout.zone(px, py) is not StripZone.LANE:
        return None
    best, best_d = None, KEY_HIT_PX
    for i, t in enumerate(times):
        d = abs(layout.time_to_x(t, span) - px)
        if d <= best_d:
            best, best_d = i, d
    return best
