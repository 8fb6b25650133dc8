"""Kill real builds at random (seeded) moments, then check the next build heals.

Each round starts `python -m adapter build phones/mi_a2.yaml --out DIR`, sends SIGTERM, SIGHUP,
SIGINT or SIGKILL after a random delay (from the Python start-up to the swap), and checks what
is left: DIR/mi_a2/ is either the previous build or a complete new one, never missing once it
existed, and nothing but staging folders (`.mi_a2.new-*`) after a SIGKILL. A final build must
succeed and leave only DIR/mi_a2/. The test suite does two kills (tests/test_reliability_build.py).

Run: python bench/bench_kill.py [--rounds 20] [--seed 14] [--max-delay 25]. Prints one line per
round and the totals.
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MI_A2 = ROOT / "phones" / "mi_a2.yaml"
SIGNALS = (signal.SIGTERM, signal.SIGHUP, signal.SIGINT, signal.SIGKILL)
FILES = ("cradle.stl", "arm_front.stl", "arm_back.stl", "plate.3mf", "assembly.step")


def build(out: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "adapter", "build", str(MI_A2), "--out", str(out), "--quiet"]
    return subprocess.Popen(
        cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def complete(folder: Path) -> bool:
    return folder.is_dir() and all((folder / n).is_file() for n in FILES)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=20)
    parser.add_argument("--seed", type=int, default=14)
    parser.add_argument("--max-delay", type=float, default=25.0)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    problems = 0
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        existed = False
        for i in range(args.rounds):
            sig = rng.choice(SIGNALS)
            delay = rng.uniform(0.5, args.max_delay)
            proc = build(out)
            time.sleep(delay)
            proc.send_signal(sig)
            _, err = proc.communicate(timeout=300)
            final = out / "mi_a2"
            left = sorted(p.name for p in out.iterdir() if p.name != "mi_a2")
            statuses = (0, 128 + sig, -sig)  # done before the signal, stopped, or killed
            ok = proc.returncode in statuses and "Traceback" not in err
            ok = ok and (not existed or complete(final))
            if sig != signal.SIGKILL:
                ok = ok and not left  # a handled signal cleans up on the way out
            else:
                ok = ok and all(n.startswith(".mi_a2.") for n in left)
            existed = existed or complete(final)
            problems += not ok
            print(
                f"round {i + 1:3d}: {sig.name:7s} at {delay:5.1f} s -> exit {proc.returncode:4d}, "
                f"output {'complete' if complete(final) else 'absent'}, left {left or 'nothing'}"
                f"{'' if ok else '  PROBLEM: ' + err.strip()[-200:]}",
                flush=True,
            )
        proc = build(out)
        _, err = proc.communicate(timeout=600)
        healed = proc.returncode == 0 and sorted(p.name for p in out.iterdir()) == ["mi_a2"]
        healed = healed and complete(out / "mi_a2")
        print(f"final build: exit {proc.returncode}, {'healed' if healed else 'NOT HEALED'}")
        problems += not healed
    print(f"{args.rounds} kills, {problems} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
