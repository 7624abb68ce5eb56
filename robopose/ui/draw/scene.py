"""Draw a :class:`~robopose.ui.draw.geometry.Scene` through a camera onto a pygame Surface.

The one drawing routine shared by ``robopose render`` and the editor's viewport. It needs a
Surface, not a window, so it runs headless. Widths scale with the surface (see
:class:`~robopose.ui.draw.style.DrawOptions`).
"""

from __future__ import annotations

import math

import numpy as np
import pygame

from robopose.model import JointKind, JointTree
from robopose.model.collision_spec import base_link_name
from robopose.ui.draw import primitives as pr
from robopose.ui.draw.backdrop import backdrop
from robopose.ui.draw.camera import Camera
from robopose.ui.draw.geometry import ArmGeometry, LimitSide, Scene, arm_geometry
from robopose.ui.draw.style import DEFAULT_OPTIONS, DEFAULT_THEME, Colour, DrawOptions, Theme, mix

ARC_RADIUS = 28.0  # [unit px] on-screen radius of a revolute joint's limit arc
ARC_SEGMENTS = 32  # segments of a full circle of limit arc


def _arm_colours(theme: Theme, ghost: bool) -> dict[str, Colour]:
    names = ("link", "link_edge", "revolute", "prismatic", "fixed", "joint_core", "effector")
    colours = {n: getattr(theme, n) for n in names}
    if ghost:
        colours = {n: mix(c, theme.background, theme.ghost_fade) for n, c in colours.items()}
    return colours


def _draw_annotations(
    surface: pygame.Surface,
    camera: Camera,
    geo: ArmGeometry,
    theme: Theme,
    unit: float,
    aa: bool,
) -> None:
    """Limit arcs of revolute joints and travel rails of prismatic joints (under the links)."""
    tree = geo.tree
    revolute = [i for i, j in enumerate(tree.joints)
                if j.kind is JointKind.REVOLUTE and np.any(geo.zero_dirs[i])]
    # Every 3D point of every arc, tick and needle, projected in one call.
    ppm = camera.pixels_per_metres(geo.positions)
    chunks, spans = [], []
    for i in revolute:
        joint = tree.joints[i]
        radius = ARC_RADIUS * unit / ppm[i]
        arc = geo.arc_angles(i, ARC_SEGMENTS)
        if joint.continuous:
            ends = np.zeros(0)
        else:
            q = float(geo.pose.q[i])
            ends = np.array([joint.lower - q, joint.upper - q])
        phi = np.concatenate([arc, ends, ends, [0.0]])
        radii = np.concatenate([np.full(len(arc), radius), np.full(len(ends), 0.6 * radius),
                                np.full(len(ends), 1.35 * radius), [radius]])
        spans.append((i, len(arc), 2 * len(ends)))
        chunks.append(geo.arc_points(i, phi, radii))
    screen = pr.pixels(camera.project(np.vstack(chunks))) if chunks else []
    k = 0
    for i, n_arc, n_ticks in spans:
        side = geo.limit_sides[i]
        pr.polyline(surface, theme.limit_arc, screen[k : k + n_arc], 2.0 * unit, aa)
        k += n_arc
        if n_ticks:
            lo_in, hi_in, lo_out, hi_out = screen[k : k + 4]
            for a, b, which in ((lo_in, lo_out, LimitSide.LOWER), (hi_in, hi_out, LimitSide.UPPER)):
                hit = side is which
                pr.line(surface, theme.at_limit if hit else theme.limit_arc, a, b,
                        (3.5 if hit else 2.0) * unit, aa, caps=False)
            k += 4
        pr.disc(surface, theme.revolute, screen[k], 3.0 * unit, aa)
        k += 1
    for i, joint in enumerate(tree.joints):
        if joint.kind is not JointKind.PRISMATIC:
            continue
        side = geo.limit_sides[i]
        lo, hi = geo.prismatic_rail(i)
        a, b = camera.project(np.array([lo, hi]))
        rail = mix(theme.prismatic, theme.background, 0.45)
        pr.line(surface, rail, a.tolist(), b.tolist(), 4.0 * unit, aa)
        d = b - a
        n = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-9) * 7.0 * unit
        for end, which in ((a, LimitSide.LOWER), (b, LimitSide.UPPER)):
            colour = theme.at_limit if side is which else theme.prismatic
            pr.line(surface, colour, (end - n).tolist(), (end + n).tolist(), 2.5 * unit, aa,
                    caps=False)


def _draw_arm(
    surface: pygame.Surface,
    camera: Camera,
    geo: ArmGeometry,
    theme: Theme,
    unit: float,
    aa: bool,
    ghost: bool = False,
    scene: Scene | None = None,
) -> np.ndarray:
    """Links and joints, far to near; returns the joints' screen positions, shape (N, 2)."""
    colours = _arm_colours(theme, ghost)
    tree = geo.tree
    n_links = len(geo.links)
    # One projection for everything: joints, mounts, link ends and axis tips.
    stacked = [geo.positions, geo.mounts, geo.positions + geo.axes]
    if n_links:
        stacked += [np.array([lk.start for lk in geo.links]), np.array([lk.end for lk in geo.links])]
    px, depth = camera.project_depth(np.vstack(stacked))
    n = len(tree)
    joint_px, joint_depth = px[:n], depth[:n]
    mount_px, tip_px = px[n : 2 * n].tolist(), px[2 * n : 3 * n]
    starts, ends = px[3 * n : 3 * n + n_links].tolist(), px[3 * n + n_links :].tolist()
    link_depth = ((depth[3 * n : 3 * n + n_links] + depth[3 * n + n_links :]) / 2).tolist()
    items: list[tuple[float, int, int]] = [(d, 0, k) for k, d in enumerate(link_depth)]
    # A joint goes on top of the links it joins, so it sorts as near as the nearest of them.
    joint_key = joint_depth.tolist()
    for k, lk in enumerate(geo.links):
        for i in {lk.joint, lk.source} - {-1}:
            joint_key[i] = min(joint_key[i], link_depth[k])
    items += [(joint_key[i] - 1e-6, 1, i) for i in range(n)]
    items.sort(key=lambda item: (-item[0], item[1]))

    width = 8.0 * unit
    if ghost:  # a ghost is only its links, thin and faded, so several stay legible together
        for a, b in zip(starts, ends):
            pr.line(surface, colours["link"], a, b, 0.5 * width, aa)
        return joint_px
    centres = joint_px.tolist()
    # A link drawn from joint ``source`` belongs to the body that joint moves (-1: the base).
    hit = _colliding_sources(tree, scene) if scene is not None else set()
    axis_d = tip_px - joint_px
    axis_len = np.hypot(axis_d[:, 0], axis_d[:, 1])
    ppm = camera.pixels_per_metres(geo.positions)
    for _, what, k in items:
        if what == 0:
            a, b = starts[k], ends[k]
            pr.line(surface, colours["link_edge"], a, b, width + 3.0 * unit, aa)
            colliding = geo.links[k].source in hit
            pr.line(surface, theme.unreachable if colliding else colours["link"], a, b, width, aa)
            continue
        joint = tree.joints[k]
        centre = centres[k]
        at_limit = geo.limit_sides[k] is not LimitSide.NONE and not ghost
        kind_colour = colours[joint.kind.value]
        colour = theme.at_limit if at_limit else kind_colour
        if joint.kind is JointKind.PRISMATIC:
            mount = mount_px[k]
            pr.disc(surface, colours["link_edge"], mount, 4.0 * unit, aa)
            s = 7.0 * unit
            square = [(centre[0] - s, centre[1] - s), (centre[0] + s, centre[1] - s),
                      (centre[0] + s, centre[1] + s), (centre[0] - s, centre[1] + s)]
            pr.polygon(surface, colours["link_edge"], [(x + (1 if x > centre[0] else -1) * unit,
                       y + (1 if y > centre[1] else -1) * unit) for x, y in square], aa)
            pr.polygon(surface, colour, square, aa)
        elif joint.kind is JointKind.REVOLUTE:
            if axis_len[k] > 1e-9:  # a short bar along the axis, shorter as it turns away
                d = axis_d[k] / axis_len[k] * 13.0 * unit * min(1.0, axis_len[k] / ppm[k])
                pr.line(surface, colour, (joint_px[k] - d).tolist(), (joint_px[k] + d).tolist(),
                        3.0 * unit, aa, caps=False)
            pr.disc(surface, colours["link_edge"], centre, 9.0 * unit, aa)
            pr.disc(surface, colour, centre, 7.5 * unit, aa)
            pr.disc(surface, colours["joint_core"], centre, 3.0 * unit, aa)
        else:
            pr.disc(surface, colours["fixed"], centre, 4.0 * unit, aa)
        if scene is not None and not ghost:
            if scene.selected == joint.name:
                pr.ring(surface, theme.selected, centre, 13.0 * unit, 2.5 * unit, aa)
            elif scene.hovered == joint.name:
                pr.ring(surface, theme.hovered, centre, 12.0 * unit, 1.5 * unit, aa)
    return joint_px


def _colliding_sources(tree: JointTree, scene: Scene) -> set[int]:
    """Joint indices whose bodies collide in ``scene`` (-1 for the base)."""
    if not scene.colliding:
        return set()
    out = {tree.index(n) for n in scene.colliding if n in tree}
    if base_link_name(tree) in scene.colliding:
        out.add(-1)
    return out


def _draw_contacts(surface: pygame.Surface, camera: Camera, scene: Scene, theme: Theme,
                   unit: float, aa: bool) -> None:
    """A ringed cross at each contact point, over the arm."""
    if not scene.contacts:
        return
    r = 9.0 * unit
    for x, y in camera.project(np.asarray(scene.contacts, dtype=float)).tolist():
        pr.ring(surface, theme.background, (x, y), r + 2.0 * unit, 2.0 * unit, aa)
        pr.ring(surface, theme.unreachable, (x, y), r, 3.0 * unit, aa)
        pr.line(surface, theme.unreachable, (x - r, y - r), (x + r, y + r), 2.5 * unit, aa)
        pr.line(surface, theme.unreachable, (x - r, y + r), (x + r, y - r), 2.5 * unit, aa)


def _draw_targets(
    surface: pygame.Surface,
    camera: Camera,
    geo: ArmGeometry,
    scene: Scene,
    theme: Theme,
    unit: float,
    aa: bool,
) -> None:
    tree = scene.tree
    for name, xyz in scene.targets.items():
        target = camera.project(np.asarray(xyz, dtype=float).reshape(1, 3))[0]
        effector = camera.project(geo.effectors[tree.effector_index(name)].reshape(1, 3))[0]
        colour = theme.unreachable if name in scene.unreachable else theme.target
        pr.dashed(surface, theme.residual, effector.tolist(), target.tolist(), 2.0 * unit,
                  6.0 * unit, aa)
        r = 11.0 * unit
        pr.ring(surface, colour, tuple(target), r, 2.5 * unit, aa)
        for dx, dy in ((1, 0), (0, 1)):
            a = (target[0] - dx * r * 1.5, target[1] - dy * r * 1.5)
            b = (target[0] + dx * r * 1.5, target[1] + dy * r * 1.5)
            pr.line(surface, colour, a, b, 1.5 * unit, aa)
        if scene.selected_target == name:
            pr.ring(surface, theme.selected, tuple(target), r + 5 * unit, 2.0 * unit, aa)


def draw_scene(
    surface: pygame.Surface,
    camera: Camera,
    scene: Scene,
    theme: Theme = DEFAULT_THEME,
    options: DrawOptions = DEFAULT_OPTIONS,
    clear: bool = True,
) -> ArmGeometry:
    """Draw ``scene`` as ``camera`` sees it; returns the arm's geometry at ``scene.pose``.

    ``clear`` first paints the backdrop (background, grid, base); without it the arm is drawn
    over whatever the surface holds.
    """
    width, height = surface.get_size()
    unit = options.unit_for(width, height)
    aa = options.antialias
    if clear:
        surface.blit(
            backdrop((width, height), camera, scene.tree.reach, theme, unit, aa, options.grid),
            (0, 0),
        )
    geo = arm_geometry(scene.tree, scene.pose)
    for ghost in scene.ghosts:
        _draw_arm(surface, camera, arm_geometry(scene.tree, ghost), theme, unit, aa, ghost=True)
    if options.limits:
        _draw_annotations(surface, camera, geo, theme, unit, aa)
    joint_px = _draw_arm(surface, camera, geo, theme, unit, aa, scene=scene)
    eff_px = camera.project(geo.effectors) if len(geo.effectors) else np.zeros((0, 2))
    for p in eff_px:
        pr.disc(surface, theme.link_edge, tuple(p), 7.0 * unit, aa)
        pr.disc(surface, theme.effector, tuple(p), 5.5 * unit, aa)
    _draw_contacts(surface, camera, scene, theme, unit, aa)
    _draw_targets(surface, camera, geo, scene, theme, unit, aa)
    if options.labels:
        _draw_labels(surface, scene, joint_px, eff_px, theme, unit, aa)
    return geo


# Where a label may go around its point: (anchor of the text rect, offset in units), nearest
# first, then farther out.
_LABEL_SPOTS = tuple(
    (anchor, (dx * k, dy * k))
    for k in (1, 2, 3)
    for anchor, (dx, dy) in (
        ("bottomleft", (12, -12)),
        ("topleft", (12, 10)),
        ("bottomright", (-12, -12)),
        ("topright", (-12, 10)),
        ("midleft", (14, 0)),
        ("midright", (-14, 0)),
        ("midbottom", (0, -14)),
        ("midtop", (0, 14)),
    )
)


def label_layout(scene: Scene, joint_px: np.ndarray, eff_px: np.ndarray, unit: float,
                 bounds: pygame.Rect) -> list[tuple[str, pygame.Rect, bool]]:
    """Where each joint and effector name goes [px]: (name, rect, is an effector), each at the
    first spot around its point that no label before it took and that lies inside ``bounds``;
    when none is free, at the spot overlapping the others least."""
    size = label_size(unit)
    tree = scene.tree
    labels = [(name, joint_px[i], False) for i, name in enumerate(tree.names)]
    for e, name in enumerate(tree.effector_names):
        if name in tree and np.hypot(*(eff_px[e] - joint_px[tree.index(name)])) < 16 * unit:
            continue  # the joint of the same name is labelled right there
        labels.append((name, eff_px[e], True))
    taken: list[pygame.Rect] = []
    out = []
    for name, point, is_effector in labels:
        w, h = pr.font(size).size(name)
        best, best_cost = None, math.inf
        for anchor, (dx, dy) in _LABEL_SPOTS:
            rect = pygame.Rect(0, 0, w, h)
            setattr(rect, anchor, (int(point[0] + dx * unit), int(point[1] + dy * unit)))
            cost = sum(rect.clip(t).width * rect.clip(t).height for t in taken)
            cost += 0 if bounds.contains(rect) else w * h
            if cost < best_cost:
                best, best_cost = rect, cost
            if cost == 0:
                break
        assert best is not None
        taken.append(best)
        out.append((name, best, is_effector))
    return out


def label_size(unit: float) -> int:
    """The font size of joint and effector names."""
    return max(12, round(21 * unit))


def _draw_labels(
    surface: pygame.Surface,
    scene: Scene,
    joint_px: np.ndarray,
    eff_px: np.ndarray,
    theme: Theme,
    unit: float,
    aa: bool,
) -> None:
    """Joint and effector names, laid out by :func:`label_layout`."""
    size = label_size(unit)
    for name, rect, is_effector in label_layout(scene, joint_px, eff_px, unit,
                                                surface.get_rect()):
        colour = theme.effector if is_effector else theme.label
        pr.text(surface, name, rect.topleft, size, colour, aa, "topleft", theme.background)
