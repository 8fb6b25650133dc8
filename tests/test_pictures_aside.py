"""The report's pictures drawn by a child forked before the parts (`EarlyFigures`, a single
build with a core to spare) are the pictures the build draws in one process, byte for byte,
and the measurement error it predicts meanwhile is the report's."""

from __future__ import annotations

import json

import pytest

from adapter.forked import can_fork
from adapter.gate.run import OpticsAsBuilt
from adapter.report.pictures import EarlyFigures, prepare_scenes

pytestmark = [
    pytest.mark.cad,
    pytest.mark.skipif(not can_fork(), reason="this platform does not fork"),
]


def test_the_early_child_draws_what_the_build_drew(mi_a2, mi_a2_outputs, tmp_path):
    early = EarlyFigures(mi_a2.design, in_child=True)  # prepares while the scenes are taken
    gate = mi_a2.gate
    early.draw(OpticsAsBuilt(gate.rig, gate.model, gate.views), prepare_scenes(mi_a2.built),
               tmp_path / "figures")  # fmt: skip
    figures, view = early.result()
    folder = mi_a2_outputs.outcome.folder
    drawn = {p.stem: p for p in (folder / "report_files").iterdir()}
    assert set(figures) <= set(drawn)
    for name, fig in figures.items():
        if fig.png is not None:
            assert drawn[name].read_bytes() == fig.png, name
        else:
            assert drawn[name].read_text() == fig.svg, name
    assert drawn[view.fallback.name].read_bytes() == view.fallback.png
    facts = json.loads((folder / "report.json").read_text())
    assert early.prediction() == facts["predicted_measurement_error"]
    assert early.screws and [p.name for p in tmp_path.iterdir()] == ["figures"]
