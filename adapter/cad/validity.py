"""Mesh checks (trimesh / manifold3d): printable solids, interference between parts, and the
ray bundles each mirror needs kept clear. Every check returns failure lines
"check-name: number vs target" (empty when it passes)."""

from __future__ import annotations

import itertools

import manifold3d
import numpy as np
import trimesh

from adapter.cad.dims import ArmDims
from adapter.design import CAMERA_NAMES, ResolvedDesign

VOLUME_TOLERANCE = 0.005
"""Tessellated volume within 0.5 % of the B-rep solid's."""
INTERFERENCE_LIMIT_MM3 = 1e-3
"""Largest intersection volume between two parts counted as no interference (mesh noise)."""
BED_Z_TOLERANCE_MM = 1e-6
"""A print lies on z = 0 to within this."""
REFLECTED_BUNDLE_LENGTH_MM = 300.0
"""How far the reflected view is followed past the mirror: beyond the whole adapter."""
BUNDLE_LIFT_MM = 0.05
"""The bundles start this far in front of the lip plane: the pocket rim and lips (which may
cover `mirror_lip_mm` of the glass's edge) are the only structure allowed closer."""


def genus(mesh: trimesh.Trimesh) -> int:
    """Genus of a closed single-body mesh, from its Euler number."""
    return int(round((2 - mesh.euler_number) / 2))


def mesh_failures(name: str, mesh: trimesh.Trimesh, solid_volume_mm3: float,
                  expected_genus: int, bed_xy_mm: tuple[float, float] | None,
                  max_height_mm: float | None) -> list[str]:
    """Checks of one printed part's mesh (as reloaded from its file)."""
    out = []
    if not mesh.is_watertight:
        out.append(f"{name}-watertight: open edges vs none")
    if not mesh.is_winding_consistent:
        out.append(f"{name}-winding: inconsistent vs consistent")
    if not mesh.is_volume:
        out.append(f"{name}-is-volume: false vs true")
    bodies = mesh.body_count
    if bodies != 1:
        out.append(f"{name}-bodies: {bodies} vs 1")
    err = abs(mesh.volume - solid_volume_mm3) / solid_volume_mm3
    if err > VOLUME_TOLERANCE:
        out.append(f"{name}-volume: {err * 100:.3f} % off the solid vs <= "
                   f"{VOLUME_TOLERANCE * 100:g} %")
    g = genus(mesh)
    if g != expected_genus:
        out.append(f"{name}-genus: {g} vs {expected_genus}")
    if np.any(mesh.area_faces <= 0):
        out.append(f"{name}-zero-area-faces: {int(np.sum(mesh.area_faces <= 0))} vs 0")
    if bed_xy_mm is not None:
        lo, hi = mesh.bounds
        if abs(lo[2]) > BED_Z_TOLERANCE_MM:
            out.append(f"{name}-on-bed: z min {lo[2]:.6f} mm vs 0")
        size = hi - lo
        if size[0] > bed_xy_mm[0] or size[1] > bed_xy_mm[1]:
            out.append(f"{name}-bed-fit: {size[0]:.1f} x {size[1]:.1f} mm vs "
                       f"{bed_xy_mm[0]:g} x {bed_xy_mm[1]:g} mm")
        if max_height_mm is not None and size[2] > max_height_mm:
            out.append(f"{name}-height: {size[2]:.1f} mm vs {max_height_mm:g} mm")
    return out


def to_manifold(mesh: trimesh.Trimesh) -> manifold3d.Manifold:
    m = manifold3d.Mesh(vert_properties=np.asarray(mesh.vertices, np.float32),
                        tri_verts=np.asarray(mesh.faces, np.uint32))
    return manifold3d.Manifold(m)


def intersection_volume(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """Volume (mm^3) of the intersection of two closed meshes."""
    if not _bounds_overlap(a.bounds, b.bounds):
        return 0.0
    return float((to_manifold(a) ^ to_manifold(b)).volume())


def _bounds_overlap(p, q) -> bool:
    return bool(np.all(p[0] <= q[1]) and np.all(q[0] <= p[1]))


def interference_failures(meshes: dict[str, trimesh.Trimesh], where: str) -> list[str]:
    """Pairwise intersection volumes of parts placed in one frame."""
    out = []
    for (na, a), (nb, b) in itertools.combinations(sorted(meshes.items()), 2):
        vol = intersection_volume(a, b)
        if vol > INTERFERENCE_LIMIT_MM3:
            out.append(f"interference-{na}-{nb}-{where}: {vol:.4f} mm^3 vs <= "
                       f"{INTERFERENCE_LIMIT_MM3:g} mm^3")
    return out


def bundles(design: ResolvedDesign, arm: ArmDims, slider_offset_mm: float
            ) -> dict[str, trimesh.Trimesh]:
    """The camera-to-mirror and mirror-to-scene ray bundles of one camera (phone frame), toward
    the lip opening, starting `BUNDLE_LIFT_MM` in front of the lip plane."""
    name = arm.camera
    cam, mirror = design.cameras[name], design.mirrors[name]
    m = mirror.mirror2phone(slider_offset_mm, cam.axis)
    u, v, n, centre = m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3]
    half = arm.lip_inner_half_mm
    lift = arm.lip_top_n_mm + BUNDLE_LIFT_MM
    c = cam.centre_mm
    c_virtual = c - 2 * np.dot(c - centre, n) * n
    corners = [centre + su * half * u + sv * half * v for su in (-1, 1) for sv in (-1, 1)]
    near, far = [], []
    for q in corners:
        # camera ray C -> q, cut at the lifted plane (n = lift)
        dc = q - c
        t = (np.dot(c - centre, n) - lift) / np.dot(c - centre, n)
        near.append(c + t * dc)
        # reflected ray from the virtual camera through q, from the lifted plane on
        dr = (q - c_virtual) / np.linalg.norm(q - c_virtual)
        s = lift / np.dot(dr, n)
        far.append((q + s * dr, q + (s + REFLECTED_BUNDLE_LENGTH_MM) * dr))
    to_mirror = trimesh.convex.convex_hull(np.array([c, *near]))
    to_scene = trimesh.convex.convex_hull(np.array([p for pair in far for p in pair]))
    return {f"{name}-camera-to-mirror": to_mirror, f"{name}-mirror-to-scene": to_scene}


def bundle_failures(design: ResolvedDesign, arms: dict[str, ArmDims],
                    meshes_at: dict[float, dict[str, trimesh.Trimesh]],
                    phone_half_z_mm: float) -> list[str]:
    """Intrusion of any printed part into any bundle, at each slider offset in `meshes_at`.
    The slab |z| < `phone_half_z_mm` (the phone and its clearance) is left out of the
    mirror-to-scene bundles for the cradle: there the phone's own end blocks the view."""
    out = []
    big = 1e4
    slab = to_manifold(trimesh.creation.box(bounds=[(-big, -big, -phone_half_z_mm),
                                                    (big, big, phone_half_z_mm)]))
    for off, meshes in meshes_at.items():
        for n in CAMERA_NAMES:
            for bname, b in bundles(design, arms[n], off).items():
                for pname, mesh in sorted(meshes.items()):
                    if pname == "cradle" and bname.endswith("mirror-to-scene"):
                        if not _bounds_overlap(b.bounds, mesh.bounds):
                            continue
                        vol = float(((to_manifold(b) - slab) ^ to_manifold(mesh)).volume())
                    else:
                        vol = intersection_volume(b, mesh)
                    if vol > INTERFERENCE_LIMIT_MM3:
                        out.append(f"bundle-{bname}-{pname}-at-{off:+g}mm: {vol:.4f} mm^3 vs "
                                   f"<= {INTERFERENCE_LIMIT_MM3:g} mm^3")
    return out


def overhang_area_mm2(mesh: trimesh.Trimesh, max_angle_deg: float = 45.0) -> float:
    """Area of faces (print frame) facing down steeper than `max_angle_deg` from vertical,
    not on the bed: bridges count too, so this is an upper bound of what needs support."""
    nz = mesh.face_normals[:, 2]
    low = mesh.triangles_center[:, 2] > BED_Z_TOLERANCE_MM * 10
    steep = nz < -np.sin(np.radians(max_angle_deg))
    return float(mesh.area_faces[steep & low].sum())
