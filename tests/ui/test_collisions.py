"""Collisions in the editor: the real loop on the bundled OpenMANIPULATOR-X, driven by events."""

import math
from dataclasses import replace

import numpy as np
import pygame

from robopose.motion import Animation, Timeline
from robopose.ui.app import run
from robopose.ui.commands import ToggleAvoidance
from robopose.ui.document import Target
from robopose.ui.draw.camera import ViewPreset
from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.draw.style import DEFAULT_THEME
from robopose.ui.editor import posing
from robopose.ui.editor.collisions import AVOID_MARGIN, checker_for, clearance_text, look
from robopose.ui.editor.session import fit_view
from robopose.ui.editor.view import status_parts
from robopose.ui.input import InputMapper
from robopose.ui.panels import HELP
from robopose.ui.state import Layout, initial_state
from robopose.ui.timeline.panel import strip_layout
from robopose.ui.timeline.state import initial_timeline
from robopose.ui.view import draw_editor

from .test_app import FakeClock, post
from .timeline_support import OMX_FILE, omx_arm


def omx_state(view=ViewPreset.FRONT):
    return initial_state(omx_arm(), OMX_FILE, Layout(1280, 800), view)


def status(state) -> str:
    return " | ".join(text for text, _ in status_parts(state))


def knob_drag(state, joint: str, turn: float, steps: int = 24):
    """Events that grab the link ``joint`` moves and turn it by ``turn`` [rad] around its centre
    on the screen, one step per frame; returns ``before_frame``."""
    tree, camera = state.tree, state.camera
    geo = arm_geometry(tree, state.doc.pose)
    i = tree.index(joint)
    child = tree.children[i][0]
    centre = camera.project(geo.positions[i].reshape(1, 3))[0]
    grab = camera.project(((geo.positions[i] + geo.mounts[child]) / 2).reshape(1, 3))[0]
    facing = float(geo.axes[i] @ camera.back)
    assert abs(facing) > 0.25  # the axis faces the camera: the drag turns it like a knob
    radius = float(np.hypot(*(grab - centre)))
    start = math.atan2(-(grab[1] - centre[1]), grab[0] - centre[0])
    points = [grab]
    for k in range(1, steps + 1):
        a = start + math.copysign(1.0, facing) * turn * k / steps
        points.append(centre + radius * np.array([math.cos(a), -math.sin(a)]))
    pixels = [tuple(round(v) for v in p) for p in points]

    def script(frame, _state):
        if frame == 0:
            post(pygame.MOUSEBUTTONDOWN, pos=pixels[0], button=1)
        elif frame < len(pixels):
            post(pygame.MOUSEMOTION, pos=pixels[frame], rel=(0, 0), buttons=(1, 0, 0))
        elif frame == len(pixels):
            post(pygame.MOUSEBUTTONUP, pos=pixels[-1], button=1)

    return script, len(pixels) + 2


def test_dragging_the_upper_arm_through_the_floor_draws_the_links_colliding():
    s = omx_state()
    assert not look(s.doc.arm, s.doc.pose).collides
    script, frames = knob_drag(s, "joint2", 2.4)
    out = run(s, max_frames=frames, clock=FakeClock(), fps=None, before_frame=script).state
    assert out.doc.pose["joint2"] > 1.0  # swung forward, down past the table top
    found = look(out.doc.arm, out.doc.pose)
    assert {"gripper", "floor"} <= found.colliding and found.clearance < 0
    assert found.points and all(abs(p[2]) < 0.2 for p in found.points)
    text = status(out)
    assert "COLLISION" in text and f"{found.clearance * 1000:+.1f} mm" in text
    assert text.index("COLLISION") < text.index("avoid: on")
    assert len(out.history.undo) == 1  # the drag is allowed, and one undo step

    # The wrist's links are drawn in the error colour, the turntable's are not.
    out = fit_view(out)  # the arm reaches under the table, out of the view it opened with
    surface = pygame.Surface((1280, 800))
    draw_editor(surface, out)
    geo = arm_geometry(out.tree, out.doc.pose)
    colour = DEFAULT_THEME.unreachable
    links = {out.tree.names[lk.source] if lk.source >= 0 else "base": lk for lk in geo.links}
    for name, hit in (("joint4", True), ("joint1", False)):
        link = links[name]
        px = out.camera.project(((3 * link.start + link.end) / 4).reshape(1, 3))[0]
        shown = tuple(surface.get_at((int(px[0]), int(px[1]))))[:3]
        assert (shown == colour) is hit, (name, shown)


def test_a_target_below_the_floor_stays_clear_and_says_why_until_avoidance_is_off():
    s = omx_state()
    tree, camera = s.tree, s.camera
    geo = arm_geometry(tree, s.doc.pose)
    grip = geo.effectors[tree.effector_index("gripper")]
    x, y = (int(v) for v in camera.project(grip.reshape(1, 3))[0])
    floor_y = camera.project(np.array([[grip[0], grip[1], -0.06]]))[0][1]
    path = [(x, round(y + (floor_y - y) * k / 20)) for k in range(1, 21)]
    seen = {}

    def script(frame, state):
        if frame == 0:  # a target on the gripper, where it is
            for kind in (pygame.MOUSEBUTTONDOWN, pygame.MOUSEBUTTONUP) * 2:
                post(kind, pos=(x, y), button=1)
        elif frame == 1:
            post(pygame.MOUSEBUTTONDOWN, pos=(x, y), button=1)
        elif frame < 2 + len(path):  # ...dragged down to 60 mm under the table top
            post(pygame.MOUSEMOTION, pos=path[frame - 2], rel=(0, 0), buttons=(1, 0, 0))
        elif frame == 2 + len(path):
            post(pygame.MOUSEBUTTONUP, pos=path[-1], button=1)
        elif frame == 4 + len(path):
            seen["avoiding"] = state
            post(pygame.KEYDOWN, key=pygame.K_c, mod=0, unicode="c")
        elif frame == 5 + len(path):
            seen["toggled"] = state
            post(pygame.KEYDOWN, key=pygame.K_SPACE, mod=pygame.KMOD_SHIFT, unicode=" ")

    out = run(s, max_frames=7 + len(path), clock=FakeClock(0.01), fps=None,
              before_frame=script).state
    checker = checker_for(s.doc.arm)
    held = seen["avoiding"]
    target = held.doc.target("gripper")
    assert target is not None and target.position[2] < -0.04
    assert checker.clearance(held.doc.pose.q) > AVOID_MARGIN  # kept clear of the table
    assert held.unreachable == {"gripper"} and held.blocked == {"gripper"}
    assert "unreachable without a collision: gripper" in status(held)
    assert not look(held.doc.arm, held.doc.pose).collides

    toggled = seen["toggled"]
    assert not toggled.avoid and "avoid: OFF" in status(toggled)
    assert out.doc.target("gripper") == target
    assert out.unreachable == frozenset() and out.blocked == frozenset()
    assert look(out.doc.arm, out.doc.pose).collides and "COLLISION" in status(out)


def test_the_timeline_marks_a_motion_through_the_table_with_the_pair():
    arm = omx_arm()
    home = arm.named_pose("home")
    down = home.replace(joint2=1.4, joint3=0.5)
    timeline = Timeline(arm.tree).add_pose(0.0, home).add_pose(2.0, down).add_pose(4.0, home)
    s = initial_state(arm, OMX_FILE, Layout(1280, 800))
    s = replace(s, timeline=initial_timeline(arm, Animation("arm.yaml", timeline),
                                             arm_file=OMX_FILE))
    out = run(s, max_frames=2, clock=FakeClock(), fps=None).state
    hits = [m for m in out.timeline.marks if m.collision]
    assert hits, out.timeline.marks
    first = hits[0]
    assert "floor" in first.label and first.segment == 0
    assert 0.0 < first.start < 2.0 < first.end < 4.0  # in contact around the low key
    assert "hits" in first.detail


def test_solving_a_target_under_the_table_keeps_the_margin_or_reaches_it_with_avoidance_off():
    s = omx_state()
    s = replace(s, doc=s.doc.with_target(Target("gripper", (0.2, 0.0, -0.05))))
    checker = checker_for(s.doc.arm)
    solved = posing.solve_full(s)  # from home, with restarts: CCD alone would go through
    assert checker.clearance(solved.doc.pose.q) > AVOID_MARGIN
    assert solved.blocked == {"gripper"} and not solved.solver.converged
    quick = posing.solve_live(s)  # a drag's quick solve keeps it too
    assert checker.clearance(quick.doc.pose.q) > AVOID_MARGIN and quick.blocked == {"gripper"}
    free = posing.solve_full(posing.toggle_avoidance(s))
    assert free.unreachable == frozenset() and look(free.doc.arm, free.doc.pose).collides
    assert posing.toggle_avoidance(posing.toggle_avoidance(s)).avoid


def test_a_reachable_target_clear_of_the_table_is_not_blocked():
    s = omx_state()
    s = replace(s, doc=s.doc.with_target(Target("gripper", (0.2, 0.0, 0.08))))
    solved = posing.solve_full(s)
    assert solved.solver.converged and solved.unreachable == frozenset()
    assert checker_for(s.doc.arm).clearance(solved.doc.pose.q) > AVOID_MARGIN


def test_an_arm_without_collision_geometry_shows_and_solves_as_before(planar_state):
    s = planar_state
    assert s.doc.arm.collision is None and look(s.doc.arm, s.doc.pose) is None
    assert not any("clearance" in text or "avoid" in text for text, _ in status_parts(s))
    assert "no collision geometry" in posing.toggle_avoidance(s).message
    assert posing.toggle_avoidance(s).avoid  # nothing to turn off


def test_the_look_is_cached_on_the_pose_and_the_checker_on_the_arm():
    arm = omx_arm()
    pose = arm.named_pose("home")
    first = look(arm, pose)
    assert look(arm, pose.with_q(pose.q.copy())) is first  # an equal pose: no new query
    assert look(arm, pose.replace(joint2=1.4)) is not first
    assert checker_for(arm) is checker_for(arm)
    assert clearance_text(first) == f"clearance {first.clearance * 1000:.1f} mm (joint2–floor)"


def test_the_help_lists_the_avoidance_key():
    assert any(keys == "C" and "collisions" in action for keys, action in HELP)
    mapper = InputMapper()
    event = pygame.event.Event(pygame.KEYDOWN, key=pygame.K_c, mod=0, unicode="c")
    assert mapper.translate(event, 0.0, omx_state()) == [ToggleAvoidance()]


def test_keying_a_pose_dragged_into_the_table_is_marked_by_the_pre_flight():
    s = omx_state()
    lay = strip_layout(s)
    ruler = (round(lay.time_to_x(2.0, s.timeline.span())), lay.ruler_y + 5)
    frames = knob_drag(s, "joint2", 2.4)[1]
    drag = []  # made once the key is there: the dope sheet it brings shrinks the 3D view

    def script(frame, state):
        if frame == 0:  # a key at 0 s from home
            post(pygame.KEYDOWN, key=pygame.K_i, mod=0, unicode="i")
        elif frame == 1:  # the playhead to 2 s on the ruler
            post(pygame.MOUSEBUTTONDOWN, pos=ruler, button=1)
            post(pygame.MOUSEBUTTONUP, pos=ruler, button=1)
        elif frame - 2 < frames:  # the upper arm swung down through the table
            if not drag:
                drag.append(knob_drag(state, "joint2", 2.4)[0])
            drag[0](frame - 2, state)
        elif frame == frames + 2:  # keyed there
            post(pygame.KEYDOWN, key=pygame.K_i, mod=0, unicode="i")

    out = run(s, max_frames=frames + 4, clock=FakeClock(), fps=None, before_frame=script).state
    ts = out.timeline
    assert [k.time for k in ts.timeline.keys] == [0.0, 2.0]
    hits = [m for m in ts.marks if m.collision]
    assert hits and hits[0].end == 2.0 and 0.0 < hits[0].start < 2.0
    assert "floor" in hits[0].label and hits[0].joint in {"joint3", "joint4", "gripper"}
