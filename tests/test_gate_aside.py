"""The gate with its stiffness model in a forked child (a single build with a core to spare)
finds what the gate finds in one process: the same checks in the same order, the same
numbers, and its verdict is known before the model ends only while the model's checks are
advisory."""

from __future__ import annotations

import dataclasses

import pytest

from adapter.cad.stages import part_failures
from adapter.forked import can_fork
from adapter.gate import structure
from adapter.gate.run import start_gate

pytestmark = [
    pytest.mark.cad,
    pytest.mark.skipif(not can_fork(), reason="this platform does not fork"),
]


def test_the_model_alongside_finds_what_it_finds_in_line(mi_a2, monkeypatch):
    pending = start_gate(mi_a2.built, part_failures(mi_a2.built, mi_a2.meshes), aside=True)
    assert pending.provisional is mi_a2.gate.passed
    # the stress check blocks: the model must be waited for (the files are exported meanwhile)
    assert structure.STRESS_BLOCKING and pending.verdict is None
    monkeypatch.setattr(structure, "STRESS_BLOCKING", False)
    monkeypatch.setattr(structure, "STRUCTURE_BLOCKING", False)
    assert pending.verdict is mi_a2.gate.passed  # all advisory: known without the model
    monkeypatch.undo()
    gate = pending.result()
    assert [dataclasses.astuple(c) for c in gate.checks] == [
        dataclasses.astuple(c) for c in mi_a2.gate.checks
    ]
    assert gate.structure == dataclasses.replace(
        mi_a2.gate.structure, seconds=gate.structure.seconds
    )
    assert set(gate.seconds) == set(mi_a2.gate.seconds) and gate.seconds["structure"] > 0
    assert pending.verdict is gate.passed
