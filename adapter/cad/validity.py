"""Mesh checks (trimesh / manifold3d): printable solids and interference between parts. Every
check returns failure lines "check-name: number vs target" (empty when it passes). The views'
clearance is the design gate's (`adapter.gate.occlusion`)."""

from __future__ import annotations

import itertools

import manifold3d
import numpy as np
import trimesh

VOLUME_TOLERANCE = 0.005
"""Tessellated volume within 0.5 % of the B-rep solid's."""
INTERFERENCE_LIMIT_MM3 = 1e-3
"""Largest intersection volume between two parts counted as no interference (mesh noise)."""
BED_Z_TOLERANCE_MM = 1e-6
"""A print lies on z = 0 to within this."""


def genus(mesh: trimesh.Trimesh) -> int:
    """Genus of a closed single-body mesh, from its Euler number."""
    return int(round((2 - mesh.euler_number) / 2))


def mesh_failures(
    name: str,
    mesh: trimesh.Trimesh,
    solid_volume_mm3: float,
    expected_genus: int,
    bed_xy_mm: tuple[float, float] | None,
    max_height_mm: float | None,
) -> list[str]:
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
        out.append(
            f"{name}-volume: {err * 100:.3f} % off the solid vs <= {VOLUME_TOLERANCE * 100:g} %"
        )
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
            out.append(
                f"{name}-bed-fit: {size[0]:.1f} x {size[1]:.1f} mm vs "
                f"{bed_xy_mm[0]:g} x {bed_xy_mm[1]:g} mm"
            )
        if max_height_mm is not None and size[2] > max_height_mm:
            out.append(f"{name}-height: {size[2]:.1f} mm vs {max_height_mm:g} mm")
    return out


def to_manifold(mesh: trimesh.Trimesh) -> manifold3d.Manifold:
    m = manifold3d.Mesh(
        vert_properties=np.asarray(mesh.vertices, np.float32),
        tri_verts=np.asarray(mesh.faces, np.uint32),
    )
    return manifold3d.Manifold(m)


def intersection_volume(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """Volume (mm^3) of the intersection of two closed meshes."""
    if not _bounds_overlap(a.bounds, b.bounds):
        return 0.0
    return float((to_manifold(a) ^ to_manifold(b)).volume())


def _bounds_overlap(p, q) -> bool:
    return bool(np.all(p[0] <= q[1]) and np.all(q[0] <= p[1]))


def interference_failures(meshes: dict[str, trimesh.Trimesh], where: str) -> list[str]:
    """Pairwise intersection volumes of parts placed in one frame (`intersection_volume`,
    each mesh converted to a solid once, not once per pair)."""
    out = []
    solids: dict[str, manifold3d.Manifold] = {}

    def solid(name: str) -> manifold3d.Manifold:
        if name not in solids:
            solids[name] = to_manifold(meshes[name])
        return solids[name]

    for (na, a), (nb, b) in itertools.combinations(sorted(meshes.items()), 2):
        if not _bounds_overlap(a.bounds, b.bounds):
            continue
        vol = float((solid(na) ^ solid(nb)).volume())
        if vol > INTERFERENCE_LIMIT_MM3:
            out.append(
                f"interference-{na}-{nb}-{where}: {vol:.4f} mm^3 vs <= "
                f"{INTERFERENCE_LIMIT_MM3:g} mm^3"
            )
    return out


def overhang_area_mm2(mesh: trimesh.Trimesh, max_angle_deg: float = 45.0) -> float:
    """Area of faces (print frame) facing down steeper than `max_angle_deg` from vertical,
    not on the bed: bridges count too, so this is an upper bound of what needs support."""
    nz = mesh.face_normals[:, 2]
    low = mesh.triangles_center[:, 2] > BED_Z_TOLERANCE_MM * 10
    steep = nz < -np.sin(np.radians(max_angle_deg))
    return float(mesh.area_faces[steep & low].sum())
