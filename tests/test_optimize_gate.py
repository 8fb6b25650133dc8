"""The optimizer's #1 passes the whole design gate (a sample: the Mi A2 through
`optimize --write-overlay`, and a seeded random phone); an overlay the gate cannot pass is not
left behind. `bench/bench_optimize.py` does every library phone and 30 random ones."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from adapter.cli import main
from adapter.design import resolve
from adapter.design_search import with_layout
from adapter.design_search_text import OVERLAY_MARK
from adapter.errors import ProfileError
from adapter.profile import load_profile

pytestmark = pytest.mark.cad

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture()
def phones(tmp_path):
    folder = tmp_path / "phones"
    shutil.copytree(ROOT / "phones" / "base", folder / "base")
    shutil.copy(ROOT / "phones" / "mi_a2.yaml", folder / "mi_a2.yaml")
    return folder


def test_write_overlay_gates_the_mi_a2s_number_one_and_phones_says_so(phones, tmp_path, capsys):
    out = tmp_path / "out"
    overlay = phones / "mi_a2_opt.yaml"
    args = ["optimize", str(phones / "mi_a2.yaml"), "--out", str(out), "--write-overlay"]
    assert main([*args, str(overlay)]) == 0
    text = capsys.readouterr().out
    assert "the design gate passed" in text
    best = json.loads((out / "mi_a2.optimize" / "optimize.json").read_text())["candidates"][0]
    design = load_profile(overlay).profile.design
    assert (design.mirror.angle_deg, design.mirror.distance_mm, design.mirror.side_mm) == (
        best["angle_deg"],
        best["distance_mm"],
        best["side_mm"],
    )
    assert design.slider.travel_mm == best["travel_mm"]
    assert overlay.read_text().startswith(OVERLAY_MARK)
    assert main(["phones", str(phones), "--out", str(out)]) == 0
    lines = {ln.split()[0]: ln for ln in capsys.readouterr().out.splitlines()[1:]}
    assert "passes check" in lines["mi_a2_opt"]
    assert lines["mi_a2"].rstrip().endswith("not checked")
    # the profile it came from is never overwritten
    before = (phones / "mi_a2.yaml").read_bytes()
    assert main([*args, str(phones / "mi_a2.yaml")]) == 2
    assert (phones / "mi_a2.yaml").read_bytes() == before


def test_an_overlay_the_gate_refuses_is_not_left_behind(phones, tmp_path):
    from adapter.overlay_gate import write_checked_overlay

    target = phones / "bad.yaml"
    previous = f"{OVERLAY_MARK} ...` (an earlier run)\nextends: mi_a2.yaml\n"
    target.write_text(previous)
    # the old optimizer's #1 (issue 12): its front arm reaches into the cradle at -5 mm
    bad = previous + "design:\n  mirror: {angle_deg: 46.3, distance_mm: 18.9, side_mm: 50}\n"
    with pytest.raises(ProfileError, match="into the cradle"):
        write_checked_overlay(target, bad, str(tmp_path / "out"))
    assert target.read_text() == previous
    fresh = phones / "fresh.yaml"
    with pytest.raises(ProfileError):
        write_checked_overlay(fresh, bad, str(tmp_path / "out"))
    assert not fresh.exists()


def test_a_random_phones_number_one_passes_the_gate(random_phone_search):
    from adapter.build import build_and_gate

    r = random_phone_search(2)  # test_optimize's search of the same phone (tests/conftest.py)
    b = r.candidates[0]
    design = resolve(
        with_layout(r.setup.loaded, b.angle_deg, b.distance_mm, b.side_mm, b.travel_mm)
    )
    _, _, gate = build_and_gate(design)
    assert gate.passed, gate.failures()
    assert gate.model.d_min_m == pytest.approx(b.result.d_min_m, rel=1e-9)
