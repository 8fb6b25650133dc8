"""Design search, vectorised: the optics of many mirror layouts (beta, b_m, one stock size l_m)
at once, each mirror cut to the clear aperture its pocket leaves, at the design b_m and at both
ends of every slider travel asked for, scored by an objective under the user's targets.

Pure numpy. The caller (`adapter.design_search`) supplies the pocket's openings (from the
adapter's own `mirror_openings`) and checks the buildability of the layouts it picks with the
adapter's sizing rules; this module only knows the optics. Lengths mm, angles degrees, d_min in
m, the depth error in m per pixel of disparity.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from analysis.batch import evaluate_layouts
from analysis.layout import FOLD, folded_mirror2phone
from analysis.rig import CameraPose, Occluder

Objective = Literal["d_min", "depth_error"]


@dataclass(frozen=True)
class Aperture:
    """What bounds a mirror's clear aperture (mm): the glass's half side and, per in-plane axis
    of the mirror frame (u, v), the half size of the pocket's opening and its height above the
    reflecting plane (`adapter.optics.MirrorOpenings.bounds()`)."""

    glass_half_mm: float
    u_half_mm: float
    u_height_mm: float
    v_half_mm: float
    v_height_mm: float


def clear_spans(rel_u, rel_v, rel_n, ap: Aperture) -> tuple[np.ndarray, np.ndarray]:
    """((N, 4) spans (u0, u1, v0, v1), (N,) True where clear) of the reflecting plane that a
    camera at (rel_u, rel_v, rel_n) in the mirror frame sees past the openings: the same
    intervals as `adapter.optics.clear_aperture`, for arrays (tested against it)."""
    rel_n = np.asarray(rel_n, float)
    ok = rel_n > 0
    out = []
    for c, a, h in ((rel_u, ap.u_half_mm, ap.u_height_mm), (rel_v, ap.v_half_mm, ap.v_height_mm)):
        c = np.asarray(c, float)
        with np.errstate(divide="ignore", invalid="ignore"):
            k = np.where(ok, h / np.where(ok, rel_n, 1.0), np.inf)
            ok = ok & (k < 1)
            k = np.where(ok, k, 0.0)
            lo = np.maximum.reduce(
                [np.full_like(c, -ap.glass_half_mm), (-a - k * c) / (1 - k), (-a + k * c) / (1 + k)]
            )
            hi = np.minimum.reduce(
                [np.full_like(c, ap.glass_half_mm), (a - k * c) / (1 - k), (a + k * c) / (1 + k)]
            )
        ok = ok & (hi > lo)
        out += [lo, hi]
    return np.stack(out, axis=-1), ok


@dataclass(frozen=True)
class Scene:
    """The cameras and what the model needs besides the mirrors (see `analysis.rig.Rig`)."""

    cameras: tuple[CameraPose, CameraPose]
    subject_height_m: float
    subject_direction: np.ndarray | None = None
    occluders: tuple[tuple[Occluder, ...], tuple[Occluder, ...]] = ((), ())
    fold: np.ndarray = field(default_factory=lambda: FOLD)


@dataclass(frozen=True)
class Optics:
    """Arrays (N,): d_min (m, inf where never or no clear aperture), baseline (mm), the common
    %FOV at d_min and the binding half-space row (see `analysis.batch.BatchResult`)."""

    d_min_m: np.ndarray
    baseline_mm: np.ndarray
    common_fov_pct: np.ndarray
    row: np.ndarray


def evaluate(scene: Scene, angle_deg, distance_mm, side_mm: float, ap: Aperture) -> Optics:
    """The full model for layouts (angle_deg, distance_mm arrays) of one stock size, each
    mirror cut to its clear aperture."""
    a, d = np.broadcast_arrays(
        np.atleast_1d(np.asarray(angle_deg, float)), np.atleast_1d(np.asarray(distance_mm, float))
    )
    spans, oks = [], np.ones(len(a), bool)
    for cam in scene.cameras:
        m2p = folded_mirror2phone(cam.centre_mm, cam.axis, a, d, scene.fold)
        rel = cam.centre_mm - m2p[:, :3, 3]
        comps = [np.einsum("ij,ij->i", rel, m2p[:, :3, i]) for i in range(3)]
        sp, ok = clear_spans(comps[0], comps[1], comps[2], ap)
        half = side_mm / 2
        spans.append(np.where(ok[:, None], sp, np.array([-half, half, -half, half])))
        oks &= ok
    r = evaluate_layouts(
        scene.cameras,
        scene.subject_height_m,
        a,
        d,
        np.full_like(a, side_mm),
        scene.fold,
        scene.subject_direction,
        scene.occluders,
        tuple(spans),
    )
    d_min = np.where(oks, r.d_min_m, np.inf)
    return Optics(d_min, r.baseline_mm, np.where(oks, r.common_fov_pct, 0.0), r.row)


def depth_error_m_per_px(working_distance_m: float, focal_px: float, baseline_mm) -> np.ndarray:
    """Depth change per pixel of disparity at the working distance Z: dZ = Z^2 / (f B), f in
    px, B in m (the stereo formula Z = f B / disparity differentiated)."""
    b_m = np.asarray(baseline_mm, float) / 1000.0
    with np.errstate(divide="ignore"):
        return np.where(b_m > 0, working_distance_m**2 / (focal_px * b_m), np.inf)


@dataclass(frozen=True)
class Goal:
    """What a layout must meet and what it minimises.

    Targets (at the design b_m): d_min <= `max_d_min_m` (and <= the working distance for the
    depth objective: the subject must fit there), baseline and common FOV at least their
    minimum. Travel: the largest of `travels_mm` (tried in that order) at whose both ends the
    subject still fits and d_min grows by at most `max_end_growth_pct`."""

    objective: Objective
    max_d_min_m: float
    min_baseline_mm: float
    min_common_fov_pct: float
    working_distance_m: float
    focal_px: float
    travels_mm: tuple[float, ...]
    max_end_growth_pct: float


@dataclass(frozen=True)
class Grid:
    """Layouts of one stock size and their numbers (arrays (N,), travels (N, T) per
    `goal.travels_mm`). `score` is the objective (inf where the optics miss a target or no
    travel is allowed); `travel_index` the first allowed travel (-1 if none)."""

    side_mm: float
    angle_deg: np.ndarray
    distance_mm: np.ndarray
    d_min_m: np.ndarray
    baseline_mm: np.ndarray
    common_fov_pct: np.ndarray
    row: np.ndarray
    depth_error_m_per_px: np.ndarray
    meets_targets: np.ndarray
    travel_ok: np.ndarray
    end_d_min_m: np.ndarray  # (N, T): the worse end's d_min at each travel
    score: np.ndarray
    at_offsets_m: np.ndarray  # (N, 1 + 2T): d_min at 0, -t1, +t1, -t2, +t2, ...

    def d_min_by_offset(self, i: int, j: int, travel_mm: float) -> dict[float, float | None]:
        """{0: d_min, -travel: ..., +travel: ...} of layout `i` at travel index `j` (None
        where never)."""
        row = self.at_offsets_m[i]
        vals = (row[0], row[1 + 2 * j], row[2 + 2 * j])
        return {
            off: (float(v) if np.isfinite(v) else None)
            for off, v in zip((0.0, -travel_mm, travel_mm), vals, strict=True)
        }

    def order(self) -> np.ndarray:
        """Indices of the scored layouts, best first (ties: larger baseline, then smaller
        b_m), excluding unscored ones."""
        idx = np.flatnonzero(np.isfinite(self.score))
        keys = (self.distance_mm[idx], -self.baseline_mm[idx], self.score[idx])
        return idx[np.lexsort(keys)]


def score_of(goal: Goal, d_min_m, baseline_mm, depth_error):
    return np.asarray(d_min_m if goal.objective == "d_min" else depth_error, float)


def grid(scene: Scene, angles_deg, distances_mm, side_mm: float, ap: Aperture, goal: Goal) -> Grid:
    """Every (angle, distance) pair of the two axes, at offset 0 and at +/- each travel. The
    model runs once per distinct (angle, b_m + offset): on a distance axis whose step divides
    the travels, the ends are other rows of the same evaluation."""
    ga, gd = (x.ravel() for x in np.meshgrid(angles_deg, distances_mm, indexing="ij"))
    offsets = [0.0] + [s * t for t in goal.travels_mm for s in (-1.0, 1.0)]
    all_a = np.concatenate([ga] * len(offsets))
    all_d = np.concatenate([gd + o for o in offsets])
    # one integer key per (angle, distance) on a micro-unit lattice: a 1-D unique is fast
    keys = np.round(all_a * 1e6).astype(np.int64) * 10**9 + np.round(all_d * 1e6).astype(np.int64)
    _, first_of, inverse = np.unique(keys, return_index=True, return_inverse=True)
    res = evaluate(scene, all_a[first_of], all_d[first_of], side_mm, ap)
    n = len(ga)
    dm = res.d_min_m[inverse.reshape(-1)].reshape(len(offsets), n)
    first = inverse.reshape(-1)[:n]
    d0 = dm[0]
    base = res.baseline_mm[first]
    fov = res.common_fov_pct[first]
    depth = depth_error_m_per_px(goal.working_distance_m, goal.focal_px, base)
    meets = (
        np.isfinite(d0)
        & (d0 <= goal.max_d_min_m)
        & (base >= goal.min_baseline_mm)
        & (fov >= goal.min_common_fov_pct)
    )
    if goal.objective == "depth_error":
        meets &= d0 <= goal.working_distance_m
    ends = np.maximum(dm[1::2], dm[2::2]).T if goal.travels_mm else np.zeros((n, 0))
    limit = (1 + goal.max_end_growth_pct / 100) * d0
    travel_ok = np.isfinite(ends) & (ends <= limit[:, None])
    score = np.where(meets & travel_ok.any(axis=1), score_of(goal, d0, base, depth), np.inf)
    return Grid(
        float(side_mm),
        ga,
        gd,
        d0,
        base,
        fov,
        res.row[first],
        depth,
        meets,
        travel_ok,
        ends,
        score,
        dm.T.copy(),
    )


def axis(lo: float, hi: float, step: float) -> np.ndarray:
    """lo, lo + step, ... up to hi, on the multiples of `step` (so neighbouring grids share
    points)."""
    k0, k1 = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
    return np.round(np.arange(k0, k1 + 1) * step, 6)


def pareto_front(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the points no other point beats in both x and y (smaller is better), sorted
    by x."""
    idx = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    idx = idx[np.lexsort((y[idx], x[idx]))]
    out, best = [], np.inf
    for i in idx:
        if y[i] < best:
            out.append(i)
            best = y[i]
    return np.array(out, int)


def sensitivity(
    cameras: tuple[CameraPose, CameraPose],
    subject_height_m: float,
    angle_deg: float,
    distance_mm: float,
    side_mm: float,
    fold=FOLD,
    subject_direction=None,
    occluders=((), ()),
    aperture: Aperture | None = None,
) -> dict:
    """How d_min (m) and the baseline (mm) move with beta and b_m around a layout, from one set
    of evaluations: the values at -1/+1 deg and -1/+1 mm (and at +/-0.1, the printing
    resolution), the one-sided rates computed from exactly those values, and whether the
    binding bound differs at a neighbour (a kink). With `aperture`, the mirrors are cut to
    their clear apertures. Infinite values become None."""
    scene = Scene(cameras, subject_height_m, subject_direction, occluders, fold)
    ap = aperture or Aperture(side_mm / 2, side_mm / 2, 0.0, side_mm / 2, 0.0)
    steps = (-1.0, -0.1, 0.0, 0.1, 1.0)
    pa = np.array([angle_deg + s for s in steps] + [angle_deg] * 5)
    pd = np.array([distance_mm] * 5 + [distance_mm + s for s in steps])
    r = evaluate(scene, pa, pd, side_mm, ap)

    def fin(x):
        return float(x) if np.isfinite(x) else None

    d0, b0, row0 = r.d_min_m[2], float(r.baseline_mm[2]), int(r.row[2])
    out: dict = {"d_min_m": fin(d0), "baseline_mm": b0}
    for k, (name, unit) in enumerate((("angle", "deg"), ("distance", "mm"))):
        dm = r.d_min_m[5 * k : 5 * k + 5]
        bm = r.baseline_mm[5 * k : 5 * k + 5]
        rows = r.row[5 * k : 5 * k + 5]
        with np.errstate(invalid="ignore"):
            below, above = (d0 - dm[1]) / 0.1, (dm[3] - d0) / 0.1
        out[name] = {
            f"d_min_m_per_{unit}_below": fin(below),
            f"d_min_m_per_{unit}_above": fin(above),
            f"d_min_m_at_minus_1{unit}": fin(dm[0]),
            f"d_min_m_at_plus_1{unit}": fin(dm[4]),
            f"d_min_m_at_minus_0.1{unit}": fin(dm[1]),
            f"d_min_m_at_plus_0.1{unit}": fin(dm[3]),
            f"baseline_mm_at_minus_1{unit}": float(bm[0]),
            f"baseline_mm_at_plus_1{unit}": float(bm[4]),
            f"baseline_mm_per_{unit}": float((bm[3] - bm[1]) / 0.2),
            "kink": bool(np.isfinite(d0) and any(int(x) != row0 for x in rows[[0, 1, 3, 4]])),
            "bound_changes_at": [steps[i] for i in (0, 1, 3, 4) if int(rows[i]) != row0],
        }
    return out


def beta_sweep(
    cameras: tuple[CameraPose, CameraPose],
    subject_height_m: float,
    distance_mm: float,
    side_mm: float,
    angles_deg,
    fold=FOLD,
    subject_direction=None,
    occluders=((), ()),
    aperture: Aperture | None = None,
) -> np.ndarray:
    """d_min (m, inf where never) over `angles_deg` at fixed b_m and l_m (whole squares, or
    cut to the clear aperture with `aperture`)."""
    a = np.asarray(angles_deg, float)
    if aperture is not None:
        scene = Scene(cameras, subject_height_m, subject_direction, occluders, fold)
        return evaluate(scene, a, np.full_like(a, distance_mm), side_mm, aperture).d_min_m
    return evaluate_layouts(
        cameras,
        subject_height_m,
        a,
        np.full_like(a, distance_mm),
        np.full_like(a, side_mm),
        fold,
        subject_direction,
        occluders,
    ).d_min_m


def sizes_or_fail(sizes_mm: Sequence[float]) -> list[float]:
    """The sorted distinct sizes; ValueError for an empty list."""
    if not sizes_mm:
        raise ValueError("no mirror sizes to search")
    return sorted({float(s) for s in sizes_mm})
