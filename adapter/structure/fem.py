"""Linear elasticity on a rectilinear voxel mesh: element matrices per distinct cell size,
scattered with numpy, a sparse direct solve (a Cholesky factor in nested-dissection order,
`adapter.structure.frontal`; SuperLU as the reference), element stresses. Pure numpy/scipy
(no CAD).

Element: the 8-node box with Wilson-Taylor incompatible modes (three bubble modes 1 - xi^2 per
displacement component, condensed out). Plain trilinear boxes lock in bending (a wall one or two
cells thick comes out several times too stiff); with the incompatible modes a box represents
pure bending exactly, so a cantilever one cell thick is within 2 % of beam theory
(tests/test_structure_fem.py). On boxes the element passes the patch test. Units: mm, N, MPa.

Node order of an element: corners (0,0,0) (1,0,0) (1,1,0) (0,1,0) (0,0,1) (1,0,1) (1,1,1)
(0,1,1) in cell steps; dof = 3 * node + component.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from adapter.structure import frontal
from adapter.structure.memory import small_pages

CORNERS = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
)
_GAUSS = np.array([-1.0, 1.0]) / np.sqrt(3.0)


def elasticity_matrix(e_mpa: float, nu: float) -> np.ndarray:
    """6x6 isotropic C (Voigt order xx, yy, zz, yz, xz, xy; engineering shear strains)."""
    lam = e_mpa * nu / ((1 + nu) * (1 - 2 * nu))
    mu = e_mpa / (2 * (1 + nu))
    c = np.zeros((6, 6))
    c[:3, :3] = lam
    c[np.arange(3), np.arange(3)] += 2 * mu
    c[np.arange(3, 6), np.arange(3, 6)] = mu
    return c


def _b_matrix(grads: np.ndarray) -> np.ndarray:
    """6 x (3 n) strain-displacement matrix from shape-function gradients (n, 3)."""
    n = len(grads)
    b = np.zeros((6, 3 * n))
    for a in range(n):
        gx, gy, gz = grads[a]
        b[0, 3 * a], b[1, 3 * a + 1], b[2, 3 * a + 2] = gx, gy, gz
        b[3, 3 * a + 1], b[3, 3 * a + 2] = gz, gy
        b[4, 3 * a], b[4, 3 * a + 2] = gz, gx
        b[5, 3 * a], b[5, 3 * a + 1] = gy, gx
    return b


def _natural_b(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per axis a, the part of B (nodal and bubble) from d/dxi_a at natural point xi: (3, 6, 24)
    and (3, 6, 9). Physical B = sum_a (2 / h_a) of them."""
    s = 2 * CORNERS - 1.0
    f = 1 + s * xi
    d = np.empty((8, 3))
    d[:, 0] = s[:, 0] * f[:, 1] * f[:, 2]
    d[:, 1] = f[:, 0] * s[:, 1] * f[:, 2]
    d[:, 2] = f[:, 0] * f[:, 1] * s[:, 2]
    d *= 0.125
    bq, ba = np.zeros((3, 6, 24)), np.zeros((3, 6, 9))
    for a in range(3):
        g = np.zeros((8, 3))
        g[:, a] = d[:, a]
        bq[a] = _b_matrix(g)
        gb = np.zeros((3, 3))
        gb[a, a] = -2 * xi[a]
        ba[a] = _b_matrix(gb)
    return bq, ba


@lru_cache(maxsize=4)
def _integrals(e_mpa: float, nu: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sum over the 2x2x2 Gauss points of Bq_a' C Bq_b, Bq_a' C Ba_b, Ba_a' C Ba_b per axis
    pair (a, b): (3, 3, 24, 24), (3, 3, 24, 9), (3, 3, 9, 9)."""
    c = elasticity_matrix(e_mpa, nu)
    qq, qa, aa = np.zeros((3, 3, 24, 24)), np.zeros((3, 3, 24, 9)), np.zeros((3, 3, 9, 9))
    for x in _GAUSS:
        for y in _GAUSS:
            for z in _GAUSS:
                bq, ba = _natural_b(np.array([x, y, z]))
                qq += np.einsum("aji,jk,bkl->abil", bq, c, bq)
                qa += np.einsum("aji,jk,bkl->abil", bq, c, ba)
                aa += np.einsum("aji,jk,bkl->abil", ba, c, ba)
    return qq, qa, aa


def element_matrices(
    sizes_mm: np.ndarray, e_mpa: float, nu: float, incompatible: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """For boxes of edges `sizes_mm` (t, 3): stiffness (t, 24, 24) in N/mm and the strain
    matrices at the eight corners (t, 8, 6, 24), read-only. `incompatible=False` gives the
    plain trilinear element (what scikit-fem's ElementHex1 assembles). The last sizes' are
    kept: the stiffness, the stresses and the energies of one model ask for the same."""
    h = np.ascontiguousarray(sizes_mm, float)
    return _element_matrices(h.tobytes(), len(h), e_mpa, nu, incompatible)


@lru_cache(maxsize=1)
def _element_matrices(
    key: bytes, t: int, e_mpa: float, nu: float, incompatible: bool
) -> tuple[np.ndarray, np.ndarray]:
    """`element_matrices` for the sizes whose float64 bytes are `key` (t of them)."""
    k, strain = _compute_element_matrices(
        np.frombuffer(key, float).reshape(t, 3), e_mpa, nu, incompatible
    )
    k.flags.writeable = False
    strain.flags.writeable = False
    return k, strain


def _compute_element_matrices(
    h: np.ndarray, e_mpa: float, nu: float, incompatible: bool
) -> tuple[np.ndarray, np.ndarray]:
    qq, qa, aa = _integrals(e_mpa, nu)
    vol = h.prod(axis=1)
    # Jacobian determinant vol / 8 times (2 / h_a)(2 / h_b)
    coef = vol[:, None, None] / 2 / (h[:, :, None] * h[:, None, :])
    k = np.einsum("tab,abij->tij", coef, qq)
    inv_h = 2 / h  # (t, 3)
    corner_q, corner_a = zip(*(_natural_b(xi) for xi in 2 * CORNERS - 1.0), strict=True)
    cq = np.einsum("ta,paij->tpij", inv_h, np.array(corner_q))  # (t, 8, 6, 24)
    if not incompatible:
        return k, cq
    kqa = np.einsum("tab,abij->tij", coef, qa)
    kaa = np.einsum("tab,abij->tij", coef, aa)
    modes = -np.linalg.solve(kaa, np.transpose(kqa, (0, 2, 1)))  # (t, 9, 24)
    k = k + kqa @ modes
    ca = np.einsum("ta,paij->tpij", inv_h, np.array(corner_a))  # (t, 8, 6, 9)
    strain = cq + np.einsum("tpij,tjk->tpik", ca, modes)
    return (k + np.transpose(k, (0, 2, 1))) / 2, strain


@dataclass(frozen=True)
class VoxelMesh:
    """Box elements on a rectilinear grid: `nodes_mm` (n, 3), `elements` (m, 8) node ids in
    `CORNERS` order, `scale` (m,) the filled share of each cell (stiffness and mass scale with
    it), `kind` (m,) an index into `sizes_mm` (t, 3), the distinct cell edge lengths."""

    nodes_mm: np.ndarray
    elements: np.ndarray
    scale: np.ndarray
    kind: np.ndarray
    sizes_mm: np.ndarray

    def element_centres_mm(self) -> np.ndarray:
        return self.nodes_mm[self.elements].mean(axis=1)

    def volumes_mm3(self) -> np.ndarray:
        """Material volume of each element (cell volume times fill)."""
        return self.sizes_mm[self.kind].prod(axis=1) * self.scale

    def subset(self, keep: np.ndarray) -> VoxelMesh:
        return VoxelMesh(
            self.nodes_mm, self.elements[keep], self.scale[keep], self.kind[keep], self.sizes_mm
        )


def connected_to(mesh: VoxelMesh, fixed_nodes: np.ndarray) -> np.ndarray:
    """Boolean per element: joined to a fixed node through shared nodes."""
    m, n = len(mesh.elements), len(mesh.nodes_mm)
    rows = np.repeat(np.arange(m), 8)
    graph = sp.coo_matrix((np.ones(8 * m), (rows, m + mesh.elements.ravel())), (m + n, m + n))
    _, label = connected_components(graph, directed=False)
    held = np.unique(label[m + np.asarray(fixed_nodes, dtype=np.int64)])
    return np.isin(label[:m], held)


def _dofs(mesh: VoxelMesh) -> np.ndarray:
    return (3 * mesh.elements[:, :, None] + np.arange(3)).reshape(-1, 24)


@small_pages()
def stiffness(mesh: VoxelMesh, e_mpa: float, nu: float) -> sp.csr_matrix:
    """Global stiffness (3 n x 3 n, N/mm), assembled by node pairs: each element adds a 3x3
    block to each of its 64 (node, node) pairs, summed per pair and laid out as a
    block-sparse matrix (`stiffness_by_entries` is the plain scatter it equals). The sums run
    per corner a: elements with distinct nodes at corner a share none of their pairs from it,
    so each corner is one fancy-indexed add of (elements x 8, 9), 10 MB reused, where one
    scatter of all 576 entries an element would write 200 MB of fresh memory
    (`_distinct_layers`: the elements of one cell, where parts overlap and are bonded, in
    turn)."""
    ke, _ = element_matrices(mesh.sizes_mm, e_mpa, nu)
    n = len(mesh.nodes_mm)
    el = mesh.elements.astype(np.int64)
    pairs, where = np.unique((el[:, :, None] * n + el[:, None, :]).ravel(), return_inverse=True)
    where = where.reshape(-1, 8, 8)
    # (kind, 24, 24) -> (kind, corner a, corner b, 3 x 3): dof 3 * node + component
    blocks = np.ascontiguousarray(ke.reshape(-1, 8, 3, 8, 3).transpose(0, 1, 3, 2, 4))
    blocks = blocks.reshape(len(ke), 8, 8, 9)
    summed = np.zeros((len(pairs), 9))
    for a in range(8):
        for layer in _distinct_layers(el[:, a]):
            # distinct nodes at corner a, and an element's eight nodes are distinct: the
            # layer's 8 pairs an element from corner a are all distinct pairs
            add = mesh.scale[layer, None, None] * blocks[mesh.kind[layer], a]  # (m, 8, 9)
            summed[where[layer, a].ravel()] += add.reshape(-1, 9)
    row, col = np.divmod(pairs, n)
    indptr = np.searchsorted(row, np.arange(n + 1))
    k = sp.bsr_matrix((summed.reshape(-1, 3, 3), col, indptr), shape=(3 * n, 3 * n))
    return k.tocsr()


def _distinct_layers(ids: np.ndarray) -> list[np.ndarray]:
    """Element indices in groups within each of which `ids` (one node per element) are
    distinct: the first element of each id, then the second, ..."""
    order = np.argsort(ids, kind="stable")
    sorted_ids = ids[order]
    start = np.flatnonzero(np.r_[True, sorted_ids[1:] != sorted_ids[:-1]])
    rank = np.arange(len(ids)) - np.repeat(start, np.diff(np.r_[start, len(ids)]))
    return [order[rank == r] for r in range(int(rank.max(initial=-1)) + 1)]


def stiffness_by_entries(mesh: VoxelMesh, e_mpa: float, nu: float) -> sp.csr_matrix:
    """`stiffness` by scattering each element's 576 entries (slower; kept as its reference)."""
    ke, _ = element_matrices(mesh.sizes_mm, e_mpa, nu)
    dofs = _dofs(mesh)
    rows = np.repeat(dofs, 24, axis=1).ravel()
    cols = np.tile(dofs, (1, 24)).ravel()
    data = (mesh.scale[:, None, None] * ke[mesh.kind]).ravel()
    n = 3 * len(mesh.nodes_mm)
    return sp.csr_matrix((data, (rows, cols)), shape=(n, n))


def rigid_body_modes(nodes_mm: np.ndarray) -> np.ndarray:
    """(3 n, 6): the three translations and three small rotations of the nodes (the near null
    space a smoothed-aggregation multigrid needs for elasticity)."""
    n = len(nodes_mm)
    r = nodes_mm - nodes_mm.mean(axis=0)
    b = np.zeros((n, 3, 6))
    for a in range(3):
        b[:, a, a] = 1.0
    x, y, z = r.T
    b[:, 1, 3], b[:, 2, 3] = -z, y
    b[:, 0, 4], b[:, 2, 4] = z, -x
    b[:, 0, 5], b[:, 1, 5] = -y, x
    return b.reshape(3 * n, 6)


@small_pages()
def solve(
    k: sp.csr_matrix,
    loads: np.ndarray,
    fixed_nodes: np.ndarray | None = None,
    fixed_dofs: np.ndarray | None = None,
    nodes_mm: np.ndarray | None = None,
    single_precision: bool = False,
) -> np.ndarray:
    """Displacements (3 n, cases) for loads (3 n, cases) with every dof of `fixed_nodes` and
    each of `fixed_dofs` (3 * node + component) held at zero. With the nodes' coordinates
    `nodes_mm` (n, 3) on a rectilinear grid, a sparse Cholesky factor in nested-dissection
    order (`adapter.structure.frontal`, about a third of SuperLU's time); without them one
    sparse LU (SuperLU, the reference). `single_precision` factors in float32 and refines the
    solutions to float64's backward error (a float64 factor where that fails): for a
    well-conditioned model, 0.1-0.4 s less a phone. Raises ValueError if the free part is
    singular (a piece held by nothing; with the nodes also a mechanism, a piece hinged by an
    edge or a corner or held in some directions only: `frontal.PIVOT_FLOOR`)."""
    free = _free_dofs(k.shape[0], fixed_nodes, fixed_dofs)
    if nodes_mm is None:
        u = np.zeros((k.shape[0], loads.shape[1]))
        u[free] = _superlu(k[free][:, free].tocsc()).solve(np.ascontiguousarray(loads[free]))
    else:
        dtype = np.float32 if single_precision else np.float64
        u = frontal_factor(k, free, nodes_mm, dtype).solve(loads)
    if not np.all(np.isfinite(u)):
        raise ValueError("stiffness matrix is singular: the solve gave non-finite values")
    return u


def _free_dofs(n: int, fixed_nodes: np.ndarray | None, fixed_dofs: np.ndarray | None) -> np.ndarray:
    """The dofs (of `n`) held by neither `fixed_nodes` (all three) nor `fixed_dofs`."""
    fixed = np.zeros(n, bool)
    if fixed_nodes is not None:
        nodes = np.asarray(fixed_nodes, dtype=np.int64)
        fixed[(3 * nodes[:, None] + np.arange(3)).ravel()] = True
    if fixed_dofs is not None:
        fixed[np.asarray(fixed_dofs, dtype=np.int64)] = True
    return np.flatnonzero(~fixed)


def _superlu(kff: sp.csc_matrix) -> spla.SuperLU:
    """SuperLU in its symmetric mode (the matrix is symmetric positive definite, so no
    pivoting is needed), minimum-degree ordering. Raises ValueError if it is singular."""
    try:
        return spla.splu(
            kff,
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.0,
            options={"SymmetricMode": True},
        )
    except RuntimeError as exc:
        raise ValueError(f"stiffness matrix is singular: {exc}") from exc


def frontal_factor(
    k: sp.spmatrix,
    free: np.ndarray,
    nodes_mm: np.ndarray,
    dtype: type[np.floating] = np.float64,
) -> frontal.FrontalCholesky:
    """The Cholesky factor of the stiffness `k` on the dofs `free` (3 * node + component) in
    the nested-dissection order of the nodes `nodes_mm` (exactly equal coordinates along a grid
    plane, as `Grid` gives them): a node's free dofs stay together; `dtype` the factor's
    precision. Raises ValueError if that part of `k` is not positive definite."""
    free = np.asarray(free, dtype=np.int64)
    node = free // 3
    used, node_of = np.unique(node, return_inverse=True)
    tree = frontal.dissect(np.asarray(nodes_mm, float)[used])
    by_node = np.argsort(node_of, kind="stable")
    first = np.searchsorted(node_of[by_node], np.arange(len(used) + 1))
    # the free dofs of each front's nodes, node by node
    counts = first[1:] - first[:-1]
    groups = []
    for g in tree.groups:
        starts = first[g]
        take = np.repeat(starts - np.cumsum(counts[g]) + counts[g], counts[g])
        groups.append(free[by_node[take + np.arange(counts[g].sum())]])
    return frontal.FrontalCholesky(k, groups, tree.parent, dtype)


@small_pages()
def von_mises_mpa(mesh: VoxelMesh, u: np.ndarray, e_mpa: float, nu: float) -> np.ndarray:
    """Von Mises stress (MPa) per element and load case, (m, cases): the largest of its eight
    corners (a wall one cell thick bends about its centre, where the stress is zero; the
    bubble modes give the linear stress through it). An element bends at constant curvature,
    so along a beam it carries its centre's moment: the peak at a clamped root reads the moment
    half a cell out (4 % low for a 40 mm cantilever in 3 mm cells). The material's stress, not
    scaled by the fill."""
    _, strain = element_matrices(mesh.sizes_mm, e_mpa, nu)
    stress = np.einsum("ij,tpjk->tpik", elasticity_matrix(e_mpa, nu), strain).reshape(-1, 48, 24)
    ue = u[_dofs(mesh)]  # (m, 24, cases)
    out = np.empty((len(mesh.elements), u.shape[1]))
    for sel in _chunks(len(mesh.elements)):
        s = stress[mesh.kind[sel]] @ ue[sel]  # (chunk, 8 corners x 6, cases)
        xx, yy, zz, yz, xz, xy = np.moveaxis(s.reshape(len(s), 8, 6, -1), 2, 0)
        vm = 0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3 * (xy**2 + yz**2 + xz**2)
        out[sel] = np.sqrt(vm.max(axis=1))
    return out


def _chunks(m: int, size: int = 2048) -> list[slice]:
    """Slices of `size` elements: the per-element matrices are gathered a chunk at a time
    (all at once they would take about 10 KB per element)."""
    return [slice(i, min(i + size, m)) for i in range(0, m, size)]


@small_pages()
def strain_energy(mesh: VoxelMesh, u: np.ndarray, e_mpa: float, nu: float) -> np.ndarray:
    """Strain energy (N mm) per element and load case, (m, cases): u_e' K_e u_e / 2, scaled by
    the fill as the stiffness is. Summed over the elements it is half the work of the loads."""
    ke, _ = element_matrices(mesh.sizes_mm, e_mpa, nu)
    ue = u[_dofs(mesh)]  # (m, 24, cases)
    out = np.empty((len(mesh.elements), u.shape[1]))
    for sel in _chunks(len(mesh.elements)):
        ku = ke[mesh.kind[sel]] @ ue[sel]
        out[sel] = 0.5 * np.einsum("mic,mic->mc", ue[sel], ku) * mesh.scale[sel, None]
    return out


def rotation_fit(points_mm: np.ndarray, disp_mm: np.ndarray) -> np.ndarray:
    """Least-squares small rotation vector (rad) of a rigid motion u = t + w x (p - c) fitted to
    displacements (n, 3) of points (n, 3)."""
    r = points_mm - points_mm.mean(axis=0)
    d = disp_mm - disp_mm.mean(axis=0)
    # w x r = -[r]x w: stack the skew matrices of -r
    a = np.zeros((len(r), 3, 3))
    a[:, 0, 1], a[:, 0, 2] = r[:, 2], -r[:, 1]
    a[:, 1, 0], a[:, 1, 2] = -r[:, 2], r[:, 0]
    a[:, 2, 0], a[:, 2, 1] = r[:, 1], -r[:, 0]
    w, *_ = np.linalg.lstsq(a.reshape(-1, 3), d.reshape(-1), rcond=None)
    return w
