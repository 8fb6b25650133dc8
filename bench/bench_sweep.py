"""The design-space sweep: N seeded random valid profiles (default 200) across the schema's
ranges, each built and gated; prints how each ended, the time and the peak memory.

Run: python bench/bench_sweep.py [--count 200] [--seed 2026] [--jobs 2]. Exit 1 if any profile
ended in an error of ours (an exception, an invalid file, an unnamed reason).
"""

from __future__ import annotations

import argparse
import collections
import resource
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _chunk(args):
    count, seed, start, folder = args
    from adapter.sweep import sweep

    return sweep(count, seed, Path(folder), start)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        step = -(-args.count // args.jobs)
        chunks = [
            (min(step, args.count - s), args.seed, s, tmp) for s in range(0, args.count, step)
        ]
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            outcomes = [o for part in pool.map(_chunk, chunks) for o in part]
    seconds = time.perf_counter() - t0
    peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    kinds = collections.Counter(o.kind for o in outcomes)
    # a gate line starts with its check's name; a refusal with "<profile>: <YAML path>:"
    reasons = collections.Counter(
        r.split(":", 1)[0] if o.kind == "gate" else r.split(": ", 2)[1]
        for o in outcomes
        for r in o.reasons
        if o.kind in ("gate", "refused")
    )
    print(
        f"{len(outcomes)} profiles, seed {args.seed}, {args.jobs} processes: "
        f"{seconds:.1f} s ({seconds / len(outcomes):.2f} s each), peak memory of a worker "
        f"{peak_mb:.0f} MB"
    )
    print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(kinds.items())))
    print("reasons: " + ", ".join(f"{k} {v}" for k, v in reasons.most_common(12)))
    for o in outcomes:
        if o.kind == "error":
            print(f"ERROR profile {o.index}:\n" + "\n".join(o.reasons))
    return 1 if kinds.get("error") else 0


if __name__ == "__main__":
    raise SystemExit(main())
