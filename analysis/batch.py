"""The full model's d_min for many mirror layouts at once (vectorised numpy).

Same geometry as `analysis.views` and `analysis.common_view` (nine half-spaces per view, exact
centred d_min), over arrays of (beta, b_m, l_m) with both mirrors laid out by
`analysis.layout.folded_mirror2phone`. The optimizer screens thousands of candidates with it;
tests check it against `analysis.model.evaluate` one rig at a time.
Lengths mm, angles degrees; d_min in m (inf where the subject never fits).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analysis.common_view import centred_dmin, segment_rows, stereo_frame
from analysis.layout import FOLD, folded_mirror2phone
from analysis.rig import CameraPose, Occluder
from analysis.vectors import unit
from analysis.views import BASE_ROWS


@dataclass(frozen=True)
class BatchResult:
    """Arrays of shape (N,): d_min (m, inf if never), baseline (mm), the paper's common %FOV at
    d_min (the smaller of the two cameras; 0 where d_min is inf) and the binding row."""

    d_min_m: np.ndarray
    baseline_mm: np.ndarray
    common_fov_pct: np.ndarray
    row: np.ndarray


def layout_rows(
    cam: CameraPose,
    angle_deg,
    distance_mm,
    side_mm,
    fold=FOLD,
    occluders: tuple[Occluder, ...] = (),
    aperture_mm=None,
):
    """(rows (N, 9 + len(occluders), 4), virtual centre (N, 3), virtual axis (N, 3), mirror
    normal (N, 3), camera in front of its mirror (N,) bool) for square mirrors of side
    `side_mm`, or, with `aperture_mm` (N, 4) = (u0, u1, v0, v1), for the rectangle
    u0 <= u <= u1, v0 <= v <= v1 of each mirror's plane (mirror frame, mm from its centre):
    the clear aperture a pocket leaves."""
    m2p = folded_mirror2phone(cam.centre_mm, cam.axis, angle_deg, distance_mm, fold)
    u, v, n, m = m2p[:, :3, 0], m2p[:, :3, 1], m2p[:, :3, 2], m2p[:, :3, 3]
    c = cam.centre_mm
    if aperture_mm is None:
        half = np.asarray(side_mm, float)[:, None] / 2
        u0, u1, v0, v1 = -half, half, -half, half
    else:
        u0, u1, v0, v1 = (np.asarray(aperture_mm, float)[:, i, None] for i in range(4))
    cv = c - 2 * ((c - m) * n).sum(-1, keepdims=True) * n
    corners = np.stack(
        [m + u1 * u + v1 * v, m + u0 * u + v1 * v, m + u0 * u + v0 * v, m + u1 * u + v0 * v],
        axis=1,
    )
    rel = corners - cv[:, None]
    en = np.cross(rel, np.roll(rel, -1, axis=1))
    inside = m + (u0 + u1) / 2 * u + (v0 + v1) / 2 * v  # the aperture's centre
    flip = np.where(((inside - cv)[:, None] * en).sum(-1) >= 0, 1.0, -1.0)
    en = unit(en * flip[..., None])
    fr = cam.frustum_normals()
    fr_r = fr[None] - 2 * (fr[None] * n[:, None]).sum(-1)[..., None] * n[:, None]
    fr_r = unit(fr_r)
    normals = np.concatenate([en, fr_r, n[:, None]], axis=1)
    offs = -(normals[:, : BASE_ROWS - 1] * cv[:, None]).sum(-1)  # all but the mirror plane
    offs = np.concatenate([offs, -(n * m).sum(-1)[:, None]], axis=1)
    rows = np.concatenate([normals, offs[..., None]], axis=-1)
    if occluders:
        occ = []
        for o in occluders:
            on = np.cross(o.point_mm - cv, o.direction)
            norm = np.linalg.norm(on, axis=-1, keepdims=True)
            on = np.where(norm > 1e-12, on / np.where(norm > 1e-12, norm, 1), 0.0)
            on = np.where(((o.blocked_mm - cv) * on).sum(-1, keepdims=True) > 0, -on, on)
            oc = np.where(norm[:, 0] > 1e-12, -(on * cv).sum(-1), 1.0)
            occ.append(np.concatenate([on, oc[:, None]], axis=-1))
        rows = np.concatenate([rows, np.stack(occ, axis=1)], axis=1)
    ax = cam.axis - 2 * (cam.axis * n).sum(-1, keepdims=True) * n
    in_front = ((c - m) * n).sum(-1) > 1e-9
    return rows, cv, ax, n, in_front


def evaluate_layouts(
    cameras: tuple[CameraPose, CameraPose],
    subject_height_m: float,
    angle_deg,
    distance_mm,
    side_mm,
    fold=FOLD,
    subject_direction=None,
    occluders: tuple[tuple[Occluder, ...], tuple[Occluder, ...]] = ((), ()),
    apertures=(None, None),
) -> BatchResult:
    """d_min and friends for each layout (arrays broadcast to (N,)); both mirrors share beta,
    b_m and l_m, as in the profile's design.mirror. `subject_direction` as in
    `analysis.model.evaluate`; `occluders` as in `analysis.rig.Rig`; `apertures` per camera
    None (the whole square) or (N, 4) as `layout_rows`'s `aperture_mm`."""
    a, d, s = np.broadcast_arrays(
        np.atleast_1d(np.asarray(angle_deg, float)),
        np.atleast_1d(np.asarray(distance_mm, float)),
        np.atleast_1d(np.asarray(side_mm, float)),
    )
    per = [
        layout_rows(cam, a, d, s, fold, occ, ap)
        for cam, occ, ap in zip(cameras, occluders, apertures, strict=True)
    ]
    n_rows = max(p[0].shape[1] for p in per)
    pad = np.array([0.0, 0.0, 0.0, 1.0])
    rows = np.stack(
        [
            np.concatenate(
                [p[0], np.broadcast_to(pad, (len(a), n_rows - p[0].shape[1], 4))], axis=1
            )
            for p in per
        ],
        axis=1,
    )
    c0, c1 = per[0][1], per[1][1]
    o, w, e, k, ok = stereo_frame(c0, c1, per[0][2], per[1][2], subject_direction)
    h_mm = subject_height_m * 1000
    ca, _, _, cf = segment_rows(rows, o, w, e, k, h_mm)
    res = centred_dmin(ca, cf)
    good = ok & per[0][4] & per[1][4]
    d_m = np.where(good, res.d_mm / 1000, np.inf)
    tan_half = []
    for cam, p in zip(cameras, per, strict=True):
        back = e - 2 * (e * p[3]).sum(-1, keepdims=True) * p[3]
        use_h = np.abs(back @ cam.image_x) >= np.abs(back @ cam.image_y)
        tan_half.append(np.tan(np.radians(np.where(use_h, cam.hfov_deg, cam.vfov_deg)) / 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        pct = 100 * subject_height_m / (2 * d_m[None] * np.stack(tan_half))
    pct = np.where(np.isfinite(d_m) & (d_m > 0), pct.min(axis=0), 0.0)
    return BatchResult(d_m, np.linalg.norm(c0 - c1, axis=-1), pct, res.row)
