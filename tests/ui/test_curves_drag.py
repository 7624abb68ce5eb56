"""The curves view through the real loop: it shows the selected keys' joints, a key point
dragged up changes its value (never past the joint's limits) and sideways its time, as one
undo step; Shift+Y draws velocity and acceleration with the excess over the caps shaded."""

from dataclasses import replace

import pygame
import pytest

from robopose.motion import Keyframe, PartialPose, Timeline
from robopose.ui.timeline.curves_geometry import curve_joints
from robopose.ui.timeline.dope_panel import sheet_layout

from .dope_support import curve_point, drive, four_keys, key, key_xy, move, press, release

CTRL = pygame.KMOD_CTRL


def test_the_curves_show_the_selected_keys_joints_else_the_selected_joint():
    s = four_keys()
    x, y = key_xy(s, 2, "joint3")
    _, result = drive(s, [lambda: (press(x, y), release(x, y)), None])
    assert curve_joints(result.state.timeline, result.state.selected) == ("joint3",)
    assert curve_joints(s.timeline, "joint2") == ("joint2",)


def test_a_key_point_dragged_up_and_sideways_changes_value_and_time_then_undo():
    s = four_keys()
    x, y = key_xy(s, 2, "joint2")
    joints = ("joint2",)
    seen, _ = drive(s, [lambda: (press(x, y), release(x, y)), None])
    s = seen[1]
    px, py = curve_point(s, (2, "joint2"), joints)
    seen, result = drive(s, [lambda: press(px, py), lambda: move(px + 12, py - 30),
                             lambda: release(px + 12, py - 30),
                             lambda: key(pygame.K_z, CTRL, "z"), None])
    dragged = seen[3].timeline.timeline
    k = next(i for i, key_ in enumerate(dragged.keys) if "joint2" in dragged.resolved(i).names
             and 2.05 < key_.time < 2.5)
    assert dragged.resolved(k)["joint2"] > 0.2 + 0.1
    assert "joint2" not in dragged.resolved(k - 1).names  # it left the key frame at 2 s
    assert len(seen[3].timeline.undo) == 1
    assert result.state.timeline.timeline == s.timeline.timeline


def test_a_key_point_dragged_far_stops_at_the_joint_limit():
    s = four_keys()
    x, y = key_xy(s, 2, "joint2")
    seen, _ = drive(s, [lambda: (press(x, y), release(x, y)), None])
    s = seen[1]
    px, py = curve_point(s, (2, "joint2"), ("joint2",))
    _, result = drive(s, [lambda: press(px, py), lambda: move(px, py - 2000),
                          lambda: release(px, py - 2000), None])
    upper = s.timeline.arm.tree.limits("joint2")[1]
    assert result.state.timeline.timeline.resolved(2)["joint2"] == pytest.approx(upper)


def test_shift_y_shades_the_velocity_over_the_servo_cap(tmp_path):
    s = four_keys()
    ts = s.timeline
    tree = ts.arm.tree
    fast = Timeline(tree, [Keyframe(0.0, PartialPose(tree, {"joint1": 0.0})),
                           Keyframe(0.3, PartialPose(tree, {"joint1": 3.0})),
                           Keyframe(3.0, PartialPose(tree, {"joint1": 3.0}))])
    animation = ts.animation.with_timeline(fast)
    sel = frozenset({(1, "joint1")})
    s = replace(s, timeline=replace(ts, animation=animation, saved=animation,
                                    sheet=replace(ts.sheet, selection=sel)))
    shot = tmp_path / "curves.png"
    seen, _ = drive(s, [lambda: key(pygame.K_y, pygame.KMOD_SHIFT, "Y"), None, None],
                    screenshot=shot)
    assert seen[1].timeline.sheet.derivatives
    from robopose.ui.draw.style import DEFAULT_THEME, mix

    excess = mix(DEFAULT_THEME.panel, DEFAULT_THEME.at_limit, 0.7)
    image = pygame.image.load(str(shot))
    x0, y0, w, h = sheet_layout(seen[2]).curves_rect
    found = sum(1 for x in range(x0, x0 + w, 2) for y in range(y0, y0 + h, 2)
                if tuple(image.get_at((x, y)))[:3] == excess)
    assert found > 20


def test_a_tangent_handle_dragged_sets_an_aligned_slope_that_a_save_keeps(tmp_path):
    from robopose.config.animation_file import load_animation
    from robopose.config.animation_save import save_animation
    from robopose.motion import TangentMode
    from robopose.ui.timeline.curves_geometry import handle_points
    from robopose.ui.timeline.dope_base import window

    s = four_keys()
    x, y = key_xy(s, 2, "joint2")
    seen, _ = drive(s, [lambda: (press(x, y), release(x, y)), None])
    s = seen[1]
    start, span = window(s.timeline)
    handles = handle_points(s.timeline, sheet_layout(s), ("joint2",), start, span)
    (*_, hx, hy), = [h for h in handles if h[1] == 1]
    before = s.timeline.timeline.tangents(2, "joint2")
    seen, result = drive(s, [lambda: press(hx, hy), lambda: move(hx, hy - 25),
                             lambda: release(hx, hy - 25), lambda: key(pygame.K_v, 0, "v"),
                             lambda: key(pygame.K_z, CTRL, "z"), None])
    dragged = seen[3].timeline.timeline
    tangent = dragged.tangents(2, "joint2")
    assert dragged[2].tangents.mode("joint2") is TangentMode.ALIGNED
    assert tangent.out_slope > before.out_slope + 0.1 and tangent.in_slope == tangent.out_slope
    assert seen[4].timeline.timeline[2].tangents.mode("joint2") is TangentMode.FREE  # V
    assert result.state.timeline.timeline == dragged  # V undone
    path = tmp_path / "tangent.yaml"
    arm = s.timeline.arm
    save_animation(replace(seen[3].timeline.animation, arm_path=arm.source), path)
    again = load_animation(path, arm).timeline
    assert again[2].tangents == dragged[2].tangents
