"""Long runs of the grammar-based YAML fuzzer (tests/yaml_grammar.py): the profile reader must
answer every generated document with plain data or one-line ProfileError messages, each in
under a second, and never build an object. The test suite runs a short, derandomized budget;
this runs many more examples with fresh randomness (or a given seed).

Run: python bench/bench_fuzz.py [--examples 20000] [--seed N]. Prints the count, how they were
answered (the most common refusals) and the slowest answer.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main() -> int:
    from hypothesis import HealthCheck, given, seed, settings

    from adapter.errors import ProfileError
    from adapter.profile.yaml_strict import read_yaml_text
    from tests.test_fuzz_yaml import check_document
    from tests.yaml_grammar import yaml_documents

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=20000)
    parser.add_argument("--seed", type=int, default=None)
    args = parser.parse_args()
    answers: collections.Counter[str] = collections.Counter()
    slowest = [0.0, ""]

    @settings(
        max_examples=args.examples,
        deadline=None,
        database=None,
        suppress_health_check=list(HealthCheck),
    )
    @given(text=yaml_documents())
    def run(text: str) -> None:
        t0 = time.process_time()  # CPU time: the machines are shared
        check_document(text)
        spent = time.process_time() - t0
        if spent > slowest[0]:
            slowest[:] = [spent, text[:200]]
        try:
            read_yaml_text(text, "f")
            answers["read as data"] += 1
        except ProfileError as exc:
            answers[exc.problems[0].rule[:60]] += 1

    if args.seed is not None:
        run = seed(args.seed)(run)
    t0 = time.perf_counter()
    run()
    total = sum(answers.values())
    print(f"{total} documents in {time.perf_counter() - t0:.1f} s, all answered")
    for rule, n in answers.most_common(12):
        print(f"  {n:6d}  {rule}")
    print(f"slowest answer {slowest[0] * 1000:.1f} ms of CPU: {slowest[1]!r}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
