"""Occlusion of the camera views by the adapter, the phone and the other mirror.

Each view is a bundle of rays: from the real camera's centre to every point of the usable part
of its mirror (the clear aperture inside the real frustum), then on from the mirror along the
reflected direction into the scene. Two checks, both on manifold3d solids:

- exact: the bundle's two convex volumes (camera to mirror, mirror to scene) are intersected
  with every obstacle; any intrusion above `INTRUSION_TOLERANCE_MM3` is found however small, and
  the clearance (gap) to every obstacle is measured;
- sampled: rays on a square grid over the aperture with a pitch of `RAY_PITCH_MM` are cast at
  every obstacle and give the blocked fraction and what blocks it. The pitch is below 1 mm / sqrt(2)
  so no 1 mm obstruction at the mirror can fall between rays.

Units mm, any one rigid frame (the assembled phone frame in the gate).
"""

from __future__ import annotations

from dataclasses import dataclass

import manifold3d
import numpy as np

from analysis.vectors import unit

RAY_PITCH_MM = 0.5
"""Grid pitch of the sampled rays on the mirror: < 1/sqrt(2) mm, so a 1 mm obstacle at the
mirror always meets a ray."""

SURFACE_CLEARANCE_MM = 0.05
"""The bundle volumes stop this far short of the mirror plane, the aperture edge and the lens,
because coincident faces make boolean intersections report slivers (fabrication notes)."""

LENS_CLEARANCE_MM = 0.5
"""Rays start this far in front of the lens: the lens's own rim belongs to the camera."""

INTRUSION_TOLERANCE_MM3 = 1e-3
"""An intersection volume at most this large is numerical noise, not an obstruction."""


@dataclass(frozen=True)
class Bundle:
    """One view's rays. `aperture_mm` is a convex polygon (K, 3) on the reflecting plane."""

    name: str
    camera_mm: np.ndarray
    aperture_mm: np.ndarray
    virtual_mm: np.ndarray
    reach_mm: float

    def inset_aperture(self, by_mm: float) -> np.ndarray:
        """The aperture shrunk toward its centroid by `by_mm` along each vertex's direction."""
        centre = self.aperture_mm.mean(axis=0)
        out = []
        for p in self.aperture_mm:
            d = centre - p
            n = np.linalg.norm(d)
            out.append(p + d * min(by_mm / n, 0.5) if n > 0 else p)
        return np.array(out)


def bundle_solids(bundle: Bundle) -> tuple[manifold3d.Manifold, manifold3d.Manifold]:
    """(camera-to-mirror, mirror-to-scene) convex solids of the bundle."""
    aperture = bundle.inset_aperture(SURFACE_CLEARANCE_MM)
    to_mirror = unit(aperture - bundle.camera_mm)
    near = bundle.camera_mm + LENS_CLEARANCE_MM * to_mirror
    far = aperture - SURFACE_CLEARANCE_MM * to_mirror
    out_dir = unit(aperture - bundle.virtual_mm)
    start = aperture + SURFACE_CLEARANCE_MM * out_dir
    end = aperture + bundle.reach_mm * out_dir
    approach = manifold3d.Manifold.hull_points(np.vstack([near, far]))
    departure = manifold3d.Manifold.hull_points(np.vstack([start, end]))
    return approach, departure


def aperture_samples(aperture_mm: np.ndarray, pitch_mm: float = RAY_PITCH_MM) -> np.ndarray:
    """Points (N, 3) on a square grid of `pitch_mm` inside a planar convex polygon."""
    p0 = aperture_mm[0]
    e1 = aperture_mm[1] - p0
    normal = np.cross(e1, aperture_mm[2] - p0)
    for k in range(3, len(aperture_mm)):  # first non-degenerate triple defines the plane
        if np.linalg.norm(normal) > 1e-12:
            break
        normal = np.cross(e1, aperture_mm[k] - p0)
    u = e1 / np.linalg.norm(e1)
    v = np.cross(normal / np.linalg.norm(normal), u)
    uv = np.column_stack([(aperture_mm - p0) @ u, (aperture_mm - p0) @ v])
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    gu = np.arange(lo[0] + pitch_mm / 2, hi[0], pitch_mm)
    gv = np.arange(lo[1] + pitch_mm / 2, hi[1], pitch_mm)
    grid = np.array(np.meshgrid(gu, gv)).reshape(2, -1).T
    inside = np.ones(len(grid), bool)
    k = len(uv)
    area2 = sum(uv[i, 0] * uv[(i + 1) % k, 1] - uv[(i + 1) % k, 0] * uv[i, 1] for i in range(k))
    orient = 1.0 if area2 > 0 else -1.0
    for i in range(k):
        a, b = uv[i], uv[(i + 1) % k]
        cross = (b[0] - a[0]) * (grid[:, 1] - a[1]) - (b[1] - a[1]) * (grid[:, 0] - a[0])
        inside &= orient * cross >= 0
    grid = grid[inside]
    return p0 + grid[:, :1] * u + grid[:, 1:] * v


@dataclass(frozen=True)
class Obstruction:
    """What one obstacle does to one bundle."""

    obstacle: str
    intrusion_mm3: float
    clearance_mm: float
    blocked_rays: int


@dataclass(frozen=True)
class BundleResult:
    """Occlusion of one view: rays cast, rays blocked (also in the common view) and per obstacle."""

    name: str
    rays: int
    blocked: int
    common_rays: int
    common_blocked: int
    obstructions: tuple[Obstruction, ...]

    @property
    def blocked_fraction(self) -> float:
        return self.blocked / self.rays if self.rays else 0.0

    @property
    def common_blocked_fraction(self) -> float:
        return self.common_blocked / self.common_rays if self.common_rays else 0.0

    def blockers(self) -> list[str]:
        return [
            o.obstacle
            for o in self.obstructions
            if o.intrusion_mm3 > INTRUSION_TOLERANCE_MM3 or o.blocked_rays
        ]


BOX_MARGIN_MM = 1e-6
"""The obstacle's bounding box is grown by this before rays are sorted out against it, so a
ray that grazes the box is still cast."""


HULL_GROWTH = 0.01
"""The segments' hull is grown by this fraction about its centroid before it clips the solid,
so every segment lies strictly inside it (none runs along its faces)."""
CLIP_MIN_SEGMENTS = 64
"""Below this many segments in the solid's box, casting them all costs less than the boolean
that clips the solid to their hull."""


def segments_blocked(
    solid: manifold3d.Manifold, starts: np.ndarray, ends: np.ndarray
) -> np.ndarray:
    """Which segments starts[i] -> ends[i] meet the solid: only those that meet the solid's
    bounding box can (most miss it). When many do, the solid is first clipped to the segments'
    convex hull (`clipped_to_hull`): a segment inside the hull meets the solid where it meets
    the clipped piece, and each piece casts only the segments that meet its own box (the
    views' rays run past their own arm's pads and the cradle's end, without touching them)."""
    out = np.zeros(len(starts), bool)
    near = np.flatnonzero(segments_meet_box(starts, ends, solid.bounding_box()))
    pieces = [solid]
    if len(near) >= CLIP_MIN_SEGMENTS:
        pieces = clipped_to_hull(solid, starts[near], ends[near])
    for piece in pieces:
        box = piece.bounding_box()
        for i in near[segments_meet_box(starts[near], ends[near], box)]:
            if not out[i]:
                out[i] = bool(piece.ray_cast(starts[i].tolist(), ends[i].tolist()))
    return out


def clipped_to_hull(
    solid: manifold3d.Manifold, starts: np.ndarray, ends: np.ndarray
) -> list[manifold3d.Manifold]:
    """The connected pieces of the solid inside the segments' convex hull grown by
    `HULL_GROWTH` (empty: no segment meets the solid); the whole solid when the segments
    span no volume."""
    points = np.vstack([starts, ends])
    centre = points.mean(axis=0)
    hull = manifold3d.Manifold.hull_points(centre + (1.0 + HULL_GROWTH) * (points - centre))
    if hull.is_empty() or hull.volume() <= 0.0:
        return [solid]
    return list((solid ^ hull).decompose())


def segments_meet_box(starts: np.ndarray, ends: np.ndarray, box: tuple) -> np.ndarray:
    """Which segments meet the axis-aligned box (xmin, ymin, zmin, xmax, ymax, zmax), grown by
    `BOX_MARGIN_MM` (the slab test, exact up to rounding)."""
    lo = np.asarray(box[:3], float) - BOX_MARGIN_MM
    hi = np.asarray(box[3:], float) + BOX_MARGIN_MM
    d = ends - starts
    t0, t1 = np.zeros(len(starts)), np.ones(len(starts))
    for k in range(3):
        with np.errstate(divide="ignore", invalid="ignore"):
            a, b = (lo[k] - starts[:, k]) / d[:, k], (hi[k] - starts[:, k]) / d[:, k]
        flat = d[:, k] == 0  # parallel to the slab: inside it or never
        inside = (starts[:, k] >= lo[k]) & (starts[:, k] <= hi[k])
        near = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(a, b))
        far = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(a, b))
        t0, t1 = np.maximum(t0, near), np.minimum(t1, far)
    return t0 <= t1


def trace(
    bundle: Bundle,
    obstacles: dict[str, manifold3d.Manifold],
    common_mask=None,
    gap_search_mm: float = 10.0,
) -> BundleResult:
    """Check one bundle against named obstacle solids.

    `common_mask(points_mm, directions)` may say which of the scene-side rays (leaving the mirror
    at `points_mm` along unit `directions`) belong to the common view; without it every ray does.
    Clearances are measured up to `gap_search_mm` (a larger gap is reported as that value).
    """
    approach, departure = bundle_solids(bundle)
    points = aperture_samples(bundle.aperture_mm)
    to_mirror = unit(points - bundle.camera_mm)
    out_dir = unit(points - bundle.virtual_mm)
    segments = [
        (
            bundle.camera_mm + LENS_CLEARANCE_MM * to_mirror,
            points - SURFACE_CLEARANCE_MM * to_mirror,
        ),
        (points + SURFACE_CLEARANCE_MM * out_dir, points + bundle.reach_mm * out_dir),
    ]
    any_blocked = np.zeros(len(points), bool)
    results = []
    for name in sorted(obstacles):
        solid = obstacles[name]
        intrusion = sum(max(0.0, (solid ^ part).volume()) for part in (approach, departure))
        gap = min(solid.min_gap(part, gap_search_mm) for part in (approach, departure))
        hit = np.zeros(len(points), bool)
        for starts, ends in segments:
            hit |= segments_blocked(solid, starts, ends)
        any_blocked |= hit
        results.append(Obstruction(name, float(intrusion), float(gap), int(hit.sum())))
    common = (
        np.ones(len(points), bool)
        if common_mask is None
        else np.asarray(common_mask(points, out_dir), bool)
    )
    return BundleResult(
        bundle.name,
        len(points),
        int(any_blocked.sum()),
        int(common.sum()),
        int((any_blocked & common).sum()),
        tuple(results),
    )
