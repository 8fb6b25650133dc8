"""Time split of `python -m adapter build` for a profile: the build123d import (fresh
processes), then parts, tessellation, checks and each export (medians of a few in-process
runs, written to a temporary folder).

usage: python bench/bench_build.py [PROFILE] [--runs N]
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
sys.path.insert(0, str(ROOT))


def import_seconds(runs: int) -> list[float]:
    code = "import time; t = time.perf_counter(); import build123d; print(time.perf_counter() - t)"
    return [
        float(
            subprocess.run(
                [sys.executable, "-c", code], capture_output=True, text=True, check=True
            ).stdout
        )
        for _ in range(runs)
    ]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("profile", nargs="?", default=str(ROOT / "phones" / "mi_a2.yaml"))
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()

    imp = import_seconds(max(1, args.runs // 2 + 1))
    from adapter.build import build_adapter
    from adapter.profile import load_profile

    loaded = load_profile(args.profile)
    splits: dict[str, list[float]] = {}
    totals = []
    report = None
    for _ in range(args.runs):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            outcome = build_adapter(loaded, Path(tmp) / loaded.name)
            totals.append(time.perf_counter() - t0)
        report = outcome.facts
        for k, v in outcome.seconds.items():
            splits.setdefault(k, []).append(v)

    print(f"profile: {args.profile}   runs: {args.runs}   (medians, seconds)")
    print(f"  {'import build123d':18s} {statistics.median(imp):7.3f}   (fresh processes)")
    for k, v in splits.items():
        print(f"  {k:18s} {statistics.median(v):7.3f}")
    print(f"  {'total after import':18s} {statistics.median(totals):7.3f}   (target < 5 s)")
    for name, part in report["parts"].items():
        print(
            f"  {name:10s} {part['triangles']:6d} triangles  {part['volume_mm3']:10.1f} mm^3  "
            f"genus {part['genus']}"
        )
    print(
        "  (gate, report and exports: see adapter/build.py; 'export-*' lines are inside 'exports')"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
