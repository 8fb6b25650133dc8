"""The optics commands end to end (files only under tmp_path)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

from adapter.cli import main

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "phones" / "mi_a2.yaml"


def run(*args, cwd=ROOT):
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=120
    )


def test_analyze_does_not_import_build123d_and_writes_pictures(mi_a2_analysis):
    p = mi_a2_analysis  # `python -X importtime -m adapter analyze`, once per session
    assert p.returncode == 0, p.stderr
    assert p.imported and not any(m.split(".")[0] in ("build123d", "OCP") for m in p.imported)
    folder = p.folder
    for name in (
        "analysis.json",
        "ray_diagram.svg",
        "ray_diagram.png",
        "dmin_vs_beta.svg",
        "dmin_vs_beta.png",
    ):
        assert (folder / name).stat().st_size > 0
    data = json.loads((folder / "analysis.json").read_text())
    assert data["model"]["d_min_bound"] in (
        "inner rays",
        "outer rays",
        "real FOV",
        "side rays",
        "mirror plane",
    )
    assert "closed_form" in data and "3D model" in p.stdout


def test_analysis_package_imports_neither_adapter_nor_matplotlib():
    code = (
        "import sys, analysis.model, analysis.layout_search, analysis.batch, analysis.plots; "
        "bad = [m for m in sys.modules if m.split('.')[0] in "
        "('adapter', 'build123d', 'matplotlib')]; print(bad); assert not bad"
    )
    p = run("-c", code)
    assert p.returncode == 0, p.stdout + p.stderr


def test_svg_is_reproducible(tmp_path, mi_a2_analysis):
    """Here and in the session's run in another process: the same bytes."""
    assert main(["analyze", str(PROFILE), "--out", str(tmp_path)]) == 0
    for name in ("ray_diagram.svg", "dmin_vs_beta.svg"):
        assert (tmp_path / "mi_a2.analysis" / name).read_bytes() == (
            mi_a2_analysis.folder / name
        ).read_bytes()


def test_optimize_writes_an_overlay_that_loads(tmp_path, capsys):
    from adapter.profile import load_profile

    phones = tmp_path / "phones"
    phones.mkdir()
    shutil.copy(PROFILE, phones / "mi_a2.yaml")
    shutil.copytree(PROFILE.parent / "base", phones / "base")  # mi_a2 extends base/common.yaml
    code = main(
        ["optimize", str(phones / "mi_a2.yaml"), "--sizes", "20,30", "--out", str(tmp_path / "out")]
    )
    assert code == 0
    text = capsys.readouterr().out
    assert "current" in text and "#1" in text and "--set design.mirror.angle_deg=" in text
    result = json.loads((tmp_path / "out/mi_a2.optimize/optimize.json").read_text())
    best = result["candidates"][0]
    assert best["meets_targets"] and best["d_min_m"] < result["current"]["d_min_m"]
    assert best["side_mm"] in (20.0, 30.0) and best["refused"] is None
    assert (tmp_path / "out/mi_a2.optimize/pareto.svg").stat().st_size > 1000
    side = yaml.safe_load((tmp_path / "out/mi_a2.optimize/optimized.yaml").read_text())
    assert side["extends"] == "mi_a2.yaml"
    assert side["design"]["mirror"]["side_mm"] == best["side_mm"]
    placed = phones / "opt.yaml"  # the out folder's overlay works once next to its profile
    shutil.copy(tmp_path / "out/mi_a2.optimize/optimized.yaml", placed)
    mirror = load_profile(placed).profile.design
    assert (mirror.mirror.angle_deg, mirror.mirror.distance_mm) == (
        best["angle_deg"],
        best["distance_mm"],
    )
    assert mirror.slider.travel_mm == best["travel_mm"]


def test_optimize_bad_input_exits_2(tmp_path, capsys):
    assert main(["optimize", str(PROFILE), "--sizes", "abc", "--out", str(tmp_path)]) == 2
    assert main(["optimize", str(PROFILE), "--sizes", "5,30", "--out", str(tmp_path)]) == 2
    assert (
        main(
            [
                "optimize",
                str(PROFILE),
                "--out",
                str(tmp_path),
                "--write-overlay",
                str(tmp_path / "elsewhere.yaml"),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert "--sizes" in err and "extends" in err


def test_optimize_help_has_examples():
    p = run("-m", "adapter", "optimize", "--help")
    assert p.returncode == 0 and "examples:" in p.stdout and "--sizes" in p.stdout


def _strict_json(path: Path) -> dict:
    def refuse(token):
        raise AssertionError(f"{path.name} contains {token}")

    return json.loads(path.read_text(), parse_constant=refuse)


def test_impossible_design_is_answered_in_words_without_nan(tmp_path, capsys):
    assert (
        main(
            ["analyze", str(PROFILE), "--set", "design.mirror.angle_deg=68", "--out", str(tmp_path)]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "d_min: never (the views never overlap" in out
    data = _strict_json(tmp_path / "mi_a2.analysis" / "analysis.json")
    assert data["model"]["d_min_m"] is None and "never" in data["model"]["d_min_reason"]
    assert data["closed_form"]["front"]["d_min_m"] is None


def test_optimize_json_is_strict(tmp_path):
    assert (
        main(
            [
                "optimize",
                str(PROFILE),
                "--sizes",
                "30",
                "--out",
                str(tmp_path),
                "--set",
                "targets.max_d_min_m=4",
            ]
        )
        == 0
    )
    data = _strict_json(tmp_path / "mi_a2.optimize" / "optimize.json")
    [failed] = data["current"]["failed_targets"]  # the paper's design needs 4.5 m
    assert failed.startswith("optics.d_min: ") and "(target <= 4 m)" in failed
    assert set(data["sensitivity"]) == {"current", "best"}


def test_optimize_subject_direction(tmp_path):
    for along, check in (
        ("phone_normal", lambda e: abs(abs(e[2]) - 1) < 1e-12),
        ("baseline", lambda e: abs(abs(e[2]) - 1) > 1e-3),
    ):
        out = tmp_path / along
        assert (
            main(
                [
                    "optimize",
                    str(PROFILE),
                    "--sizes",
                    "30",
                    "--set",
                    f"targets.subject_along={along}",
                    "--out",
                    str(out),
                ]
            )
            == 0
        )
        data = _strict_json(out / "mi_a2.optimize/optimize.json")
        assert data["subject_along"] == along
        for c in data["candidates"]:
            assert check(c["subject_direction"])  # the Mi A2's cameras are offset across
