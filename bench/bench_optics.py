"""Optics benchmarks: closed forms, the full model, and the default `optimize` run.

    python3 bench/bench_optics.py [--repeats 5]

Prints medians of several repeats. Targets: closed form >= 1e6 evaluations/s (vectorised),
full-model d_min >= 2,000 evaluations/s, default optimize < 5 s (on a 2-core machine).
No assertions: this is a report, not a test.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis import paper  # noqa: E402
from analysis.batch import evaluate_layouts  # noqa: E402
from analysis.layout import folded_mirror, phone_camera  # noqa: E402
from analysis.model import d_min_only_m, evaluate  # noqa: E402
from analysis.rig import Occluder, Rig  # noqa: E402


def median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    n = 1_000_000
    beta, dist = rng.uniform(45, 65, n), rng.uniform(15, 40, n)
    side = rng.choice([20.0, 25.0, 30.0, 40.0], n)

    def closed():
        paper.alpha_virtual_deg(side, beta, dist)
        paper.d_min_m(side, beta, dist, 50.0, 1.8)

    t = median_time(closed, args.repeats)
    print(
        f"closed form (alpha_virtual + d_min), vectorised: {n / t:,.0f} evaluations/s "
        f"(median of {args.repeats}, {n:,} designs per call)"
    )

    front = phone_camera("front", [10.0, -8.0, 3.65], +1, 67.8, 52.3, 5184, 3880)
    back = phone_camera("back", [27.7, -10.0, -4.45], -1, 63.1, 49.4)
    cams = (front, back)
    occ = tuple(
        (
            Occluder(
                f"{c.name} edge",
                np.array([0.0, 0.0, z]),
                np.array([1.0, 0, 0]),
                np.array([0.0, -1.0, z - np.sign(z)]),
            ),
        )
        for c, z in ((front, 3.65), (back, -3.65))
    )
    m = 20_000
    t = median_time(
        lambda: evaluate_layouts(cams, 1.8, beta[:m], dist[:m], side[:m], occluders=occ),
        args.repeats,
    )
    print(
        f"full 3D model d_min, vectorised (analysis.batch): {m / t:,.0f} evaluations/s "
        f"(median of {args.repeats}, {m:,} layouts per call)"
    )

    k = 200
    rigs = [
        Rig(
            cams,
            (
                folded_mirror(front, beta[i], dist[i], side[i]),
                folded_mirror(back, beta[i], dist[i], side[i]),
            ),
            1.8,
            occ,
        )
        for i in range(k)
    ]
    t = median_time(lambda: [d_min_only_m(r) for r in rigs], args.repeats)
    print(
        f"full 3D model d_min, one rig per call (analysis.model.d_min_only_m): "
        f"{k / t:,.0f} evaluations/s"
    )
    t = median_time(lambda: [evaluate(r) for r in rigs], args.repeats)
    print(
        f"full 3D model, every result (views, angles, free-placement LP, fill, depth), "
        f"one rig per call (analysis.model.evaluate): {k / t:,.0f} rigs/s"
    )

    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "adapter", "optimize", "phones/mi_a2.yaml", "--out", tmp]

        def opt():
            subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)

        t = median_time(opt, args.repeats)
    print(
        f"default `python -m adapter optimize phones/mi_a2.yaml` (whole process): "
        f"{t:.2f} s (median of {args.repeats})"
    )


if __name__ == "__main__":
    main()
