"""Sizes of the phone seat (phone frame, mm): three datum pads on the front plate, a spring
tongue in the back plate that presses the phone onto them, and the link strips that tie a
plate cut back for its view to the end wall when the keep-out notches leave it hanging on a
sliver of side wall. Pure arithmetic; raises ProfileError.

The seat is kinematic: the pads define the back face's plane (three points), the tongue's dome
presses the phone onto them with `PRELOAD_INTERFERENCE_MM` of designed interference, the edge
clamp (the side-wall screw) presses the edge onto the opposite side wall, and the end wall
stops +y. Nothing hard touches the phone's finish: the pads and the tongue's contact are
shallow domes (no edge), and the edge screw carries a felt or TPU pad (docs/adding-a-phone.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.base import fail as _fail
from adapter.sizing.plate_cuts import LinkStrip, ScreenRelief
from adapter.sizing.seat_grid import (  # noqa: F401  (SEAT_GRID_MM re-exported)
    SEAT_GRID_MM,
    boxes_clear,
    boxes_within,
    grid_xy,
    in_outline,
    points_clear,
)

DOME_BASE_RADIUS_MM = 3.0
"""Footprint radius of a datum pad and of the tongue's contact: a shallow spherical cap (for
0.3 mm of height its sphere's radius is 15 mm), so the phone meets a smooth crown, no edge."""
PAD_EDGE_MARGIN_MM = 1.0
"""Plain plate kept between a pad's footprint and a window, recess, cut-back or the body's edge."""
PRELOAD_INTERFERENCE_MM = 0.5
"""How far the tongue's dome reaches past the nominal body face: the tongue's deflection with a
nominal phone in, and so its preload."""
THICKNESS_TOLERANCE_MM = 0.2
"""Spread of a phone's (or a case's) thickness the seat must take: a phone this much thinner is
still pressed (PRELOAD_INTERFERENCE_MM exceeds it), one this much thicker still goes in (the
tongue's strain is checked at interference + tolerance)."""
PLA_STRAIN_LIMIT = 0.02
"""Largest bending strain allowed in a printed PLA flexure: PLA yields at about 2-3 % (issue 11)."""
TONGUE_DESIGN_STRAIN = 0.012
"""Strain the tongue is sized for at its largest deflection: 60 % of the limit, for layer
adhesion and creep (the tongue bends across the print's layers' direction)."""
TONGUE_MIN_LENGTH_MM = 12.0
"""Shortest tongue: long enough to give under a thumb when the phone goes in."""
TONGUE_WIDTH_MM = 6.0
"""Width of the tongue: room for its contact dome (TONGUE_DOME_RADIUS_MM) and half a perimeter
each side."""
TONGUE_DOME_RADIUS_MM = 2.5
"""Footprint radius of the tongue's contact dome."""
PRELOAD_INSIDE_MARGIN_MM = 1.0
"""The tongue's dome apex (where the preload acts) lies at least this far inside the datum
pads' triangle, so the push loads all three pads."""
TONGUE_EDGE_MARGIN_MM = 0.8
"""Plain plate kept between the tongue's slot and a window, a rail's foot or the body's edge:
two 0.4 mm extrusions."""
TONGUE_SLOT_MM = 0.8
"""Width of the slot round the tongue: twice the 0.4 mm nozzle, so the slicer leaves it open
(the tongue prints standing, the slot is a vertical gap between perimeters)."""
LEAD_IN_MM = 0.6
"""45 deg chamfer round the cradle's opening: the phone's edge finds its way in instead of
catching on the plates' and walls' inner edges. Less than the tongue's and the pads' margin
from the open end, so it never reaches them."""
PLA_MODULUS_MPA = 2500.0
"""Young's modulus of PLA (issue 11), for the tongue's preload force."""


@dataclass(frozen=True)
class Dome:
    """A shallow spherical cap standing on a plate's inner face: apex at `apex_mm` (phone
    frame), pointing along `sign` * z (toward the phone), `height_mm` above the face."""

    apex_mm: tuple[float, float, float]
    sign: float
    base_radius_mm: float
    height_mm: float

    @property
    def sphere_radius_mm(self) -> float:
        a, h = self.base_radius_mm, self.height_mm
        return (a * a + h * h) / (2 * h)


@dataclass(frozen=True)
class Tongue:
    """The spring tongue: a cantilever cut free of the back plate by a U-shaped slot, its root
    at `root_mm` (x, y), running `length_mm` along `direction` (a unit vector in x, y), with the
    contact dome near its tip. `strain` is the bending strain at the largest deflection
    (interference + tolerance), `preload_n` the force on a nominal phone."""

    root_mm: tuple[float, float]
    direction: tuple[float, float]
    length_mm: float
    width_mm: float
    slot_mm: float
    thickness_mm: float
    z_mm: tuple[float, float]  # the plate's inner and outer face
    dome: Dome
    strain: float
    preload_n: float
    min_preload_n: float


@dataclass(frozen=True)
class PhoneSeat:
    """The datum pads (front plate), the tongue (back plate), the link strips and the front
    plate's screen relief."""

    pads: tuple[Dome, ...]
    tongue: Tongue | None
    strips: tuple[LinkStrip, ...]
    link_sections_mm2: dict[str, float]
    relief: ScreenRelief | None = None
    lead_in_mm: float = 0.0


def box_rects(boxes) -> list[tuple[float, float, float, float]]:
    """(x0, y0, x1, y1) of boxes with `lo`/`hi` corners."""
    return [(b.lo[0], b.lo[1], b.hi[0], b.hi[1]) for b in boxes]


def seat_avoid(d: ResolvedDesign, sign: float, windows, recesses) -> list:
    """Footprints on the `sign` face that a pad or tongue must stay clear of: that face's
    windows, recesses and the phone's own bumps."""
    out = box_rects(windows) + box_rects(recesses)
    for n in CAMERA_NAMES:
        b = d.cameras[n].bump
        if b is not None and float(d.cameras[n].axis[2]) == sign:
            out.append(
                (
                    b.centre_mm[0] - b.size_x_mm / 2,
                    b.centre_mm[1] - b.size_y_mm / 2,
                    b.centre_mm[0] + b.size_x_mm / 2,
                    b.centre_mm[1] + b.size_y_mm / 2,
                )
            )
    return out


def pad_triangles(
    d: ResolvedDesign, length: float, y_top: float, avoid: list, face_z: float
) -> list[tuple[Dome, ...]]:
    """Candidate sets of three datum pads on the front plate's inner face (z = `face_z`; the
    screen is flat glass everywhere, unlike the back with its camera bumps), largest triangle
    first: on each diagonal of the plate (the farthest pair, and the farthest pair across it),
    the point farthest from it on either side. Each pad clear of `avoid` and below `y_top` (the
    plate's view cut-back). Raises ProfileError if the plate has no room for a triangle."""
    m = DOME_BASE_RADIUS_MM + PAD_EDGE_MARGIN_MM
    x, y = grid_xy(d, length)
    keep = in_outline(d, x, y, m, length) & (y < y_top - m) & points_clear(x, y, m, avoid)
    pts = np.column_stack([x[keep], y[keep]])
    if len(pts) < 3:
        raise _fail(
            d,
            "design.mirror.distance_mm",
            "the front plate left under the view cut-back has no room for the phone's three "
            "datum pads; move the mirrors further out or the cameras away from the edges",
        )
    h = d.fits.phone_clearance_mm
    out = []
    for a, b in _diagonals(pts):
        e = (b - a) / np.linalg.norm(b - a)
        off = (pts - a) @ np.array([-e[1], e[0]])
        for k in (int(np.argmax(off)), int(np.argmin(off))):
            if abs(off[k]) < 2 * m:
                continue
            tri = tuple(
                Dome((float(p[0]), float(p[1]), face_z - h), -1.0, DOME_BASE_RADIUS_MM, h)
                for p in (a, b, pts[k])
            )
            out.append((abs(off[k]) * np.linalg.norm(b - a), tri))
    if not out:
        raise _fail(
            d,
            "design.mirror.distance_mm",
            "the front plate's datum pads would stand in a line (no room for a triangle)",
        )
    return [tri for _, tri in sorted(out, key=lambda x: -x[0])]


def _row_ends(pts: np.ndarray) -> np.ndarray:
    """The first and last point (in x) of each row (equal y) of 2D points: every vertex of
    their convex hull is one (a point between two others of its row is on no hull's corner),
    and a grid's rows are far fewer than its points."""
    q = pts[np.lexsort((pts[:, 0], pts[:, 1]))]
    new_row = q[1:, 1] != q[:-1, 1]
    return q[np.r_[True, new_row] | np.r_[new_row, True]]


def _hull(pts: np.ndarray) -> np.ndarray:
    """The convex hull's vertices of 2D points (Andrew's monotone chain; collinear points
    dropped), counter-clockwise from the lowest x (then y)."""
    order = sorted(map(tuple, _row_ends(pts)))

    def half(seq):
        out: list = []
        for p in seq:
            while len(out) >= 2:
                (ax, ay), (bx, by) = out[-2], out[-1]
                if (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax) > 0:
                    break
                out.pop()
            out.append(p)
        return out[:-1]

    return np.array(half(order) + half(order[::-1]))


def _diagonals(pts: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The farthest pair of points, and the farthest pair across it (the other diagonal);
    both lie on the points' convex hull."""
    hull = _hull(pts)
    dist = np.linalg.norm(hull[:, None, :] - hull[None, :, :], axis=2)
    i, j = np.unravel_index(int(np.argmax(dist)), dist.shape)
    a, b = hull[i], hull[j]
    e = (b - a) / np.linalg.norm(b - a)
    side = (hull - a) @ np.array([-e[1], e[0]])
    up, down = hull[side > 1e-9], hull[side < -1e-9]
    out = [(a, b)]
    if len(up) and len(down):
        cross = np.linalg.norm(up[:, None, :] - down[None, :, :], axis=2)
        k, m = np.unravel_index(int(np.argmax(cross)), cross.shape)
        out.append((up[k], down[m]))
    return out


def _inside_triangle(pts, tri, margin: float) -> np.ndarray:
    """Which of the points `pts` (n x 2) lie inside the triangle `tri` (3 x 2) by at least
    `margin`?"""
    tri, pts = np.asarray(tri, float), np.atleast_2d(np.asarray(pts, float))
    dists = []
    for i in range(3):
        a, b = tri[i], tri[(i + 1) % 3]
        e = b - a
        n = np.array([-e[1], e[0]]) / np.linalg.norm(e)
        dists.append((pts - a) @ n)
    d = np.array(dists)  # 3 x n
    (ux, uy), (vx, vy) = tri[1] - tri[0], tri[2] - tri[0]
    orient = np.sign(ux * vy - uy * vx)  # +1 counter-clockwise: the normals point inward
    return np.all(orient * d >= margin, axis=0)


def tongue_strain(thickness_mm: float, deflection_mm: float, length_mm: float) -> float:
    """Bending strain at the root of a cantilever with its tip deflected (fabrication notes):
    1.5 t d / L^2."""
    return 1.5 * thickness_mm * deflection_mm / length_mm**2


def tongue_force_n(width: float, thickness: float, deflection: float, length: float) -> float:
    """Tip force (N) of a rectangular PLA cantilever deflected `deflection`: 3 E I d / L^3."""
    inertia = width * thickness**3 / 12
    return 3 * PLA_MODULUS_MPA * inertia * deflection / length**3


def _under(
    d: ResolvedDesign, x: np.ndarray, y: np.ndarray, m: float, recesses: list
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per point (x, y) on the back face: the depth of the back plate's recess under it and the
    height of the phone's surface there (a camera bump's top), both as distances beyond the
    body face, and whether the point may carry the tongue's dome (False where a bump's or a
    recess's edge is within `m`: the dome would straddle it)."""
    depth, surface = np.zeros(np.shape(x)), np.zeros(np.shape(x))
    straddles = np.zeros(np.shape(x), bool)
    for r in recesses:
        dx = np.minimum(x - r.lo[0], r.hi[0] - x)
        dy = np.minimum(y - r.lo[1], r.hi[1] - y)
        within = (dx > m) & (dy > m)
        depth = np.where(within, np.maximum(depth, r.hi[2] - r.lo[2] - CUTTER_OVERLAP_MM), depth)
        straddles |= ~within & (dx > -m) & (dy > -m)
    settled = straddles.copy()  # the first bump a point is on or near decides it
    for n in CAMERA_NAMES:
        b = d.cameras[n].bump
        if b is None or float(d.cameras[n].axis[2]) > 0:
            continue
        dx, dy = np.abs(x - b.centre_mm[0]), np.abs(y - b.centre_mm[1])
        hx, hy = b.size_x_mm / 2, b.size_y_mm / 2
        on = (dx < hx - m) & (dy < hy - m)
        near = (dx < hx + m) & (dy < hy + m)
        surface = np.where(~settled & on, b.height_mm, surface)
        straddles |= ~settled & ~on & near
        settled |= on | near
    return depth, surface, ~straddles


TONGUE_DIRECTIONS = ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0))
"""The tongue runs from its root along one of these (x, y); among equally good places, +y
first, then +x (the order breaks ties)."""


def place_tongue(
    d: ResolvedDesign,
    length: float,
    y_top: float,
    avoid: list,
    recesses: list,
    plate_z: tuple[float, float],
    pads: tuple[Dome, ...],
) -> Tongue:
    """The spring tongue in the back plate (z in `plate_z`, inner face plate_z[1]), its dome
    as near the pads' centroid as the plate allows and inside their triangle (so the preload
    cannot tip the phone off a pad); the tongue and its slot clear of the windows in `avoid`,
    wholly in or wholly out of a bump recess, below `y_top`. Over a camera bump the dome presses
    the bump's flat top. Raises ProfileError if none fits."""
    travel = PRELOAD_INTERFERENCE_MM + THICKNESS_TOLERANCE_MM
    bw, s = TONGUE_WIDTH_MM, TONGUE_SLOT_MM
    tip_in = TONGUE_DOME_RADIUS_MM + 0.5  # dome centre back from the free end
    tri = [p.apex_mm[:2] for p in pads]
    centroid = np.mean(np.asarray(tri), axis=0)
    rec = box_rects(recesses)
    gx, gy = grid_xy(d, length)
    inside = _inside_triangle(np.column_stack([gx, gy]), tri, PRELOAD_INSIDE_MARGIN_MM)
    px, py = gx[inside], gy[inside]
    depth, surface, ok = _under(d, px, py, TONGUE_DOME_RADIUS_MM + TONGUE_EDGE_MARGIN_MM, recesses)
    t = np.minimum(d.wall_thickness_mm, plate_z[1] - plate_z[0] - depth)
    lever = np.maximum(TONGUE_MIN_LENGTH_MM, np.sqrt(1.5 * t * travel / TONGUE_DESIGN_STRAIN))
    lt = np.ceil(lever + tip_in)
    m, half = TONGUE_EDGE_MARGIN_MM, bw / 2 + s
    fits, roots = [], []
    for ux, uy in TONGUE_DIRECTIONS:
        rx, ry = px - ux * (lt - tip_in), py - uy * (lt - tip_in)
        tx, ty = rx + ux * (lt + s), ry + uy * (lt + s)
        x0, x1 = (np.minimum(rx, tx), np.maximum(rx, tx)) if ux else (px - half, px + half)
        y0, y1 = (np.minimum(ry, ty), np.maximum(ry, ty)) if uy else (py - half, py + half)
        f = ok & (y1 <= y_top - m) & boxes_clear(x0, y0, x1, y1, m, avoid)
        for cx, cy in ((x0, y0), (x0, y1), (x1, y0), (x1, y1)):
            f &= in_outline(d, cx, cy, m, length)
        within = np.zeros(np.shape(px), bool)
        for r in rec:  # wholly in or wholly out of each recess, and in one where it is deep
            w = boxes_within(x0, y0, x1, y1, r)
            f &= w | boxes_clear(x0, y0, x1, y1, m, [r])
            within |= w
        fits.append(f & ((depth > 0) == within))
        roots.append((rx, ry))
    fit = np.array(fits)  # direction x point
    if not fit.any():
        raise _fail(
            d,
            "design.mirror.distance_mm",
            "no room in the back plate for the spring tongue that presses the phone onto its "
            "datum pads; move the mirrors further out (a longer cradle)",
        )
    k_pt, k_dir = np.nonzero(fit.T)  # point by point (grid order), each one's directions
    dist = np.hypot(px[k_pt] - centroid[0], py[k_pt] - centroid[1])
    # the distance rounded to 1e-6 mm ranks first: only places within 1e-6 of the nearest can
    # tie with it (rounding the thousands of others would change nothing)
    close = dist <= dist.min() + 2e-6
    k_pt, k_dir, dist = k_pt[close], k_dir[close], dist[close]
    near = np.array([round(float(v), 6) for v in dist])
    ux, uy = np.array(TONGUE_DIRECTIONS)[k_dir].T
    # nearest the centroid, then +y, then +x; the first in grid order among equals
    k = int(np.lexsort((np.arange(len(k_pt)), -ux, -uy, near))[0])
    i, j = int(k_pt[k]), int(k_dir[k])
    p = (float(px[i]), float(py[i]))
    root = (float(roots[j][0][i]), float(roots[j][1][i]))
    direction, recess, surface = TONGUE_DIRECTIONS[j], float(depth[i]), float(surface[i])
    t, lt = float(t[i]), float(lt[i])
    floor = plate_z[1] - recess
    apex = -(d.body_thickness_mm / 2 + d.case_thickness_mm + surface) + PRELOAD_INTERFERENCE_MM
    dome = Dome((p[0], p[1], apex), 1.0, TONGUE_DOME_RADIUS_MM, apex - floor)
    lever = lt - tip_in
    return Tongue(
        root,
        direction,
        lt,
        bw,
        s,
        t,
        (plate_z[0], floor),
        dome,
        tongue_strain(t, travel, lever),
        tongue_force_n(bw, t, PRELOAD_INTERFERENCE_MM, lever),
        tongue_force_n(bw, t, PRELOAD_INTERFERENCE_MM - THICKNESS_TOLERANCE_MM, lever),
    )
