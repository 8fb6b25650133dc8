"""The 3D model of the two virtual cameras: every number `analyze` reports, for one rig.

`evaluate(rig)` never raises for an impossible layout: a camera behind its mirror, a mirror
outside the real view or views that never overlap come back with d_min None and a `reason` in
words. No NaN or infinity reaches `as_dict()`.

Conventions (see `analysis.common_view` for the stereo frame O, w, e, k):
- inner_ray_deg: angle of a view's inner boundary ray (the one toward the other camera) from
  w, positive toward the other camera (the paper's alpha_in); outer_ray_deg: angle of its outer
  boundary from w, positive away from the other camera. alpha_virtual = inner + outer. All in
  the figure plane (spanned by w and e through the virtual centre).
- d_min_m: from O along w, for a subject segment of the rig's height along e centred on the
  line O + d w ("centred"), and for the best placement ("free").
- d_min_bound, the kind of limit that sets d_min: "inner rays" / "outer rays" (a mirror edge
  on the side toward / away from the other camera), "side rays" (a mirror edge across the
  figure plane), "real FOV" (an edge of the real camera's frustum, reflected), "occluder" (an
  edge of the phone body), "mirror plane" (the subject would be behind a mirror) or "virtual
  cameras" (d >= 0). d_min_detail names the view, the edge, the side and the subject's end.
Lengths in mm unless named _m; angles in degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from analysis.common_view import centred_dmin, free_dmin, segment_rows, stereo_frame
from analysis.metrics import axis_angle_deg, depth_resolution, figure_plane_fov_deg
from analysis.reflection import householder
from analysis.rig import Rig, pair, vec3
from analysis.views import (
    BASE_ROWS,
    View,
    halfspace_rows,
    image_fill_fraction,
    rig_views,
    wedge_deg,
)


def _finite(x):
    """float(x) if finite, else None (JSON-ready)."""
    return float(x) if x is not None and np.isfinite(x) else None


@dataclass(frozen=True)
class ViewResult:
    """One view's numbers (degrees, percent)."""

    name: str
    usable: bool
    reason: str | None
    virtual_centre_mm: tuple[float, float, float]
    virtual_axis: tuple[float, float, float]
    flip_image_axis: str
    real_figure_plane_fov_deg: float
    alpha_virtual_deg: float | None
    inner_ray_deg: float | None
    outer_ray_deg: float | None
    inner_set_by: str | None
    outer_set_by: str | None
    across_deg: float | None
    image_fill_pct: float
    virtual_camera2phone: tuple[tuple[float, ...], ...] = ()
    """The proper virtual camera (4x4 rows: image x, image y, axis, centre as columns), valid
    after flipping each recorded image along `flip_image_axis`."""


@dataclass(frozen=True)
class ModelResult:
    """Every result of the 3D model for one rig (see the module docstring for conventions)."""

    views: tuple[ViewResult, ViewResult]
    baseline_mm: float
    axis_angle_deg: float
    subject_direction: tuple[float, float, float] | None
    d_min_m: float | None
    d_min_bound: str | None
    d_min_detail: str | None
    d_min_reason: str | None
    d_min_free_m: float | None
    d_min_free_offset_mm: tuple[float, float] | None
    d_min_free_bounds: tuple[str, ...]
    common_fov_pct: float | None
    focal_px: float
    dz_per_px_mm: dict[str, float | None] = field(default_factory=dict)
    segment_40cm_error_pct: float | None = None

    def as_dict(self) -> dict:
        """JSON-ready (tuples to lists, no NaN: None for undefined)."""

        def conv(x):
            if isinstance(x, tuple | list):
                return [conv(v) for v in x]
            if isinstance(x, dict):
                return {k: conv(v) for k, v in x.items()}
            if isinstance(x, ViewResult):
                return {k: conv(getattr(x, k)) for k in x.__dataclass_fields__}
            if isinstance(x, float | np.floating):
                return _finite(x)
            return x

        return {k: conv(getattr(self, k)) for k in self.__dataclass_fields__}


def stacked_rows(views) -> np.ndarray:
    """(2, R, 4): both views' rows, the shorter padded with rows that always hold."""
    n = max(len(v.halfspaces) for v in views)
    pad = np.array([0.0, 0.0, 0.0, 1.0])
    return np.stack(
        [np.vstack([v.halfspaces, np.tile(pad, (n - len(v.halfspaces), 1))]) for v in views]
    )


def row_bound(
    views: tuple[View, View], flat: int, e: np.ndarray, k: np.ndarray, o: np.ndarray
) -> tuple[str, str]:
    """(category, detail) of the flat row index (view, row, endpoint) of `segment_rows`."""
    if flat < 0:
        return "virtual cameras", "the subject must be in front of the virtual cameras"
    n_rows = max(len(v.halfspaces) for v in views)
    v, r = divmod(flat // 2, n_rows)
    view = views[v]
    label = view.labels[r]
    end = "top" if flat % 2 else "bottom"
    n = view.halfspaces[r, :3]
    sigma = 1.0 if (view.centre_mm - o) @ e >= 0 else -1.0
    if label.startswith("mirror plane"):
        cat = "mirror plane"
    else:
        side = "side rays"
        if abs(n @ e) >= abs(n @ k):
            side = "inner rays" if np.sign(n @ e) == sigma else "outer rays"
        cat = "real FOV" if label.startswith("real FOV") else "occluder" if r >= BASE_ROWS else side
        label = f"{label}, {side}"
    return cat, f"{view.name} view: {label} (subject's {end} end)"


def _view_result(view: View, w, e, o, fig_fov: float) -> ViewResult:
    sigma = 1.0 if (view.centre_mm - o) @ e >= 0 else -1.0
    toward = -sigma * e
    fig = wedge_deg(view, w, toward)
    across = wedge_deg(view, w, np.cross(w, e))
    common: dict[str, Any] = dict(
        name=view.name,
        virtual_centre_mm=vec3(view.centre_mm),
        virtual_axis=vec3(view.axis),
        flip_image_axis="x",
        real_figure_plane_fov_deg=fig_fov,
        image_fill_pct=100 * image_fill_fraction(view),
        virtual_camera2phone=tuple(tuple(float(x) for x in row) for row in view.virtual2phone),
    )
    if fig is None:
        reason = view.empty_reason or f"the {view.name} view misses the figure plane"
        return ViewResult(
            usable=view.empty_reason is None,
            reason=reason,
            alpha_virtual_deg=None,
            inner_ray_deg=None,
            outer_ray_deg=None,
            inner_set_by=None,
            outer_set_by=None,
            across_deg=None,
            **common,
        )
    lo, hi, lab_lo, lab_hi = fig
    return ViewResult(
        usable=True,
        reason=None,
        alpha_virtual_deg=hi - lo,
        inner_ray_deg=hi,
        outer_ray_deg=-lo,
        inner_set_by=lab_hi,
        outer_set_by=lab_lo,
        across_deg=None if across is None else across[1] - across[0],
        **common,
    )


def _infinite_reason(views, vr, batch, e, k, o) -> str:
    """Why no distance works, in words."""
    diverging = [v for v in vr if v.inner_ray_deg is not None and v.inner_ray_deg <= 0]
    if diverging:
        v = diverging[0]
        return (
            f"the views never overlap: the {v.name} view's inner ray turns "
            f"{-v.inner_ray_deg:.1f} deg away from the other camera (set by "
            f"{v.inner_set_by}), so the inner rays never cross"
        )
    flat = int(batch.row[()])
    if bool(batch.never[()]):
        _, detail = row_bound(views, flat, e, k, o)
        return f"the views never hold the subject at any distance: {detail} rules it out"
    _, lo = row_bound(views, flat, e, k, o)
    _, hi = row_bound(views, int(batch.upper_row[()]), e, k, o)
    upper = float(batch.d_upper_mm[()]) / 1000
    if upper <= 0:
        return f"the views never hold the subject together: {hi} excludes it at every distance"
    return (
        f"the views never hold the subject together: {lo} needs d >= "
        f"{float(batch.d_lower_mm[()]) / 1000:.3g} m, but {hi} loses it beyond "
        f"{upper:.3g} m (the outer rays converge before the inner rays cross)"
    )


def evaluate(rig: Rig, subject_direction=None) -> ModelResult:
    """The full model for one rig. Never raises for a bad layout (ValueError only for bad
    poses, from the rig's own checks). `subject_direction` (3,) optionally replaces the
    baseline as the direction of the subject's segment (projected perpendicular to w)."""
    views = rig_views(rig)
    c0, c1 = views[0].centre_mm, views[1].centre_mm
    baseline = float(np.linalg.norm(c0 - c1))
    angle = axis_angle_deg(views[0].axis, views[1].axis)
    o, w, e, k, ok = stereo_frame(c0, c1, views[0].axis, views[1].axis, subject_direction)
    f_px = min(c.focal_px for c in rig.cameras)
    h_mm = rig.subject_height_m * 1000
    fig_fovs = [figure_plane_fov_deg(v, e if ok else v.axis) for v in views]
    empty = [v.empty_reason for v in views if v.empty_reason]
    none: dict[str, Any] = dict(
        d_min_m=None,
        d_min_bound=None,
        d_min_detail=None,
        d_min_free_m=None,
        d_min_free_offset_mm=None,
        d_min_free_bounds=(),
        common_fov_pct=None,
        segment_40cm_error_pct=None,
    )
    if not ok:
        vr = pair(
            ViewResult(
                v.name,
                v.empty_reason is None,
                v.empty_reason,
                vec3(v.centre_mm),
                vec3(v.axis),
                "x",
                ff,
                None,
                None,
                None,
                None,
                None,
                None,
                100 * image_fill_fraction(v),
            )
            for v, ff in zip(views, fig_fovs, strict=True)
        )
        reason = (
            "the stereo frame is undefined: the virtual cameras look in opposite "
            "directions or lie one behind the other along the viewing direction"
        )
        return ModelResult(
            vr,
            baseline,
            angle,
            None,
            d_min_reason=reason,
            focal_px=f_px,
            dz_per_px_mm=depth_resolution(f_px, baseline, None),
            **none,
        )
    vr = pair(_view_result(v, w, e, o, ff) for v, ff in zip(views, fig_fovs, strict=True))
    direction = vec3(e)
    if empty:
        return ModelResult(
            vr,
            baseline,
            angle,
            direction,
            d_min_reason="; ".join(empty),
            focal_px=f_px,
            dz_per_px_mm=depth_resolution(f_px, baseline, None),
            **none,
        )
    hs = stacked_rows(views)
    a, b, c, f = segment_rows(hs, o, w, e, k, h_mm)
    batch = centred_dmin(a, f)
    d_mm = float(batch.d_mm)
    free_d, s_off, r_off, tight = free_dmin(a, b, c, f)
    n_rows = max(len(v.halfspaces) for v in views)

    def real_row(t: int) -> bool:  # padding rows always hold; never name them
        return t < 0 or (t // 2) % n_rows < len(views[t // 2 // n_rows].labels)

    free_bounds = tuple(sorted({row_bound(views, t, e, k, o)[1] for t in tight if real_row(t)}))
    if not np.isfinite(d_mm):
        reason = _infinite_reason(views, vr, batch, e, k, o)
        return ModelResult(
            vr,
            baseline,
            angle,
            direction,
            d_min_reason=reason,
            focal_px=f_px,
            dz_per_px_mm=depth_resolution(f_px, baseline, None),
            **{
                **none,
                "d_min_free_m": _finite(free_d / 1000),
                "d_min_free_offset_mm": None if not np.isfinite(free_d) else (s_off, r_off),
                "d_min_free_bounds": free_bounds,
            },
        )
    cat, detail = row_bound(views, int(batch.row), e, k, o)
    d_m = d_mm / 1000
    pct = (
        min(
            100 * rig.subject_height_m / (2 * d_m * math.tan(math.radians(ff) / 2))
            for ff in fig_fovs
        )
        if d_m > 0
        else None
    )
    dz = depth_resolution(f_px, baseline, d_m)
    seg = None if dz["d_min"] is None else 100 * dz["d_min"] / 400.0
    return ModelResult(
        vr,
        baseline,
        angle,
        direction,
        d_m,
        cat,
        detail,
        None,
        _finite(free_d / 1000),
        (s_off, r_off),
        free_bounds,
        pct,
        f_px,
        dz,
        seg,
    )


def d_min_only_m(rig: Rig, subject_direction=None) -> float:
    """Just the centred d_min (m, inf where the subject never fits), with the same half-spaces
    per view as `evaluate` (occluders included) but without the angles, the polygon or the
    LP: the optimizer's one-rig path."""
    rows, centres, axes = [], [], []
    for cam, mirror, occ in zip(rig.cameras, rig.mirrors, rig.occluders, strict=True):
        if (cam.centre_mm - mirror.centre_mm) @ mirror.normal <= 1e-9:
            return float("inf")
        r, cv = halfspace_rows(cam, mirror, occ)
        rows.append(r)
        centres.append(cv)
        axes.append(householder(mirror.normal) @ cam.axis)
    o, w, e, k, ok = stereo_frame(centres[0], centres[1], axes[0], axes[1], subject_direction)
    if not ok:
        return float("inf")
    n = max(len(r) for r in rows)
    rows = [np.vstack([r, np.tile([0.0, 0.0, 0.0, 1.0], (n - len(r), 1))]) for r in rows]
    a, _, _, f = segment_rows(np.stack(rows), o, w, e, k, rig.subject_height_m * 1000)
    return float(centred_dmin(a, f).d_mm) / 1000
