"""Residuals and "unreachable" through the editor's real loop: every change that moves the arm
(a joint drag, a mirror, a library pose, undo, the timeline) recomputes them from the pose on
screen, and targets are not drawn while the timeline is scrubbed or played."""

import math
from collections.abc import Callable
from functools import partial

import numpy as np
import pygame

from robopose.ui.draw.geometry import arm_geometry
from robopose.ui.editor.panel import scene_of
from robopose.ui.timeline.panel import strip_layout

from .loop_support import drive as loop_drive


def mouse(kind, pos, **fields):
    pygame.event.post(pygame.event.Event(kind, pos=pos, **fields))


def double_click(pos):
    for kind in (pygame.MOUSEBUTTONDOWN, pygame.MOUSEBUTTONUP) * 2:
        mouse(kind, pos, button=1)


def key(k, text="", mod=0):
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=mod, unicode=text))


def drive(state, frames):
    seen, result = loop_drive(state, frames, step=0.5)  # presses double-click only within a frame
    return seen, result.state


def true_residuals(state):
    effectors = arm_geometry(state.tree, state.doc.pose).effectors
    return {t.effector: float(np.linalg.norm(effectors[state.tree.effector_index(t.effector)]
                                             - np.asarray(t.position)))
            for t in state.doc.targets}


def assert_current(state):
    shown = dict(state.solver.errors)
    truth = true_residuals(state)
    assert shown.keys() == truth.keys()
    for name, value in truth.items():
        assert abs(shown[name] - value) < 1e-9, (name, shown[name], value)


def px(state, point):
    return tuple(int(v) for v in state.camera.project(np.asarray(point))[0])


def test_a_joint_drag_and_its_undo_recompute_the_residuals(planar_state):
    s = planar_state
    tip = arm_geometry(s.tree, s.doc.pose).effectors[0]
    aim = px(s, tip + np.array([-0.02, 0.03, 0]))
    geo = arm_geometry(s.tree, s.doc.pose)
    cx, cy = px(s, geo.positions[0])
    grab = (cx + 40, cy)
    path = [(cx + 40 * math.cos(a), cy - 40 * math.sin(a)) for a in np.linspace(0, 1.2, 6)]
    frames: list[Callable[[], None] | None] = [
        partial(double_click, aim), partial(mouse, pygame.MOUSEBUTTONDOWN, grab, button=1)]
    frames += [partial(mouse, pygame.MOUSEMOTION, p, rel=(0, 0), buttons=(1, 0, 0))
               for p in path]
    frames += [partial(mouse, pygame.MOUSEBUTTONUP, path[-1], button=1), None,
               partial(key, pygame.K_z, mod=pygame.KMOD_CTRL), None]
    seen, out = drive(s, frames)
    reached = seen[1]
    assert dict(reached.solver.errors)["tip"] < 1e-3 and not reached.unreachable
    dragged = seen[len(path) + 3]
    assert dragged.doc.pose["j1"] > 0.9  # the base turned: the tip left its target
    assert_current(dragged)
    assert "tip" in dragged.unreachable  # said so, not the stale "reached"
    for state in seen[2:]:
        assert_current(state)
    assert_current(out)  # after the undo too
    assert out.doc.pose["j1"] == reached.doc.pose["j1"] and not out.unreachable


def test_mirror_and_a_library_pose_recompute_the_residuals(figure_state):
    s = figure_state
    hand = arm_geometry(s.tree, s.doc.pose).effectors[s.tree.effector_index("l_hand")]
    seen, out = drive(s, [
        lambda: double_click(px(s, hand + np.array([0.01, 0.02, 0]))),
        lambda: key(pygame.K_a, "a"),  # the library pose 'wave'
        lambda: key(pygame.K_m, "m"),  # mirrored
    ])
    assert [t.effector for t in seen[1].doc.targets] == ["l_hand"]
    for state in (seen[2], seen[3], out):
        assert_current(state)
    assert seen[2].doc.pose != seen[1].doc.pose and out.doc.pose != seen[2].doc.pose


def test_targets_are_hidden_while_scrubbing_and_the_residuals_follow_the_playhead(planar_state):
    from robopose.ui import commands as c
    from robopose.ui.spine import apply
    from robopose.ui.timeline import commands as tc

    s = apply(planar_state, c.KeyFromPose())  # a key at 0 s with the arm straight
    s = apply(apply(s, tc.Scrub(1.0)), c.SetJoint("j1", 0.6))
    s = apply(apply(s, c.KeyFromPose()), c.FitView())  # and one at 1 s with the base turned
    tip = arm_geometry(s.tree, s.doc.pose).effectors[0]
    s = apply(s, c.DoubleClick(*px(s, tip)))
    assert [t.effector for t in s.doc.targets] == ["tip"]
    lay = strip_layout(s)
    span = s.timeline.span()
    y = lay.ruler_y + 4
    xs = [lay.time_to_x(t, span) for t in (0.0, 0.4, 0.8)]
    seen, out = drive(s, [
        lambda: mouse(pygame.MOUSEBUTTONDOWN, (int(xs[0]), y), button=1),
        lambda: mouse(pygame.MOUSEMOTION, (int(xs[1]), y), rel=(10, 0), buttons=(1, 0, 0)),
        lambda: mouse(pygame.MOUSEMOTION, (int(xs[2]), y), rel=(10, 0), buttons=(1, 0, 0)),
        lambda: mouse(pygame.MOUSEBUTTONUP, (int(xs[2]), y), button=1),
        None,
    ])
    assert scene_of(s).targets  # drawn when posing
    scrubbing = seen[2]
    assert scrubbing.timeline.drag is not None and scene_of(scrubbing).targets == {}
    for state in seen[1:]:
        assert_current(state)
    assert scene_of(out).targets and out.timeline.drag is None
