"""The optimizer's trade-off picture: d_min against the depth error per pixel of disparity (at
the working distance) for every layout that meets the targets, its Pareto front, the current
design and the candidates marked (matplotlib, Agg; the style of `analysis.plots`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from analysis.plots import _pyplot, _save

MAX_CLOUD_POINTS = 1500
"""At most this many of the layouts are drawn as the grey cloud."""


def pareto(
    d_min_m: np.ndarray,
    depth_mm_per_px: np.ndarray,
    front: np.ndarray,
    marks: list[tuple[str, float, float]],
    stem: Path,
    title: str,
    working_distance_m: float,
) -> list[Path]:
    """Write `stem`.svg and .png. `front` indexes the Pareto front; `marks` are (label,
    d_min m, depth error mm/px), the first one the current design."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 5))
    # thinned evenly (the cloud's shape, not every point) and rasterised: a vector file with
    # thousands of dots is slow to write and to open
    step = max(1, len(d_min_m) // MAX_CLOUD_POINTS)
    ax.scatter(
        d_min_m[::step],
        depth_mm_per_px[::step],
        s=4,
        c="0.75",
        rasterized=True,
        label="layouts whose optics meet the targets" + (f" (every {step}th)" if step > 1 else ""),
    )
    if len(front):
        ax.plot(
            d_min_m[front],
            depth_mm_per_px[front],
            "-",
            c="tab:blue",
            lw=1.5,
            label="Pareto front of the optics alone (the sizing refuses part of it)",
        )
    for i, (label, x, y) in enumerate(marks):
        style = dict(marker="s", c="tab:red", s=50) if i == 0 else dict(marker="o", c="k", s=30)
        ax.scatter([x], [y], zorder=3, **style)
        ax.annotate(label, (x, y), textcoords="offset points", xytext=(5, 4), fontsize=8)
    ax.set_xlabel("d_min (m): the subject fits in both views from here on")
    ax.set_ylabel(f"depth error at {working_distance_m:g} m (mm per pixel of disparity)")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    out = _save(fig, stem)
    plt.close(fig)
    return out
