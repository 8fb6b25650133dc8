"""Gate checks of the tripod mount (`adapter.sizing.tripod`), on the built meshes (manifold3d):

- `assembly.tripod_socket`: the rig stands on the foot's contact face, square to `up` (read off
  the mesh: the lowest faces, their area and tilt), with nothing else below it (both arms at
  either slider end); a 1/4"-20 screw (its major diameter) along `up` through the socket clears
  the part (so the hole's axis is within `axis_tolerance_deg` of vertical); the nut fits its
  pocket, slides in along its slot without touching, is blocked 1 mm along +-up, toward the
  bed and across the slot and when turned (the flats take the screw's torque), with at least
  `TRIPOD_NUT_WALL_MM` of plastic round it in its plane. The figure: conditions failed.
- `assembly.tripod_balance`: the horizontal offset of the rig's centre of mass (the parts'
  meshes at the filament's density, the glass, the nut, the phone dummy at the phone's mass)
  from the socket's axis, and the tipping moment it gives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d
import numpy as np
import trimesh

from adapter.cad.assembly import BuiltAdapter
from adapter.cad.validity import to_manifold
from adapter.checks import Check
from adapter.sizing.tripod import (
    GLASS_DENSITY_G_CM3,
    TRIPOD_NUT_MASS_G,
    TRIPOD_NUT_WALL_MM,
    UNC_QUARTER_MAJOR_MM,
    MassPoint,
    TripodDims,
    centre_of_mass,
    phone_mass_g,
)

COLLISION_LIMIT_MM3 = 1e-3
"""Overlap volumes up to this are mesh noise."""
BLOCKED_MIN_MM3 = 0.5
"""A move counts as blocked when the nut overlaps the part by more than this."""
CONTACT_FLAT_MM = 0.01
"""Faces within this of the lowest point (along up) belong to the contact face."""
CONTACT_MIN_AREA_MM2 = 150.0
"""Least contact face the tripod head's plate presses (a 14 mm disc)."""
CONTACT_TILT_LIMIT_DEG = 0.1
"""Largest tilt of the contact face from square to up."""
MOVE_MM = 1.0
"""How far the nut is moved to test that it is held."""
TURN_DEG = 10.0
"""How far the nut is turned to test that its flats are held."""
WALL_TOLERANCE_MM = 0.1
"""The wall check grows the pocket by the wall less this (faceting of the mesh)."""
WALL_MISSING_LIMIT_MM3 = 1.0
"""Plastic that may be missing from the wall round the nut (mesh noise at the pocket's edges)."""
COM_OFFSET_LIMIT_MM = 15.0
"""Largest horizontal offset of the rig's centre of mass from the socket's axis: at about 3 N
that is under 0.05 N m of tipping moment, far below what a hand-tight 1/4" screw on a rubber
pad holds (about 1 N m)."""
GRAVITY_M_S2 = 9.81
"""Standard gravity."""
SEGMENTS = 48
"""Facets of the probe cylinders."""


def _place(m: manifold3d.Manifold, t2p: np.ndarray) -> manifold3d.Manifold:
    return m.transform(np.asarray(t2p, float)[:3, :4])


def _hex(af_mm: float, z0: float, z1: float) -> manifold3d.Manifold:
    """A hexagonal prism (T frame), corners on +-x, flats across y, z in [z0, z1]."""
    r = af_mm / math.sqrt(3)
    return manifold3d.Manifold.cylinder(z1 - z0, r, r, 6).translate((0.0, 0.0, z0))


def _rounded_hex(af_mm: float, grow_mm: float, z0: float, z1: float) -> manifold3d.Manifold:
    """The points within `grow_mm` (in plane) of the hexagon of `_hex`: a hull of cylinders at
    its corners."""
    r = af_mm / math.sqrt(3)
    cyls = [
        manifold3d.Manifold.cylinder(z1 - z0, grow_mm, grow_mm, SEGMENTS).translate(
            (r * math.cos(a), r * math.sin(a), z0)
        )
        for a in np.radians(np.arange(0, 360, 60))
    ]
    return manifold3d.Manifold.batch_hull(cyls)


def nut_solid(t: TripodDims, shift_t=(0.0, 0.0, 0.0), turn_deg: float = 0.0) -> manifold3d.Manifold:
    """The nut (nominal, its hole ignored) seated in its pocket, moved `shift_t` (T) and turned
    about the socket's axis, in the phone frame."""
    z0 = t.slot_z_mm[0] + (t.slot_z_mm[1] - t.slot_z_mm[0] - t.nut_thickness_mm) / 2
    nut = _hex(t.nut_across_flats_mm, z0, z0 + t.nut_thickness_mm).rotate((0.0, 0.0, turn_deg))
    return _place(nut.translate(tuple(shift_t)), t.tripod2phone)


def _slot_end(t: TripodDims) -> float:
    return t.foot_x_mm[1] if t.slot_dir_x > 0 else t.foot_x_mm[0]


def insertion_sweep(t: TripodDims) -> manifold3d.Manifold:
    """The nut swept from outside the foot's inner end along its slot to its seat."""
    out = abs(_slot_end(t)) + t.nut_across_flats_mm
    seat = nut_solid(t)
    far = nut_solid(t, (t.slot_dir_x * out, 0.0, 0.0))
    return manifold3d.Manifold.batch_hull([seat, far])


def screw_probe(t: TripodDims) -> manifold3d.Manifold:
    """The tripod screw (its major diameter) along up from below the contact face to the top
    of its bore."""
    r = UNC_QUARTER_MAJOR_MM / 2
    cyl = manifold3d.Manifold.cylinder(t.bore_height_mm + MOVE_MM, r, r, SEGMENTS)
    return _place(cyl.translate((0.0, 0.0, -MOVE_MM)), t.tripod2phone)


def wall_missing_mm3(t: TripodDims, part: manifold3d.Manifold) -> float:
    """Volume of the band `TRIPOD_NUT_WALL_MM` (less the tolerance) round the nut's pocket, in
    the pocket's plane, that is neither plastic nor the pocket or its slot."""
    z0, z1 = t.slot_z_mm
    af = t.slot_width_mm
    band = _rounded_hex(af, TRIPOD_NUT_WALL_MM - WALL_TOLERANCE_MM, z0, z1)
    lo, hi = sorted((0.0, _slot_end(t) + t.slot_dir_x * 10.0))
    slot = manifold3d.Manifold.cube((hi - lo, af + 2 * WALL_TOLERANCE_MM, z1 - z0)).translate(
        (lo, -af / 2 - WALL_TOLERANCE_MM, z0)
    )
    pocket = _rounded_hex(af, WALL_TOLERANCE_MM, z0, z1) + slot
    missing = _place(band - pocket, t.tripod2phone) - part
    return float(missing.volume())


def contact_face(mesh: trimesh.Trimesh, up: np.ndarray) -> tuple[float, float, float]:
    """(height along up, area mm^2, tilt deg from square to up) of the mesh's lowest faces."""
    heights = mesh.vertices @ up
    low = heights.min()
    on = np.all(heights[mesh.faces] <= low + CONTACT_FLAT_MM, axis=1)
    area = float(mesh.area_faces[on].sum())
    if not on.any():
        return float(low), 0.0, 90.0
    normal = (mesh.face_normals[on] * mesh.area_faces[on, None]).sum(axis=0)
    normal /= np.linalg.norm(normal)
    tilt = math.degrees(math.acos(min(1.0, max(-1.0, float(-normal @ up)))))
    return float(low), area, tilt


@dataclass(frozen=True)
class SocketFindings:
    """What the socket check measured (mm, mm^3, deg)."""

    contact_height_mm: float
    contact_area_mm2: float
    contact_tilt_deg: float
    lowest_other_mm: float  # lowest point of the other parts above the contact plane
    lowest_other_name: str
    screw_overlap_mm3: float
    nut_overlap_mm3: float
    path_overlap_mm3: float
    held: dict[str, float]  # move -> overlap
    wall_missing_mm3: float
    axis_tolerance_deg: float

    def failures(self) -> list[str]:
        out = []
        if self.contact_area_mm2 < CONTACT_MIN_AREA_MM2:
            out.append(f"contact face {self.contact_area_mm2:.0f} mm^2")
        if self.contact_tilt_deg > CONTACT_TILT_LIMIT_DEG:
            out.append(f"contact face tilted {self.contact_tilt_deg:.2f} deg")
        if self.lowest_other_mm < 0:
            out.append(f"{self.lowest_other_name} {-self.lowest_other_mm:.1f} mm below the head")
        if self.screw_overlap_mm3 > COLLISION_LIMIT_MM3:
            out.append(f"the screw hits the part ({self.screw_overlap_mm3:.2f} mm^3)")
        if self.nut_overlap_mm3 > COLLISION_LIMIT_MM3:
            out.append(f"the nut does not fit ({self.nut_overlap_mm3:.2f} mm^3)")
        if self.path_overlap_mm3 > COLLISION_LIMIT_MM3:
            out.append(f"the nut's way in is blocked ({self.path_overlap_mm3:.2f} mm^3)")
        free = [k for k, v in self.held.items() if v <= BLOCKED_MIN_MM3]
        if free:
            out.append("the nut is loose along " + ", ".join(free))
        if self.wall_missing_mm3 > WALL_MISSING_LIMIT_MM3:
            out.append(f"the wall round the nut is thin ({self.wall_missing_mm3:.1f} mm^3 short)")
        return out


def socket_findings(
    t: TripodDims, cradle: trimesh.Trimesh, others: dict[str, trimesh.Trimesh]
) -> SocketFindings:
    """Measure the socket on the cradle's mesh (phone frame) and the other parts' (placed)."""
    up = t.up_vec
    height, area, tilt = contact_face(cradle, up)
    lows = {n: float((m.vertices @ up).min()) - height for n, m in others.items()}
    low_name = min(lows, key=lambda n: lows[n])
    part = to_manifold(cradle)
    moves = {
        "-up": (0.0, 0.0, -MOVE_MM),
        "+up": (0.0, 0.0, MOVE_MM),
        "the bed side": (-t.slot_dir_x * MOVE_MM, 0.0, 0.0),
        "+across": (0.0, MOVE_MM, 0.0),
        "-across": (0.0, -MOVE_MM, 0.0),
    }
    held = {k: float((part ^ nut_solid(t, v)).volume()) for k, v in moves.items()}
    held["a turn"] = float((part ^ nut_solid(t, turn_deg=TURN_DEG)).volume())
    clearance = (t.hole_mm - UNC_QUARTER_MAJOR_MM) / 2
    return SocketFindings(
        height,
        area,
        tilt,
        lows[low_name],
        low_name,
        float((part ^ screw_probe(t)).volume()),
        float((part ^ nut_solid(t)).volume()),
        float((part ^ insertion_sweep(t)).volume()),
        held,
        wall_missing_mm3(t, part),
        math.degrees(math.atan2(2 * clearance, t.bore_height_mm)),
    )


def socket_check(t: TripodDims, f: SocketFindings) -> Check:
    failed = f.failures()
    return Check(
        "assembly.tripod_socket",
        not failed,
        '1/4"-20 nut socket square to up' if not failed else "; ".join(failed),
        f"contact face >= {CONTACT_MIN_AREA_MM2:g} mm^2 within {CONTACT_TILT_LIMIT_DEG:g} deg "
        "of square to up with nothing below it; screw and nut clear, nut's way in clear, nut "
        f"held along +-up, toward the bed, across and against turning; >= "
        f"{TRIPOD_NUT_WALL_MM:g} mm wall round it",
        f"up {tuple(round(v, 3) for v in t.up)}; contact face {f.contact_area_mm2:.0f} mm^2, "
        f"tilt {f.contact_tilt_deg:.3f} deg; lowest other part {f.lowest_other_name} "
        f"{f.lowest_other_mm:.1f} mm above it; a {UNC_QUARTER_MAJOR_MM:g} mm screw in the "
        f"{t.hole_mm:g} mm hole overlaps {f.screw_overlap_mm3:.3f} mm^3 (axis within "
        f"{f.axis_tolerance_deg:.1f} deg of up); nut {f.nut_overlap_mm3:.3f} mm^3, way in "
        f"{f.path_overlap_mm3:.3f} mm^3; moved/turned: "
        + ", ".join(f"{k} {v:.1f} mm^3" for k, v in f.held.items())
        + f"; wall short by {f.wall_missing_mm3:.2f} mm^3",
        float(len(failed)),
        0.0,
    )


def rig_masses(built: BuiltAdapter) -> list[MassPoint]:
    """Masses read off the built parts: each printed part's mesh (at the slider's middle) at the
    filament's density, the glass at each mirror's centre, the nut in its pocket, the phone
    dummy's centroid at the phone's mass."""
    d = built.design
    rho = d.printer.filament_density_g_cm3 * 1e-3
    out = []
    for name, mesh in built.placed_meshes(0.0).items():
        if name == "phone_dummy":
            out.append(MassPoint("phone", phone_mass_g(d), tuple(mesh.center_mass)))
        else:
            out.append(MassPoint(name, mesh.volume * rho, tuple(mesh.center_mass)))
    s = d.mirror_stock
    for n, m in d.mirrors.items():
        g = s.side_mm**2 * s.thickness_mm * 1e-3 * GLASS_DENSITY_G_CM3
        out.append(MassPoint(f"glass_{n}", g, tuple(float(v) for v in m.centre_mm)))
    t = built.dims.cradle.tripod
    if t is not None:
        nut_c = t.tripod2phone @ np.array([0.0, 0.0, sum(t.slot_z_mm) / 2, 1.0])
        out.append(MassPoint("tripod nut", TRIPOD_NUT_MASS_G, tuple(nut_c[:3])))
    return out


def balance(t: TripodDims, masses) -> tuple[float, float, float]:
    """(total g, horizontal offset mm of the centre of mass from the socket's axis, tipping
    moment N m)."""
    total, com = centre_of_mass(masses)
    r = com - t.socket_mm
    up = t.up_vec
    offset = float(np.linalg.norm(r - (r @ up) * up))
    return total, offset, total * 1e-3 * GRAVITY_M_S2 * offset * 1e-3


def balance_check(t: TripodDims, masses) -> Check:
    total, offset, moment = balance(t, masses)
    _, com = centre_of_mass(masses)
    return Check(
        "assembly.tripod_balance",
        offset <= COM_OFFSET_LIMIT_MM,
        f"centre of mass {offset:.1f} mm off the socket's axis",
        f"<= {COM_OFFSET_LIMIT_MM:g} mm",
        f"{total:.0f} g ("
        + ", ".join(f"{m.name} {m.mass_g:.0f} g" for m in masses)
        + f"); centre {tuple(round(float(v), 1) for v in com)} mm, socket "
        f"{tuple(round(float(v), 1) for v in t.socket_mm)} mm (phone frame); tipping moment "
        f"{moment:.3f} N m",
        offset,
        COM_OFFSET_LIMIT_MM,
    )


def tripod_checks(built: BuiltAdapter) -> list[Check]:
    t = built.dims.cradle.tripod
    if t is None:
        return [
            Check(
                "assembly.tripod_socket",
                False,
                "no tripod mount",
                'a 1/4"-20 socket under the rig',
                built.dims.cradle.tripod_refusal + "; built without it (advisory: the rig "
                "still works held or on a table)",
                1.0,
                0.0,
                advisory=True,
            )
        ]
    placed = {}
    for off in (-built.design.slider_travel_mm, built.design.slider_travel_mm):
        for n, m in built.placed_meshes(off, with_phone=True).items():
            if n != "cradle":
                placed[f"{n} at {off:+g} mm"] = m
    found = socket_findings(t, built.meshes["cradle"], placed)
    return [socket_check(t, found), balance_check(t, rig_masses(built))]
