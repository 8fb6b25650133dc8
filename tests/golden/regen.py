"""Regenerate the golden files in this folder from the current code and profiles.

    python tests/golden/regen.py           # rewrite them, then review: git diff tests/golden/
    python tests/golden/regen.py --check   # exit 1 and print the diff if any would change

A golden file pins a result so that a refactor cannot change it unnoticed: regenerate only when
the change is meant (a schema field added, a phone re-measured), read the whole diff, and say in
the commit message why each changed line changed. Writes only the files listed in `GOLDEN`.
"""

from __future__ import annotations

import difflib
import json
import sys
from collections.abc import Callable
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def mi_a2_resolved() -> str:
    """phones/mi_a2.yaml resolved (its `extends` chain merged, defaults filled in), as JSON."""
    from adapter.profile import load_profile

    data = load_profile(ROOT / "phones" / "mi_a2.yaml").profile.model_dump(mode="json")
    return json.dumps(data, indent=2, sort_keys=True) + "\n"


GOLDEN: dict[str, Callable[[], str]] = {"mi_a2_resolved.json": mi_a2_resolved}


def main(argv: list[str]) -> int:
    check = "--check" in argv
    changed = 0
    for name, make in GOLDEN.items():
        path = HERE / name
        new = make()
        old = path.read_text() if path.exists() else ""
        if new == old:
            continue
        changed += 1
        diff = difflib.unified_diff(
            old.splitlines(True), new.splitlines(True), f"a/{name}", f"b/{name}"
        )
        sys.stdout.writelines(diff)
        if not check:
            path.write_text(new)
    if check:
        return 1 if changed else 0
    print(f"{changed} golden file(s) rewritten; review them with: git diff tests/golden/")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main(sys.argv[1:]))
