"""Where the dope sheet and the curves view sit and what is under a pixel. No pygame.

The sheet area lies between the 3D view and the timeline strip. With the curves view on, the
dope sheet takes its left part and the curves view the rest; both show the same stretch of
time. The dope sheet is a column of joint names and, right of it, a ruler over rows of keys: a
summary row (every key frame), then one row per keyable joint in tree order, indented by depth.
A joint with joints below it heads a group that folds: folded, its row shows its whole subtree's
keys and the rows below it go.
"""

from __future__ import annotations

from dataclasses import dataclass

from robopose.model import JointTree

NAMES_W = 150  # [px] the joint name column
RULER_H = 20  # [px] the time ruler on top of the rows
ROW_H = 18  # [px] one row
MARKER_H = 14  # [px] the marker lane under the ruler
KEY_HIT_PX = 6  # [px] how near a key a click must land
CURVES_SHARE = 0.45  # of the sheet area's width, when the curves view is on
SHEET_HEIGHT = 260  # [px] the sheet area's height at 1280x800


@dataclass(frozen=True)
class Row:
    """One dope sheet row: ``joint`` None is the summary; ``covers`` the joints whose keys it
    shows and selects; ``group`` whether it heads a foldable subtree."""

    joint: str | None
    depth: int
    covers: tuple[str, ...]
    group: bool = False
    folded: bool = False


def rows_of(tree: JointTree, collapsed: frozenset[str]) -> tuple[Row, ...]:
    """The summary row, then a row per keyable joint that no folded group hides."""
    keyable = set(tree.independent)
    names = tree.names
    ends = tree.subtree_end
    parents = tree.parent_indices
    depth = [0] * len(names)
    for i, p in enumerate(parents):
        depth[i] = depth[p] + 1 if p >= 0 else 0
    out = [Row(None, 0, tuple(n for n in names if n in keyable))]
    i = 0
    while i < len(names):
        name, end = names[i], int(ends[i])
        if name not in keyable:
            i += 1
            continue
        group = end - i > 1
        folded = group and name in collapsed
        covers = tuple(n for n in names[i:end] if n in keyable) if folded else (name,)
        out.append(Row(name, depth[i], covers, group, folded))
        i = end if folded else i + 1
    return tuple(out)


@dataclass(frozen=True)
class SheetLayout:
    """The sheet area (x, y, width, height) [px] and whether the curves view takes part."""

    x: int
    y: int
    width: int
    height: int
    curves: bool = True

    @property
    def dope_width(self) -> int:
        return round(self.width * (1 - CURVES_SHARE)) if self.curves else self.width

    @property
    def axis_x0(self) -> int:
        return self.x + NAMES_W

    @property
    def axis_width(self) -> int:
        return max(self.dope_width - NAMES_W - 8, 10)

    @property
    def marker_y(self) -> int:
        return self.y + RULER_H

    @property
    def rows_y(self) -> int:
        return self.y + RULER_H + MARKER_H

    @property
    def curves_rect(self) -> tuple[int, int, int, int] | None:
        if not self.curves:
            return None
        x = self.x + self.dope_width
        return (x, self.y, self.x + self.width - x, self.height)

    def in_dope(self, px: float, py: float) -> bool:
        return self.x <= px < self.x + self.dope_width and self.y <= py < self.y + self.height

    def in_curves(self, px: float, py: float) -> bool:
        r = self.curves_rect
        return r is not None and r[0] <= px < r[0] + r[2] and r[1] <= py < r[1] + r[3]

    def time_to_x(self, t: float, start: float, span: float) -> float:
        return self.axis_x0 + (t - start) / max(span, 1e-9) * self.axis_width

    def x_to_time(self, px: float, start: float, span: float) -> float:
        return start + (px - self.axis_x0) / self.axis_width * span

    def row_at(self, py: float, count: int) -> int | None:
        """The index of the row under ``py``, if any."""
        k = int((py - self.rows_y) // ROW_H)
        return k if py >= self.rows_y and 0 <= k < count else None

    def row_y(self, k: int) -> int:
        return self.rows_y + k * ROW_H


@dataclass(frozen=True)
class CurvesLayout:
    """The curves view inside ``rect``: a value graph on top and, with the derivatives on,
    a velocity and an acceleration graph under it, over the same time axis."""

    x: int
    y: int
    width: int
    height: int
    derivatives: bool = False

    LEFT = 54  # [px] the value labels
    RIGHT = 8
    TOP = RULER_H + MARKER_H

    @property
    def axis_x0(self) -> int:
        return self.x + self.LEFT

    @property
    def axis_width(self) -> int:
        return max(self.width - self.LEFT - self.RIGHT, 10)

    def graphs(self) -> tuple[tuple[int, int], ...]:
        """(top y, height) [px] of the value graph and, with derivatives, the two below."""
        top, h = self.y + self.TOP, self.height - self.TOP - 4
        if not self.derivatives:
            return ((top, h),)
        first = int(h * 0.5)
        rest = (h - first) // 2
        return ((top, first - 4), (top + first, rest - 4), (top + first + rest, rest - 4))

    def time_to_x(self, t: float, start: float, span: float) -> float:
        return self.axis_x0 + (t - start) / max(span, 1e-9) * self.axis_width

    def x_to_time(self, px: float, start: float, span: float) -> float:
        return start + (px - self.axis_x0) / self.axis_width * span


def curves_layout(sheet: SheetLayout, derivatives: bool) -> CurvesLayout | None:
    rect = sheet.curves_rect
    return CurvesLayout(*rect, derivatives=derivatives) if rect is not None else None
