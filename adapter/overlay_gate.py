"""`optimize --write-overlay`: write the overlay, load it and run the design gate on it; keep
it only if the gate passes. Imports build123d (through `adapter.build`)."""

from __future__ import annotations

from pathlib import Path

from adapter import check_status
from adapter.errors import CheckFailed, ProfileError
from adapter.outputs import write_text_atomic


def write_checked_overlay(target: Path, text: str, out_root: str) -> int:
    """Write `text` at `target` (the caller has checked it may), load it and gate it. Returns
    the number of checks passed; on a failed check (CheckFailed) or a refused profile
    (ProfileError) the previous file, if any, is put back (or the new one removed) and the
    error re-raised, so nothing unchecked is left behind."""
    from adapter.build import build_and_gate
    from adapter.design import resolve
    from adapter.profile.loader import load_profile

    before = target.read_bytes() if target.exists() else None
    target.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(target, text)
    try:
        loaded = load_profile(target)
        _, _, gate = build_and_gate(resolve(loaded))
        check_status.record(out_root, loaded, gate.passed, gate.failures())
        if not gate.passed:
            raise CheckFailed(gate.failures())
    except (CheckFailed, ProfileError):
        if before is None:
            target.unlink(missing_ok=True)
        else:
            target.write_bytes(before)
        raise
    return len(gate.checks)
