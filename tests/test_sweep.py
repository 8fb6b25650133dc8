"""A small seeded sample of the design-space sweep (the full 200 run from
bench/bench_sweep.py, or here with `-m slow`): never an exception, never an invalid file."""

from __future__ import annotations

import os

import pytest

from adapter.sweep import CHECK_PREFIXES, sweep

pytestmark = pytest.mark.cad  # every sweep profile is built, gated and exported

SEED = 2026
ASIDE = (os.cpu_count() or 1) > 1
"""Each build's stiffness model and pictures on the second core, as `build` runs one profile."""


def _assert_sound(outcomes):
    errors = [o for o in outcomes if o.kind == "error"]
    assert not errors, "\n".join(r for o in errors for r in o.reasons)
    for o in outcomes:
        assert o.kind in ("pass", "gate", "refused")
        if o.kind != "pass":
            assert o.reasons


def test_every_check_of_the_gate_is_a_named_refusal_to_the_sweep(mi_a2):
    """A blocking check failing in a sweep profile is the gate's refusal, not an error of ours:
    every check the gate makes (and the structure checks, blocking since issue 11) is in a
    family the sweep knows."""
    names = [c.name for c in mi_a2.gate.checks]
    assert any(n.startswith("structure.") for n in names)
    assert [n for n in names if not n.startswith(CHECK_PREFIXES)] == []


def test_sweep_sample(tmp_path):
    _assert_sound(sweep(4, SEED, tmp_path, aside=ASIDE))


@pytest.mark.slow
def test_full_sweep(tmp_path):
    outcomes = sweep(200, SEED, tmp_path)
    _assert_sound(outcomes)
    assert len(outcomes) == 200
