"""The common view of two virtual cameras: d_min by exact geometry.

Stereo frame (`stereo_frame`): origin O at the midpoint of the two virtual centres; w, the mean
viewing direction, is the normalised sum of the two virtual optical axes; e, the direction of the
subject's segment, is the vector from virtual camera 1 to virtual camera 0 projected perpendicular
to w (for the paper's rig, the phone's normal z: a standing subject's height lies along the
baseline); k = w x e is across the figure plane (the plane through O spanned by w and e).

The subject is a segment of length h parallel to e whose centre is at O + d w + s e + r k. The
distance d is measured along w from O (the paper's d_min is from the virtual cameras; for the
paper's symmetric rig both virtual centres lie on the plane d = 0). Each view is convex (an
intersection of half-spaces n . p + c >= 0), so the segment is inside it iff both endpoints are:
every row gives a linear condition on (d, s, r). "Centred" fixes s = r = 0 and needs only the
largest lower bound on d; "free" lets the subject move in s and r (a 3-variable LP, solved
exactly by enumerating vertices). d_min is infinite when no distance works.

Everything is vectorised over leading batch axes where noted; lengths in mm.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from itertools import combinations

import numpy as np

from analysis.vectors import unit_and_norm

_A_EPS = 1e-12


def stereo_frame(c0, c1, axis0, axis1, subject_direction=None):
    """(O, w, e, k, ok) for virtual centres c0, c1 and virtual axes axis0, axis1 (..., 3).

    `subject_direction` (3,), if given, replaces the baseline c0 - c1 as the direction that is
    projected perpendicular to w to give e (for example the phone's normal). ok is False where
    w or e is undefined (axes opposite, or the cameras one behind the other along w); there the
    returned vectors are meaningless."""
    c0, c1 = np.asarray(c0, float), np.asarray(c1, float)
    o = (c0 + c1) / 2
    w, wn = unit_and_norm(np.asarray(axis0, float) + np.asarray(axis1, float))
    b = c0 - c1
    if subject_direction is not None:
        sd = np.asarray(subject_direction, float)
        b = np.broadcast_to(sd / np.linalg.norm(sd), b.shape)
        # Keep e's sign so that virtual camera 0 sits on its + side, as with the baseline.
        b = b * np.where(np.sum(b * (c0 - c1), axis=-1, keepdims=True) < 0, -1.0, 1.0)
    e, en = unit_and_norm(b - np.sum(b * w, axis=-1, keepdims=True) * w)
    k = np.cross(w, e)
    ok = (wn > 1e-9) & (en > 1e-9 * np.maximum(1.0, np.linalg.norm(b, axis=-1)))
    return o, w, e, k, ok


def segment_rows(halfspaces, o, w, e, k, h_mm):
    """Linear conditions on (d, s, r) for both endpoints of the subject segment.

    halfspaces (..., V, R, 4); o, w, e, k (..., 3). Returns coefficients (a, b, c, f) each of
    shape (..., V, R, 2): a d + b s + c r + f >= 0, last axis the endpoint (-h/2, +h/2)."""
    n, c0 = halfspaces[..., :3], halfspaces[..., 3]

    def dot(x):
        return np.einsum("...vri,...i->...vr", n, x)

    a, b, c = dot(w), dot(e), dot(k)
    base = dot(o) + c0
    tau = np.array([-0.5, 0.5]) * h_mm
    f = base[..., None] + b[..., None] * tau
    rep = np.ones(2)
    return a[..., None] * rep, b[..., None] * rep, c[..., None] * rep, f


@dataclass(frozen=True)
class CentredBatch:
    """Centred d_min for a batch. d_mm is +inf where infeasible. `row` is the flat index
    (view, row, endpoint) of the binding lower bound (-1: d >= 0 binds); for infeasible entries,
    `row` is the row that can never hold (`never` True) or the binding lower bound, and
    `upper_row` the upper bound it conflicts with."""

    d_mm: np.ndarray
    row: np.ndarray
    upper_row: np.ndarray
    never: np.ndarray
    d_lower_mm: np.ndarray
    d_upper_mm: np.ndarray


def centred_dmin(a, f, tol_mm: float = 1e-7) -> CentredBatch:
    """Smallest d >= 0 with a d + f >= 0 for every row. a, f (..., V, R, 2)."""
    shape = a.shape[:-3]
    a = a.reshape(*shape, -1)
    f = f.reshape(*shape, -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = -f / a
    pos, neg = a > _A_EPS, a < -_A_EPS
    lower = np.where(pos, bound, -np.inf)
    upper = np.where(neg, bound, np.inf)
    never_rows = ~pos & ~neg & (f < -tol_mm)
    d_lo = np.max(lower, axis=-1)
    # Ties (a symmetric rig binds in both views) go to the first row, whatever the rounding.
    lo_row = np.argmax(lower >= d_lo[..., None] - tol_mm, axis=-1)
    lo_row = np.where(d_lo > 0, lo_row, -1)
    d_lo = np.maximum(d_lo, 0.0)
    up_row = np.argmin(upper, axis=-1)
    d_hi = np.take_along_axis(upper, up_row[..., None], -1)[..., 0]
    never = np.any(never_rows, axis=-1)
    ok = ~never & (d_lo <= d_hi + tol_mm)
    row = np.where(never, np.argmax(never_rows, axis=-1), lo_row)
    return CentredBatch(
        np.where(ok, d_lo, np.inf), row, np.where(ok, -1, up_row), never, d_lo, d_hi
    )


@lru_cache(maxsize=16)
def _combos(n: int, k: int) -> np.ndarray:
    return np.array(list(combinations(range(n), k)))


def free_dmin(a, b, c, f, tol_mm: float = 1e-6) -> tuple[float, float, float, list[int]]:
    """Smallest d >= 0 over free offsets (s, r) with a d + b s + c r + f >= 0 for every row
    (one rig: arrays (V, R, 2)). Returns (d, s, r, tight flat row indices; -1 is d >= 0), or
    (inf, nan, nan, []) if no placement fits. The optimum of this bounded LP is a vertex, so
    every vertex (3 tight rows) is solved by Cramer's rule and the feasible one with least d
    is kept."""
    m = np.stack([a.ravel(), b.ravel(), c.ravel()], axis=1)
    rhs = -f.ravel()
    m = np.vstack([m, [1.0, 0.0, 0.0]])
    rhs = np.append(rhs, 0.0)
    idx = _combos(len(m), 3)
    r0, r1, r2 = m[idx[:, 0]], m[idx[:, 1]], m[idx[:, 2]]
    c12, c20, c01 = np.cross(r1, r2), np.cross(r2, r0), np.cross(r0, r1)
    det = np.einsum("ij,ij->i", r0, c12)
    good = np.abs(det) > 1e-12
    idx, det = idx[good], det[good]
    r = rhs[idx]
    # Cramer's rule with the rows' cross products: x = sum_i rhs_i (r_j x r_k) / det.
    sol = (r[:, :1] * c12[good] + r[:, 1:2] * c20[good] + r[:, 2:] * c01[good]) / det[:, None]
    slack = sol @ m.T - rhs
    feasible = np.all(slack >= -tol_mm, axis=1)
    if not np.any(feasible):
        return float("inf"), float("nan"), float("nan"), []
    d = float(np.min(sol[feasible, 0]))
    # The optimal face is often an edge (e.g. any sideways offset works at d_min); report the
    # mean of its vertices, a point inside it, rather than an arbitrary far corner.
    fixed = rhs - m[:, 0] * (d + tol_mm)
    pairs = _combos(len(m), 2)
    m2 = m[:, 1:][pairs]
    det2 = m2[:, 0, 0] * m2[:, 1, 1] - m2[:, 0, 1] * m2[:, 1, 0]
    keep = np.abs(det2) > 1e-12
    m2, det2, r2 = m2[keep], det2[keep], fixed[pairs[keep]]
    s_v = (r2[:, 0] * m2[:, 1, 1] - m2[:, 0, 1] * r2[:, 1]) / det2
    r_v = (m2[:, 0, 0] * r2[:, 1] - r2[:, 0] * m2[:, 1, 0]) / det2
    pts = np.stack([s_v, r_v], axis=1)
    ok = np.all(pts @ m[:, 1:].T - fixed >= -10 * tol_mm, axis=1)
    best = int(np.argmin(sol[feasible, 0]))
    s, rr = pts[ok].mean(axis=0) if np.any(ok) else sol[feasible][best, 1:]
    slack = m @ np.array([d, s, rr]) - rhs
    tight = np.nonzero(np.abs(slack) <= 1e-9 * max(1.0, abs(d)) + 10 * tol_mm)[0]
    n_rows = len(m) - 1
    return d, float(s), float(rr), [int(t) if t < n_rows else -1 for t in tight]
