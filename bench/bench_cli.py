"""Command-line speed on this machine: `analyze` (with Python start-up), the design gate,
`build` split by stage, and a parallel build of every phone against one after another.

Run: python bench/bench_cli.py [--runs 5]. Prints medians; the machines are shared and noisy,
so compare ratios measured in one run. Targets: analyze < 1 s, gate < 2 s, build < 5 s beyond
the build123d import, parallel build of all phones >= 1.6x faster than sequential on 2 cores.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
MI_A2 = ROOT / "phones" / "mi_a2.yaml"


def wall(cmd: list[str], runs: int) -> list[float]:
    out = []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            subprocess.run([*cmd, "--out", tmp], cwd=ROOT, check=False, capture_output=True)
            out.append(time.perf_counter() - t0)
    return out


def med(xs) -> str:
    return f"{statistics.median(xs):7.3f} s"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    py = [sys.executable, "-m", "adapter"]
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} CPUs, {platform.system()} "
        f"{platform.release()}, Python {platform.python_version()}"
    )
    print(f"medians of {args.runs} runs")
    analyze = [*py, "analyze", str(MI_A2)]
    print(
        f"analyze, whole process, no pictures   {med(wall([*analyze, '--no-plots'], args.runs))}"
        "   (target < 1 s)"
    )
    print(f"analyze, whole process, with pictures {med(wall(analyze, args.runs))}")
    print(
        f"check, whole process                  {med(wall([*py, 'check', str(MI_A2)], args.runs))}"
    )

    from adapter.build import build_adapter  # timed apart from the import
    from adapter.profile import load_profile

    loaded = load_profile(MI_A2)
    stages: dict[str, list[float]] = {}
    gate: dict[str, list[float]] = {}
    totals = []
    for _ in range(args.runs):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            outcome = build_adapter(loaded, Path(tmp) / "mi_a2")
            totals.append(time.perf_counter() - t0)
        for k, v in outcome.seconds.items():
            stages.setdefault(k, []).append(v)
        for k, v in outcome.gate.seconds.items():
            gate.setdefault(k, []).append(v)
    print("build of the Mi A2 in process (after the import), by stage:")
    for k, v in stages.items():
        print(f"  {k:20s} {med(v)}")
    print(f"  {'total':20s} {med(totals)}   (target < 5 s)")
    print("  gate, by part:")
    for k, v in gate.items():
        print(f"    {k:18s} {med(v)}")
    print(f"    {'gate total':18s} {med(stages['gate'])}   (target < 2 s)")

    phones = sorted(str(p) for p in (ROOT / "phones").glob("*.yaml"))
    seq = wall([*py, "build", *phones, "--jobs", "1", "--quiet"], max(1, args.runs // 2))
    par = wall([*py, "build", *phones, "--jobs", "2", "--quiet"], max(1, args.runs // 2))
    ratio = statistics.median(seq) / statistics.median(par)
    print(f"build all {len(phones)} phones, one after another {med(seq)}")
    print(
        f"build all {len(phones)} phones, 2 processes      {med(par)}   speed-up {ratio:.2f}x "
        "(target >= 1.6x)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
