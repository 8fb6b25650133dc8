"""The whole `build phones/mi_a2.yaml` (a fresh process: Python start, imports, parts, gate,
exports, report) against a bare `python -c "import build123d"`, as ratios measured in one run:
the commands alternate, so a busy machine slows them alike. Target: at most 2x (wall time).

Run: python bench/bench_build_ratio.py [--runs 5] [--also OTHER_CHECKOUT]. Prints medians of
wall time and of CPU time (user + system of the build's own process: the kernel does not pass
on to us the time of the children it forks (measured), so this is the build's critical path
when a core is free for them; the CPU time is what a shared machine disturbs least; the wall
time is what a user waits), and the median of
each stage's time as the build prints it on stderr. `--also` times the same build from another
checkout of the project (e.g. before a change) in the same run.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


STAGE = re.compile(r"^\s+(.+?)\.\.\. ([0-9.]+) s$")
"""A stage line of the build's progress: `  parts... 1.89 s`."""


def stage_seconds(stderr: str) -> dict[str, float]:
    """Each stage's seconds from a build's progress on stderr."""
    out = {}
    for line in stderr.splitlines():
        m = STAGE.match(line)
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


def timed(cmd: list[str], root: Path, stages: dict | None = None) -> tuple[float, float]:
    """(wall seconds, CPU seconds) of `cmd` run in `root` with `root` first on the path;
    `stages` collects the stage times the command prints (name -> list of seconds)."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if stages is not None:
        for name, sec in stage_seconds(done.stderr).items():
            stages.setdefault(name, []).append(sec)
    return wall, cpu


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--also", type=Path, help="another checkout whose build is timed too")
    args = ap.parse_args()
    bare = [sys.executable, "-c", "import build123d"]
    timed(bare, ROOT)  # warm the file cache
    roots = {"this checkout": ROOT}
    if args.also:
        roots[f"{args.also}"] = args.also.resolve()
    results: dict[str, list[tuple[float, float]]] = {"import": []}
    stages: dict[str, dict[str, list[float]]] = {label: {} for label in roots}
    for _ in range(args.runs):
        results["import"].append(timed(bare, ROOT))
        for label, root in roots.items():
            with tempfile.TemporaryDirectory() as tmp:
                cmd = [sys.executable, "-m", "adapter", "build", "phones/mi_a2.yaml"]
                # progress on (it is what a user sees; printing it costs nothing measurable)
                results.setdefault(label, []).append(
                    timed([*cmd, "--out", tmp], root, stages[label])
                )
    wall0 = statistics.median(w for w, _ in results["import"])
    cpu0 = statistics.median(c for _, c in results["import"])
    print(f"load average at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(f"{'':34s} {'wall':>8s} {'CPU':>8s} {'wall ratio':>11s} {'CPU ratio':>10s}")
    for label, xs in results.items():
        wall = statistics.median(w for w, _ in xs)
        cpu = statistics.median(c for _, c in xs)
        name = "python -c 'import build123d'" if label == "import" else f"build ({label})"
        print(f"{name:34s} {wall:7.2f}s {cpu:7.2f}s {wall / wall0:10.2f}x {cpu / cpu0:9.2f}x")
    print("target: build <= 2x the import (wall)")
    for label, by_stage in stages.items():
        print(f"stages, median seconds ({label}):")
        for name, xs in by_stage.items():
            print(f"  {name:28s} {statistics.median(xs):6.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
