"""A sparse Cholesky factor for the voxel model's stiffness matrix: nested dissection on the
grid's node coordinates, then a multifrontal factor whose fronts are dense LAPACK blocks.

Why: SuperLU (scipy's only sparse direct solver) factors a symmetric positive definite matrix
as a general LU, twice the work and the memory of a Cholesky factor, with level-2 BLAS kernels;
its best ordering (minimum degree) knows nothing of the grid. On a voxel grid a plane of nodes
normal to an axis is an exact separator (an element spans two adjacent grid planes, so nodes on
either side of a plane share no element): cutting recursively along the plane with the fewest
nodes gives the nested-dissection order, near-optimal for 3D grids, and its separators are the
dense fronts of a multifrontal factor, so the work is level-3 BLAS (potrf, trsm, syrk) on a few
hundred blocks. Pure numpy/scipy (threadpoolctl keeps their BLAS to one thread: `threads`).

Frames and units: none (indices and matrix entries as given). Each front is a node set of the
dissection tree: its own unknowns (the pivots, contiguous in the order) and the later unknowns
its columns reach (the update rows, all in its ancestors' separators).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg.blas import dsyrk, dtrsm, ssyrk, strsm
from scipy.linalg.lapack import dpotrf, spotrf

from adapter.structure.threads import one_blas_thread

_KERNELS = {np.float64: (dpotrf, dtrsm, dsyrk), np.float32: (spotrf, strsm, ssyrk)}

LEAF_NODES = 64
"""A node set this small is not cut further (its front is dense: 192 unknowns at most, where a
cut would save less work than the Python overhead of two more fronts). The Mi A2's factor:
16, 32, 64, 128 nodes give 1799, 1081, 649, 377 fronts and 27, 28, 31, 37 M entries."""
MIN_SIDE_SHARE = 0.2
"""A cut plane leaves at least this share of the nodes on each side: the plane with the fewest
nodes among those is taken (a lopsided cut saves little work, a large separator costs its
cube). The Mi A2's factor: 0.1, 0.15, 0.2, 0.25, 0.3, 0.4 give 37, 34, 31, 33, 32, 44 M
entries (SuperLU's minimum-degree LU: 47.5 M in L and U)."""

SLICE_COST_ENTRIES = 400
"""A slice add's fixed cost in entries of a flat gather-add-scatter (about 2 us against 5 ns):
blocks of consecutive rows are added slice by slice where that is cheaper."""

REFINE_STEPS = 5
"""Most refinement steps of a single-precision factor before it is redone in double: each
step gains about three digits (the Mi A2: residual 3e-2, 4e-5, 5e-8, 9e-11), so double
precision's backward error takes three or four; more means the float32 factor is too poor."""

REFINE_MIN_GAIN = 10.0
"""A refinement step that shrinks the residual less than this many times means the float32
factor is too poor for the matrix (ill-conditioned): it is redone in float64 at once."""


PIVOT_FLOOR = 1e-12
"""A float64 pivot below this share of its unknown's diagonal entry means the matrix is
singular (a mechanism: a piece joined to the rest by an edge or a corner, or held in some
directions only): the Schur complement has lost all but round-off of the stiffness there.
A pivot's share is at least 1 / cond(A_s), so only a matrix whose solutions lost 12 of their
16 digits is refused (random voxel models with rigid regions and 5 % fills: 2e-7 at least;
hinged ones: 1e-14 at most). Without it a hinge comes out as a tiny positive pivot about
half the time: displacements of 1e8-1e13 mm, and no error."""


@dataclass(frozen=True)
class Dissection:
    """Nested-dissection tree over nodes: `groups[f]` the node ids of front f (a separator, or a
    leaf), in postorder (children before parents); `parent[f]` its parent front, -1 at a root."""

    groups: list[np.ndarray]
    parent: np.ndarray


def dissect(points: np.ndarray, leaf_nodes: int = LEAF_NODES) -> Dissection:
    """Nested dissection of nodes at `points` (n, 3) on a rectilinear grid (coordinates equal
    along a grid plane: round them before). Each cut is a plane of equal coordinate along one
    axis, chosen by `_cut`. Raises nothing; for points off a grid the cuts need not separate
    (an element across a cut), and `FrontalCholesky` then refuses the tree (ValueError)."""
    groups: list[np.ndarray] = []
    parent: list[int] = []

    def visit(idx: np.ndarray) -> int:
        cut = _cut(points[idx]) if len(idx) > leaf_nodes else None
        kids = []
        if cut is not None:
            axis, value = cut
            c = points[idx, axis]
            kids = [visit(idx[c < value]), visit(idx[c > value])]
            idx = idx[c == value]
        groups.append(idx)
        parent.append(-1)
        for k in kids:
            parent[k] = len(groups) - 1
        return len(groups) - 1

    visit(np.arange(len(points)))
    return Dissection(groups, np.array(parent))


def _cut(pts: np.ndarray) -> tuple[int, float] | None:
    """(axis, coordinate) of the plane with the fewest of `pts` among those leaving at least
    `MIN_SIDE_SHARE` of them on either side; None if no plane does."""
    best: tuple[int, int, float] | None = None
    least = MIN_SIDE_SHARE * len(pts)
    for axis in range(3):
        values, count = np.unique(pts[:, axis], return_counts=True)
        below = np.cumsum(count) - count
        above = len(pts) - below - count
        ok = (below >= least) & (above >= least)
        if not ok.any():
            continue
        i = int(np.argmin(np.where(ok, count, len(pts) + 1)))
        if best is None or count[i] < best[0]:
            best = (int(count[i]), axis, float(values[i]))
    return None if best is None else (best[1], best[2])


@dataclass
class _Front:
    start: int  # its pivots are start:stop of the order
    stop: int
    update: np.ndarray  # the later unknowns its columns reach, sorted
    entries: np.ndarray  # the matrix's lower entries in its columns: flat positions (F order)
    values: np.ndarray
    child_rows: list[tuple[int, np.ndarray]]  # (child, where the child's update rows land)
    l11: np.ndarray | None = None
    l21: np.ndarray | None = None


def _runs(rows: np.ndarray, split: int) -> np.ndarray:
    """(r, 3) the runs of consecutive values of sorted `rows`, also cut where the values reach
    `split`: start in `rows`, stop, and the first value."""
    cut = np.flatnonzero(np.diff(rows) != 1) + 1
    at = int(np.searchsorted(rows, split))
    lo = np.union1d(np.concatenate([[0], cut]), [at] if 0 < at < len(rows) else [])
    lo = lo.astype(np.int64)
    hi = np.concatenate([lo[1:], [len(rows)]])
    return np.stack([lo, hi, rows[lo]], axis=1)


def _extend_add(panel: np.ndarray, schur: np.ndarray, update: np.ndarray, rows: np.ndarray):
    """Add a child's update matrix, rows and columns `rows` of the front, to the front: columns
    before the pivot count m into `panel` (all rows), the rest into `schur` (rows and columns
    past m); the lower triangle at least. By blocks of consecutive rows where they are few (a
    slice add runs at memory speed), else by flat gather-add-scatters (a 2D `np.ix_` index is
    4-5 times slower than either)."""
    m = panel.shape[1]
    runs = _runs(rows, m)
    if len(runs) * (len(runs) + 1) // 2 * SLICE_COST_ENTRIES < len(rows) ** 2 // 2:
        for i, (i0, i1, ti) in enumerate(runs):
            for j0, j1, tj in runs[: i + 1]:
                if tj < m:
                    panel[ti : ti + i1 - i0, tj : tj + j1 - j0] += update[i0:i1, j0:j1]
                else:
                    schur[ti - m : ti - m + i1 - i0, tj - m : tj - m + j1 - j0] += update[
                        i0:i1, j0:j1
                    ]
        return
    k = int(np.searchsorted(rows, m))
    size = len(panel)
    # F order: entry (i, j) of a (rows, cols) array at i + j * rows
    flat = panel.ravel(order="F")
    flat[(rows[:, None] + rows[:k] * size).ravel(order="F")] += update[:, :k].ravel(order="F")
    late = rows[k:] - m
    flat = schur.ravel(order="F")
    flat[(late[:, None] + late * len(schur)).ravel(order="F")] += update[k:, k:].ravel(order="F")


def _check_pivots(l11: np.ndarray, diagonal: np.ndarray, start: int) -> None:
    """Raises ValueError if a pivot of the float64 factor `l11` (its unknowns' diagonal
    entries `diagonal`, the first the order's `start`) is below `PIVOT_FLOOR` of its entry."""
    share = np.diag(l11) ** 2 / diagonal
    low = int(np.argmin(share))
    if share[low] < PIVOT_FLOOR:
        raise ValueError(
            f"stiffness matrix is singular (pivot {start + low} keeps {share[low]:.1e} of its "
            "diagonal entry: a mechanism, a piece joined by an edge or a corner or held in some "
            "directions only)"
        )


class FrontalCholesky:
    """The Cholesky factor P' A_s P = L L' of the symmetric positive definite submatrix A_s of
    the sparse matrix `a` on the unknowns of `dof_groups` (the others, held, are left out),
    ordered front by front: `dof_groups[f]` the unknowns of front f of the tree `parent`
    (postorder). Only entries on or below the diagonal in that order are read. `dtype`
    float32 halves the factor's memory and time; `solve` refines its solutions to float64's
    accuracy, and a float32 factor that fails or does not refine is redone in float64. Raises
    ValueError if A_s is not positive definite (a piece held by nothing), if the tree is not
    an elimination tree of it (a front's columns reach an unknown in none of its ancestors: a
    root's reach none at all) or not in postorder, or if a group is empty or repeats an
    unknown."""

    @one_blas_thread()
    def __init__(
        self,
        a: sp.spmatrix,
        dof_groups: list[np.ndarray],
        parent: np.ndarray,
        dtype: type[np.floating] = np.float64,
    ):
        self.perm = np.concatenate(dof_groups).astype(np.int64)
        self.n = a.shape[0]
        if a.shape[1] != self.n or len(np.unique(self.perm)) != len(self.perm):
            raise ValueError(f"matrix {a.shape}: the groups must be distinct unknowns of it")
        if min(len(g) for g in dof_groups) == 0:
            raise ValueError("a front with no unknowns (an empty group)")
        ordered = sp.csr_matrix(a)[self.perm][:, self.perm].tocsc()
        ordered.sort_indices()
        self.ordered = ordered  # A_s in the factor's order (its matrix-vector products)
        self.diagonal = ordered.diagonal()  # the pivots' scale (`PIVOT_FLOOR`)
        self.fronts = self._symbolic(ordered, [len(g) for g in dof_groups], parent)
        self.dtype = dtype
        try:
            self._factor()
        except ValueError:
            if dtype == np.float64:
                raise
            # positive definite, but not to float32's precision: factor in double
            self.dtype = np.float64
            self._factor()

    @staticmethod
    def _symbolic(a: sp.csc_matrix, sizes: list[int], parent: np.ndarray) -> list[_Front]:
        """Each front's update rows (its columns' rows and its children's update rows, past its
        pivots) and where the matrix's entries (on or below the diagonal of the pivot block,
        and below it) and the children's updates land in it."""
        stops = np.cumsum(sizes)
        parent = np.asarray(parent, dtype=np.int64)
        if parent.shape != (len(sizes),) or np.any(
            (parent >= 0) & (parent <= np.arange(len(sizes)))
        ):
            raise ValueError("the dissection tree is not in postorder (a parent before its child)")
        if np.any(parent < -1) or np.any(parent >= len(sizes)):
            raise ValueError("the dissection tree names a parent front that does not exist")
        kids: list[list[int]] = [[] for _ in sizes]
        for f, p in enumerate(parent):
            if p >= 0:
                kids[p].append(f)
        fronts: list[_Front] = []
        for f, stop in enumerate(stops):
            start = int(stop - sizes[f])
            lo, hi = a.indptr[start], a.indptr[stop]
            rows = a.indices[lo:hi]
            cols = np.repeat(np.arange(sizes[f]), np.diff(a.indptr[start : stop + 1]))
            # the upper triangle's entries: the earlier columns' (their fronts had them)
            low = rows >= start
            rows, cols, values = rows[low], cols[low], a.data[lo:hi][low]
            reach = [rows[rows >= stop]] + [fronts[c].update for c in kids[f]]
            for c in kids[f]:
                if len(fronts[c].update) and fronts[c].update[0] < start:
                    raise ValueError("the dissection tree is not an elimination tree of the matrix")
            update = np.unique(np.concatenate(reach))
            update = update[update >= stop]
            if parent[f] < 0 and len(update):
                # a root's Schur complement would go nowhere: the later front would miss it
                raise ValueError("the dissection tree is not an elimination tree of the matrix")
            index = np.concatenate([np.arange(start, stop), update])
            size = len(index)
            # a child reaching none of its ancestors (a piece of its own) passes nothing up
            where = [(c, np.searchsorted(index, fronts[c].update)) for c in kids[f]]
            where = [(c, rows) for c, rows in where if len(rows)]
            entries = np.searchsorted(index, rows) + cols * size
            fronts.append(_Front(start, int(stop), update, entries, values, where))
        return fronts

    def _factor(self) -> None:
        """Each front in turn: assemble its columns and its children's updates, factor its
        pivot block, pass the Schur complement of its update rows up."""
        # the update matrices wait on a stack (postorder: a front's children's are on top when
        # it is assembled), so the memory is reused: fresh pages cost more than the copies
        potrf, trsm, syrk = _KERNELS[self.dtype]
        stack = np.empty(self._stack_entries(), self.dtype)
        top = 0
        pending: dict[int, tuple[int, int]] = {}  # front -> (offset on the stack, its size)
        for f, fr in enumerate(self.fronts):
            m, u = fr.stop - fr.start, len(fr.update)
            # the pivots' columns (every row), and the update rows' own block apart, so that
            # syrk updates it in place (F order, contiguous): above the stack's top
            panel = np.zeros((m + u, m), self.dtype, order="F")
            schur = stack[top : top + u * u].reshape((u, u), order="F")
            schur[...] = 0.0
            panel.ravel(order="F")[fr.entries] = fr.values
            base = top
            for c, rows in fr.child_rows:
                at, uc = pending.pop(c)
                base = min(base, at)
                child = stack[at : at + uc * uc].reshape((uc, uc), order="F")
                _extend_add(panel, schur, child, rows)
            l11, info = potrf(panel[:m], lower=1, clean=1, overwrite_a=1)
            if info != 0:
                raise ValueError(
                    f"stiffness matrix is not positive definite (pivot {fr.start + info})"
                )
            if self.dtype == np.float64:
                _check_pivots(l11, self.diagonal[fr.start : fr.stop], fr.start)
            fr.l11 = l11
            if u:
                fr.l21 = trsm(1.0, l11, panel[m:], side=1, lower=1, trans_a=1)
                schur = syrk(-1.0, fr.l21, beta=1.0, c=schur, lower=1, overwrite_c=1)
                # down over the children's, which are spent (numpy copes with the overlap)
                stack[base : base + u * u] = schur.ravel(order="F")
                pending[f] = (base, u)
            top = base + u * u

    def _stack_entries(self) -> int:
        """The most entries the update stack of `_factor` holds at once (a front's own update
        matrix above its children's)."""
        top, most = 0, 0
        held: dict[int, tuple[int, int]] = {}
        for f, fr in enumerate(self.fronts):
            u2 = len(fr.update) ** 2
            most = max(most, top + u2)
            base = min([top] + [held.pop(c)[0] for c, _ in fr.child_rows])
            if u2:
                held[f] = (base, u2)
            top = base + u2
        return most

    @one_blas_thread()
    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with A_s x = b for b (n,) or (n, cases) over all of the matrix's n unknowns, in
        float64 (x is zero on the unknowns left out). A float32 factor's solution is refined
        (`refine`) to float64's backward error, or the factor redone in float64 if that
        fails. Raises ValueError if A_s is not positive definite."""
        rhs = np.asarray(b, float)[self.perm].reshape(len(self.perm), -1)
        x = self.sweep(rhs)
        if self.dtype != np.float64:
            refined = self.refine(rhs, x)
            if refined is None:
                self.dtype = np.float64
                self._factor()
                refined = self.sweep(rhs)
            x = refined
        out = np.zeros((self.n, x.shape[1]))
        out[self.perm] = x
        return out.reshape((self.n, *np.shape(b)[1:]))

    def refine(self, b: np.ndarray, x: np.ndarray) -> np.ndarray | None:
        """Iterative refinement of x for A_s x = b (the factor's order): residuals in float64,
        corrections by the factor, until each case's residual is within float64's backward
        error, |r|_inf <= |x|_inf |A_s|_inf eps sqrt(n) (LAPACK's dsposv criterion); None if
        that takes more than `REFINE_STEPS` steps."""
        a = self.ordered
        a_inf = float(abs(a).sum(axis=1).max())
        bound = a_inf * np.finfo(float).eps * np.sqrt(a.shape[0])
        last = np.inf
        for _ in range(REFINE_STEPS + 1):
            r = b - a @ x
            size = np.abs(r).max(axis=0)
            if np.all(size <= bound * np.abs(x).max(axis=0)):
                return x
            worst = float((size / np.maximum(np.abs(b).max(axis=0), 1e-300)).max())
            if worst > last / REFINE_MIN_GAIN:
                return None  # stalled: the float32 factor is too poor for this matrix
            last = worst
            x = x + self.sweep(r)
        return None

    def sweep(self, b: np.ndarray) -> np.ndarray:
        """x with A_s x = b for b (n_s, cases) in the factor's order, in the factor's precision
        (returned as float64): the forward and the backward substitution, front by front."""
        _, trsm, _ = _KERNELS[self.dtype]
        x = np.asarray(b, self.dtype).copy(order="F")
        for fr in self.fronts:
            y = trsm(1.0, fr.l11, x[fr.start : fr.stop], lower=1)
            x[fr.start : fr.stop] = y
            if fr.l21 is not None:
                x[fr.update] -= fr.l21 @ y
        for fr in reversed(self.fronts):
            rhs = x[fr.start : fr.stop]
            if fr.l21 is not None:
                rhs = rhs - fr.l21.T @ x[fr.update]
            x[fr.start : fr.stop] = trsm(1.0, fr.l11, rhs, lower=1, trans_a=1)
        return x.astype(float)

    @property
    def nnz(self) -> int:
        """Entries of L (the pivot blocks' lower triangles and the update blocks)."""
        return sum(
            (fr.stop - fr.start) * (fr.stop - fr.start + 1) // 2
            + (fr.stop - fr.start) * len(fr.update)
            for fr in self.fronts
        )
