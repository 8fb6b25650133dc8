"""A build whose files are exported while the stiffness model still runs (its stress check
blocks): when the model rejects the build, the exported files go with the staging folder and
only the rejected report is written."""

from __future__ import annotations

import json

import pytest

from adapter.build import write_outputs
from adapter.checks import Check
from adapter.gate.run import start_gate

pytestmark = pytest.mark.cad


def _rejecting_model(built, poses):
    return [
        Check("structure.stress", False, "99 MPa", "< 10 MPa", "a model that rejects", 99.0, 10.0)
    ], None


def test_a_model_that_rejects_after_the_exports_leaves_only_the_rejected_report(mi_a2, tmp_path):
    pending = start_gate(mi_a2.built, [], structure_model=_rejecting_model)
    assert pending.provisional  # every other check passes: the files are exported meanwhile
    assert pending.verdict is None
    out = tmp_path / "mi_a2"
    outcome = write_outputs(mi_a2.loaded, mi_a2.built, mi_a2.meshes, pending, out)
    assert not outcome.gate.passed
    assert not out.exists()
    rejected = tmp_path / "mi_a2.rejected"
    assert outcome.folder == rejected
    assert sorted(p.name for p in rejected.glob("*.stl")) == []
    assert not (rejected / "plate.3mf").exists()
    facts = json.loads((rejected / "report.json").read_text())
    stress = [c for c in facts["checks"] if c["name"] == "structure.stress"]
    assert stress and not stress[0]["passed"]
    assert [p.name for p in tmp_path.iterdir()] == ["mi_a2.rejected"]  # no staging left
