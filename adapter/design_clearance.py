"""Does the cradle's end edge block part of a view's common field? The optics model cuts each
view by the phone's clamped end edge only (`adapter.optics.body_edge_occluders`); the printed
cradle reaches past it by its clearance and end wall, and stands on the face by the plate (or,
where a view cut-back took the plate, by the clearance). A reflected view that heads back
toward the phone can clear the phone's edge and still graze the cradle's: the design gate's
ray trace then finds the common view blocked. This checks that edge (from the sizing stage's
`CradleSection`) with the same rule as the gate: no ray of the common view at d_min may be
blocked. No CAD; the gate remains the judge of every other part.
"""

from __future__ import annotations

import numpy as np

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.optics import design_rig, subject_direction
from adapter.sizing.parts import CradleSection
from analysis import model
from analysis.rig import Occluder
from analysis.views import HALFSPACE_LABELS, View, clip_polygon, occluder_row, rig_views

PROBE_PITCH_MM = 0.5
"""Spacing of the points probed on the blocked part of the aperture: a square grid inside it and
points along its edges (so a sliver narrower than the grid is still probed), as fine as the
gate's rays (`adapter.gate.occlusion.RAY_PITCH_MM`). A fixed count per triangle (the lattice
before) left 4 mm between probes along a long thin sliver: random_12_12's #1 passed this check
and the gate found 0.01 % of its common view blocked by the cradle."""
BLOCKED_SIDE_MM = 1.0
"""How far inside the cradle the edge's `blocked_mm` point is taken (any positive distance
names the same side)."""


def cradle_edges(design: ResolvedDesign, c: CradleSection) -> dict[str, Occluder]:
    """Per camera, the cradle's end edge on that camera's side: the outer top edge of the end
    wall (y = the end wall's outer face), at the face plane where a view cut-back took the
    plate, else at the plate's outer face."""
    out = {}
    for n in CAMERA_NAMES:
        s = float(design.cameras[n].axis[2])
        cut = any(v.sign == s for v in c.view_cuts)
        z = s * c.inner_half_z_mm if cut else c.plate_z_mm[1 if s > 0 else 0]
        out[n] = Occluder(
            f"cradle end edge ({n} side)",
            np.array([0.0, c.outer_y_max_mm, z]),
            np.array([1.0, 0.0, 0.0]),
            np.array([0.0, c.outer_y_max_mm - BLOCKED_SIDE_MM, z - s * BLOCKED_SIDE_MM]),
        )
    return out


def _usable(view: View) -> np.ndarray:
    """The view's mirror polygon cut by its occluder rows (as the gate's `usable_aperture`)."""
    poly, labels = view.polygon_mm, list(view.polygon_labels)
    for row in view.halfspaces[len(HALFSPACE_LABELS) :]:
        if np.linalg.norm(row[:3]) > 0:
            poly, labels = clip_polygon(poly, labels, row[:3], view.centre_mm, "occluder")
    return poly


def _samples(poly: np.ndarray, pitch_mm: float = PROBE_PITCH_MM) -> np.ndarray:
    """Points covering a convex planar polygon (K, 3): its vertices, points along its edges and
    a square grid inside it, all `pitch_mm` apart (every point of it lies within a pitch of
    one)."""
    if len(poly) < 3:
        return np.zeros((0, 3))
    p0 = poly[0]
    u = poly[1] - p0
    u /= np.linalg.norm(u)
    normal = np.cross(poly[1] - p0, poly[2] - p0)
    v = np.cross(normal / np.linalg.norm(normal), u)
    uv = np.column_stack([(poly - p0) @ u, (poly - p0) @ v])
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    gu, gv = np.meshgrid(np.arange(lo[0], hi[0], pitch_mm), np.arange(lo[1], hi[1], pitch_mm))
    grid = np.column_stack([gu.ravel(), gv.ravel()])
    inside = np.ones(len(grid), bool)
    nxt = np.roll(uv, -1, axis=0)
    orient = np.sign(np.sum(uv[:, 0] * nxt[:, 1] - nxt[:, 0] * uv[:, 1]))  # +1 anticlockwise
    for a, b in zip(uv, nxt, strict=True):
        e = b - a
        inside &= orient * (e[0] * (grid[:, 1] - a[1]) - e[1] * (grid[:, 0] - a[0])) >= 0
    steps = [
        max(2, int(np.ceil(np.linalg.norm(b - a) / pitch_mm)) + 1)
        for a, b in zip(uv, nxt, strict=True)
    ]
    edges = [
        a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)
        for a, b, n in zip(uv, nxt, steps, strict=True)
    ]
    flat = np.concatenate([grid[inside], *edges])
    return p0 + flat[:, :1] * u + flat[:, 1:] * v


def _area(p: np.ndarray) -> float:
    """Area of a convex planar polygon (K, 3)."""
    fan = sum(np.cross(p[m] - p[0], p[m + 1] - p[0]) for m in range(1, len(p) - 1))
    return float(np.linalg.norm(fan)) / 2


def blocked_common_fraction(view: View, other: View, edge: Occluder, d_min_m) -> float:
    """The fraction of `view`'s usable aperture whose reflected rays the edge blocks and that
    land in `other`'s view at the d_min distance (the gate's common-view mask; all of them when
    there is no d_min)."""
    poly = _usable(view)
    if len(poly) < 3:
        return 0.0
    row = occluder_row(edge, view.centre_mm)
    if np.linalg.norm(row[:3]) == 0:
        return 0.0
    blocked, _ = clip_polygon(poly, list(range(len(poly))), -row[:3], view.centre_mm, "edge")
    if len(blocked) < 3:
        return 0.0
    pts = _samples(blocked)
    c = view.centre_mm
    dirs = pts - c
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    if d_min_m is None:
        common = np.ones(len(pts), bool)
    else:
        reach = 1000.0 * d_min_m
        ahead = c + dirs * (reach + np.einsum("ij,ij->i", pts - c, dirs))[:, None]
        common = other.contains(ahead)
    if not common.any():
        return 0.0

    return _area(blocked) / max(_area(poly), 1e-12) * float(common.mean())


def cradle_edge_problem(
    design: ResolvedDesign,
    section: CradleSection,
    d_min_by_offset: dict[float, float | None] | None = None,
) -> str | None:
    """Where the cradle's end edge would block a common view (the design b_m or an end of the
    slider travel), in words; None if it blocks none. `d_min_by_offset` ({0, -t, +t}: m or
    None) saves the model's run where the caller knows it (the search's grid)."""
    edges = cradle_edges(design, section)
    direction = subject_direction(design)
    t = design.slider_travel_mm
    for off in (0.0, -t, t) if t else (0.0,):  # a travel of 0: one rig
        rig = design_rig(design, off)
        if d_min_by_offset is not None:
            d_min = d_min_by_offset[off]
        else:
            d_min = model.evaluate(rig, direction).d_min_m
        views = rig_views(rig)
        for i, n in enumerate(CAMERA_NAMES):
            if views[i].empty_reason is not None:
                continue
            frac = blocked_common_fraction(views[i], views[1 - i], edges[n], d_min)
            if frac > 0:
                return (
                    f"{design.name}: design.mirror: at slider {off:+g} mm the {n} view, "
                    f"reflected back toward the phone, would graze the cradle's end edge "
                    f"(about {100 * frac:.2f} % of its common view blocked); lower angle_deg "
                    "or move the mirror"
                )
    return None
