"""The nested-dissection Cholesky (adapter/structure/frontal.py, fem.solve with nodes) on the
matrices the gate can make: random voxel models on non-uniform grids (holes, partial fills,
rigid regions, a second part with its own nodes bonded in places, partial supports) against
scipy's sparse LU; hand-made trees it must refuse; mechanisms it must call singular. No CAD:
the models are cells of a grid, built with numpy."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components
from threadpoolctl import threadpool_info, threadpool_limits

from adapter.structure import fem, frontal, memory, threads
from adapter.structure.model import E_PLA_MPA, NU_PLA, RIGID_FACTOR

RANDOM_MODELS = 120
"""Random models compared with scipy's sparse LU (5 s in all on 2 cores at a load of 4, 8 s
at 9; 200 took 8.5-12 s)."""
MODEL_CELLS = (50, 400)
"""Fewest and most cells of a random model's grid (its holes leave 60-100 % of them)."""
SOLVE_RTOL = 1e-6
"""The two solves' largest difference, as a share of the largest displacement: both are
backward stable in float64, so they differ by the condition number times eps (the random
models reach 1e9 with rigid regions, fills of 5 % and cells 0.3-3 mm)."""


CELL_EDGES_MM = np.array([0.3, 0.5, 1.2, 2.5, 3.0])
"""The random grids' cell edges: non-uniform grids (a grid plane merged 0.3 mm from a face,
the 2.5 mm pitch, a 3 mm cell), few enough distinct cells that the element matrices of a
model are computed for a few dozen sizes, not hundreds."""


def _grid_mesh(
    cells: np.ndarray,
    axes_mm: list[np.ndarray],
    own: np.ndarray | None = None,
    scale: np.ndarray | None = None,
) -> fem.VoxelMesh:
    """Elements on the cells (c, 3) of the rectilinear grid `axes_mm`, as the model makes them:
    node keys from grid indices; a corner where `own` (c, 8) is True gets a node of its own
    (a second part's, at the same coordinates), else the shared one (bonded)."""
    shape = np.array([len(a) - 1 for a in axes_mm])
    ny1, nz1 = shape[1] + 1, shape[2] + 1
    c = cells[:, None, :] + fem.CORNERS
    keys = (c[..., 0] * ny1 + c[..., 1]) * nz1 + c[..., 2]
    n_grid = int((shape + 1).prod())
    if own is not None:
        keys = np.where(own, keys + n_grid, keys)
    uk, inv = np.unique(keys.ravel(), return_inverse=True)
    i, rest = np.divmod(uk % n_grid, ny1 * nz1)
    j, k = np.divmod(rest, nz1)
    nodes = np.stack([axes_mm[0][i], axes_mm[1][j], axes_mm[2][k]], axis=1)
    h = np.stack([np.diff(axes_mm[a])[cells[:, a]] for a in range(3)], axis=1)
    sizes, kind = np.unique(np.round(h, 9), axis=0, return_inverse=True)
    fill = np.ones(len(cells)) if scale is None else scale
    return fem.VoxelMesh(nodes, inv.reshape(-1, 8), fill, kind.ravel(), sizes)


def _random_model(
    rng: np.random.Generator, edges_mm: np.ndarray | None = CELL_EDGES_MM
) -> fem.VoxelMesh:
    """A grid of `MODEL_CELLS` cells of `edges_mm` (None: any of 0.3-3 mm), a share of them
    left out (holes), fills 5-100 %, in some models a fifth of the elements `RIGID_FACTOR`
    stiffer; a second part, a box of 1-27 cells over the first, with nodes of its own except
    at about half of the corners it shares with the first (bonded, as a carriage on its
    rail)."""
    shape = rng.integers(2, 12, 3)
    while not MODEL_CELLS[0] <= shape.prod() <= MODEL_CELLS[1]:
        shape = rng.integers(2, 12, 3)
    steps = [
        rng.uniform(0.3, 3.0, s) if edges_mm is None else rng.choice(edges_mm, s) for s in shape
    ]
    axes = [np.concatenate([[0.0], np.cumsum(step)]) for step in steps]
    cells = np.argwhere(np.ones(shape, bool))
    first = cells[rng.random(len(cells)) > rng.uniform(0.0, 0.4)]
    lo = rng.integers(0, shape)
    hi = np.minimum(shape, lo + rng.integers(1, 4, 3))
    second = cells[np.all((cells >= lo) & (cells < hi), axis=1)]
    corners = second[:, None, :] + fem.CORNERS
    first_corners = {tuple(p) for p in (first[:, None, :] + fem.CORNERS).reshape(-1, 3)}
    shared = np.array([tuple(p) in first_corners for p in corners.reshape(-1, 3)]).reshape(-1, 8)
    own = np.vstack([np.zeros((len(first), 8), bool), ~(shared & (rng.random(shared.shape) < 0.5))])
    scale = rng.uniform(0.05, 1.0, len(first) + len(second))
    if rng.random() < 0.3:
        scale[rng.random(len(scale)) < 0.2] *= RIGID_FACTOR
    return _grid_mesh(np.vstack([first, second]), axes, own, scale)


def _pieces(mesh: fem.VoxelMesh, shared_nodes: int) -> np.ndarray:
    """Per element, a label of its piece: elements joined through `shared_nodes` or more
    nodes (4, a face: a corner or an edge is a hinge) in one piece."""
    m, n = len(mesh.elements), len(mesh.nodes_mm)
    rows = np.repeat(np.arange(m), 8)
    inc = sp.csr_matrix((np.ones(8 * m), (rows, mesh.elements.ravel())), (m, n))
    share = (inc @ inc.T).tocoo()
    join = share.data >= shared_nodes
    graph = sp.coo_matrix((np.ones(join.sum()), (share.row[join], share.col[join])), (m, m))
    return connected_components(graph, directed=False)[1]


def _supports(
    mesh: fem.VoxelMesh, rng: np.random.Generator, shared_nodes: int, partial: float = 0.05
) -> np.ndarray:
    """Held dofs: one element's face of each piece (`_pieces`) in all three directions, the
    nodes in no element, and a random share `partial` of the other dofs (a node held in z
    only, ...)."""
    n = len(mesh.nodes_mm)
    fixed = np.zeros((n, 3), bool)
    fixed[np.setdiff1d(np.arange(n), mesh.elements)] = True
    label = _pieces(mesh, shared_nodes)
    for piece in np.unique(label):
        fixed[mesh.elements[rng.choice(np.flatnonzero(label == piece)), :4]] = True
    fixed |= rng.random((n, 3)) < partial
    return np.flatnonzero(fixed.ravel())


def _box_model(shape: tuple[int, int, int]) -> tuple[fem.VoxelMesh, np.ndarray, sp.csr_matrix]:
    """A box of 1 mm cells held at x = 0: (mesh, its free dofs, its stiffness)."""
    axes = [np.arange(s + 1.0) for s in shape]
    mesh = _grid_mesh(np.argwhere(np.ones(shape, bool)), axes)
    held = np.flatnonzero(mesh.nodes_mm[:, 0] == 0.0)
    fixed = (3 * held[:, None] + np.arange(3)).ravel()
    free = np.setdiff1d(np.arange(3 * len(mesh.nodes_mm)), fixed)
    return mesh, free, fem.stiffness(mesh, E_PLA_MPA, NU_PLA)


def test_a_root_whose_columns_reach_a_later_front_is_refused():
    """Two roots of one box: the first's Schur complement would reach the second and be lost
    (a solution half wrong), so the tree is refused; in postorder with a parent it is one."""
    mesh, free, k = _box_model((6, 4, 3))
    x = mesh.nodes_mm[free // 3, 0]
    groups = [np.flatnonzero(x < 3), np.flatnonzero(x >= 3)]
    kff = k[free][:, free]
    with pytest.raises(ValueError, match="not an elimination tree"):
        frontal.FrontalCholesky(kff, groups, np.array([-1, -1]))
    with pytest.raises(ValueError, match="postorder"):
        frontal.FrontalCholesky(kff, groups[::-1], np.array([-1, 0]))
    chol = frontal.FrontalCholesky(kff, groups, np.array([1, -1]))
    b = np.random.default_rng(3).normal(size=(len(free), 2))
    ref = spla.spsolve(kff.tocsc(), b)
    assert np.abs(chol.solve(b) - ref).max() <= SOLVE_RTOL * np.abs(ref).max()


def _mechanisms() -> dict[str, tuple[fem.VoxelMesh, np.ndarray]]:
    """Singular models the voxel grid can make, each with a held set (dofs): a block hinged
    to a held block along one edge line, one joined by a single corner node, and a piece of
    its own held in z only (a datum pad's contact); everything else held at x = 0."""
    axes = [np.arange(8.0), np.arange(5.0), np.arange(4.0)]
    cells = np.argwhere(np.ones((7, 4, 3), bool))
    x, y, z = cells.T
    base = (x < 3) & (z < 1)
    shapes = {
        "edge hinge": base | ((x >= 3) & (x < 5) & (z >= 1)),
        "corner hinge": base | ((x >= 3) & (x < 5) & (y >= 1) & (z >= 1)),
        "piece held in z only": (x < 2) | (x > 3),
    }
    out = {}
    for name, keep in shapes.items():
        mesh = _grid_mesh(cells[keep], axes)
        p = mesh.nodes_mm
        fixed = np.zeros((len(p), 3), bool)
        fixed[p[:, 0] == 0.0] = True
        fixed[np.setdiff1d(np.arange(len(p)), mesh.elements)] = True
        if name == "piece held in z only":
            fixed[(p[:, 0] >= 4.0) & (p[:, 2] == 0.0), 2] = True
        out[name] = (mesh, np.flatnonzero(fixed.ravel()))
    return out


@pytest.mark.parametrize("single", [False, True])
def test_a_mechanism_is_singular_not_a_huge_displacement(single):
    """Every mechanism is refused with ValueError (which the gate reports as the structure
    check's failure, "no model"), in both precisions; SuperLU, for comparison, returns
    displacements of 1e12 mm or more on them."""
    for name, (mesh, fixed) in _mechanisms().items():
        k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
        loads = np.random.default_rng(2).normal(size=(k.shape[0], 3))
        with pytest.raises(ValueError, match="singular|positive definite"):
            fem.solve(k, loads, fixed_dofs=fixed, nodes_mm=mesh.nodes_mm, single_precision=single)
        assert np.abs(fem.solve(k, loads, fixed_dofs=fixed)).max() > 1e6, name


HINGED_SEEDS = (38, 52, 62, 103, 134)
"""Seeds of `_random_model` (cells of any size: with `CELL_EDGES_MM`'s few sizes every
hinged model met a negative pivot) whose pieces held through one face each (`_supports` by shared
nodes, no partial supports) leave a piece hinged by an edge or a corner: singular (smallest
eigenvalue 1e-18 of the largest or less). Without `frontal.PIVOT_FLOOR` the Cholesky returned
3e12-5e13 mm on 38, 62, 103 and 134 (a tiny positive pivot) and refused 52 (a negative one)."""


def _eigen_share(kff: sp.spmatrix) -> float:
    """Smallest over largest eigenvalue of the symmetric `kff` (shift-invert, shifted by 1e-9
    of the largest so that the shifted matrix is regular)."""
    top = spla.eigsh(kff, k=1, which="LA", return_eigenvectors=False)[0]
    shift = 1e-9 * top
    low = spla.eigsh(kff + shift * sp.identity(kff.shape[0]), k=1, sigma=0, which="LM")[0][0]
    return float((low - shift) / top)


@pytest.mark.parametrize("seed", HINGED_SEEDS)
def test_a_random_hinged_model_is_singular_in_both_precisions(seed):
    rng = np.random.default_rng(seed)
    mesh = _random_model(rng, edges_mm=None)
    k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
    fixed = _supports(mesh, rng, shared_nodes=1, partial=0.0)
    loads = rng.normal(size=(k.shape[0], 3))
    free = np.setdiff1d(np.arange(k.shape[0]), fixed)
    assert _eigen_share(k[free][:, free]) < 1e-15
    for single in (False, True):
        with pytest.raises(ValueError, match="singular|positive definite"):
            fem.solve(k, loads, fixed_dofs=fixed, nodes_mm=mesh.nodes_mm, single_precision=single)


def test_random_voxel_models_solve_as_scipys_lu():
    """`RANDOM_MODELS` seeded random models (`_random_model`: holes, fills, rigid regions, a
    bonded second part with nodes of its own at the first's coordinates; `_supports`: a face
    of each piece held, 5 % of the dofs held alone), half of them factored in float32: the
    displacements equal scipy's sparse LU to `SOLVE_RTOL`, the held dofs are exactly zero,
    and each case's residual is within float64's backward error (LAPACK dsposv's test, as
    `refine` stops on)."""
    rng = np.random.default_rng(20261216)
    eps = np.finfo(float).eps
    for t in range(RANDOM_MODELS):
        mesh = _random_model(rng)
        k = fem.stiffness(mesh, E_PLA_MPA, NU_PLA)
        fixed = _supports(mesh, rng, shared_nodes=4)
        loads = rng.normal(size=(k.shape[0], 2))
        u = fem.solve(k, loads, fixed_dofs=fixed, nodes_mm=mesh.nodes_mm, single_precision=t % 2)
        free = np.setdiff1d(np.arange(k.shape[0]), fixed)
        kff = k[free][:, free].tocsc()
        lu = spla.splu(kff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})  # fmt: skip
        ref = lu.solve(loads[free])
        assert np.abs(u[free] - ref).max() <= SOLVE_RTOL * np.abs(ref).max(), t
        assert not u[fixed].any(), t
        residual = np.abs(loads[free] - kff @ u[free]).max(axis=0)
        bound = abs(kff).sum(axis=1).max() * eps * np.sqrt(len(free))
        assert np.all(residual <= bound * np.abs(u[free]).max(axis=0)), t


class _ThreadProbe:
    """Loads that note the BLAS libraries' thread counts when the solve reads them."""

    def __init__(self, values: np.ndarray):
        self.values, self.seen = values, []

    def __array__(self, dtype=None, copy=None):
        self.seen.append(
            {lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"}
        )
        return np.asarray(self.values, dtype)


def test_the_factor_and_its_solve_run_one_blas_thread_and_restore_the_count():
    """Inside the solve the loaded BLAS libraries run `BLAS_THREADS` thread (OpenBLAS's own
    threads only wait on a busy machine: `adapter.structure.threads`); after it, and after a
    refused factor, as many as before."""
    mesh, free, k = _box_model((4, 3, 2))
    kff = k[free][:, free]
    x = mesh.nodes_mm[free // 3, 0]
    groups = [np.flatnonzero(x < 2), np.flatnonzero(x > 2), np.flatnonzero(x == 2)]
    with threadpool_limits(2, user_api="blas"):
        before = {lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"}
        chol = frontal.FrontalCholesky(kff, groups, np.array([2, 2, -1]))
        probe = _ThreadProbe(np.ones(len(free)))
        chol.solve(probe)
        assert probe.seen and all(s == {threads.BLAS_THREADS} for s in probe.seen)
        with pytest.raises(ValueError):
            frontal.FrontalCholesky(kff, groups, np.array([-1, -1, -1]))
        after = {lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"}
    assert before == after == {2}


def test_a_dissection_of_points_off_the_grid_is_refused_not_wrong():
    """Nodes moved off their grid planes (coordinates not rounded): the cuts no longer
    separate, and the factor refuses the tree rather than factor the wrong matrix."""
    mesh, free, k = _box_model((8, 6, 4))
    moved = mesh.nodes_mm + np.random.default_rng(4).normal(scale=1e-6, size=mesh.nodes_mm.shape)
    with pytest.raises(ValueError, match="not an elimination tree"):
        fem.frontal_factor(k, free, moved)


def test_the_huge_page_switch_is_found_in_numpy_1_and_2_and_missing_is_none():
    """numpy 2 keeps it in `_core.multiarray`, numpy 1.26 (pyproject allows it) in
    `core.multiarray`; a numpy without it gives None (the FE then runs unchanged)."""

    def switch(on: bool) -> bool:
        return not on

    def module(**parts) -> SimpleNamespace:
        return SimpleNamespace(**parts)

    two = module(_core=module(multiarray=module(_set_madvise_hugepage=switch)))
    one = module(core=module(multiarray=module(_set_madvise_hugepage=switch)))
    assert memory.hugepage_switch(two) is switch
    assert memory.hugepage_switch(one) is switch
    assert memory.hugepage_switch(module(_core=module(multiarray=module()))) is None
    assert memory.hugepage_switch(module()) is None
    assert memory.hugepage_switch(np) is not None  # this numpy has it


@pytest.mark.parametrize("shape", [(1, 1, 1), (2, 2, 2), (1, 1, 60), (30, 1, 1)])
@pytest.mark.parametrize("single", [False, True])
def test_tiny_single_front_and_elongated_models_solve_as_scipys_lu(shape, single):
    """One element (12 free unknowns), a box of one front (under `LEAF_NODES`), and a bar one
    cell across (a cut every few cells, its fronts a chain; slender, so float32 may not
    refine): the factor equals scipy's LU."""
    mesh, free, k = _box_model(shape)
    loads = np.random.default_rng(6).normal(size=(k.shape[0], 2))
    chol = fem.frontal_factor(k, free, mesh.nodes_mm, np.float32 if single else np.float64)
    if len(mesh.nodes_mm) <= frontal.LEAF_NODES:
        assert len(chol.fronts) == 1
    u = chol.solve(loads)
    kff = k[free][:, free].tocsc()
    ref = spla.splu(kff).solve(loads[free])
    assert np.abs(u[free] - ref).max() <= SOLVE_RTOL * np.abs(ref).max()
