"""Pictures of the optics (matplotlib, Agg backend; imported only here, inside the functions).

Both pictures are drawn in the stereo frame of `analysis.common_view`: horizontal = distance along
the mean viewing direction w from the midpoint O of the virtual centres, vertical = along the
subject direction e. SVGs are reproducible (fixed hash salt, no date).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from analysis import paper
from analysis.common_view import stereo_frame
from analysis.layout_search import beta_sweep
from analysis.model import ModelResult
from analysis.rig import Rig
from analysis.views import rig_views

_SALT = "catadioptric-adapter"


class _Figures:
    """The two pyplot calls used here (`subplots`, `close`) on plain Agg figures: importing
    pyplot costs about 0.5 s (it sets up the GUI machinery) and a build draws these on every
    run. Figures made here are never registered with pyplot, so there is nothing to close."""

    @staticmethod
    def subplots(*args, figsize=None, **kw):
        from matplotlib.figure import Figure

        fig = Figure(figsize=figsize)
        return fig, fig.subplots(*args, **kw)

    @staticmethod
    def close(fig) -> None:
        del fig


def _pyplot() -> _Figures:
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = _SALT
    matplotlib.rcParams["svg.fonttype"] = "path"
    return _Figures()


FORMATS = ("svg", "png")
"""Files each picture is written as, by default."""


def _save(fig, stem: Path, formats: tuple[str, ...] = FORMATS) -> list[Path]:
    stem.parent.mkdir(parents=True, exist_ok=True)
    out = []
    meta_of = {"svg": {"Date": None}, "png": {"Software": None}}
    for ext, meta in ((f, meta_of[f]) for f in formats):
        path = stem.with_suffix("." + ext)
        fig.savefig(path, format=ext, metadata=meta, dpi=120)
        out.append(path)
    return out


def _clip2d(poly: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """Convex 2D polygon `poly` clipped by convex counter-clockwise polygon `clip`."""
    out = poly
    for i in range(len(clip)):
        a, b = clip[i], clip[(i + 1) % len(clip)]
        edge = b - a
        if len(out) == 0:
            break
        side = edge[0] * (out[:, 1] - a[1]) - edge[1] * (out[:, 0] - a[0])
        new = []
        for j in range(len(out)):
            k = (j + 1) % len(out)
            if side[j] >= 0:
                new.append(out[j])
            if (side[j] >= 0) != (side[k] >= 0):
                t = side[j] / (side[j] - side[k])
                new.append(out[j] + t * (out[k] - out[j]))
        out = np.array(new) if new else np.zeros((0, 2))
    return out


def _ccw(p: np.ndarray) -> np.ndarray:
    area = np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
    return p if area >= 0 else p[::-1]


def ray_diagram(
    rig: Rig,
    result: ModelResult,
    stem: Path,
    title: str = "",
    body_box_mm: tuple | None = None,
    formats: tuple[str, ...] = FORMATS,
) -> list[Path]:
    """Side view: phone (the box (min corner, max corner) if given), mirrors, real and virtual
    cameras, both views, their common region and a subject at d_min. Writes stem.<format>
    for each of `formats` (svg, png)."""
    plt = _pyplot()
    views = rig_views(rig)
    o, w, e, _, ok = stereo_frame(
        views[0].centre_mm, views[1].centre_mm, views[0].axis, views[1].axis
    )
    if not ok:
        w, e = views[0].axis, np.cross(views[0].axis, rig.cameras[0].image_y)

    def to2(p):
        p = np.atleast_2d(p) - o
        return np.stack([p @ w, p @ e], axis=1)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5.5), gridspec_kw={"width_ratios": [1, 1.4]})
    colours = ("tab:blue", "tab:orange")
    reach_m = (result.d_min_m or 4.0) * 1.3
    for ax, scale in ((ax1, 1.0), (ax2, 1000.0)):
        if body_box_mm is not None and ax is ax1:
            lo, hi = (np.asarray(x, float) for x in body_box_mm)
            corners = np.array(
                [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
            )
            pc = to2(corners)
            ax.fill(
                [pc[:, 0].min(), pc[:, 0].max(), pc[:, 0].max(), pc[:, 0].min()],
                [pc[:, 1].min(), pc[:, 1].min(), pc[:, 1].max(), pc[:, 1].max()],
                color="0.8",
                label="phone",
            )
        for i, (view, vr) in enumerate(zip(views, result.views, strict=True)):
            col = colours[i]
            mc = to2(view.mirror.corners_mm()) / scale
            ax.plot(mc[[0, 1, 2, 3, 0], 0], mc[[0, 1, 2, 3, 0], 1], color="k", lw=2)
            rc = to2(view.camera.centre_mm)[0] / scale
            vc = to2(view.centre_mm)[0] / scale
            ax.plot(*rc, "o", color=col, label=f"{view.name} camera" if ax is ax1 else None)
            ax.plot(
                *vc,
                "o",
                mfc="none",
                color=col,
                label=f"{view.name} virtual camera" if ax is ax1 else None,
            )
            if vr.inner_ray_deg is None or vr.outer_ray_deg is None:
                continue
            sigma = 1.0 if vc[1] >= 0 else -1.0
            reach = (150.0 if ax is ax1 else reach_m * 1000) / scale
            tri = [vc]
            for ang in (vr.inner_ray_deg, -vr.outer_ray_deg):
                phi = np.radians(ang)
                d2 = np.array([np.cos(phi), -sigma * np.sin(phi)])
                tri.append(vc + reach * d2)
                if ax is ax1:
                    # Where this boundary ray meets the mirror, and the real ray to it.
                    mm = to2(view.mirror.centre_mm)[0]
                    nn = to2(view.mirror.centre_mm + view.mirror.normal)[0] - mm
                    t = ((mm - vc) @ nn) / (d2 @ nn) if abs(d2 @ nn) > 1e-12 else None
                    if t is not None and t > 0:
                        hit = vc + t * d2
                        ax.plot(*np.array([rc, hit]).T, color=col, lw=0.8)
                        ax.plot(*np.array([vc, hit]).T, color=col, lw=0.6, ls=":")
            corners = np.array(tri)
            ax.fill(corners[:, 0], corners[:, 1], color=col, alpha=0.15)
        if ax is ax2:
            tris = []
            for view, vr in zip(views, result.views, strict=True):
                if vr.inner_ray_deg is None or vr.outer_ray_deg is None:
                    break
                vc = to2(view.centre_mm)[0] / 1000
                sigma = 1.0 if vc[1] >= 0 else -1.0
                pts = [vc]
                for ang in (vr.inner_ray_deg, -vr.outer_ray_deg):
                    phi = np.radians(ang)
                    pts.append(vc + reach_m * np.array([np.cos(phi), -sigma * np.sin(phi)]))
                tris.append(_ccw(np.array(pts)))
            if len(tris) == 2:
                common = _clip2d(tris[0], tris[1])
                if len(common):
                    ax.fill(
                        common[:, 0],
                        common[:, 1],
                        color="tab:green",
                        alpha=0.35,
                        label="common view",
                    )
            if result.d_min_m is not None:
                h = rig.subject_height_m
                ax.plot(
                    [result.d_min_m] * 2,
                    [-h / 2, h / 2],
                    color="tab:red",
                    lw=3,
                    label=f"subject {h:g} m at d_min {result.d_min_m:.2f} m",
                )
    ax1.set(
        xlabel="along the viewing direction (mm)",
        ylabel="along the subject (mm)",
        title="close-up",
        aspect="equal",
    )
    ax1.set_xlim(-90, 80)
    ax1.legend(fontsize=7, loc="lower right")
    ax2.set(
        xlabel="distance from the virtual cameras (m)",
        ylabel="along the subject (m)",
        title=result.d_min_bound
        and f"d_min set by: {result.d_min_bound}"
        or (result.d_min_reason or "")[:80],
    )
    ax2.set_xlim(-0.1, reach_m)
    if ax2.get_legend_handles_labels()[0]:
        ax2.legend(fontsize=7, loc="upper left")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    paths = _save(fig, stem, formats)
    plt.close(fig)
    return paths


def dmin_vs_beta(
    rig: Rig,
    angle_deg: float,
    distance_mm: float,
    side_mm: float,
    stem: Path,
    title: str = "",
    optimum: tuple[float, float, float] | None = None,
    angles_deg=None,
    subject_direction=None,
    formats: tuple[str, ...] = FORMATS,
) -> list[Path]:
    """d_min against beta at the design's b_m and l_m: the full model and the paper's closed
    form (with the model's baseline), the design and the best beta marked; `optimum`
    (beta, b_m, l_m) adds the optimizer's layout as a second curve; `subject_direction` as in
    `analysis.model.evaluate`. Writes stem.svg/.png."""
    from analysis.batch import evaluate_layouts

    plt = _pyplot()
    a = np.arange(40.0, 70.01, 0.1) if angles_deg is None else np.asarray(angles_deg, float)
    h = rig.subject_height_m
    fig, ax = plt.subplots(figsize=(8, 5))

    def curve(dist, side, label, style):
        d = beta_sweep(
            rig.cameras,
            h,
            dist,
            side,
            a,
            occluders=rig.occluders,
            subject_direction=subject_direction,
        )
        ax.plot(a, np.where(np.isfinite(d), d, np.nan), style, label=label)
        return d

    d = curve(distance_mm, side_mm, f"3D model, b_m {distance_mm:g} mm, l_m {side_mm:g} mm", "-")
    base = evaluate_layouts(
        rig.cameras, h, a, np.full_like(a, distance_mm), np.full_like(a, side_mm)
    ).baseline_mm
    cf = paper.d_min_m(side_mm, a, distance_mm, base, h)
    ax.plot(
        a,
        np.where(np.isfinite(cf) & (cf > 0), cf, np.nan),
        "--",
        color="0.4",
        label="paper's closed form (same baseline)",
    )
    here = float(
        beta_sweep(
            rig.cameras,
            h,
            distance_mm,
            side_mm,
            [angle_deg],
            occluders=rig.occluders,
            subject_direction=subject_direction,
        )[0]
    )
    if np.isfinite(here):
        ax.plot(angle_deg, here, "o", color="tab:red", label=f"design: {here:.2f} m")
    if np.any(np.isfinite(d)):
        i = int(np.argmin(d))
        ax.plot(
            a[i],
            d[i],
            "v",
            color="tab:green",
            label=f"best beta here: {a[i]:.1f} deg, {d[i]:.2f} m",
        )
    if optimum is not None:
        ob, od, os_ = optimum
        curve(od, os_, f"3D model, b_m {od:g} mm, l_m {os_:g} mm (optimum)", "-")
        best = float(
            beta_sweep(
                rig.cameras,
                h,
                od,
                os_,
                [ob],
                occluders=rig.occluders,
                subject_direction=subject_direction,
            )[0]
        )
        ax.plot(
            ob,
            best,
            "*",
            ms=12,
            color="tab:purple",
            label=f"optimizer: beta {ob:g} deg, {best:.2f} m",
        )
    finite = d[np.isfinite(d)]
    top = min(12.0, 2.5 * float(np.median(finite))) if len(finite) else 10.0
    ax.set(
        xlabel="mirror angle beta (deg)",
        ylabel="d_min (m)",
        ylim=(0, top),
        title=title or "d_min against beta",
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    paths = _save(fig, stem, formats)
    plt.close(fig)
    return paths
