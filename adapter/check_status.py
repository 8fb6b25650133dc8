"""Which profiles passed `check`: a small cache keyed by the profile's digest and the code's,
so `phones` can tell "loads" from "passes check" without building anything.

The cache is `<out root>/.status/check.json` (the tool's own output folder). An entry counts only
for the same resolved profile (`LoadedProfile.digest()`) checked by the same code (a digest of
the `adapter` and `analysis` sources): anything else reads as "not checked". No CAD import.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path

from adapter.profile.loader import LoadedProfile

CACHE_FILE = Path(".status") / "check.json"
PACKAGES = ("adapter", "analysis")
"""The sources whose change makes every cached result stale (the gate's code lives there)."""


def code_digest() -> str:
    """SHA-256 over the Python sources of `PACKAGES` (relative path and bytes, sorted)."""
    root = Path(__file__).resolve().parent.parent
    h = hashlib.sha256()
    for pkg in PACKAGES:
        for path in sorted((root / pkg).rglob("*.py")):
            h.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def key(loaded: LoadedProfile, code: str | None = None) -> str:
    return hashlib.sha256(f"{loaded.digest()}:{code or code_digest()}".encode()).hexdigest()


@dataclass(frozen=True)
class Status:
    """A cached gate result: passed, the failed checks' lines, when (UTC, ISO 8601)."""

    passed: bool
    failures: tuple[str, ...]
    when: str


def _read(path: Path) -> dict:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def record(out_root: str | Path, loaded: LoadedProfile, passed: bool, failures=()) -> None:
    """Remember the gate's verdict on this profile (read-modify-write; a lost race only loses
    an entry, which then reads as "not checked")."""
    path = Path(out_root) / CACHE_FILE
    data = _read(path)
    data[key(loaded)] = {
        "profile": loaded.shown,
        "passed": bool(passed),
        "failures": list(failures),
        "when": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    tmp.replace(path)


def lookup(out_root: str | Path, loaded: LoadedProfile, code: str | None = None) -> Status | None:
    """The cached verdict for this profile and code, or None (never checked, or stale)."""
    entry = _read(Path(out_root) / CACHE_FILE).get(key(loaded, code))
    if not isinstance(entry, dict) or not isinstance(entry.get("passed"), bool):
        return None
    return Status(entry["passed"], tuple(entry.get("failures", ())), str(entry.get("when", "")))
