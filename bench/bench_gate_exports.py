"""CPU seconds of the build's later stages in the main process: the scenes, the design gate
(its stiffness model forked aside, as `build` runs it), the exports with the checks of the
written files, and the report's predicted measurement error, for one profile, in this
checkout and (`--also`) another, alternating in one run so a busy machine slows them alike.

Each run is a fresh process that builds the parts once (not timed) and then times each stage
with `time.process_time` (CPU of this process only: on a shared machine the wall time of a
stage says more about the other processes than about it).

Run: python bench/bench_gate_exports.py [PROFILE] [--runs 3] [--also OTHER_CHECKOUT]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, sys, tempfile, time
from pathlib import Path
from adapter.build import _parts, _scenes
from adapter.cad import stages
from adapter.design import resolve
from adapter.gate.run import start_gate
from adapter.measurement_prediction import predicted_errors
from adapter.profile.loader import load_profile

import adapter
assert Path(adapter.__file__).parents[1] == Path.cwd(), adapter.__file__  # the code timed
built, meshes, failures = _parts(resolve(load_profile(Path(sys.argv[1]))), lambda n, f, *a: f(*a))
built.assembled_cradle()  # the STEP's assembled cradle is the parts stage's work
out = {}
def timed(name, fn, *args):
    t0 = time.process_time()
    value = fn(*args)
    out[name] = time.process_time() - t0
    return value
timed("scenes", _scenes, built)
timed("gate", start_gate, built, failures, True).result()
with tempfile.TemporaryDirectory() as folder:
    timed("exports", stages.export_printables, built, meshes, Path(folder), stages.Timer())
timed("predicted error", predicted_errors, built.design)
print(json.dumps(out))
"""


def run_once(root: Path, profile: Path) -> dict[str, float]:
    """The stage times of one fresh process on `root`'s code (run in `root`: `python -c`
    puts the working folder first on the path)."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(profile)],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
    )
    if done.returncode != 0:
        raise SystemExit(f"{root}: failed\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("profile", nargs="?", default="phones/mi_a2.yaml")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--also", type=Path, help="another checkout timed in the same run")
    args = ap.parse_args()
    roots = {"this checkout": ROOT}
    if args.also:
        roots[str(args.also)] = args.also.resolve()
    runs: dict[str, list[dict[str, float]]] = {label: [] for label in roots}
    for _ in range(args.runs):
        for label, root in roots.items():
            runs[label].append(run_once(root, Path(args.profile).resolve()))
    print(f"{args.profile}: CPU seconds, median of {args.runs} (load {os.getloadavg()[0]:.1f})")
    stages = list(next(iter(runs.values()))[0])
    print(f"{'':28s}" + "".join(f"{s:>16s}" for s in [*stages, "sum"]))
    for label, xs in runs.items():
        med = [statistics.median(x[s] for x in xs) for s in stages]
        print(f"{label[-28:]:28s}" + "".join(f"{v:16.3f}" for v in [*med, sum(med)]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
