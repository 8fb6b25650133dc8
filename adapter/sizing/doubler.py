"""Sizes of the plate doublers (phone frame, mm): a slab on each plate's outer face in front of
its rail's box, under the arm. Pure arithmetic.

A plate is a 2 mm wall between its rail and the side walls. The rail's foot and box hand the
rail's moment to the datum side wall behind the carriage's wedge face (away from the camera);
in front of it the plate was bare, and where the plate is narrow (a view cut-back, a spring
tongue's slot or a keep-out notch in the datum wall leave a strip of it) its bending took much
of the strain energy (the Pixel 8's back plate: 43 %, most of it in the strip between the
tongue's slot and the cut-back, by the datum wall). The doubler thickens that strip: from the
box's end (a `RAIL_BOX_CLEARANCE_MM` short of the wedge face) toward the camera up to the view
cut-back, the reflected view's lower face (each slider end's, at every height) and the camera's
ray bundle; from the bed face across the plate up to the first keep-out (the spring tongue, the
screen relief, a window), `PLATE_DOUBLER_REACH_MM` past the rail's head or the far wall; as high
as `PLATE_DOUBLER_HEIGHT_MM` and a clearance under every piece of the arm's swept volume over
it (the carriage, the body, the hood, each read off its outline at -travel).

It is a prism along the phone's x standing on the bed face (the cradle prints on that side
wall): every layer rests on the one below, so it prints without supports; it lies on solid
plate (off the windows, the tongue's slot and the relief), so it opens nothing and the genus is
unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from adapter.design import CameraName, ResolvedDesign
from adapter.sizing.arm import ArmDims, bundle_section_bbox
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.cradle import Box3, view_cut_start, view_floor_lines
from adapter.sizing.stiffening import KEEP_OUT_LIFT_MM, RAIL_BOX_CLEARANCE_MM, Rect, prism_bounds

PLATE_DOUBLER_HEIGHT_MM = 6.0
"""Most a doubler stands above its plate's outer face: a 2 mm plate with 6 mm on it is about
60 times as stiff in bending; higher gains little there (the gate's model, Pixel 8), and the
arm's reach caps it lower on every library phone."""
PLATE_DOUBLER_REACH_MM = 20.0
"""How far past its rail's head (its face away from the bed face) a doubler reaches across the
plate at most: beyond it the plate carries little of the rail's moment (the gate's model:
the iPhone 13's front doubler beyond its head, 3.4 g, changed nothing; the Pixel 8's back one
needs 17.5 mm past its head, to the spring tongue's slot, where the tongue's dome holds the
plate)."""
PLATE_DOUBLER_MIN_HEIGHT_MM = 1.0
"""A doubler lower than this (the arm passes just over the plate) is not made."""
PLATE_DOUBLER_MIN_LENGTH_MM = 2.0
"""A doubler shorter than this along y (the cut-back or the bundle starts just past the box) is
not made: it would be a sliver beside the box."""


@dataclass(frozen=True)
class PlateDoubler:
    """A doubler on one plate's outer face (phone frame, mm): the prism x in `x_mm` over the
    outline `yz_mm` (a simple polygon in (y, z), its base a `CUTTER_OVERLAP_MM` inside the
    plate)."""

    camera: CameraName
    x_mm: tuple[float, float]
    yz_mm: tuple[tuple[float, float], ...]

    def bounds(self) -> Box3:
        return prism_bounds(self.x_mm, self.yz_mm)


def _overlaps(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return a[0] < b[1] and b[0] < a[1]


def plate_doubler(
    d: ResolvedDesign,
    arm: ArmDims,
    cut_y_mm: float,
    end_y_mm: float,
    bed_x_mm: float,
    plate_face_z_mm: float,
    keep_out: list[Rect],
    lift_over: Sequence[Rect] = (),
) -> list[PlateDoubler]:
    """The doubler on `arm`'s plate, as one to three prisms along x (none where there is no
    room for one). `cut_y_mm` is where the plate's view cut-back starts (phone y; inf without
    one), `end_y_mm` the end wall's outer face (where a plate without a cut-back ends),
    `bed_x_mm` the bed face's x (the doubler runs from it across the plate), `plate_face_z_mm`
    the plate's outer face and `keep_out` the rectangles (phone x0, y0, x1, y1, margins
    included) it keeps off: the windows, the spring tongue, the screen relief. Where the first
    keep-out across its strip is one of `lift_over` (the tongue's: it bends out of the plate,
    nothing is cut there) and the rail's head lies past it, it runs on over it
    `KEEP_OUT_LIFT_MM` off the plate and down onto the plate past it, up to the next keep-out
    or the head's far face (the Pixel 7's back tongue lies across the strip between the bed
    face and the rail: the rail's moment had no doubler to reach the bed face along)."""
    n, s = arm.camera, arm.sign
    centre = tuple(float(v) for v in d.cameras[n].centre_mm)
    face = plate_face_z_mm
    y0 = centre[1] + arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM
    y1 = min(cut_y_mm, end_y_mm, view_cut_start(d, n, face))
    if y1 - y0 < PLATE_DOUBLER_MIN_LENGTH_MM:
        return []
    inward = -math.copysign(1.0, bed_x_mm)
    head = centre[0] + s * -arm.web_dir_x * arm.rail_half_x_mm  # the head's face away from the bed
    reach = head + inward * PLATE_DOUBLER_REACH_MM
    limit = -bed_x_mm if (reach + bed_x_mm) * inward > 0 else reach  # the far wall or the reach
    strip = [r for r in keep_out if _overlaps((r[1], r[3]), (y0, y1))]

    def ahead(r: Rect) -> float:  # its edge away from the bed face
        return r[2] if inward > 0 else r[0]

    def first(start: float) -> Rect | None:  # the first keep-out across the strip from `start`
        hits = [
            r
            for r in strip
            if _overlaps((r[0], r[2]), (min(start, limit), max(start, limit)))
            and (ahead(r) - start) * inward > 0
        ]
        return min(hits, key=lambda r: r[0] if inward > 0 else -r[2], default=None)

    pieces: list[PlateDoubler] = []
    start = bed_x_mm
    while True:
        r = first(start)
        if r is not None and r[0] <= start <= r[2]:
            return pieces  # on the bed face itself
        near = limit if r is None else (r[0] if inward > 0 else r[2])  # its edge toward the bed
        if (near - start) * inward > 0:
            piece = _doubler(d, arm, centre, face, (start, near), y0, y1, 0.0)
            if piece is not None:
                pieces.append(piece)
        if r is None or r not in lift_over:
            return pieces
        limit = head if (limit - head) * inward > 0 else limit  # past it: to the rail's head
        if (limit - ahead(r)) * inward <= 0:
            return pieces  # the head (or the reach) ends on it: no plate past it to link to
        lifted = _doubler(d, arm, centre, face, (near, ahead(r)), y0, y1, KEEP_OUT_LIFT_MM)
        if lifted is None:
            return pieces
        pieces.append(lifted)
        start = ahead(r)


def _doubler(
    d: ResolvedDesign,
    arm: ArmDims,
    centre: tuple[float, ...],
    face: float,
    x_span: tuple[float, float],
    y0: float,
    y1: float,
    lift: float,
) -> PlateDoubler | None:
    """One prism of `plate_doubler` over phone x `x_span`, along y from `y0` toward the camera
    up to `y1` and the bundle, under the arm and the view's lower face; its base `lift` off
    the plate (a `CUTTER_OVERLAP_MM` inside it when 0). None where it would be lower than
    `PLATE_DOUBLER_MIN_HEIGHT_MM` (above the lift) or shorter than
    `PLATE_DOUBLER_MIN_LENGTH_MM`."""
    n, s = arm.camera, arm.sign
    xs = (min(x_span), max(x_span))

    # the camera's bundle (apex at the camera, so its edge is a line in (Y, Z) through it;
    # the window is sized at the plate only) and the reflected view's lower face, from the
    # plate's face up to the doubler's greatest height
    hmax = PLATE_DOUBLER_HEIGHT_MM
    face_k = s * (face - centre[2])
    m = d.camera_window_margin_mm
    near, far_level = (
        bundle_section_bbox(arm, d.mirrors[n].side_mm, [z]) for z in (face_k, face_k + hmax)
    )
    bx = sorted(centre[0] + s * x for x in (far_level[0], far_level[2]))
    cone = _overlaps((bx[0] - m, bx[1] + m), xs)
    if cone:
        y1 = min(y1, centre[1] + near[1] - m)
    if y1 - y0 < PLATE_DOUBLER_MIN_LENGTH_MM:
        return None
    # each slider end's lower face of the reflected view, where it comes down to the plate:
    # (y where it meets the plate's face, dy per mm of height above it, < 0)
    floors = []
    for qy, qz, ry, rz in view_floor_lines(d, n):
        rh = s * rz  # along the height above the face
        if rh < -1e-12 and (s * (qz - face)) / -rh >= 0:
            floors.append((qy + s * (qz - face) / -rh * ry, ry / rh))
    cone_low, cone_high = centre[1] + near[1] - m, centre[1] + far_level[1] - m

    def height(y: float) -> float:
        h = min([hmax, *(cap(y) for cap in _arm_caps(arm, centre, xs, face_k))])
        for y_face, slope in floors:  # under the view's lower face
            if slope < 0:
                h = min(h, (y - y_face) / slope)
        if cone and cone_high < cone_low:
            h = min(h, hmax * (cone_low - y) / (cone_low - cone_high))
        return max(h, 0.0)

    ys = {y0, y1, cone_high, *(y_f + hmax * k for y_f, k in floors)} | {
        centre[1] + v + e
        for _, outline in _arm_pieces(arm, centre, xs)
        for v, _ in outline
        for e in (-RAIL_BOX_CLEARANCE_MM, RAIL_BOX_CLEARANCE_MM)
    }
    tops = [(y, height(y)) for y in sorted(y for y in ys if y0 <= y <= y1)]
    if lift > 0.0:
        tops = _above(tops, lift + PLATE_DOUBLER_MIN_HEIGHT_MM)
        if not tops:
            return None
        y0, y1 = tops[0][0], tops[-1][0]
        if y1 - y0 < PLATE_DOUBLER_MIN_LENGTH_MM:
            return None
    if max(h for _, h in tops) < PLATE_DOUBLER_MIN_HEIGHT_MM:
        return None
    base = face + s * lift if lift > 0.0 else face - s * CUTTER_OVERLAP_MM
    outline = [(y0, base), (y1, base)] + [(y, face + s * h) for y, h in reversed(tops)]
    kept: list[tuple[float, float]] = []
    for q in outline:  # no repeated point, nor one on the line through its neighbours
        if kept and abs(kept[-1][0] - q[0]) < 1e-9 and abs(kept[-1][1] - q[1]) < 1e-9:
            continue
        while len(kept) >= 2 and _collinear(kept[-2], kept[-1], q):
            kept.pop()
        kept.append(q)
    while len(kept) >= 3 and _collinear(kept[-2], kept[-1], kept[0]):
        kept.pop()
    return PlateDoubler(
        n,
        (float(xs[0]), float(xs[1])),
        tuple((float(y), float(z)) for y, z in kept),
    )


def _above(tops: list[tuple[float, float]], level: float) -> list[tuple[float, float]]:
    """The first run (from the start) of the polyline `tops` (y, height) that stays at or above
    `level`, ended where it crosses it; [] when it starts below."""
    if not tops or tops[0][1] < level:
        return []
    out = [tops[0]]
    for (ya, ha), (yb, hb) in zip(tops, tops[1:], strict=False):
        if hb >= level:
            out.append((yb, hb))
            continue
        out.append((ya + (yb - ya) * (ha - level) / (ha - hb), level))
        break
    return out


def _arm_pieces(
    arm: ArmDims, centre: tuple[float, ...], xs: tuple[float, float]
) -> list[tuple[float, tuple[tuple[float, float], ...]]]:
    """(half width in X_K, (Y, Z) outline in K) of each prism of the arm's swept volume (the
    carriage, the body, the hood) that comes within `RAIL_BOX_CLEARANCE_MM` of phone x `xs`."""
    y0, y1 = arm.carriage_y_mm
    z0, z1 = arm.z_carriage_mm
    pieces: list[tuple[float, tuple[tuple[float, float], ...]]] = [
        (arm.carriage_half_x_mm, ((y0, z0), (y1, z0), (y1, z1), (y0, z1)))
    ]
    pieces.append((arm.rim_half_mm, arm.profile_yz_mm))
    if arm.hood is not None:
        pieces.append((arm.hood.half_x_mm, arm.hood.profile_yz_mm))
    out = []
    for half_x, outline in pieces:
        px = sorted(centre[0] + arm.sign * x for x in (-half_x, half_x))
        if _overlaps((px[0] - RAIL_BOX_CLEARANCE_MM, px[1] + RAIL_BOX_CLEARANCE_MM), xs):
            out.append((half_x, tuple(outline)))
    return out


def _arm_caps(
    arm: ArmDims, centre: tuple[float, ...], xs: tuple[float, float], face_k: float
) -> list:
    """For each piece of `_arm_pieces`: phone y -> the most height above the plate's face
    (Z_K `face_k`) that keeps `RAIL_BOX_CLEARANCE_MM` under the piece at -travel, within the
    same clearance along y."""
    c = RAIL_BOX_CLEARANCE_MM

    def cap_of(outline):
        return lambda y: (
            _lowest_z(outline, y - centre[1] - c, y - centre[1] + c) - (arm.travel_mm + c + face_k)
        )

    return [cap_of(outline) for _, outline in _arm_pieces(arm, centre, xs)]


def _lowest_z(outline: tuple[tuple[float, float], ...], y0: float, y1: float) -> float:
    """The least Z of a closed (Y, Z) outline over Y in [y0, y1] (inf where it is not there)."""
    zs = [z for y, z in outline if y0 <= y <= y1]
    for (ya, za), (yb, zb) in zip(outline, (*outline[1:], outline[0]), strict=True):
        for y in (y0, y1):
            if min(ya, yb) <= y <= max(ya, yb) and ya != yb:
                zs.append(za + (zb - za) * (y - ya) / (yb - ya))
    return min(zs, default=math.inf)


def _collinear(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> bool:
    return abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) < 1e-9


def plate_doublers(
    d: ResolvedDesign,
    arms: dict[CameraName, ArmDims],
    cut_y_mm: dict[CameraName, float],
    end_y_mm: float,
    bed_x_mm: float,
    plate_face_z_mm: dict[CameraName, float],
    keep_out: dict[CameraName, list[Rect]],
    lift_over: dict[CameraName, list[Rect]] | None = None,
) -> tuple[PlateDoubler, ...]:
    """Each plate's doubler prisms (`plate_doubler`), for the plates that have room for one;
    the arguments per camera as there (a plate without a cut-back has no `cut_y_mm`)."""
    out: list[PlateDoubler] = []
    for n, arm in arms.items():
        out += plate_doubler(
            d,
            arm,
            cut_y_mm.get(n, math.inf),
            end_y_mm,
            bed_x_mm,
            plate_face_z_mm[n],
            keep_out[n],
            (lift_over or {}).get(n, []),
        )
    return tuple(out)
