"""What the hardware panel shows of a calibration: the step in the terminal's words, the
margin being typed, each joint's range so far as a bar and numbers (step 2), each joint's
positive sense (step 3), the step's error, and what the last calibration changed.

Plain lines of text with their colours; :mod:`robopose.ui.hardware.view` lays them out.
"""

from __future__ import annotations

import math

from robopose.ui.draw.style import Colour, Theme
from robopose.ui.hardware.calibration_state import CalibrationPanel, CalStep, Span

BAR_CELLS = 18  # the range bar spans ±180° of servo rotation in this many cells


def range_bar(span: Span) -> str:
    """``span`` as a text bar over ±180°: ``=`` the range reached, ``|`` where it is now,
    ``:`` the zero pose."""
    def cell(angle: float) -> int:
        return min(BAR_CELLS - 1, max(0, int((angle + math.pi) / (2 * math.pi) * BAR_CELLS)))

    lo, hi, now, zero = cell(span.low), cell(span.high), cell(span.now), cell(0.0)
    chars = ["=" if lo <= k <= hi else "-" for k in range(BAR_CELLS)]
    chars[zero] = ":"
    chars[now] = "|"
    return "[" + "".join(chars) + "]"


def calibration_lines(panel: CalibrationPanel, theme: Theme) -> list[tuple[str, Colour]]:
    """The calibration's lines for the hardware panel (none while idle with nothing to report)."""
    if not panel.active:
        return [(line, theme.text_dim) for line in panel.report]
    lines: list[tuple[str, Colour]] = [("CALIBRATION", theme.label)]
    if panel.step in (CalStep.ZERO, CalStep.RANGE, CalStep.DIRECTION):
        lines.append((f"Torque is off on {panel.servos} servo(s) of {panel.arm}: support the arm.",
                      theme.at_limit))
    lines.append((panel.step.value, theme.target))
    if panel.step in (CalStep.ZERO, CalStep.RANGE):
        shown = panel.margin_text or "?"
        ok = panel.margin is not None
        lines.append((f"margin {shown}° (type digits, Backspace; 0..45)",
                      theme.label if ok else theme.at_limit))
    if panel.step is CalStep.RANGE:
        for span in panel.spans:
            lines.append((f"{span.joint} {math.degrees(span.low):+.0f}..{math.degrees(span.high):+.0f}° "
                          f"{range_bar(span)}", theme.label))
    if panel.step is CalStep.DIRECTION:
        lines += [(f"{joint}: {sense}", theme.label) for joint, sense in panel.senses]
    if panel.error:
        lines.append((panel.error, theme.at_limit))
    if panel.step is not CalStep.WRITING:
        lines.append(("Enter: next, Esc: cancel (torque as it was, nothing written)",
                      theme.text_dim))
    return lines
