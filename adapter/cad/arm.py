"""Mirror arm: a mirror pocket on a solid wedge, and the carriage that slides on its rail.

Built in the camera frame K (see `adapter.sizing.parts`), the same shape for both cameras:
- the pocket holds the square glass on its seat (pocket = stock + fit clearance); its rim stops
  flush with the glass's front face, and two thin lip tabs on the +/-u edges reach
  `mirror_lip_mm` over the glass (`mirror_lip_thickness_mm` thick); a push-out hole runs from the
  seat to the bed face;
- behind the seat (away from the camera) a wedge fills the corner between the seat, the
  carriage face (Y = const) and the bed face (Z = const, the highest Z), so all structure stays
  behind the mirror plane or beside the mirror, out of both ray bundles;
- the carriage is a C-channel round the rail's head (slot for the rail's web), with a screw
  clamp (nut slot or heat-set insert) bearing on the rail.

The seat face is picked from the finished B-rep once, right after the last boolean, and a
`RigidJoint` "reflecting_plane" is made on it: the mirror's reflecting plane (the seat for a
back-surface mirror, the seat + glass thickness for a first-surface one).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from build123d import (
    Align,
    Cylinder,
    Face,
    GeomType,
    Location,
    Plane,
    Polygon,
    Pos,
    RigidJoint,
    Solid,
    extrude,
)

from adapter.cad.geom import box, clamp_solids, cut_all, frame, fuse_all, loc
from adapter.design import CameraName
from adapter.sizing.parts import CUTTER_OVERLAP_MM, ArmDims, PartDims

JOINT_LABEL = "reflecting_plane"


@dataclass
class BuiltArm:
    """A built arm in its build frame K, with a handle to its seat face and its joint."""

    name: str
    dims: ArmDims
    part: Solid
    seat_face: Face
    volume_mm3: float

    @property
    def joint(self) -> RigidJoint:
        return self.part.joints[JOINT_LABEL]

    def placed(self, slider_offset_mm: float = 0.0) -> Solid:
        """A copy in the phone frame at the slider offset; its joint moves with it."""
        out = copy.deepcopy(self.part)
        out.location = loc(self.dims.arm2phone(slider_offset_mm))
        out.label = self.name
        return out


def _mirror_box(d: ArmDims, lo, hi) -> Solid:
    return loc(d.mirror_in_k) * box(lo, hi)


def _tabs(d: ArmDims) -> list[Solid]:
    """The two lip tabs on the +/-u edges, standing on the rim's top (overlapping it by the
    cutter overlap so the fuse is a clean volume) and reaching `lip` over the glass."""
    ov, t = CUTTER_OVERLAP_MM, d.lip_tab_length_mm / 2
    a, li, n0, n1 = d.rim_half_mm, d.lip_inner_half_mm, d.lip_under_n_mm - ov, d.lip_top_n_mm
    return [_mirror_box(d, (li, -t, n0), (a, t, n1)), _mirror_box(d, (-a, -t, n0), (-li, t, n1))]


def find_seat_face(part: Solid, d: ArmDims) -> Face:
    """The pocket's floor: the largest planar face facing +n at the seat plane (build frame)."""
    m = d.mirror_in_k
    n, centre = m[:3, 2], m[:3, 3]
    best, best_area = None, 0.0
    for f in part.faces():
        if f.geom_type != GeomType.PLANE:
            continue
        c = f.center()
        normal = np.array(tuple(f.normal_at(c)))
        if np.dot(normal, n) < 1 - 1e-9:
            continue
        if abs(np.dot(np.array(tuple(c)) - centre, n) - d.seat_n_mm) > 1e-6:
            continue
        if f.area > best_area:
            best, best_area = f, f.area
    if best is None:
        raise ValueError(f"{d.camera} arm: no seat face found")
    return best


def build_arm(dims: PartDims, camera: CameraName) -> BuiltArm:
    """The mirror arm for `camera`, in its build frame K (mm). Raises ValueError if a boolean
    does not give one solid."""
    d = dims.arms[camera]
    ov = CUTTER_OVERLAP_MM
    rim = d.rim_half_mm
    body = extrude(Plane.YZ * Polygon(*d.profile_yz_mm, align=None), amount=rim, both=True)
    z0, z1 = d.z_carriage_mm
    carriage = box(
        (-d.carriage_half_x_mm, d.carriage_y_mm[0], z0),
        (d.carriage_half_x_mm, d.carriage_y_mm[1], z1),
    )
    rail_yc = (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2
    wd = d.web_dir_x
    clamp2k = frame((-wd * d.cavity_half_x_mm, rail_yc, d.clamp_z_mm), (-wd, 0, 0), (0, 0, 1))
    boss, clamp_cut = clamp_solids(d.clamp, clamp2k, (z0 - d.clamp_z_mm, z1 - d.clamp_z_mm))
    solid = fuse_all(body, [carriage, boss], f"{camera} arm body")

    pocket = _mirror_box(
        d,
        (-d.pocket_half_mm, -d.pocket_half_mm, d.seat_n_mm),
        (d.pocket_half_mm, d.pocket_half_mm, d.lip_under_n_mm + ov),
    )
    cavity = box(
        (-d.cavity_half_x_mm, d.cavity_y_mm[0], z0 - ov),
        (d.cavity_half_x_mm, d.cavity_y_mm[1], z1 + ov),
    )
    sx = sorted((wd * (d.cavity_half_x_mm - ov), wd * (d.carriage_half_x_mm + ov)))
    slot = box(
        (sx[0], rail_yc - d.slot_half_y_mm, z0 - ov), (sx[1], rail_yc + d.slot_half_y_mm, z1 + ov)
    )
    hy, _ = d.push_hole_yz_mm
    hole = Pos(0, hy, d.push_hole_z0_mm) * Cylinder(
        d.push_hole_mm / 2,
        d.z_top_mm + ov - d.push_hole_z0_mm,
        align=(Align.CENTER, Align.CENTER, Align.MIN),
    )
    cuts = [pocket, cavity, slot, hole, *clamp_cut]
    if d.hollow_yz_mm is not None:
        cuts.append(
            extrude(
                Plane.YZ * Polygon(*d.hollow_yz_mm, align=None),
                amount=d.hollow_half_x_mm,
                both=True,
            )
        )
    solid = cut_all(solid, cuts, f"{camera} arm cuts")
    solid = fuse_all(solid, _tabs(d), f"{camera} arm lips")
    if not solid.is_valid:
        raise ValueError(f"{camera} arm: invalid solid")

    seat = find_seat_face(solid, d)
    c = seat.center()
    normal = np.array(tuple(seat.normal_at(c)))
    origin = np.array(tuple(c)) + d.reflect_offset_mm * normal
    solid.label = f"arm_{camera}"
    RigidJoint(
        JOINT_LABEL,
        to_part=solid,
        joint_location=Location(
            Plane(origin=tuple(origin), x_dir=tuple(d.mirror_in_k[:3, 0]), z_dir=tuple(normal))
        ),
    )
    return BuiltArm(f"arm_{camera}", d, solid, seat, solid.volume)


def joint_matrix(location: Location) -> np.ndarray:
    """4x4 of a build123d Location."""
    t = location.wrapped.Transformation()
    out = np.eye(4)
    for i in range(3):
        for j in range(4):
            out[i, j] = t.Value(i + 1, j + 1)
    return out


def reflecting_plane_pose(built: BuiltArm, slider_offset_mm: float = 0.0) -> np.ndarray:
    """4x4 of the reflecting plane (x = u, z = normal toward the camera) in the phone frame at
    the slider offset, read off the part's joint."""
    return joint_matrix(built.placed(slider_offset_mm).joints[JOINT_LABEL].location)


def seat_pose_from_brep(
    built: BuiltArm, slider_offset_mm: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """(centre, normal) of the reflecting plane computed from the seat face's B-rep moved to the
    slider offset: centre = face.center() + offset along face.normal_at()."""
    face = built.seat_face.moved(loc(built.dims.arm2phone(slider_offset_mm)))
    c = face.center()
    normal = np.array(tuple(face.normal_at(c)))
    return np.array(tuple(c)) + built.dims.reflect_offset_mm * normal, normal


def print2part_arm(d: ArmDims) -> np.ndarray:
    """4x4 from the build frame K to the print frame: the bed face (Z = z_top) down on z = 0,
    the seat facing up (a half turn about Y)."""
    out = np.diag([-1.0, 1.0, -1.0, 1.0])
    out[2, 3] = d.z_top_mm
    return out
