"""Test-fit coupon: small pieces cut out of the real parts, to print in minutes and check the
fits before the full print.

Every piece is the intersection of a full part (built by the same builders from the same
`PartDims`) with a box, so its fits are the full part's by construction:
- `cradle_end`: the clamped end of the cradle down to a wall past the phone's seat (the three
  datum domes, the spring tongue, the phone clamp), the window nearest the end and the rounded
  corners (inner size, corner radius, wall, end wall, whatever else is there), its rails cut
  off at the plates, printed open end down (the end wall is a bridge across the phone's
  thickness, the cavity's outline lies in the bed plane, where a print is most accurate);
- `pocket`: one mirror mount (the pocket open at its +v end, the three datum pads, the two
  springs and the latch; a window between the springs saves plastic), printed flat, seat down,
  the flexures on the bed;
- `rail`: a length of one rail (head, scale, the closed end-stop groove, a stub of web on a
  foot), as long as the short carriage plus the slider travel both ways, printed like the
  cradle (web to the bed);
- `slider`: that arm's carriage, cut short at its clamp end (clamp included), printed like the
  arm (bed face down).

Boxes are in the part's build frame; `coupon_pieces` returns the pieces with their print
transforms (build frame -> bed, on z = 0).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from build123d import Solid

from adapter.cad.arm import print2part_arm
from adapter.cad.assembly import BED_GAP_MM, BuiltAdapter, bed_layout, build_parts
from adapter.cad.cradle import print2part_cradle
from adapter.cad.export import tessellate, transformed
from adapter.cad.geom import box, loc, one_solid
from adapter.cad.hood import hood_adds
from adapter.cad.printables import FileWriters, Printable, write_printables, written_failures
from adapter.cad.validity import mesh_failures
from adapter.coupon_refusals import bed_refusal, mass_refusal, solid_failure
from adapter.design import CameraName, ResolvedDesign
from adapter.errors import CheckFailed
from adapter.outputs import staged_dir
from adapter.sizing.coupon import (
    cradle_end_genus,
    cradle_end_y_mm,
    cradle_end_z_mm,
    pocket_box_mm,
    pocket_genus,
    short_carriage_mm,
)
from adapter.sizing.parts import CUTTER_OVERLAP_MM

COUPON_CAMERA: CameraName = "back"
"""The pocket, rail and slider come from the back camera's arm: the same shape as the front's
(one builder makes both), and the back rail is the one a bump makes hardest to reach."""
RAIL_STUB_WALLS = 2.0
"""The rail coupon's web reaches this many walls past the carriage's side: one wall of free
web, so the carriage slides past the foot, and one wall for the foot."""
RAIL_FOOT_WALLS = 2.0
"""The rail coupon's foot reaches this many walls past the rail on each side (along the
cradle's y): a base on the bed for the web, which in the cradle stands on the bed face."""
BIG_MM = 1000.0
"""Half-size of a box side that must not cut anything: larger than any part."""


@dataclass
class Piece:
    """One coupon piece: its solid in the part's build frame and the build -> print transform
    (not yet shifted onto z = 0)."""

    name: str
    solid: Solid
    build2print: np.ndarray


def _cut(part: Solid, lo, hi, what: str, place: np.ndarray | None = None) -> Solid:
    cutter = box(lo, hi)
    if place is not None:
        cutter = loc(place) * cutter
    return _one(part.intersect(cutter), what)


def _one(result, what: str) -> Solid:
    """The single solid of a boolean's result (a shape or a list of shapes)."""
    shapes = result if isinstance(result, list) else [result]
    solids = [s for sh in shapes for s in sh.solids()]
    if len(solids) != 1:
        raise ValueError(f"coupon {what}: the boolean gave {len(solids)} solids, not 1")
    return one_solid(solids[0].clean(), f"coupon {what}")


def _cradle_end(built: BuiltAdapter) -> list[tuple[str, Solid]]:
    """The cradle's end slice as one solid if it can be: where both plates are cut back for the
    views and a keep-out splits the end wall, the slice falls apart, so it is taken deeper, to
    below each view cut-back in turn (where a plate holds the halves together). If it still
    falls apart, each part is a piece of its own (cradle_end_1, _2, ...)."""
    dims = built.dims
    c = dims.cradle
    y0 = cradle_end_y_mm(dims)
    deeper = sorted(
        (
            v.y_start_mm - c.wall_mm
            for v in c.view_cuts
            if v.y_start_mm - c.wall_mm < y0 and v.y_start_mm - c.wall_mm > -c.length_mm
        ),
        reverse=True,
    )
    solids: list[Solid] = []
    z0, z1 = cradle_end_z_mm(dims)
    for y in [y0, *deeper]:
        result = built.cradle.intersect(box((-BIG_MM, y, z0), (BIG_MM, BIG_MM, z1)))
        shapes = result if isinstance(result, list) else [result]
        solids = [one_solid(s.clean(), "coupon cradle end") for sh in shapes for s in sh.solids()]
        if len(solids) == 1:
            return [("cradle_end", solids[0])]
    return [(f"cradle_end_{i}", s) for i, s in enumerate(solids, start=1)]


def coupon_pieces(built: BuiltAdapter) -> list[Piece]:
    """The coupon's pieces cut from the built parts. Raises ValueError if a cut does not give
    one solid."""
    dims = built.dims
    c = dims.cradle
    ov = CUTTER_OVERLAP_MM
    cradle_print = print2part_cradle(dims)
    # open end down, end wall up: a short print; the end wall bridges the phone's thickness
    end_print = np.array([[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])
    ends = [Piece(n, solid, end_print) for n, solid in _cradle_end(built)]

    arm = built.arms[f"arm_{COUPON_CAMERA}"]
    d = arm.dims
    lo, hi, window = pocket_box_mm(d)
    slab = _cut(arm.part, lo, hi, "pocket slab", d.mirror_in_k)
    for hood in hood_adds(d):  # the hood's tip over the rim is not the mount's (nor a fit)
        slab = _one(slab.cut(hood), "pocket less the hood")
    if window is not None:
        slab = _one(slab.cut(loc(d.mirror_in_k) * box(*window)), "pocket")
    # flat, seat down: mirror frame (u, v, n) -> print (x, y, z), its rear on z = 0
    pocket_print = np.linalg.inv(d.mirror_in_k)

    # a short carriage: its clamp end, as long as the arm's own least carriage length
    z0 = d.z_carriage_mm[0]
    z1 = z0 + short_carriage_mm(d)
    slider = _cut(
        arm.part,
        (-BIG_MM, d.carriage_y_mm[0] - ov, z0 - ov),
        (BIG_MM, d.y_wedge_mm - ov, z1),
        "slider",
    )

    # the rail in its camera frame K where that carriage runs over the whole travel (every
    # tick), its head and a stub of its web past the carriage, on a foot (not a fit: a base
    # so the thin web stands up on the bed as in the cradle)
    t, wd = d.travel_mm, d.web_dir_x
    ry0, ry1 = d.rail_y_mm
    stub = d.carriage_half_x_mm + RAIL_STUB_WALLS * c.wall_mm
    xs = sorted((-wd * (d.rail_half_x_mm + ov), wd * stub))
    rz = (z0 - t - ov, z1 + t)
    rail = _cut(built.cradle, (xs[0], ry0 - ov, rz[0]), (xs[1], ry1 + ov, rz[1]), "rail", d.k2phone)
    fx = sorted((wd * (stub - c.wall_mm), wd * stub))
    foot = loc(d.k2phone) * box(
        (fx[0], ry0 - RAIL_FOOT_WALLS * c.wall_mm, rz[0]),
        (fx[1], ry1 + RAIL_FOOT_WALLS * c.wall_mm, rz[1]),
    )
    rail = _one(rail.fuse(foot), "rail foot")
    return [
        *ends,
        Piece("pocket", slab, pocket_print),
        Piece("rail", rail, cradle_print),
        Piece("slider", slider, print2part_arm(d)),
    ]


MAX_COUPON_MASS_G = 35.0
"""The coupon must stay a short print: well under the full adapter's mass. The phone's seat
(three datum domes, the spring tongue, the clamp) spans the whole cradle on every library phone,
so the cradle piece is the cradle less its rails (13-19 g); the rest is about 7-10 g."""
COUPON_PLATE_FILE = "coupon.3mf"


def piece_genus(built: BuiltAdapter, name: str) -> int:
    """The designed genus of a coupon piece, from the dims its part is built from (never the
    mesh's own): the pocket's by `pocket_genus`; the slider is the carriage, its clamp's
    and shoe's genus; the rail has none; the cradle end is counted by `cradle_end_genus`."""
    d = built.arms[f"arm_{COUPON_CAMERA}"].dims
    if name == "pocket":
        return pocket_genus(d)
    if name == "slider":
        return d.carriage_clamp_genus
    if name == "rail":
        return 0
    if name == "cradle_end":
        return cradle_end_genus(built.dims, cradle_end_y_mm(built.dims))
    raise ValueError(f"coupon piece {name!r} has no designed genus (the cradle end fell apart)")


def coupon_meshes(built: BuiltAdapter) -> dict[str, tuple[Piece, trimesh.Trimesh]]:
    """Each piece with its mesh in print orientation: centred on x = y = 0, on z = 0."""
    out = {}
    for piece in coupon_pieces(built):
        base = piece.build2print
        mesh = transformed(tessellate(piece.solid), base)
        lo, hi = mesh.bounds
        shift = np.eye(4)
        shift[:3, 3] = (-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2])
        mesh.apply_transform(shift)
        out[piece.name] = (piece, mesh)
    return out


def run_coupon(design: ResolvedDesign, out_dir: Path) -> dict:
    """Build the parts for `design`, then `write_coupon`. Raises CheckFailed or ProfileError."""
    try:
        built = build_parts(design)
    except ValueError as exc:
        raise CheckFailed([solid_failure(exc)]) from exc
    return write_coupon(built, out_dir)


def write_coupon(
    built: BuiltAdapter,
    out_dir: Path,
    *,
    max_mass_g: float = MAX_COUPON_MASS_G,
    writers: FileWriters | None = None,
) -> dict:
    """Cut the coupon from built (not necessarily tessellated) parts, check it and write one
    STL per piece, a 3MF plate and coupon.json into `out_dir` (swapped in whole, or left
    untouched on failure): each piece a valid solid, its mesh and its written file of the
    designed genus, the whole under `max_mass_g`. Returns the report. Raises ProfileError
    for a coupon the profile makes too heavy or too large for its bed (naming the value to
    change), CheckFailed for a piece or file that fails its check."""
    design = built.design
    writers = writers or FileWriters()
    try:
        pieces = coupon_meshes(built)
        items = [
            Printable(f"coupon_{n}", m, piece.solid.volume, piece_genus(built, n))
            for n, (piece, m) in pieces.items()
        ]
    except ValueError as exc:
        raise CheckFailed([solid_failure(exc)]) from exc
    p = design.printer
    bed = (p.bed_x_mm, p.bed_y_mm)
    # what the profile makes impossible first (in its words), then the checks of the pieces
    volume = sum(item.volume_mm3 for item in items)
    density = design.printer.filament_density_g_cm3
    mass = volume / 1000 * density
    if mass > max_mass_g:
        grams = {n: item.volume_mm3 / 1000 * density for n, item in zip(pieces, items, strict=True)}
        raise mass_refusal(design, grams, max_mass_g)
    sizes = {item.name: tuple(item.mesh.extents[:2]) for item in items}
    centres = bed_layout(sizes, bed)
    if centres is None:
        raise bed_refusal(design, sizes, BED_GAP_MM)
    failures = []
    for (name, (piece, _)), item in zip(pieces.items(), items, strict=True):
        if not piece.solid.is_valid:
            failures.append(f"coupon-{name}-valid: invalid solid vs valid")
        failures += mesh_failures(
            item.name, item.mesh, item.volume_mm3, item.genus, bed, p.max_height_mm
        )
    if failures:
        raise CheckFailed(failures)
    laid = []
    for item in items:
        m2 = item.mesh.copy()
        m2.apply_translation((centres[item.name][0], centres[item.name][1], 0.0))
        laid.append((item.name, m2))
    report = {
        "phone": design.phone_name,
        "profile_sha256": design.profile_digest,
        "camera": COUPON_CAMERA,
        "filament_density_g_cm3": density,
        "volume_mm3": round(volume, 3),
        "mass_g": round(mass, 3),
        "pieces": {
            n: {
                "volume_mm3": round(item.volume_mm3, 3),
                "mass_g": round(item.volume_mm3 / 1000 * density, 3),
                "print_size_mm": [round(float(x), 2) for x in item.mesh.extents],
                "genus": item.genus,
            }
            for n, item in zip(pieces, items, strict=True)
        },
        "fits": {
            "phone_clearance_mm": design.fits.phone_clearance_mm,
            "mirror_pocket_clearance_mm": design.fits.mirror_pocket_clearance_mm,
            "slider_clearance_mm": design.fits.slider_clearance_mm,
        },
    }
    with staged_dir(out_dir) as stage:
        write_printables(items, laid, stage, COUPON_PLATE_FILE, writers)
        failures = written_failures(items, stage, COUPON_PLATE_FILE, bed, p.max_height_mm)
        if failures:
            raise CheckFailed(failures)
        (stage / "coupon.json").write_text(json.dumps(report, indent=2, sort_keys=True) + "\n")
    return report
