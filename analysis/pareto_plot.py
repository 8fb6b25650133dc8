"""The optimizer's trade-off picture: d_min against the depth error per pixel of disparity (at
the working distance) for every layout that meets the targets, its Pareto front, the current
design and the candidates marked.

Written as SVG by hand (a scatter, a line, a few labels): importing matplotlib for it took
about a quarter of `optimize`'s 2 s budget. The colours and sizes follow `analysis.plots`'
matplotlib style; the file is reproducible (no date, fixed number formats)."""

from __future__ import annotations

import math
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

MAX_CLOUD_POINTS = 1500
"""At most this many of the layouts are drawn as the grey cloud."""
WIDTH_PX, HEIGHT_PX = 800, 500
"""The picture's size (matplotlib's 8 x 5 in at 100 dpi)."""
MARGIN_PX = {"left": 80, "right": 20, "top": 40, "bottom": 56}
"""Room round the plot area for the tick labels, axis labels and title."""
TICKS = 6
"""About this many ticks per axis (1, 2 or 5 times a power of ten apart)."""
GREY, BLUE, RED = "#bfbfbf", "#1f77b4", "#d62728"


def nice_ticks(lo: float, hi: float, about: int = TICKS) -> np.ndarray:
    """Ticks in [lo, hi], a step of 1, 2 or 5 times a power of ten, about `about` of them."""
    raw = (hi - lo) / max(about, 1)
    if not raw > 0:
        return np.array([lo])
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw)
    return np.arange(math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9) + 1) * step


def _limits(values: list[np.ndarray]) -> tuple[float, float]:
    """The finite values' range, padded by 5 % each side (a unit round a single value)."""
    v = np.concatenate([np.asarray(x, float).ravel() for x in values])
    v = v[np.isfinite(v)]
    if not len(v):
        return 0.0, 1.0
    lo, hi = float(v.min()), float(v.max())
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(lo), 1.0) * 0.05
    return lo - pad, hi + pad


def _fmt(x: float) -> str:
    return f"{x:.1f}"


def pareto_svg(
    d_min_m: np.ndarray,
    depth_mm_per_px: np.ndarray,
    front: np.ndarray,
    marks: list[tuple[str, float, float]],
    title: str,
    working_distance_m: float,
) -> str:
    """The picture as SVG text. `front` indexes the Pareto front; `marks` are (label, d_min m,
    depth error mm/px), the first one the current design."""
    d_min_m, depth = np.asarray(d_min_m, float), np.asarray(depth_mm_per_px, float)
    mx = np.array([m[1] for m in marks], float)
    my = np.array([m[2] for m in marks], float)
    x0, x1 = _limits([d_min_m, mx])
    y0, y1 = _limits([depth, my])
    left, top = MARGIN_PX["left"], MARGIN_PX["top"]
    right, bottom = WIDTH_PX - MARGIN_PX["right"], HEIGHT_PX - MARGIN_PX["bottom"]

    def px(x):
        return left + (np.asarray(x, float) - x0) / (x1 - x0) * (right - left)

    def py(y):
        return bottom - (np.asarray(y, float) - y0) / (y1 - y0) * (bottom - top)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH_PX}" height="{HEIGHT_PX}" '
        f'viewBox="0 0 {WIDTH_PX} {HEIGHT_PX}" font-family="DejaVu Sans, sans-serif">',
        f'<rect width="{WIDTH_PX}" height="{HEIGHT_PX}" fill="white"/>',
        f'<text x="{(left + right) / 2:.1f}" y="{top - 14}" font-size="13" '
        f'text-anchor="middle">{escape(title)}</text>',
    ]
    for t in nice_ticks(x0, x1):
        x = float(px(t))
        out.append(
            f'<line class="grid" x1="{_fmt(x)}" y1="{top}" x2="{_fmt(x)}" y2="{bottom}" '
            'stroke="#000" stroke-opacity="0.15"/>'
            f'<text x="{_fmt(x)}" y="{bottom + 16}" font-size="11" '
            f'text-anchor="middle">{t:g}</text>'
        )
    for t in nice_ticks(y0, y1):
        y = float(py(t))
        out.append(
            f'<line class="grid" x1="{left}" y1="{_fmt(y)}" x2="{right}" y2="{_fmt(y)}" '
            'stroke="#000" stroke-opacity="0.15"/>'
            f'<text x="{left - 6}" y="{_fmt(y + 4)}" font-size="11" '
            f'text-anchor="end">{t:g}</text>'
        )
    # thinned evenly: the cloud's shape, not every point
    step = max(1, len(d_min_m) // MAX_CLOUD_POINTS)
    cx, cy = px(d_min_m[::step]), py(depth[::step])
    ok = np.isfinite(cx) & np.isfinite(cy)
    out.append(f'<g class="cloud" fill="{GREY}">')
    out += [
        f'<circle cx="{_fmt(a)}" cy="{_fmt(b)}" r="1.6"/>'
        for a, b in zip(cx[ok], cy[ok], strict=True)
    ]
    out.append("</g>")
    if len(front):
        pts = " ".join(
            f"{_fmt(a)},{_fmt(b)}"
            for a, b in zip(px(d_min_m[front]), py(depth[front]), strict=True)
        )
        out.append(
            f'<polyline class="front" points="{pts}" fill="none" stroke="{BLUE}" '
            'stroke-width="1.5"/>'
        )
    for i, (label, x, y) in enumerate(marks):
        a, b = float(px(x)), float(py(y))
        if i == 0:
            out.append(
                f'<rect class="mark" x="{_fmt(a - 4)}" y="{_fmt(b - 4)}" width="8" height="8" '
                f'fill="{RED}"/>'
            )
        else:
            out.append(f'<circle class="mark" cx="{_fmt(a)}" cy="{_fmt(b)}" r="3.5" fill="#000"/>')
        out.append(
            f'<text class="label" x="{_fmt(a + 6)}" y="{_fmt(b - 5)}" font-size="10">'
            f"{escape(label)}</text>"
        )
    out.append(
        f'<rect x="{left}" y="{top}" width="{right - left}" height="{bottom - top}" '
        'fill="none" stroke="#000"/>'
    )
    out.append(
        f'<text x="{(left + right) / 2:.1f}" y="{HEIGHT_PX - 14}" font-size="12" '
        'text-anchor="middle">d_min (m): the subject fits in both views from here on</text>'
    )
    ylab = f"depth error at {working_distance_m:g} m (mm per pixel of disparity)"
    out.append(
        f'<text transform="translate(18 {(top + bottom) / 2:.1f}) rotate(-90)" font-size="12" '
        f'text-anchor="middle">{escape(ylab)}</text>'
    )
    legend = [
        (
            "cloud",
            "layouts whose optics meet the targets" + (f" (every {step}th)" if step > 1 else ""),
        ),
        ("front", "Pareto front of the optics alone (the sizing refuses part of it)"),
        ("current", "the current design"),
        ("candidate", "the candidates, best first"),
    ]
    lx, ly = right - 370, top + 10
    out.append(
        f'<rect x="{lx - 8}" y="{ly - 4}" width="366" height="{16 * len(legend) + 6}" '
        'fill="white" fill-opacity="0.85" stroke="#ccc"/>'
    )
    for k, (kind, text) in enumerate(legend):
        y = ly + 16 * k + 6
        key = {
            "cloud": f'<circle cx="{lx + 6}" cy="{y}" r="2.5" fill="{GREY}"/>',
            "front": f'<line x1="{lx}" y1="{y}" x2="{lx + 12}" y2="{y}" stroke="{BLUE}" '
            'stroke-width="1.5"/>',
            "current": f'<rect x="{lx + 2}" y="{y - 4}" width="8" height="8" fill="{RED}"/>',
            "candidate": f'<circle cx="{lx + 6}" cy="{y}" r="3.5" fill="#000"/>',
        }[kind]
        out.append(f'{key}<text x="{lx + 20}" y="{y + 4}" font-size="10">{escape(text)}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def pareto(
    d_min_m: np.ndarray,
    depth_mm_per_px: np.ndarray,
    front: np.ndarray,
    marks: list[tuple[str, float, float]],
    stem: Path,
    title: str,
    working_distance_m: float,
) -> list[Path]:
    """Write `stem`.svg (see `pareto_svg`); returns the path written."""
    path = stem.with_suffix(".svg")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(pareto_svg(d_min_m, depth_mm_per_px, front, marks, title, working_distance_m))
    return [path]
