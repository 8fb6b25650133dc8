"""Gate checks of the phone seat, measured on the generated cradle (phone frame, mm):

- `assembly.phone_seating`: the gaps between the phone's faces and the cradle are read off the
  cradle mesh by rays cast from points on the body's faces along their outward normals. Points
  the cradle reaches into are the spring tongue's preload (compliant, not a stop); the
  preloads (the tongue, found in the geometry, and the edge screw, from the sizes) seat the
  phone on the faces they push toward, whose touching points then stay in contact (bilateral)
  if the preload is inside their support and still presses a phone `THICKNESS_TOLERANCE_MM`
  thinner. The phone is pushed home onto the end wall, which holds it (by the clamps' friction)
  where it touches over half the width, and the tightened screw's tip is a one-sided stop on
  the edge. The worst small rotation the remaining play allows is a linear programme (each
  contact: normal . (t + w x p) <= gap); the relative rotation of the two virtual cameras it
  causes comes from the optics (the read-back mirrors moved against the phone).
- `assembly.plate_link`: per plate, the section of wall it hangs on: the cradle's section in
  the wall band (z = +-half the cavity) intersected with its section at mid-plate.
- `assembly.screen_coverage`: the share of the screen under the cradle (the cradle in front of
  the screen, projected on it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d
import numpy as np
import trimesh
from scipy.optimize import linprog

from adapter.cad.assembly import BuiltAdapter
from adapter.cad.validity import to_manifold
from adapter.checks import Check
from adapter.design import CAMERA_NAMES
from adapter.sizing.plate_cuts import MIN_PLATE_LINK_MM2
from adapter.sizing.seat import THICKNESS_TOLERANCE_MM, PhoneSeat
from analysis.reflection import virtual_camera
from analysis.rig import MirrorPose, Rig

SEAT_TILT_LIMIT_DEG = 0.1
"""Largest rocking of the phone in its cradle, and of the two virtual cameras against each other
(issue 11): 0.1 deg is about 6 px at f = 3256 px, within what a stereo calibration absorbs."""
SEAT_SAMPLE_MM = 1.5
"""Spacing of the probe points on the body's faces."""
CONTACT_TOLERANCE_MM = 0.02
"""A face point this close to the cradle (the chord tolerance) touches it."""
PROBE_BACK_MM = 1.5
"""Probe rays start this far inside the body, so a dome that reaches into it is seen."""
MAX_GAP_MM = 3.0
"""Gaps longer than this are openings (windows, cut-backs), not stops."""
END_DATUM_FRACTION = 0.5
"""The end wall counts as a datum (the phone pushed home stays there, held by the tongue's and
the screw's friction) where it touches the top edge over at least this share of the width."""
LP_ROTATION_BOUND_RAD = 0.05
"""Bound on the rotation in the play programme (2.9 deg): a phone free to turn reaches it."""
LP_TRANSLATION_BOUND_MM = 5.0
"""Bound on the translation in the play programme (the phone may slide out along -y)."""
SCREEN_COVERAGE_LIMIT_PCT = 15.0
"""Largest share of the screen the cradle may cover when the front camera sits in the top bezel
(issue 11); with the camera in the screen the cradle must cover it, so the share is reported."""
PRELOAD_RELIEF_MM = 0.1
"""The preload zone cut from the phone dummy for the interference check reaches this much past
the tongue's designed interference."""


@dataclass(frozen=True)
class Seating:
    """The seat's play: worst rotation (deg) about x, y, z, the worst relative rotation of the
    virtual cameras (deg), the tongue's reach into the body (mm) and what holds the phone."""

    tilt_deg: tuple[float, float, float]
    virtual_deg: float
    tongue_reach_mm: float | None
    held: tuple[str, ...]
    contacts: int

    @property
    def worst_tilt_deg(self) -> float:
        return max(self.tilt_deg)


def _face_points(built: BuiltAdapter) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """(point, outward normal, face) on the (cased) body's faces within the cradle."""
    d, c = built.design, built.dims.cradle
    k = d.case_thickness_mm
    hw, ht, r = d.body_width_mm / 2 + k, d.body_thickness_mm / 2 + k, d.body_corner_radius_mm
    y_lo = -c.length_mm + SEAT_SAMPLE_MM / 2
    out = []
    bumps = [d.cameras[n].bump for n in CAMERA_NAMES if d.cameras[n].bump is not None]
    for x in np.arange(-hw + SEAT_SAMPLE_MM / 2, hw, SEAT_SAMPLE_MM):
        for y in np.arange(y_lo, 0.0, SEAT_SAMPLE_MM):
            corner = math.hypot(abs(x) - (d.body_width_mm / 2 - r), y + r)
            if y > -r and abs(x) > d.body_width_mm / 2 - r and corner > r:
                continue
            for s in (1.0, -1.0):
                on_bump = any(
                    b.centre_mm[2] * s > 0
                    and abs(x - b.centre_mm[0]) < b.size_x_mm / 2 + 1
                    and abs(y - b.centre_mm[1]) < b.size_y_mm / 2 + 1
                    for b in bumps
                )
                if not on_bump:
                    face = "front" if s > 0 else "back"
                    out.append((np.array([x, y, s * ht]), np.array([0, 0, s]), face))
    # and at each dome's apex (datum pads, the tongue's dome): on a grid alone, how close a
    # probe falls to an apex depends on where the pad sits, and a pad sampled 0.8 mm off its
    # apex reads a gap above the contact tolerance
    # a dome over a camera bump (the tongue may press a camera bar's flat top) is probed from
    # the bump's top: from the body's face it read a 2-3 mm gap, so no preload
    for dome in (*c.seat.pads, *((c.seat.tongue.dome,) if c.seat.tongue else ())):
        x, y, _ = dome.apex_mm
        s = 1.0 if dome.apex_mm[2] > 0 else -1.0
        top = ht + _bump_height_at(bumps, x, y, s)
        out.append((np.array([x, y, s * top]), np.array([0, 0, s]), "front" if s > 0 else "back"))
    zs = (-0.8 * ht, 0.0, 0.8 * ht)
    for y in np.arange(y_lo, -r, SEAT_SAMPLE_MM):
        for s in (1.0, -1.0):
            for z in zs:
                out.append((np.array([s * hw, y, z]), np.array([s, 0, 0]), f"side{s:+.0f}"))
    for x in np.arange(-(d.body_width_mm / 2 - r), d.body_width_mm / 2 - r, SEAT_SAMPLE_MM):
        for z in zs:
            out.append((np.array([x, k, z]), np.array([0, 1.0, 0]), "end"))
    return out


def _bump_height_at(bumps, x: float, y: float, side: float) -> float:
    """Height (mm) of the camera bump on the `side` (+1 screen, -1 back) face at (x, y) of the
    phone frame, its rounded corners followed; 0 off every bump."""
    for b in bumps:
        if b.centre_mm[2] * side <= 0:
            continue
        dx = abs(x - b.centre_mm[0]) - (b.size_x_mm / 2 - b.corner_radius_mm)
        dy = abs(y - b.centre_mm[1]) - (b.size_y_mm / 2 - b.corner_radius_mm)
        if math.hypot(max(dx, 0.0), max(dy, 0.0)) <= b.corner_radius_mm:
            return b.height_mm
    return 0.0


def _gaps(cradle: manifold3d.Manifold, probes) -> np.ndarray:
    """Gap (mm) from each probe point along its normal to the cradle; nan if none within
    MAX_GAP_MM; negative where the cradle reaches into the body."""
    out = np.full(len(probes), np.nan)
    for i, (p, n, _) in enumerate(probes):
        start = p - PROBE_BACK_MM * n
        hits = cradle.ray_cast(tuple(start), tuple(p + MAX_GAP_MM * n))
        if hits:
            # the hit's distance is a fraction of the segment
            out[i] = hits[0].distance * (PROBE_BACK_MM + MAX_GAP_MM) - PROBE_BACK_MM
    return out


def _inside_hull(point: np.ndarray, pts: np.ndarray) -> bool:
    """Is `point` (2D) inside the convex hull of `pts` (n x 2)?"""
    if len(pts) < 3:
        return False
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(pts)
    except QhullError:
        return False
    return bool(np.all(hull.equations[:, :2] @ point + hull.equations[:, 2] <= 1e-9))


def _max_rotations(rows_le, rhs_le, rows_eq) -> list[np.ndarray]:
    """The six extreme rotations (+-x, +-y, +-z) the contacts allow: each a solution (t, w)."""
    bounds = [(-LP_TRANSLATION_BOUND_MM, LP_TRANSLATION_BOUND_MM)] * 3 + [
        (-LP_ROTATION_BOUND_RAD, LP_ROTATION_BOUND_RAD)
    ] * 3
    a_eq = np.asarray(rows_eq) if len(rows_eq) else None
    b_eq = np.zeros(len(rows_eq)) if len(rows_eq) else None
    sols = []
    for k in range(3):
        for sign in (1.0, -1.0):
            cost = np.zeros(6)
            cost[3 + k] = -sign
            res = linprog(
                cost,
                A_ub=rows_le,
                b_ub=rhs_le,
                A_eq=a_eq,
                b_eq=b_eq,
                bounds=bounds,
                method="highs",
            )
            sols.append(res.x if res.success else np.zeros(6))
    return sols


def rotation(w: np.ndarray) -> np.ndarray:
    """Rotation matrix of the rotation vector `w` (rad)."""
    angle = float(np.linalg.norm(w))
    if angle == 0:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


def virtual_rotation_deg(rig: Rig, motion: np.ndarray) -> float:
    """Angle (deg) by which the relative rotation of the two virtual cameras changes when the
    phone moves by `motion` (4x4, in the cradle) and the mirrors stay with the cradle."""
    inv = np.linalg.inv(motion)

    def relative(mirrors) -> np.ndarray:
        vs = [
            virtual_camera(c.camera2phone, m.centre_mm, m.normal)[0][:3, :3]
            for c, m in zip(rig.cameras, mirrors, strict=True)
        ]
        return vs[0].T @ vs[1]

    moved = [
        MirrorPose(m.name, inv @ m.mirror2phone, m.size_u_mm, m.size_v_mm) for m in rig.mirrors
    ]
    change = relative(moved) @ relative(rig.mirrors).T
    return math.degrees(math.acos(float(np.clip((np.trace(change) - 1) / 2, -1.0, 1.0))))


def seating(built: BuiltAdapter, rig: Rig) -> Seating:
    """The seat's play measured on the built cradle (see the module's docstring)."""
    c = built.dims.cradle
    probes = _face_points(built)
    gaps = _gaps(built.manifold("cradle"), probes)
    faces = np.array([f for _, _, f in probes])
    pts = np.array([p for p, _, _ in probes])
    nrm = np.array([n for _, n, _ in probes])
    found = ~np.isnan(gaps)
    pressed = found & (gaps < -CONTACT_TOLERANCE_MM)
    hard = found & ~pressed
    held, shift = [], np.zeros(3)
    preloads = []  # (datum face, push direction, pressing point in the face's plane)
    reach = None
    if np.any(pressed):  # the tongue: it pushes the body away from the face it reaches into
        face = faces[pressed][0]
        n_face = nrm[pressed][0]
        reach = float(-np.min(gaps[pressed]))
        datum = "front" if face == "back" else "back"
        preloads.append((datum, -n_face, pts[pressed].mean(axis=0), reach))
    screw_side = c.bed_side  # the screw in the far wall presses the edge onto the bed side wall
    screw_at = np.array([-screw_side * c.inner_half_x_mm, c.clamp_y_mm, c.clamp_z_mm])
    preloads.append((f"side{screw_side:+.0f}", np.array([screw_side, 0, 0]), screw_at, math.inf))
    eq_mask = np.zeros(len(probes), bool)
    for datum, push, at, r in preloads:
        on = hard & (faces == datum)
        if not np.any(on):
            continue
        step = float(np.min(gaps[on]))  # the preload slides the body onto the datum face
        shift = shift + step * push
        if r - step < THICKNESS_TOLERANCE_MM:
            continue  # a slightly thinner phone would not be pressed: no preload
        g = gaps - nrm @ (step * push)
        touching = on & (g <= CONTACT_TOLERANCE_MM)
        axes = [i for i in range(3) if abs(push[i]) < 0.5]
        if _inside_hull(at[axes], pts[touching][:, axes]):
            eq_mask |= touching
            held.append(datum)
    end = hard & (faces == "end")
    end_rows: list[list[float]] = []
    if np.any(end):  # the phone is pushed home: its top edge touches the end wall
        shift = shift + float(np.min((gaps - nrm @ shift)[end])) * np.array([0.0, 1.0, 0.0])
        # friction holds it home along the edge's line (no sliding out, no yaw) wherever it
        # touches; with nothing pressing it onto the end wall it may still pitch off it, so
        # the end's rows constrain only t_y + w_z x
        home = end & ((gaps - nrm @ shift) <= CONTACT_TOLERANCE_MM)
        xs = pts[home][:, 0]
        if len(xs) and xs.max() - xs.min() >= END_DATUM_FRACTION * built.design.body_width_mm:
            end_rows = [[0.0, 1.0, 0.0, 0.0, 0.0, x] for x in xs]
            held.append("end")
    g = gaps - nrm @ shift
    rows = np.hstack([nrm, np.cross(pts, nrm)])
    le = hard & ~eq_mask & ~end
    # the tightened screw's tip is a stop too (the edge cannot move into it)
    tip_n = np.array([-screw_side, 0.0, 0.0])
    a_ub = np.vstack([rows[le], np.hstack([tip_n, np.cross(screw_at, tip_n)])])
    b_ub = np.append(g[le], 0.0)
    a_eq = np.vstack([rows[eq_mask], np.asarray(end_rows).reshape(-1, 6)])
    sols = _max_rotations(a_ub, b_ub, a_eq)
    tilt = tuple(
        math.degrees(max(abs(sols[2 * k][3 + k]), abs(sols[2 * k + 1][3 + k]))) for k in range(3)
    )
    worst_virtual = 0.0
    for sol in sols:
        motion = np.eye(4)
        motion[:3, :3] = rotation(sol[3:])
        motion[:3, 3] = sol[:3]
        worst_virtual = max(worst_virtual, virtual_rotation_deg(rig, motion))
    return Seating(tilt, worst_virtual, reach, tuple(held), int(np.sum(hard)))


def seating_check(s: Seating, strain: float | None) -> Check:
    ok = s.worst_tilt_deg <= SEAT_TILT_LIMIT_DEG and s.virtual_deg <= SEAT_TILT_LIMIT_DEG
    reach = "no preload" if s.tongue_reach_mm is None else f"{s.tongue_reach_mm:.2f} mm"
    detail = (
        f"tilt about x/y/z {s.tilt_deg[0]:.3f}/{s.tilt_deg[1]:.3f}/{s.tilt_deg[2]:.3f} deg; "
        f"held on {', '.join(s.held) or 'nothing'}; tongue reach {reach}"
        + (f", strain {100 * strain:.2f} % at the thickest phone" if strain is not None else "")
        + f"; {s.contacts} probe contacts"
    )
    return Check(
        "assembly.phone_seating",
        ok,
        f"{s.worst_tilt_deg:.3f} deg tilt, {s.virtual_deg:.3f} deg between the virtual cameras",
        f"<= {SEAT_TILT_LIMIT_DEG:g} deg each",
        detail,
        max(s.worst_tilt_deg, s.virtual_deg),
        SEAT_TILT_LIMIT_DEG,
    )


def _section(m: manifold3d.Manifold, z: float) -> manifold3d.CrossSection:
    return m.slice(z)


def plate_links_mm2(built: BuiltAdapter) -> dict[str, float]:
    """Per plate, the wall section (mm^2) it hangs on, measured on the cradle mesh."""
    c = built.dims.cradle
    m = built.manifold("cradle")
    band = c.inner_half_z_mm / 2
    out = {}
    for name, (z0, z1) in (
        ("back", (c.plate_z_mm[0], -c.inner_half_z_mm)),
        ("front", (c.inner_half_z_mm, c.plate_z_mm[1])),
    ):
        s = 1.0 if name == "front" else -1.0
        plate = _section(m, (z0 + z1) / 2)
        wall = _section(m, s * band)
        out[name] = float((plate ^ wall).area())
    return out


def plate_link_check(links: dict[str, float]) -> Check:
    worst = min(links, key=links.get)
    return Check(
        "assembly.plate_link",
        links[worst] >= MIN_PLATE_LINK_MM2,
        f"{links[worst]:.1f} mm^2 ({worst} plate)",
        f">= {MIN_PLATE_LINK_MM2:g} mm^2 of wall under each plate",
        ", ".join(f"{n} {a:.1f} mm^2" for n, a in links.items()),
        links[worst],
        MIN_PLATE_LINK_MM2,
    )


def screen_coverage_pct(built: BuiltAdapter) -> float:
    """Share (%) of the screen the cradle covers: the cradle in front of the screen, projected
    on it, over the screen's area (the face below the top bezel, corners taken square)."""
    d = built.design
    m = built.manifold("cradle").trim_by_plane((0, 0, 1), d.body_thickness_mm / 2)
    shadow = m.project()
    y0, y1 = d.screen_y_mm
    w = d.body_width_mm
    screen = manifold3d.CrossSection.square((w, y1 - y0)).translate((-w / 2, y0))
    return 100.0 * float((shadow ^ screen).area()) / (w * (y1 - y0))


def coverage_check(built: BuiltAdapter, pct: float) -> Check:
    bezel = built.design.screen_top_bezel_mm is not None
    where = "front camera in the top bezel" if bezel else "front camera in the screen"
    return Check(
        "assembly.screen_coverage",
        pct <= SCREEN_COVERAGE_LIMIT_PCT or not bezel,
        f"{pct:.1f} % of the screen",
        f"<= {SCREEN_COVERAGE_LIMIT_PCT:g} %" if bezel else "reported (camera in the screen)",
        where,
        pct,
        SCREEN_COVERAGE_LIMIT_PCT if bezel else None,
    )


def relieved_meshes(built: BuiltAdapter, meshes: dict[str, trimesh.Trimesh]):
    """`meshes` with the tongue's designed preload zone cut out of the phone dummy, so the
    interference check counts everything but the preload (which the seating check measures)."""
    return preload_relieved(built.dims.cradle.seat, meshes)


def preload_relieved(seat: PhoneSeat | None, meshes: dict[str, trimesh.Trimesh]):
    """`meshes` with the preload zone of `seat`'s tongue cut out of the phone dummy (the
    sizing's seat: a test can relieve a cradle built alone)."""
    if seat is None or seat.tongue is None or "phone_dummy" not in meshes:
        return meshes
    dome = seat.tongue.dome
    x, y, z = dome.apex_mm
    a, dz = dome.base_radius_mm, dome.height_mm
    box = trimesh.creation.box(
        extents=(2 * a + 0.2, 2 * a + 0.2, 2 * (dz + PRELOAD_RELIEF_MM)),
        transform=trimesh.transformations.translation_matrix((x, y, z)),
    )
    phone = to_manifold(meshes["phone_dummy"]) - to_manifold(box)
    out = dict(meshes)
    mesh = phone.to_mesh()
    out["phone_dummy"] = trimesh.Trimesh(mesh.vert_properties[:, :3], mesh.tri_verts)
    return out


def seat_checks(built: BuiltAdapter, rig: Rig) -> list[Check]:
    """`assembly.phone_seating`, `assembly.plate_link` and `assembly.screen_coverage`, on the
    built cradle and the rig read back off the built arms."""
    seat = built.dims.cradle.seat
    strain = seat.tongue.strain if seat is not None and seat.tongue is not None else None
    return [
        seating_check(seating(built, rig), strain),
        plate_link_check(plate_links_mm2(built)),
        coverage_check(built, screen_coverage_pct(built)),
    ]
