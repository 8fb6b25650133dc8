"""Design search: the mirror layout (beta, b_m, l_m from a stock list) with the smallest d_min
that meets the baseline and common-FOV targets and passes a buildability mask.

A vectorised grid over (beta, b_m) for every stock size, then local refinement around the best
seeds at the printing resolution (0.1 deg, 0.1 mm by default), all with the full model in
`analysis.batch`. The caller re-evaluates the winners one by one with `analysis.model` and
validates them against the profile's rules. Lengths mm, angles degrees, d_min in m.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

import numpy as np

from analysis.batch import evaluate_layouts
from analysis.layout import FOLD
from analysis.rig import CameraPose

Mask = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Candidate:
    """One mirror layout and its screened numbers."""

    angle_deg: float
    distance_mm: float
    side_mm: float
    d_min_m: float
    baseline_mm: float
    common_fov_pct: float

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class SearchSpace:
    """Ranges and the resolution of the answer (what a print can hold)."""

    angle_range_deg: tuple[float, float] = (30.0, 75.0)
    distance_range_mm: tuple[float, float] = (5.0, 80.0)
    coarse_angle_step_deg: float = 0.5
    coarse_distance_step_mm: float = 1.0
    angle_step_deg: float = 0.1
    distance_step_mm: float = 0.1


def _score(res, a, d, s, min_baseline_mm, min_common_fov_pct, mask):
    ok = (
        (res.baseline_mm >= min_baseline_mm)
        & (res.common_fov_pct >= min_common_fov_pct)
        & np.isfinite(res.d_min_m)
    )
    if mask is not None:
        ok &= mask(a, d, s)
    return np.where(ok, res.d_min_m, np.inf)


def search(
    cameras: tuple[CameraPose, CameraPose],
    subject_height_m: float,
    sizes_mm: Sequence[float],
    *,
    min_baseline_mm: float = 0.0,
    min_common_fov_pct: float = 0.0,
    mask: Mask | None = None,
    space: SearchSpace = SearchSpace(),
    fold=FOLD,
    seeds_per_size: int = 3,
    subject_direction=None,
    occluders=((), ()),
) -> list[Candidate]:
    """The best layout for each stock size that has a feasible one, best first. `mask(a, d, s)`
    returns True where a layout is buildable; `occluders` as in `analysis.rig.Rig`. Raises
    ValueError for an empty size list."""
    if not sizes_mm:
        raise ValueError("no mirror sizes to search")
    sp = space
    angles = np.arange(
        sp.angle_range_deg[0], sp.angle_range_deg[1] + 1e-9, sp.coarse_angle_step_deg
    )
    dists = np.arange(
        sp.distance_range_mm[0], sp.distance_range_mm[1] + 1e-9, sp.coarse_distance_step_mm
    )
    out: list[Candidate] = []

    def run(a, d, s):
        res = evaluate_layouts(
            cameras, subject_height_m, a, d, s, fold, subject_direction, occluders
        )
        return res, _score(res, a, d, s, min_baseline_mm, min_common_fov_pct, mask)

    for size in sizes_mm:
        a, d = (x.ravel() for x in np.meshgrid(angles, dists, indexing="ij"))
        s = np.full_like(a, float(size))
        _, score = run(a, d, s)
        order = np.argsort(score)[:seeds_per_size]
        best = None
        for i in order:
            if not np.isfinite(score[i]):
                break
            ca, cd = a[i], d[i]
            half_a, half_d = sp.coarse_angle_step_deg, sp.coarse_distance_step_mm
            for _ in range(8):
                la = np.arange(ca - half_a, ca + half_a + 1e-9, sp.angle_step_deg)
                ld = np.arange(cd - half_d, cd + half_d + 1e-9, sp.distance_step_mm)
                ga, gd = (x.ravel() for x in np.meshgrid(la, ld, indexing="ij"))
                ga = (
                    np.round(np.clip(ga, *sp.angle_range_deg) / sp.angle_step_deg)
                    * sp.angle_step_deg
                )
                gd = (
                    np.round(np.clip(gd, *sp.distance_range_mm) / sp.distance_step_mm)
                    * sp.distance_step_mm
                )
                gs = np.full_like(ga, float(size))
                res, sc = run(ga, gd, gs)
                j = int(np.argmin(sc))
                moved = (ga[j], gd[j]) != (ca, cd)
                ca, cd = ga[j], gd[j]
                if best is None or sc[j] < best.d_min_m:
                    best = Candidate(
                        round(float(ca), 6),
                        round(float(cd), 6),
                        float(size),
                        float(res.d_min_m[j]),
                        float(res.baseline_mm[j]),
                        float(res.common_fov_pct[j]),
                    )
                if not moved:
                    break
        if best is not None and np.isfinite(best.d_min_m):
            out.append(best)
    return sorted(out, key=lambda c: (c.d_min_m, -c.baseline_mm))


def sensitivity(
    cameras: tuple[CameraPose, CameraPose],
    subject_height_m: float,
    angle_deg: float,
    distance_mm: float,
    side_mm: float,
    fold=FOLD,
    subject_direction=None,
    occluders=((), ()),
) -> dict:
    """How d_min (m) and the baseline (mm) move with beta and b_m around a layout: one-sided
    differences over 0.1 deg / 0.1 mm below and above (per deg, per mm; they differ at a kink,
    where the binding bound changes, e.g. at an optimum), their mean, and the values at -1/+1
    deg and -1/+1 mm. Infinite values become None."""

    def at(a, d):
        r = evaluate_layouts(
            cameras, subject_height_m, a, d, side_mm, fold, subject_direction, occluders
        )
        return float(r.d_min_m[0]), float(r.baseline_mm[0])

    def fin(x):
        return float(x) if np.isfinite(x) else None

    d0, b0 = at(angle_deg, distance_mm)
    h = 0.1  # the printing resolution: an optimum's kink lies within one grid step
    out = {"d_min_m": fin(d0), "baseline_mm": b0}
    for name, da, dd, unit in (("angle", 1.0, 0.0, "deg"), ("distance", 0.0, 1.0, "mm")):
        dp, bp = at(angle_deg + h * da, distance_mm + h * dd)
        dm, bm = at(angle_deg - h * da, distance_mm - h * dd)
        d_lo, b_lo = at(angle_deg - da, distance_mm - dd)
        d_hi, b_hi = at(angle_deg + da, distance_mm + dd)
        with np.errstate(invalid="ignore"):
            below, above = (d0 - dm) / h, (dp - d0) / h
        kink = bool(
            np.isfinite(below)
            and np.isfinite(above)
            and abs(above - below) > 0.1 * max(abs(above), abs(below), 1e-9)
        )
        out[name] = {
            f"d_min_m_per_{unit}": fin((below + above) / 2),
            f"d_min_m_per_{unit}_below": fin(below),
            f"d_min_m_per_{unit}_above": fin(above),
            f"d_min_pct_per_{unit}": fin(100 * (below + above) / 2 / d0)
            if np.isfinite(d0)
            else None,
            "kink": kink,
            f"baseline_mm_per_{unit}": (bp - bm) / (2 * h),
            f"d_min_m_at_minus_1{unit}": fin(d_lo),
            f"d_min_m_at_plus_1{unit}": fin(d_hi),
            f"baseline_mm_at_minus_1{unit}": b_lo,
            f"baseline_mm_at_plus_1{unit}": b_hi,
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
) -> np.ndarray:
    """d_min (m, inf where never) over `angles_deg` at fixed b_m and l_m."""
    a = np.asarray(angles_deg, float)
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
