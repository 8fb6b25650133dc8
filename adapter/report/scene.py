"""The assembly as the maker sees it, for the report's pictures and its 3D view: the printed
parts and the phone dummy placed at a slider offset, the two mirrors on the reflecting planes
read off the built arms, and a screw in every clamp hole found on the built parts; and the
same pulled apart (the exploded view). A nut sits in every nut slot that crosses a screw hole.

Everything is in the phone frame (mm, see `adapter.design`). The screws are found on the
geometry, not from the sizing: every cylindrical face of the clamp screw's clearance diameter
is a screw hole; its tip is the end that opens onto another part (the rail, the phone).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from OCP.BRepClass3d import BRepClass3d_SolidClassifier
from OCP.gp import gp_Pnt
from OCP.TopAbs import TopAbs_IN

from adapter.cad.arm import reflecting_plane_pose
from adapter.cad.assembly import PRINTED_PARTS, BuiltAdapter
from adapter.design import CAMERA_NAMES
from adapter.sizing.arm import NUT_SLOT_CLEARANCE_MM

M3_DIAMETER_MM = 3.0
"""Nominal M3 thread diameter: the screw's shank in the pictures."""
M3_HEAD_HEIGHT_MM = 3.0
"""ISO 4762 M3 socket head height (k): the screw's head in the pictures."""
HOLE_MATCH_MM = 0.01
"""A cylindrical face within this of the clearance hole's radius is a screw hole."""
PROBE_MM = 1.0
"""How far past a hole's end a point is tested for another part (the screw tip's side)."""
NUT_SEARCH_MM = 8.0
"""A nut slot's walls are looked for within this of the nut's centre (an M3 nut's corner is
3.2 mm out): the part's other faces are further."""
EXPLODE_MM = 28.0
"""How far the exploded view pulls each part from its place."""


@dataclass(frozen=True)
class NutSlot:
    """Where a clamp's nut sits (phone frame): its centre on the screw's axis, the normal of
    the slot wall its flats face and the way the slot opens (the nut goes in along it)."""

    centre_mm: np.ndarray
    axis: np.ndarray
    flat_normal: np.ndarray
    opening: np.ndarray


@dataclass(frozen=True)
class ScrewHole:
    """A clamp screw hole in the phone frame: `tip_mm` the end the screw tip presses from,
    `outward` the unit direction toward the head; `part` the printed part it is in;
    `nut` the nut slot that crosses it (None: none does, e.g. a heat-set insert's hole)."""

    part: str
    tip_mm: np.ndarray
    outward: np.ndarray
    length_mm: float
    nut: NutSlot | None = None


def mirror_mesh(built: BuiltAdapter, camera: str, slider_offset_mm: float) -> trimesh.Trimesh:
    """The glass of one mirror, on the reflecting plane read off its arm's joint."""
    pose = reflecting_plane_pose(built.arms[f"arm_{camera}"], slider_offset_mm)
    m = built.design.mirrors[camera]
    reflect = built.arms[f"arm_{camera}"].dims.reflect_offset_mm
    # The glass lies behind (first-surface) or in front of (back-surface) the reflecting plane.
    centre_n = m.thickness_mm / 2 - reflect
    box = trimesh.creation.box((m.side_mm, m.side_mm, m.thickness_mm))
    box.apply_translation((0.0, 0.0, centre_n))
    box.apply_transform(pose)
    return box


INSIDE_TOLERANCE_MM = 1e-6
"""A point this near a solid's face counts as inside it (build123d's `is_inside` default)."""


class InsideTest:
    """`Solid.is_inside` for many points of one solid: OCCT's classifier is loaded once (the
    load, which sorts every face, is what made each `is_inside` call cost 20 ms)."""

    def __init__(self, solid, tolerance_mm: float = INSIDE_TOLERANCE_MM):
        self._solid, self._tolerance_mm = solid, tolerance_mm
        self._classifier = None  # loaded at the first point: some solids are never asked

    def __call__(self, point_mm) -> bool:
        """Whether the point (the solid's frame, mm) is inside the solid or on its surface."""
        if self._classifier is None:
            self._classifier = BRepClass3d_SolidClassifier(self._solid.wrapped)
        c = self._classifier
        c.Perform(gp_Pnt(*(float(x) for x in point_mm)), self._tolerance_mm)
        return c.State() == TopAbs_IN or c.IsOnAFace()


def screw_holes(built: BuiltAdapter, slider_offset_mm: float = 0.0) -> list[ScrewHole]:
    """Every clamp screw hole of the printed parts, in the phone frame at the slider offset."""
    from build123d import GeomType

    radius = built.design.fasteners.screw_clearance_hole_mm / 2
    others = {n: InsideTest(built.solid(n)) for n in (*PRINTED_PARTS, "phone_dummy")}
    holes = []
    for name in PRINTED_PARTS:
        part2phone = built.part2phone(name, slider_offset_mm)
        # per hole: a point on its axis, the axis, each wall face's extent along it
        lines: list[tuple[np.ndarray, np.ndarray, list[tuple[float, float]]]] = []
        for face in built.solid(name).faces():
            if face.geom_type != GeomType.CYLINDER or abs(face.radius - radius) > HOLE_MATCH_MM:
                continue
            axis = face.axis_of_rotation
            p = np.array(tuple(axis.position))
            d = np.array(tuple(axis.direction))
            for q, e, spans in lines:  # the faces of one hole share its axis
                if abs(abs(np.dot(e, d)) - 1) < 1e-6 and np.linalg.norm(np.cross(p - q, e)) < 1e-3:
                    spans.append(_span(face, q, e))
                    break
            else:
                lines.append((p, d, [_span(face, p, d)]))
        for p, d, spans in lines:
            a, b = p + min(s[0] for s in spans) * d, p + max(s[1] for s in spans) * d
            gap = _widest_gap(spans)
            if gap is None:  # a slot at one end of the hole (a shoe's slot runs into it):
                # the screw runs on through the nut in it, so the hole reaches past the slot
                gap, a, b = _slot_at_an_end(built, name, p, d, a, b)
            ends = []
            for end, out in ((a, -d), (b, d)):
                probe = end + PROBE_MM * out
                hit = any(
                    inside(
                        _apply(
                            np.linalg.inv(built.part2phone(o, slider_offset_mm)) @ part2phone,
                            probe,
                        )
                    )
                    for o, inside in others.items()
                    if o != name
                )
                ends.append(hit)
            tip, head = (b, a) if ends[1] and not ends[0] else (a, b)
            nut = None
            if gap is not None:
                centre = p + gap * d
                nut = _nut_slot(built, _planes(built, name, centre), centre, d, part2phone)
            r = part2phone[:3, :3]
            holes.append(
                ScrewHole(
                    name,
                    _apply(part2phone, tip),
                    r @ ((head - tip) / np.linalg.norm(head - tip)),
                    float(np.linalg.norm(head - tip)),
                    nut,
                )
            )
    return holes


def _planes(built: BuiltAdapter, name: str, near_mm: np.ndarray) -> list:
    """(point, unit normal) of the part's flat facets within `NUT_SEARCH_MM` of `near_mm`
    (part frame), off its tessellation (a flat face's triangles carry its exact plane)."""
    mesh = built.meshes[name]
    centres = mesh.triangles_center
    keep = np.linalg.norm(centres - near_mm, axis=1) < NUT_SEARCH_MM
    return list(zip(centres[keep], mesh.face_normals[keep], strict=True))


def _span(face, p: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    ts = [float(np.dot(np.array(tuple(v)) - p, d)) for v in face.vertices()]
    return min(ts), max(ts)


def _slot_at_an_end(
    built: BuiltAdapter, name: str, p: np.ndarray, d: np.ndarray, a: np.ndarray, b: np.ndarray
) -> tuple[float | None, np.ndarray, np.ndarray]:
    """(where along the hole's axis from `p` a nut slot opens at one of the hole's ends `a`,
    `b`, those ends with that one moved past the slot), part frame: the end past which a
    nut's thickness of air lies between two flat walls half the slot's width off the axis
    (the slot's sides); (None, a, b) when neither end has one."""
    f = built.design.fasteners
    half_width = (f.nut_across_flats_mm + NUT_SLOT_CLEARANCE_MM) / 2
    half_t = (f.nut_thickness_mm + NUT_SLOT_CLEARANCE_MM) / 2
    for end, out in ((a, -d), (b, d)):
        centre = end + half_t * out
        walls = [
            n
            for point, n in _planes(built, name, centre)
            if abs(np.dot(n, d)) < 1e-6
            and abs(abs(np.dot(point - centre, n)) - half_width) < HOLE_MATCH_MM
        ]
        if len(walls) >= 2 and any(np.dot(walls[0], n) < -0.999 for n in walls[1:]):
            past = end + 2 * half_t * out
            return float(np.dot(centre - p, d)), *((past, b) if end is a else (a, past))
    return None, a, b


def _widest_gap(spans: list[tuple[float, float]]) -> float | None:
    """The middle of the widest break between a hole's wall faces along its axis (where a
    slot crosses the hole), or None when the wall runs unbroken."""
    spans = sorted(spans)
    best, at, reach = HOLE_MATCH_MM, None, spans[0][1]
    for lo, hi in spans[1:]:
        if lo - reach > best:
            best, at = lo - reach, (lo + reach) / 2
        reach = max(reach, hi)
    return at


def _nut_slot(
    built: BuiltAdapter,
    planes: list[tuple[np.ndarray, np.ndarray]],
    centre: np.ndarray,
    axis: np.ndarray,
    part2phone: np.ndarray,
) -> NutSlot:
    """The nut slot whose gap in a screw hole's wall is centred on `centre` (part frame),
    read off the part's flat facets near it (`_planes`): its side walls are parallel to the
    axis half the slot's width from the centre (the nut's flats face them), its closed end is
    across the axis a nut's corner (and half the clearance) from it, and it opens the other
    way."""
    f = built.design.fasteners
    half_width = (f.nut_across_flats_mm + NUT_SLOT_CLEARANCE_MM) / 2
    reach = f.nut_across_flats_mm / np.sqrt(3) + NUT_SLOT_CLEARANCE_MM / 2
    normal, end = None, None
    for point, n in planes:
        dist = float(np.dot(point - centre, n))
        if abs(np.dot(n, axis)) > 1e-6:
            continue
        if normal is None and abs(abs(dist) - half_width) < HOLE_MATCH_MM:
            normal = n
        elif end is None and abs(abs(dist) - reach) < HOLE_MATCH_MM:
            end = np.sign(dist) * n  # from the centre toward the closed end
    if normal is None:  # no slot wall found: the flats face any way across the axis
        normal = np.cross(axis, [1.0, 0, 0] if abs(axis[0]) < 0.9 else [0, 1.0, 0])
    normal = normal / np.linalg.norm(normal)
    across = np.cross(axis, normal)
    opening = -across if end is not None and np.dot(end, across) > 0 else across
    r = part2phone[:3, :3]
    return NutSlot(_apply(part2phone, centre), r @ axis, r @ normal, r @ opening)


def nut_mesh(built: BuiltAdapter, slot: NutSlot, pulled_mm: float = 0.0) -> trimesh.Trimesh:
    """An ISO 4032 hex nut in its slot (flats toward the slot's walls), pulled out along the
    slot's opening by `pulled_mm`."""
    f = built.design.fasteners
    frame = np.eye(4)
    # a 6-sided cylinder has its corners on its local x: x across the corners, z the axis
    frame[:3, :3] = np.column_stack(
        [np.cross(slot.flat_normal, slot.axis), slot.flat_normal, slot.axis]
    )
    frame[:3, 3] = slot.centre_mm + pulled_mm * slot.opening
    nut = trimesh.creation.cylinder(
        f.nut_across_flats_mm / np.sqrt(3), f.nut_thickness_mm, sections=6
    )
    nut.apply_transform(frame)
    return nut


def _apply(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    return m[:3, :3] @ p + m[:3, 3]


def screw_mesh(built: BuiltAdapter, hole: ScrewHole, pulled_mm: float = 0.0) -> trimesh.Trimesh:
    """A socket head cap screw in `hole`, its tip on the tip end, pulled out by `pulled_mm`."""
    f = built.design.fasteners
    z = hole.outward
    x = np.cross(z, [1.0, 0, 0] if abs(z[0]) < 0.9 else [0, 1.0, 0])
    x /= np.linalg.norm(x)
    frame = np.eye(4)
    frame[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    frame[:3, 3] = hole.tip_mm + pulled_mm * z
    shank = trimesh.creation.cylinder(M3_DIAMETER_MM / 2, f.screw_length_mm, sections=20)
    shank.apply_translation((0, 0, f.screw_length_mm / 2))
    head = trimesh.creation.cylinder(f.screw_head_diameter_mm / 2, M3_HEAD_HEIGHT_MM, sections=24)
    head.apply_translation((0, 0, f.screw_length_mm + M3_HEAD_HEIGHT_MM / 2))
    screw = trimesh.util.concatenate([shank, head])
    screw.apply_transform(frame)
    return screw


def assembly_scene(
    built: BuiltAdapter,
    slider_offset_mm: float = 0.0,
    with_phone: bool = True,
    holes: list[ScrewHole] | None = None,
) -> dict[str, trimesh.Trimesh]:
    """Named meshes of the assembled adapter (phone frame): parts, mirrors and screws
    (`holes` as `screw_holes` gives them at this offset; found when not given)."""
    out = built.placed_meshes(slider_offset_mm, with_phone)
    for cam in CAMERA_NAMES:
        out[f"mirror_{cam}"] = mirror_mesh(built, cam, slider_offset_mm)
    holes = screw_holes(built, slider_offset_mm) if holes is None else holes
    for i, hole in enumerate(holes):
        out[f"screw_{i + 1}_{hole.part}"] = screw_mesh(built, hole)
        if hole.nut is not None:
            out[f"nut_{i + 1}_{hole.part}"] = nut_mesh(built, hole.nut)
    return out


def exploded_scene(
    built: BuiltAdapter, holes: list[ScrewHole] | None = None
) -> dict[str, trimesh.Trimesh]:
    """The assembly pulled apart along the ways the parts go together: the phone out of the
    cradle (-y), each arm off the end of its rail (+y) and away from the phone (its side of z),
    each mirror out of its pocket along its normal, each screw out of its hole."""
    e = EXPLODE_MM
    shift = {"phone_dummy": np.array([0.0, -1.2 * e, 0.0]), "cradle": np.zeros(3)}
    for cam in CAMERA_NAMES:
        side = 1.0 if cam == "front" else -1.0
        shift[f"arm_{cam}"] = np.array([0.0, e, side * 0.6 * e])
    out = {}
    for name, mesh in built.placed_meshes(0.0).items():
        m = mesh.copy()
        m.apply_translation(shift[name])
        out[name] = m
    for cam in CAMERA_NAMES:
        m = mirror_mesh(built, cam, 0.0)
        normal = reflecting_plane_pose(built.arms[f"arm_{cam}"], 0.0)[:3, 2]
        m.apply_translation(shift[f"arm_{cam}"] + 0.8 * e * normal)
        out[f"mirror_{cam}"] = m
    for i, hole in enumerate(screw_holes(built, 0.0) if holes is None else holes):
        m = screw_mesh(built, hole, pulled_mm=0.6 * e)
        m.apply_translation(shift[hole.part])
        out[f"screw_{i + 1}_{hole.part}"] = m
        if hole.nut is not None:
            m = nut_mesh(built, hole.nut, pulled_mm=0.4 * e)
            m.apply_translation(shift[hole.part])
            out[f"nut_{i + 1}_{hole.part}"] = m
    return out
