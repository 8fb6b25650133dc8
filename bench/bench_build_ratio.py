"""The whole `build phones/mi_a2.yaml` (a fresh process: Python start, imports, parts, gate,
exports, report) against a bare `python -c "import build123d"`, as ratios measured in one run:
the commands alternate, so a busy machine slows them alike. Target: at most 2x (wall time).

Run: python bench/bench_build_ratio.py [--runs 5] [--also OTHER_CHECKOUT]. Prints medians of
wall time and of CPU time, user and system apart (of the process and of the children it
waited for: the build's forked children, which run on a second core while it goes on; the CPU
time is what a shared machine disturbs least; the wall time is what a user waits), and the
median of each stage's time as the build prints it on stderr, their sum and the sum without
the wait for the stiffness model (`WAIT_STAGE`). `--also` times the same build
from another checkout of the project (e.g. before a change) in the same run.

Both commands run as a user's Python does, reading compiled bytecode: with
PYTHONDONTWRITEBYTECODE set (as in some sandboxes) every build would compile the project's
200-odd modules from source (0.4-0.7 s) while build123d's come compiled with it. So both run
with a bytecode cache of their own (PYTHONPYCACHEPREFIX, a temporary folder: nothing is
written into the checkouts), filled by a first untimed run of each command.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


STAGE = re.compile(r"^\s+(.+?)\.\.\. ([0-9.]+) s$")
"""A stage line of the build's progress: `  parts... 1.89 s`."""


WAIT_STAGE = "stiffness"
"""The stage in which the build only waits for its stiffness model's child (forked after the
tessellation): the stage sum without it is the build with a model that ends in time."""


def stage_seconds(stderr: str) -> dict[str, float]:
    """Each stage's seconds from a build's progress on stderr."""
    out = {}
    for line in stderr.splitlines():
        m = STAGE.match(line)
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


PYCACHE = Path(tempfile.gettempdir()) / f"bench-build-ratio-pycache-{os.getpid()}"
"""The bytecode cache of the timed commands (see the module docstring)."""


def timed(cmd: list[str], root: Path, stages: dict | None = None) -> tuple[float, float, float]:
    """(wall, user CPU, system CPU) seconds of `cmd` run in `root` with `root` first on the
    path, its CPU including the children it waited for; `stages` collects the stage times
    the command prints (name -> list of seconds)."""
    env = {**os.environ, "PYTHONPATH": str(root), "PYTHONPYCACHEPREFIX": str(PYCACHE)}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    with tempfile.TemporaryFile("w+") as err:
        t0 = time.perf_counter()
        child = subprocess.Popen(cmd, cwd=root, env=env, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - t0
        child.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        stderr = err.read()
    if child.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{stderr}")
    if stages is not None:
        for name, sec in stage_seconds(stderr).items():
            stages.setdefault(name, []).append(sec)
    return wall, usage.ru_utime, usage.ru_stime


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--also", type=Path, help="another checkout whose build is timed too")
    args = ap.parse_args()
    bare = [sys.executable, "-c", "import build123d"]
    roots = {"this checkout": ROOT}
    if args.also:
        roots[f"{args.also}"] = args.also.resolve()
    cmd = [sys.executable, "-m", "adapter", "build", "phones/mi_a2.yaml", "--out"]
    try:
        return _run(args.runs, roots, bare, cmd)
    finally:
        shutil.rmtree(PYCACHE, ignore_errors=True)


def _run(runs: int, roots: dict[str, Path], bare: list[str], cmd: list[str]) -> int:
    timed(bare, ROOT)  # warm the file cache and write the bytecode
    for root in roots.values():
        with tempfile.TemporaryDirectory() as tmp:
            timed([*cmd, tmp], root)
    results: dict[str, list[tuple[float, float, float]]] = {"import": []}
    stages: dict[str, dict[str, list[float]]] = {label: {} for label in roots}
    unwaited: dict[str, list[float]] = {}  # each build's wall less its stiffness wait
    for _ in range(runs):
        results["import"].append(timed(bare, ROOT))
        for label, root in roots.items():
            with tempfile.TemporaryDirectory() as tmp:
                # progress on (it is what a user sees; printing it costs nothing measurable)
                results.setdefault(label, []).append(timed([*cmd, tmp], root, stages[label]))
                waits = stages[label].get(WAIT_STAGE, [])
                unwaited.setdefault(label, []).append(
                    results[label][-1][0] - (waits[-1] if waits else 0.0)
                )
    med = {
        label: tuple(statistics.median(x[i] for x in xs) for i in range(3))
        for label, xs in results.items()
    }
    wall0, user0, sys0 = med["import"]
    print(f"load average at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(f"{'':34s} {'wall':>8s} {'user':>8s} {'sys':>7s} {'wall ratio':>11s} {'CPU ratio':>10s}")
    for label, (wall, user, system) in med.items():
        name = "python -c 'import build123d'" if label == "import" else f"build ({label})"
        print(
            f"{name:34s} {wall:7.2f}s {user:7.2f}s {system:6.2f}s {wall / wall0:10.2f}x "
            f"{(user + system) / (user0 + sys0):9.2f}x"
        )
    print("target: build <= 2x the import (wall); CPU includes the build's forked children")
    for label, by_stage in stages.items():
        print(f"stages, median seconds ({label}):")
        for name, xs in by_stage.items():
            print(f"  {name:28s} {statistics.median(xs):6.2f}")
        total = sum(statistics.median(xs) for xs in by_stage.values())
        waiting = statistics.median(by_stage.get(WAIT_STAGE, [0.0]))
        print(
            f"  {'sum':28s} {total:6.2f}  ({total / wall0:.2f}x the import); without the "
            f"{WAIT_STAGE} wait {total - waiting:.2f} ({(total - waiting) / wall0:.2f}x)"
        )
        rest = statistics.median(unwaited[label])
        print(f"  {'wall less the wait':28s} {rest:6.2f}  ({rest / wall0:.2f}x the import)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
