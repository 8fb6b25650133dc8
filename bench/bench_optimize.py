"""`optimize` on this machine: the whole process's wall time (median of repeated runs, Python
start-up and the feasibility included), and, for every library phone and a seeded set of random
valid phones (`adapter.sweep_profiles.random_profile`), whether the optimizer's #1 passes the
full design gate (`check`: the CAD built, poses read back, optics, interference, occlusion,
printability).

Run: python bench/bench_optimize.py [--runs 5] [--random 30] [--seed 12] [--no-gate]
     python bench/bench_optimize.py --time-library --timing-only --runs 3   (timing alone)
Prints one line per phone (d_min, baseline, depth error, travel, the search's wall and CPU
seconds in this process, gate verdict) and the totals. Target: optimize < 2 s whole process;
every #1 passes the gate.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
MI_A2 = ROOT / "phones" / "mi_a2.yaml"


def wall(cmd: list[str], runs: int) -> tuple[list[float], list[float]]:
    """(wall seconds, CPU seconds user + system) of each run: the CPU time hardly depends on
    how many other jobs share the machine, the wall time does."""
    out, cpu = [], []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            p = subprocess.run([*cmd, "--out", tmp], cwd=ROOT, check=False, capture_output=True)
            out.append(time.perf_counter() - t0)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
            if p.returncode != 0:
                raise SystemExit(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr.decode()}")
    return out, cpu


def gate_one(path: Path, gate: bool) -> dict:
    """Search one profile, then build and gate its #1 (in this process)."""
    from adapter.design import resolve
    from adapter.design_search import run_search, with_layout
    from adapter.errors import CheckFailed, ProfileError

    t0, c0 = time.perf_counter(), time.process_time()
    r = run_search(str(path), [], None, 5)
    row = {
        "name": path.stem,
        "search_s": time.perf_counter() - t0,
        "search_cpu_s": time.process_time() - c0,
        "best": None,
    }
    if not r.candidates:
        row["verdict"] = "no candidate: " + "; ".join(
            f"{o.side_mm:g} mm: {o.top_reason() or 'nothing meets the targets'}" for o in r.sizes
        )
        return row
    b = r.candidates[0]
    row["best"] = b
    if not gate:
        row["verdict"] = "not gated"
        return row
    from adapter.build import build_and_gate

    t0 = time.perf_counter()
    try:
        design = resolve(
            with_layout(r.setup.loaded, b.angle_deg, b.distance_mm, b.side_mm, b.travel_mm)
        )
        _, _, g = build_and_gate(design)
        row["verdict"] = "PASS" if g.passed else "FAIL " + "; ".join(g.failures())
    except (CheckFailed, ProfileError) as exc:
        row["verdict"] = f"FAIL {exc}"
    row["gate_s"] = time.perf_counter() - t0
    return row


def line(row: dict) -> str:
    b = row["best"]
    times = f"{row['search_s']:5.2f} s {row['search_cpu_s']:5.2f} s"
    if b is None:
        return f"{row['name']:22s} {'':>52s} {times}  {row['verdict']}"
    return (
        f"{row['name']:22s} {b.angle_deg:5.1f} {b.distance_mm:5.1f} {b.side_mm:3g} "
        f"{b.travel_mm:3g} {b.result.d_min_m:6.3f} {b.end_d_min_m:6.3f} "
        f"{b.result.baseline_mm:6.1f} {1000 * b.depth_error_m_per_px:6.1f} "
        f"{times}  {row['verdict']}" + (f" ({row['gate_s']:.0f} s)" if "gate_s" in row else "")
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--random", type=int, default=30)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--no-gate", action="store_true")
    ap.add_argument(
        "--skip", type=int, default=0, help="draw and drop this many random phones first"
    )
    ap.add_argument("--no-library", action="store_true", help="only the random phones")
    ap.add_argument(
        "--until-candidates",
        action="store_true",
        help="draw random phones until --random of them have a #1 (the others are listed)",
    )
    ap.add_argument("--no-timing", action="store_true", help="skip the whole-process timing")
    ap.add_argument(
        "--time-library", action="store_true", help="time every library phone, not only the Mi A2"
    )
    ap.add_argument("--timing-only", action="store_true", help="only the whole-process timing")
    args = ap.parse_args()

    timed = sorted((ROOT / "phones").glob("*.yaml")) if args.time_library else [MI_A2]
    for path in [] if args.no_timing else timed:
        rel = path.relative_to(ROOT)
        times, cpu = wall([sys.executable, "-m", "adapter", "optimize", str(rel)], args.runs)
        print(
            f"optimize {rel}, whole process: median {statistics.median(times):.3f} s "
            f"wall (min {min(times):.3f}, max {max(times):.3f}, {args.runs} runs), median "
            f"{statistics.median(cpu):.3f} s CPU; load average {os.getloadavg()[0]:.1f}",
            flush=True,
        )
    if args.timing_only:
        return 0
    from adapter.sweep_profiles import random_profile

    print(
        f"{'phone':22s} {'beta':>5s} {'b_m':>5s} {'l_m':>3s} {'t':>3s} {'d_min':>6s} "
        f"{'ends':>6s} {'base':>6s} {'dZ/px':>6s} {'search':>7s} {'CPU':>7s}  gate of #1"
    )
    print(
        f"{'':22s} {'deg':>5s} {'mm':>5s} {'mm':>3s} {'mm':>3s} {'m':>6s} {'m':>6s} "
        f"{'mm':>6s} {'mm':>6s}"
    )
    rows = []
    for path in [] if args.no_library else sorted((ROOT / "phones").glob("*.yaml")):
        rows.append(gate_one(path, not args.no_gate))
        print(line(rows[-1]), flush=True)
    rng = np.random.default_rng(args.seed)
    for _ in range(args.skip):
        random_profile(rng)
    with tempfile.TemporaryDirectory() as tmp:
        i, found = args.skip, 0
        while (found if args.until_candidates else i - args.skip) < args.random:
            path = Path(tmp) / f"random_{args.seed}_{i:02d}.yaml"
            path.write_text(yaml.safe_dump(random_profile(rng).data))
            rows.append(gate_one(path, not args.no_gate))
            print(line(rows[-1]), flush=True)
            found += rows[-1]["best"] is not None
            i += 1
    have = [r for r in rows if r["best"] is not None]
    passed = [r for r in have if r["verdict"] == "PASS"]
    print(
        f"\n{len(rows)} phones: {len(have)} with a candidate, {len(passed)} of them pass the "
        f"gate; search median {statistics.median(r['search_s'] for r in rows):.2f} s in-process "
        f"({statistics.median(r['search_cpu_s'] for r in rows):.2f} s CPU)"
    )
    return 0 if len(passed) == len(have) or args.no_gate else 1


if __name__ == "__main__":
    raise SystemExit(main())
