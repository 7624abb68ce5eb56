"""Camera projections against hand-computed values, and navigation round trips."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robopose.errors import RoboposeError
from robopose.ui.draw.camera import Camera, Projection, ViewPreset, camera_along, plane_normal

W, H = 800, 600


def cam(preset: ViewPreset, **kw) -> Camera:
    return Camera(width=W, height=H, scale=1000.0, **kw).with_view(preset)


def test_front_view_maps_x_right_and_z_up():
    c = cam(ViewPreset.FRONT)
    pts = c.project([[0, 0, 0], [0.1, 0, 0], [0, 0, 0.1], [0, 0.3, 0]])
    np.testing.assert_allclose(pts, [[400, 300], [500, 300], [400, 200], [400, 300]], atol=1e-9)


def test_side_view_maps_y_right_and_z_up():
    c = cam(ViewPreset.SIDE)
    pts = c.project([[0, 0.1, 0], [0, 0, 0.1], [0.5, 0, 0]])
    np.testing.assert_allclose(pts, [[500, 300], [400, 200], [400, 300]], atol=1e-9)


def test_top_view_maps_x_right_and_y_up():
    c = cam(ViewPreset.TOP)
    pts = c.project([[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.7]])
    np.testing.assert_allclose(pts, [[500, 300], [400, 200], [400, 300]], atol=1e-9)


def test_target_and_scale_shift_and_zoom():
    c = Camera(width=W, height=H, scale=500.0, target=(0.2, 0.0, 0.1))
    np.testing.assert_allclose(c.project([[0.2, 0, 0.1], [0.3, 0, 0.1]]), [[400, 300], [450, 300]])


def test_depth_grows_away_from_the_eye():
    c = cam(ViewPreset.FRONT)
    _, depth = c.project_depth([[0, -1, 0], [0, 1, 0]])  # the eye is on the −y side
    assert depth[0] < depth[1]


def test_iso_view_is_symmetric_in_x_and_y():
    c = cam(ViewPreset.ISO)
    (ax, ay), (bx, by), (zx, zy) = c.project([[0.1, 0, 0], [0, -0.1, 0], [0, 0, 0.1]])
    assert ay == pytest.approx(by) and ax - 400 == pytest.approx(400 - bx)
    assert zx == pytest.approx(400) and zy < 300


def test_perspective_shrinks_far_points_and_keeps_target_plane_scale():
    c = cam(ViewPreset.FRONT, distance=1.0).with_view(ViewPreset.FRONT)
    c = Camera(width=W, height=H, scale=1000.0, distance=1.0, projection=Projection.PERSPECTIVE)
    near, mid, far = c.project([[0.1, -0.5, 0], [0.1, 0, 0], [0.1, 1.0, 0]])
    assert mid[0] == pytest.approx(500)
    assert near[0] == pytest.approx(600)  # half the distance: twice the offset
    assert far[0] == pytest.approx(450)


@pytest.mark.parametrize("preset", list(ViewPreset))
def test_unproject_inverts_project_in_the_view_plane(preset):
    c = Camera(width=W, height=H, scale=800.0, target=(0.1, 0.05, 0.2), distance=1.5).with_view(
        preset
    )
    p = np.array([0.13, -0.07, 0.31])
    x, y = c.project(p)[0]
    q = c.unproject(x, y, through=p)
    np.testing.assert_allclose(q, p, atol=1e-9)


def test_unproject_lands_in_the_plane_facing_the_camera():
    c = cam(ViewPreset.FRONT)
    q = c.unproject(500, 200, through=(0, 0.25, 0))
    np.testing.assert_allclose(q, [0.1, 0.25, 0.1], atol=1e-12)


def test_pan_moves_the_scene_with_the_mouse():
    c = cam(ViewPreset.TOP)
    p = np.array([[0.05, 0.02, 0.0]])
    before = c.project(p)[0]
    after = c.pan(30, -12).project(p)[0]
    np.testing.assert_allclose(after - before, [30, -12], atol=1e-9)


@given(st.floats(0.2, 5.0), st.floats(0, W), st.floats(0, H))
def test_zoom_keeps_the_point_under_the_cursor(factor, x, y):
    c = cam(ViewPreset.ISO)
    p = c.unproject(x, y, through=(0, 0, 0))
    z = c.zoom(factor, about=(x, y))
    np.testing.assert_allclose(z.project(p)[0], [x, y], atol=1e-6)
    assert z.scale == pytest.approx(c.scale * factor)


def test_zoom_rejects_nonpositive_factors():
    with pytest.raises(RoboposeError):
        cam(ViewPreset.TOP).zoom(0.0)


def test_orbit_clamps_elevation():
    c = cam(ViewPreset.FRONT).orbit(0.3, 4.0)
    assert c.elevation == pytest.approx(math.pi / 2)
    assert c.azimuth == pytest.approx(0.3)


@pytest.mark.parametrize("preset", list(ViewPreset))
def test_fit_puts_every_point_inside_the_margin(preset):
    rng = np.random.default_rng(3)
    pts = rng.uniform(-0.3, 0.4, size=(40, 3))
    c = Camera(width=W, height=H).with_view(preset).fit(pts, margin=0.1)
    screen = c.project(pts)
    assert np.all(screen[:, 0] >= 0.1 * W - 1e-6) and np.all(screen[:, 0] <= 0.9 * W + 1e-6)
    assert np.all(screen[:, 1] >= 0.1 * H - 1e-6) and np.all(screen[:, 1] <= 0.9 * H + 1e-6)
    # tight along at least one direction
    span = screen.max(axis=0) - screen.min(axis=0)
    assert span[0] == pytest.approx(0.8 * W, rel=0.02) or span[1] == pytest.approx(0.8 * H, rel=0.02)


def test_fit_of_a_single_point_centres_it():
    c = cam(ViewPreset.FRONT).fit(np.array([[0.3, 0.1, 0.2]]))
    np.testing.assert_allclose(c.project([[0.3, 0.1, 0.2]])[0], [400, 300], atol=1e-9)
    assert math.isfinite(c.scale)


def test_plane_normal_of_parallel_axes_points_up_or_toward_viewer():
    assert plane_normal(np.array([[0, 0, -1.0], [0, 0, 2.0]])).tolist() == [0, 0, 1]
    np.testing.assert_allclose(plane_normal(np.array([[0, 1.0, 0]])), [0, -1, 0])
    assert plane_normal(np.array([[0, 0, 1.0], [0, 1.0, 0]])) is None


def test_camera_along_z_is_the_top_view_and_along_y_the_front_view():
    top = camera_along((0, 0, 1), width=W, height=H, scale=1000.0)
    np.testing.assert_allclose(top.project([[0.1, 0, 0], [0, 0.1, 0]]), [[500, 300], [400, 200]],
                               atol=1e-9)
    front = camera_along((0, -1, 0), width=W, height=H, scale=1000.0)
    np.testing.assert_allclose(front.project([[0.1, 0, 0.1]]), [[500, 200]], atol=1e-9)


def test_view_parse_lists_choices():
    with pytest.raises(RoboposeError, match="front, side, top, iso, perspective"):
        ViewPreset.parse("back")
