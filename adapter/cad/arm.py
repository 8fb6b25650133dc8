"""Mirror arm: a mirror mount on a solid wedge, and the carriage that slides on its rail.

Built in the camera frame K (see `adapter.sizing.parts`), the same shape for both cameras:
- the mount (`adapter.cad.mount`, sized in `adapter.sizing.mount`): a pocket open at its +v
  end, so the glass slides in down the mirror's slope; two floor springs press it onto three
  datum pads over its front face, a floor latch catches its +v edge. The rim stops flush with
  the glass's front face; only the pads (`mirror_lip_mm` over the glass,
  `mirror_lip_thickness_mm` thick) rise above it;
- behind the seat (away from the camera) a wedge fills the corner between the seat, the
  carriage face (Y = const) and the bed face (Z = const, the highest Z), so all structure stays
  behind the mirror plane or beside the mirror, out of both ray bundles; its hollow stops a
  wall under the bed face (a closed box section, stiff in twist);
- the carriage is a C-channel round the rail's head (slot for the rail's web), with a screw
  clamp (nut slot or heat-set insert) bearing on the rail.

The datum faces (the pads' undersides) are picked from the finished B-rep once, right after the
last boolean, and a `RigidJoint` "reflecting_plane" is made on the plane through them: the
mirror's reflecting plane (the datum for a first-surface mirror, the datum less the glass
thickness for a back-surface one).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from build123d import (
    Face,
    Location,
    Plane,
    Polygon,
    RigidJoint,
    Solid,
    extrude,
)

from adapter.cad.geom import box, clamp_solids, cut_all, frame, fuse_all, loc, mouth_chamfer
from adapter.cad.hood import hood_adds, hood_cuts
from adapter.cad.mount import find_datum_faces, mount_adds, mount_cuts
from adapter.cad.shoe import shoe_cutters, shoe_nub
from adapter.design import CameraName
from adapter.sizing.base import ELEPHANT_FOOT_CHAMFER_MM
from adapter.sizing.parts import CUTTER_OVERLAP_MM, ArmDims, PartDims

JOINT_LABEL = "reflecting_plane"


@dataclass
class BuiltArm:
    """A built arm in its build frame K, with handles to its datum faces and its joint."""

    name: str
    dims: ArmDims
    part: Solid
    datum_faces: tuple[Face, ...]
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


def datum_plane(
    faces: list[Face], mirror2part: np.ndarray, reflect_offset_mm: float
) -> tuple[np.ndarray, np.ndarray]:
    """(centre, normal toward the camera) of the reflecting plane from the datum faces' B-rep
    (in the faces' frame): the plane through the pads' undersides, at the point nearest the
    designed mirror centre (the glass's place in its plane is set by the pocket walls), moved
    `reflect_offset_mm` along the normal. Raises ValueError if the faces are not coplanar."""
    centres = np.array([tuple(f.center()) for f in faces])
    normals = np.array([tuple(f.normal_at(f.center())) for f in faces])
    normal = -normals[0]
    if np.any(normals @ -normal < 1 - 1e-9) or np.ptp(centres @ normal) > 1e-6:
        raise ValueError("the datum pads are not coplanar")
    c0 = mirror2part[:3, 3]
    on_plane = c0 - ((c0 - centres[0]) @ normal) * normal
    return on_plane + reflect_offset_mm * normal, normal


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
    shoe = d.shoe
    hole_from = None if shoe is None else sum(shoe.back_slot_x_mm) / 2  # from behind the shoe
    boss, clamp_cut = clamp_solids(
        d.clamp, clamp2k, (z0 - d.clamp_z_mm, z1 - d.clamp_z_mm), hole_from
    )
    if shoe is not None:
        clamp_cut += shoe_cutters(d, shoe, clamp2k)
    solid = fuse_all(body, [carriage, boss, *hood_adds(d)], f"{camera} arm body")

    cavity = box(
        (-d.cavity_half_x_mm, d.cavity_y_mm[0], z0 - ov),
        (d.cavity_half_x_mm, d.cavity_y_mm[1], z1 + ov),
    )
    sx = sorted((wd * (d.cavity_half_x_mm - ov), wd * (d.carriage_half_x_mm + ov)))
    slot = box(
        (sx[0], rail_yc - d.slot_half_y_mm, z0 - ov), (sx[1], rail_yc + d.slot_half_y_mm, z1 + ov)
    )
    cuts = [*mount_cuts(d), cavity, slot, *clamp_cut, *hood_cuts(d), *bed_chamfers(d)]
    if d.hollow_yz_mm is not None:  # one cut per cell: the ribs between them stay
        outline = Polygon(*d.hollow_yz_mm, align=None)
        cuts += [
            extrude(Plane.YZ.offset(x0) * outline, amount=x1 - x0) for x0, x1 in d.hollow_cells_x_mm
        ]
    solid = cut_all(solid, cuts, f"{camera} arm cuts")
    nub = [] if shoe is None else [shoe_nub(shoe, clamp2k)]
    solid = fuse_all(solid, [*mount_adds(d), *nub], f"{camera} arm mount")
    if not solid.is_valid:
        raise ValueError(f"{camera} arm: invalid solid")

    solid.label = f"arm_{camera}"
    return BuiltArm(f"arm_{camera}", d, solid, reflecting_joint(solid, d), solid.volume)


def reflecting_joint(solid: Solid, d: ArmDims) -> tuple[Face, ...]:
    """Find the datum faces on the finished arm and put the "reflecting_plane" `RigidJoint` on
    the plane through them (see the module docstring); returns the datum faces. Raises
    ValueError if there is not one per pad or they are not coplanar."""
    datums = find_datum_faces(solid, d)
    origin, normal = datum_plane(datums, d.mirror_in_k, d.reflect_offset_mm)
    RigidJoint(
        JOINT_LABEL,
        to_part=solid,
        joint_location=Location(
            Plane(origin=tuple(origin), x_dir=tuple(d.mirror_in_k[:3, 0]), z_dir=tuple(normal))
        ),
    )
    return tuple(datums)


def bed_chamfers(d: ArmDims) -> list[Solid]:
    """Elephant's-foot chamfers (`ELEPHANT_FOOT_CHAMFER_MM`) round the carriage channel's and
    the web slot's mouths on the bed face (Z = z_top, the arm lying on it as it prints)."""
    c, wd = ELEPHANT_FOOT_CHAMFER_MM, d.web_dir_x
    rail_yc = (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2
    xs = sorted((0.0, wd * (d.carriage_half_x_mm + 2 * c + 1.0)))  # out past the outer face
    return [
        mouth_chamfer(
            (-d.cavity_half_x_mm, d.cavity_y_mm[0]),
            (d.cavity_half_x_mm, d.cavity_y_mm[1]),
            d.z_top_mm,
            -1.0,
            c,
        ),
        mouth_chamfer(
            (xs[0], rail_yc - d.slot_half_y_mm),
            (xs[1], rail_yc + d.slot_half_y_mm),
            d.z_top_mm,
            -1.0,
            c,
        ),
    ]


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
    the slider offset, read off the part's joint: where `placed` puts it (the part moved to
    the offset carries its joints' relative locations along), without copying the B-rep."""
    joint = built.part.joints[JOINT_LABEL]
    return joint_matrix(loc(built.dims.arm2phone(slider_offset_mm)) * joint.relative_location)


def seat_pose_from_brep(
    built: BuiltArm, slider_offset_mm: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """(centre, normal) of the reflecting plane computed from the datum faces' B-rep moved to
    the slider offset (`datum_plane`)."""
    place = built.dims.arm2phone(slider_offset_mm)
    faces = [f.moved(loc(place)) for f in built.datum_faces]
    return datum_plane(faces, place @ built.dims.mirror_in_k, built.dims.reflect_offset_mm)


def print2part_arm(d: ArmDims) -> np.ndarray:
    """4x4 from the build frame K to the print frame: the bed face (Z = z_top) down on z = 0,
    the seat facing up (a half turn about Y)."""
    out = np.diag([-1.0, 1.0, -1.0, 1.0])
    out[2, 3] = d.z_top_mm
    return out
