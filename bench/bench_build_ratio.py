"""The whole `build phones/mi_a2.yaml` (a fresh process: Python start, imports, parts, gate,
exports, report) against a bare `python -c "import build123d"`, as a ratio measured in one run:
the two commands alternate, so a busy machine slows both alike. Target: at most 2x.

Run: python bench/bench_build_ratio.py [--runs 5]. Prints both medians and the ratio.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def timed(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr}")
    return seconds


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    bare, build = [], []
    timed([sys.executable, "-c", "import build123d"])  # warm the file cache for both
    for _ in range(args.runs):
        bare.append(timed([sys.executable, "-c", "import build123d"]))
        with tempfile.TemporaryDirectory() as tmp:
            build.append(
                timed(
                    [sys.executable, "-m", "adapter", "build", "phones/mi_a2.yaml"]
                    + ["--out", tmp, "--quiet"]
                )
            )
    b, w = statistics.median(bare), statistics.median(build)

    def runs(xs: list[float]) -> str:
        return ", ".join(f"{x:.2f}" for x in xs)

    print(f"python -c 'import build123d'      median {b:6.2f} s  ({runs(bare)})")
    print(f"build phones/mi_a2.yaml (whole)   median {w:6.2f} s  ({runs(build)})")
    print(f"ratio {w / b:.2f}x (target <= 2x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
