"""The voxel finite-element model against closed forms: a printed rectangular cantilever
(tip deflection P L^3 / 3 E I, tip slope P L^2 / 2 E I, bending stress M c / I), the element
against scikit-fem's trilinear hexahedron, rigid-body motions, and the voxel fill against
exact volumes. No CAD."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse as sp
import trimesh

from adapter.structure import fem, frontal, memory
from adapter.structure.model import E_PLA_MPA, NU_PLA
from adapter.structure.voxels import Grid, face_planes, fill_fractions

BEAM_L_MM, BEAM_B_MM, BEAM_T_MM = 40.0, 6.0, 2.0  # a printed strip, as thin as a wall
TIP_LOAD_N = 1.0
BEAM_TOLERANCE = 0.03
"""Tip deflection, slope and mid-span surface stress within 3 % of Euler-Bernoulli: the
model's clamped root (no warping, Poisson's ratio held at the wall) and shear make it about
1.5 % stiffer than the beam formula."""
ROOT_STRESS_TOLERANCE = 0.10
"""The root stress sits on the clamp's corner (a stress singularity): within 10 %."""


def _voxel_mesh(boxes: list[trimesh.Trimesh], pitch_mm: float) -> fem.VoxelMesh:
    """Disjoint boxes (touching or apart) voxelised on one grid as one part, every face a grid
    plane: boxes that touch share nodes, boxes a cell apart share none."""
    bounds = np.array([b.bounds for b in boxes])
    box = np.array([bounds[:, 0].min(0), bounds[:, 1].max(0)])
    planes = [face_planes(b, min_area_mm2=1.0) for b in boxes]
    grid = Grid.around(
        box, pitch_mm, tuple(np.concatenate([p[a] for p in planes]) for a in range(3))
    )
    fill = sum(fill_fractions(b.vertices, b.faces, grid) for b in boxes)
    ijk = np.argwhere(fill > 0.02)
    corners = ijk[:, None, :] + fem.CORNERS
    ny1, nz1 = grid.shape[1] + 1, grid.shape[2] + 1
    keys = (corners[..., 0] * ny1 + corners[..., 1]) * nz1 + corners[..., 2]
    uk, inv = np.unique(keys.ravel(), return_inverse=True)
    i, rest = np.divmod(uk, ny1 * nz1)
    j, k = np.divmod(rest, nz1)
    nodes = np.stack([grid.axes_mm[0][i], grid.axes_mm[1][j], grid.axes_mm[2][k]], axis=1)
    sizes, kind = np.unique(np.round(grid.sizes_mm(ijk), 9), axis=0, return_inverse=True)
    return fem.VoxelMesh(nodes, inv.reshape(-1, 8), fill[tuple(ijk.T)], kind.ravel(), sizes)


def _box(size, centre) -> trimesh.Trimesh:
    b = trimesh.creation.box(size)
    b.apply_translation(centre)
    return b


def _beam(
    pitch_mm: float, rotated_deg: float = 0.0
) -> tuple[fem.VoxelMesh, np.ndarray, np.ndarray]:
    """The beam along +x from the wall at x = 0, voxelised from its triangle mesh; (mesh,
    clamped nodes, tip nodes)."""
    box = _box((BEAM_L_MM, BEAM_B_MM, BEAM_T_MM), (BEAM_L_MM / 2, 0.3, 0.1))
    # every face a grid plane (the end faces are below the default area): nodes on the wall
    mesh = _voxel_mesh([box], pitch_mm)
    nodes = mesh.nodes_mm
    clamped = np.flatnonzero(np.abs(nodes[:, 0]) < 1e-9)
    assert len(clamped) >= 4
    tip = np.flatnonzero(np.abs(nodes[:, 0] - BEAM_L_MM) < 1e-9)
    return mesh, clamped, tip


@pytest.mark.parametrize("pitch_mm", [3.0, 2.0, 1.0])
def test_a_voxel_cantilever_bends_as_beam_theory_says(pitch_mm):
    mesh, clamped, tip = _beam(pitch_mm)
    assert mesh.volumes_mm3().sum() == pytest.approx(BEAM_L_MM * BEAM_B_MM * BEAM_T_MM, rel=1e-6)
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
    loads = np.zeros((k.shape[0], 1))
    loads[3 * tip + 2, 0] = -TIP_LOAD_N / len(tip)
    u = fem.solve(k, loads, clamped)
    i = BEAM_B_MM * BEAM_T_MM**3 / 12
    ei = E_PLA_MPA * i
    deflection = -u[3 * tip + 2, 0].mean()
    slope = fem.rotation_fit(mesh.nodes_mm[tip], u.reshape(-1, 3)[tip])[1]
    assert deflection == pytest.approx(TIP_LOAD_N * BEAM_L_MM**3 / (3 * ei), rel=BEAM_TOLERANCE)
    assert slope == pytest.approx(TIP_LOAD_N * BEAM_L_MM**2 / (2 * ei), rel=BEAM_TOLERANCE)
    vm = fem.von_mises_mpa(mesh, u, E_PLA_MPA, NU_PLA)[:, 0]
    # away from the root and the tip: an element carries its centre's bending moment (the
    # incompatible modes bend it at constant curvature), M c / I on its surface
    x = mesh.element_centres_mm()[:, 0]
    mid = (x > BEAM_L_MM / 4) & (x < 3 * BEAM_L_MM / 4)
    want = TIP_LOAD_N * (BEAM_L_MM - x[mid]) * (BEAM_T_MM / 2) / i
    assert np.abs(vm[mid] / want - 1).max() < BEAM_TOLERANCE
    root = TIP_LOAD_N * BEAM_L_MM * (BEAM_T_MM / 2) / i
    assert vm.max() == pytest.approx(root, rel=ROOT_STRESS_TOLERANCE)


def test_plain_trilinear_elements_lock_where_incompatible_modes_do_not():
    """One element through the thickness: the plain hexahedron is several times too stiff."""
    mesh, clamped, tip = _beam(2.0)
    plain, _ = fem.element_matrices(mesh.sizes_mm, E_PLA_MPA, NU_PLA, incompatible=False)
    full, _ = fem.element_matrices(mesh.sizes_mm, E_PLA_MPA, NU_PLA)
    # the condensed modes only soften: K_plain - K_full is positive semidefinite
    for a, b in zip(plain, full, strict=True):
        assert np.linalg.eigvalsh(a - b).min() > -1e-9 * np.abs(a).max()
    assert not np.allclose(plain, full)


def test_the_plain_element_is_scikit_fems_hexahedron():
    """Cross-check with scikit-fem: its ElementHex1 linear elasticity on one box."""
    from skfem import Basis, ElementHex1, ElementVector, MeshHex, asm
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    size = np.array([[1.5, 0.7, 2.0]])
    sk_mesh = MeshHex.init_tensor(*(np.array([0.0, h]) for h in size[0]))
    basis = Basis(sk_mesh, ElementVector(ElementHex1()))
    k_sk = asm(linear_elasticity(*lame_parameters(E_PLA_MPA, NU_PLA)), basis).toarray()
    ours, _ = fem.element_matrices(size, E_PLA_MPA, NU_PLA, incompatible=False)
    # match our corners to skfem's nodes by position, then take each node's three dofs
    p = sk_mesh.p.T
    ours_xyz = fem.CORNERS * size
    node = [int(np.argmin(np.linalg.norm(p - q, axis=1))) for q in ours_xyz]
    assert np.allclose(p[node], ours_xyz)
    perm = basis.nodal_dofs[:, node].T.ravel()
    assert np.allclose(k_sk[np.ix_(perm, perm)], ours[0], rtol=1e-9, atol=1e-9 * np.abs(ours).max())


def test_the_fast_assembly_and_element_loops_equal_the_plain_ones():
    """The node-block assembly equals the entry-by-entry scatter, and the chunked stress and
    energy equal each element's C B u and u' K u / 2, on a mesh of several cell sizes and
    fills and more elements than one chunk."""
    mesh, clamped, _ = _beam(0.5)
    rng = np.random.default_rng(3)
    m = len(mesh.elements)
    assert m > 2048
    sizes = rng.uniform(0.4, 2.5, (5, 3))
    mesh = fem.VoxelMesh(mesh.nodes_mm, mesh.elements, rng.uniform(0.1, 1, m),
                         rng.integers(0, 5, m), sizes)  # fmt: skip
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
    ref = fem.stiffness_by_entries(mesh, E_PLA_MPA, NU_PLA)
    assert abs(k - ref).max() <= 1e-12 * abs(ref).max()
    # elements sharing nodes in one cell (overlapping parts, bonded): summed, not overwritten
    again = np.r_[np.arange(500), np.arange(0, 500, 3)]  # a few hundred, some twice
    twice = fem.VoxelMesh(mesh.nodes_mm, mesh.elements[again], mesh.scale[again],
                          mesh.kind[again], sizes)  # fmt: skip
    ref = fem.stiffness_by_entries(twice, E_PLA_MPA, NU_PLA)
    assert abs(fem.stiffness(twice, E_PLA_MPA, NU_PLA) - ref).max() <= 1e-12 * abs(ref).max()
    u = rng.normal(size=(k.shape[0], 2)) * 1e-3
    ke, strain = fem.element_matrices(sizes, E_PLA_MPA, NU_PLA)
    ue = u[(3 * mesh.elements[:, :, None] + np.arange(3)).reshape(-1, 24)]
    stress = np.einsum("ij,mpjk,mkc->mpic", fem.elasticity_matrix(E_PLA_MPA, NU_PLA),
                       strain[mesh.kind], ue)  # fmt: skip
    xx, yy, zz, yz, xz, xy = np.moveaxis(stress, 2, 0)
    vm = 0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3 * (xy**2 + yz**2 + xz**2)
    assert np.allclose(fem.von_mises_mpa(mesh, u, E_PLA_MPA, NU_PLA), np.sqrt(vm.max(axis=1)),
                       rtol=1e-12, atol=0)  # fmt: skip
    energy = 0.5 * np.einsum("mic,mij,mjc->mc", ue, ke[mesh.kind], ue) * mesh.scale[:, None]
    assert np.allclose(fem.strain_energy(mesh, u, E_PLA_MPA, NU_PLA), energy, rtol=1e-12, atol=0)


def test_rigid_motions_need_no_force():
    mesh, _, _ = _beam(2.0)
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
    modes = fem.rigid_body_modes(mesh.nodes_mm)
    assert np.abs(k @ modes).max() < 1e-9 * np.abs(k).max() * 100


def test_the_rotation_fit_reads_back_a_rotation():
    rng = np.random.default_rng(0)
    p = rng.uniform(-10, 10, (50, 3))
    w = np.array([1e-3, -2e-3, 5e-4])
    u = np.array([0.1, 0.2, -0.3]) + np.cross(w, p)
    assert np.allclose(fem.rotation_fit(p, u), w, atol=1e-12)


def test_an_unheld_piece_is_found():
    mesh, clamped, _ = _beam(2.0)
    assert fem.connected_to(mesh, clamped).all()
    assert not fem.connected_to(mesh, np.zeros(0, int)).any()


@pytest.mark.parametrize("pitch_mm", [2.0, 1.0])
def test_fill_fractions_keep_a_slanted_solid_volume(pitch_mm):
    """A sphere and a box turned 30 deg about two axes: the voxel fill sums to the volume."""
    sphere = trimesh.creation.icosphere(subdivisions=4, radius=9.0)
    box = trimesh.creation.box((20.0, 7.0, 2.0))
    box.apply_transform(trimesh.transformations.euler_matrix(math.radians(30), math.radians(30), 0))
    for m in (sphere, box):
        grid = Grid.around(m.bounds, pitch_mm, tuple(face_planes(m)))
        fill = fill_fractions(m.vertices, m.faces, grid)
        cells = np.argwhere(fill > 0)
        vol = (fill[tuple(cells.T)] * grid.sizes_mm(cells).prod(axis=1)).sum()
        assert vol == pytest.approx(m.volume, rel=0.01)
        assert fill.min() >= 0 and fill.max() <= 1


def test_grid_planes_follow_the_walls():
    """A wall's faces become grid planes, so its cells are whole (fill 1), not two halves."""
    box = trimesh.creation.box((10.0, 10.0, 2.0))
    box.apply_translation((0.37, 0.0, 0.55))
    grid = Grid.around(box.bounds, 3.0, tuple(face_planes(box)))
    fill = fill_fractions(box.vertices, box.faces, grid)
    z = grid.axes_mm[2]
    assert np.any(np.isclose(z, -0.45)) and np.any(np.isclose(z, 1.55))
    assert np.isclose(fill[fill > 0].min(), 1.0) or np.allclose(fill[fill > 1e-9], 1.0)
    assert np.diff(z).max() <= 3.0 + 1e-9


SOLVE_RTOL = 1e-9
"""The nested-dissection Cholesky against SuperLU: displacements, stresses and energies within
this share of their largest value (both are direct solves in float64: they differ by round-off,
1e-12 on the gate's matrices, docs/structure.md)."""


def _bracket() -> fem.VoxelMesh:
    """A plate with a wall and a rib, like the cradle's (mm): 1,900 elements at 1.5 mm, slanted
    cells left out (every face on the grid), so the cuts are planes of the grid."""
    plate = _box((30.0, 20.0, 2.0), (0.0, 0.0, 1.0))
    wall = _box((2.0, 20.0, 14.0), (-14.0, 0.0, 9.0))
    rib = _box((26.0, 2.0, 6.0), (0.0, 3.1, 5.0))
    return _voxel_mesh([plate, wall, rib], 1.5)


def _fixed_and_loads(mesh: fem.VoxelMesh, cases: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """The wall's outer face held in all three directions, the plate's far edge in z only;
    seeded random loads."""
    p = mesh.nodes_mm
    held = np.flatnonzero(np.isclose(p[:, 0], -15.0))
    edge = np.flatnonzero(np.isclose(p[:, 0], 15.0) & np.isclose(p[:, 2], 0.0))
    fixed = np.concatenate([(3 * held[:, None] + np.arange(3)).ravel(), 3 * edge + 2])
    loads = np.random.default_rng(7).normal(size=(3 * len(p), cases))
    return fixed, loads


@pytest.mark.parametrize("single", [False, True])
def test_the_nested_dissection_solve_equals_superlu(single):
    """The gate's solve (Cholesky in nested-dissection order, in float64 or in float32 with
    refinement) against the plain SuperLU solve: the same displacements, stresses, energies
    and seat rotations to round-off."""
    mesh = _bracket()
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
    fixed, loads = _fixed_and_loads(mesh)
    fast = fem.solve(k, loads, fixed_dofs=fixed, nodes_mm=mesh.nodes_mm, single_precision=single)
    plain = fem.solve(k, loads, fixed_dofs=fixed)
    assert np.abs(fast - plain).max() <= SOLVE_RTOL * np.abs(plain).max()
    assert np.abs(fast.reshape(-1, 3, 3)[fixed // 3, fixed % 3]).max() == 0.0
    for figure in (fem.von_mises_mpa, fem.strain_energy):
        a, b = figure(mesh, fast, E_PLA_MPA, NU_PLA), figure(mesh, plain, E_PLA_MPA, NU_PLA)
        assert np.abs(a - b).max() <= SOLVE_RTOL * np.abs(b).max()
    top = np.flatnonzero(np.isclose(mesh.nodes_mm[:, 2], 16.0))
    w = [fem.rotation_fit(mesh.nodes_mm[top], u.reshape(-1, 3)[top]) for u in (fast.T, plain.T)]
    assert np.abs(w[0] - w[1]).max() <= SOLVE_RTOL * np.abs(w[1]).max()


def test_the_dissection_cuts_along_grid_planes_and_separates():
    """The tree partitions the nodes; every element's nodes lie on one path to the root (no
    element joins two subtrees that are not one inside the other: the separators separate);
    every cut is one grid plane."""
    mesh = _bracket()
    tree = frontal.dissect(mesh.nodes_mm, leaf_nodes=16)
    assert len(tree.groups) > 15
    order = np.concatenate(tree.groups)
    assert np.array_equal(np.sort(order), np.arange(len(mesh.nodes_mm)))
    front = np.empty(len(order), int)
    for f, g in enumerate(tree.groups):
        front[g] = f
    ancestors = []
    for f, p in enumerate(tree.parent):
        assert p == -1 or p > f  # postorder
        chain = {f}
        while p != -1:
            chain.add(int(p))
            p = tree.parent[p]
        ancestors.append(chain)
    for el in front[mesh.elements]:
        low = int(el.min())  # postorder: the earliest front is the deepest
        assert set(el.tolist()) <= ancestors[low]
    parents = set(tree.parent[tree.parent >= 0].tolist())
    for f in parents:
        pts = mesh.nodes_mm[tree.groups[f]]
        assert any(np.ptp(pts[:, a]) == 0.0 for a in range(3))


def test_pieces_of_their_own_solve_apart():
    """Two boxes a cell apart, each held: a front whose piece reaches none of its ancestors
    passes nothing up (a hand-made tree: the first box, then the second in two fronts)."""
    mesh = _voxel_mesh([_box((6.0, 4.0, 3.0), (0, 0, 0)), _box((6.0, 4.0, 3.0), (10.0, 0, 0))], 1.0)
    p = mesh.nodes_mm
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
    held = np.flatnonzero(np.isclose(p[:, 1], -2.0))
    fixed = (3 * held[:, None] + np.arange(3)).ravel()
    loads = np.random.default_rng(1).normal(size=(3 * len(p), 2))
    free = np.setdiff1d(np.arange(3 * len(p)), fixed)
    dof_x = p[free // 3, 0]
    groups = [np.flatnonzero(dof_x < 5.0), np.flatnonzero((dof_x > 5) & (dof_x < 10)),
              np.flatnonzero(dof_x >= 10)]  # fmt: skip
    chol = frontal.FrontalCholesky(k[free][:, free], groups, np.array([2, 2, -1]))
    assert len(chol.fronts[0].update) == 0
    u = chol.solve(loads[free])
    plain = fem.solve(k, loads, fixed_dofs=fixed)[free]
    assert np.abs(u - plain).max() <= SOLVE_RTOL * np.abs(plain).max()


def test_a_tree_that_is_no_elimination_tree_is_refused():
    """Two halves of one box made siblings: the first's columns reach the second, which is not
    its ancestor, so the factor would be wrong: ValueError."""
    mesh = _voxel_mesh([_box((6.0, 4.0, 3.0), (0, 0, 0))], 1.0)
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA) + sp.identity(3 * len(mesh.nodes_mm))
    x = mesh.nodes_mm[np.arange(k.shape[0]) // 3, 0]
    groups = [np.flatnonzero(x < 0), np.flatnonzero(x == 0), np.flatnonzero(x > 0)]
    frontal.FrontalCholesky(k, [groups[0], groups[2], groups[1]], np.array([2, 2, -1]))
    with pytest.raises(ValueError, match="not an elimination tree"):
        frontal.FrontalCholesky(k, groups, np.array([2, 2, -1]))


def test_a_free_node_with_no_stiffness_is_singular_for_both_solves():
    """A node in no element, not held (on the grid's planes, as the dissection needs)."""
    mesh = _voxel_mesh([_box((6.0, 4.0, 3.0), (0, 0, 0))], 1.0)
    p = mesh.nodes_mm
    extra = fem.VoxelMesh(np.vstack([p, [[20.0, 0.0, 0.5]]]), mesh.elements, mesh.scale,
                          mesh.kind, mesh.sizes_mm)  # fmt: skip
    k = fem.stiffness(extra, E_PLA_MPA, NU_PLA)
    held = np.flatnonzero(np.isclose(p[:, 1], -2.0))
    loads = np.ones((k.shape[0], 1))
    for nodes_mm in (extra.nodes_mm, None):
        with pytest.raises(ValueError, match="singular|positive definite"):
            fem.solve(k, loads, held, nodes_mm=nodes_mm)


@pytest.mark.parametrize("spring", [0.0, 3e-8])
def test_a_float32_factor_refines_or_is_redone_in_double(spring):
    """A float32 factor of a held model stays float32 (refined to double's accuracy). The
    bracket held by nothing but a spring to ground at every dof, `spring` times the largest
    diagonal entry, is positive definite in float64 but singular to float32's precision
    (6e-8): the factor is redone in float64. Both equal SuperLU to round-off."""
    mesh = _bracket()
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
    fixed, loads = _fixed_and_loads(mesh)
    if spring:
        k = (k + spring * k.diagonal().max() * sp.identity(k.shape[0])).tocsr()
        fixed = np.zeros(0, int)
    free = np.setdiff1d(np.arange(k.shape[0]), fixed)
    chol = fem.frontal_factor(k, free, mesh.nodes_mm, np.float32)
    u = chol.solve(loads)
    assert chol.dtype == (np.float64 if spring else np.float32)
    plain = fem.solve(k, loads, fixed_dofs=fixed)
    assert np.abs(u - plain).max() <= SOLVE_RTOL * np.abs(plain).max()


def test_the_model_turns_numpy_huge_page_advice_off_and_back():
    """Inside a `small_pages` function numpy advises no huge pages; after it, as before (also
    when it raises)."""
    switch = getattr(getattr(np, "_core", None), "multiarray", None)
    switch = getattr(switch, "_set_madvise_hugepage", None)
    if switch is None:
        pytest.skip("this numpy has no huge-page switch")
    seen = []

    @memory.small_pages()
    def probe(fail: bool) -> None:
        seen.append(switch(False))  # returns the setting it replaces
        if fail:
            raise RuntimeError

    before = switch(True)
    try:
        probe(False)
        with pytest.raises(RuntimeError):
            probe(True)
        assert seen == [False, False]
        assert switch(True) is True
    finally:
        switch(before)
