"""The design-review report of a real build: self-contained HTML that renders with its pictures
in Chromium, Markdown with its figure files, JSON with every number, the OpenCV stereo file,
and a failing build's report written beside the untouched output folder."""

from __future__ import annotations

import json

import numpy as np
import pytest

from adapter.build import build_adapter
from adapter.errors import CheckFailed
from adapter.profile import load_profile
from adapter.report.facts import build_date
from tests import chromium
from tests.conftest import MI_A2, run_cli
from tests.test_stereo_pair import _read_opencv_yaml

FIGURES = 6  # ray diagram, d_min plot, three parts, the assembly


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    stages = []
    folder = tmp_path_factory.mktemp("report") / "mi_a2"
    outcome = build_adapter(
        load_profile(MI_A2), folder, progress=lambda name, s: stages.append(name)
    )
    return outcome, stages


def _strict(text: str):
    def refuse(name):
        raise ValueError(f"{name} in report.json")

    return json.loads(text, parse_constant=refuse)


def test_progress_names_each_stage(build):
    _, stages = build
    assert stages == ["parts", "tessellate", "print-checks", "gate", "exports", "report"]


def test_json_has_every_check_and_number(build):
    outcome, _ = build
    facts = _strict((outcome.folder / "report.json").read_text())
    assert facts["status"] == "PASS"
    assert [c["name"] for c in facts["checks"]] == [c.name for c in outcome.gate.checks]
    assert facts["model_as_built"]["d_min_m"] == pytest.approx(outcome.gate.model.d_min_m)
    assert facts["stereo_pair"]["baseline_mm"] == pytest.approx(
        outcome.gate.model.baseline_mm, abs=1e-3
    )
    assert facts["bom"]["mirrors"]["count"] == 2
    assert facts["bom"]["filament_total_g"] == pytest.approx(
        sum(p["volume_mm3"] for p in facts["parts"].values()) / 1000 * 1.24, abs=0.05
    )
    assert "phone.body.corner_radius_mm" in facts["profile"]["estimated_fields"]
    assert len(facts["profile"]["sha256"]) == 64 and facts["versions"]["build123d"]
    assert facts["build_date"] is None


def test_build_date_only_from_source_date_epoch(monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    assert build_date() is None
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    assert build_date() == "2023-11-14T22:13:20Z"


def test_markdown_links_files_that_exist(build):
    outcome, _ = build
    text = (outcome.folder / "report.md").read_text()
    links = [
        line.split("](", 1)[1].rstrip(")") for line in text.splitlines() if line.startswith("![")
    ]
    assert len(links) == FIGURES
    assert all((outcome.folder / link).is_file() for link in links)
    assert "## Bill of materials" in text and "| optics.d_min | pass |" in text


def test_stereo_file_matches_the_report(build):
    outcome, _ = build
    data = _read_opencv_yaml((outcome.folder / "stereo_pair.yml").read_text())
    facts = _strict((outcome.folder / "report.json").read_text())
    assert data["R"].ravel() == pytest.approx(np.ravel(facts["stereo_pair"]["R"]), abs=1e-8)
    assert data["baseline_mm"] == pytest.approx(facts["stereo_pair"]["baseline_mm"], abs=1e-3)


@pytest.mark.skipif(
    chromium.CHROMIUM is None, reason="chromium not installed (.ci/run installs it)"
)
def test_html_renders_with_its_pictures(build, tmp_path):
    outcome, _ = build
    html = (outcome.folder / "report.html").read_text()
    assert "http://" not in html.replace("http://www.w3.org", "")  # nothing fetched
    dom = chromium.dump_dom(outcome.folder / "report.html", tmp_path / "chromium")
    assert f'data-images-loaded="{FIGURES}/{FIGURES}"' in dom
    assert "Design review: Xiaomi Mi A2" in dom


def test_failing_gate_writes_only_a_report_beside_the_output(tmp_path):
    out = tmp_path / "mi_a2"
    out.mkdir()
    (out / "cradle.stl").write_text("a previous, passing build")
    with pytest.raises(CheckFailed) as info:
        build_adapter(load_profile(MI_A2, ["design.mirror.angle_deg=58"]), out)
    assert any(line.startswith("optics.d_min: ") for line in info.value.failures)
    assert [p.name for p in out.iterdir()] == ["cradle.stl"]
    rejected = tmp_path / "mi_a2.rejected"
    assert not list(rejected.glob("*.stl")) and not list(rejected.glob("*.3mf"))
    facts = _strict((rejected / "report.json").read_text())
    assert facts["status"] == "FAIL" and facts["files_sha256"] == {}
    assert 'class="status FAIL"' in (rejected / "report.html").read_text()


def test_cli_quiet_and_check_command(tmp_path):
    done = run_cli("build", "phones/mi_a2.yaml", "--out", str(tmp_path), "--quiet")
    assert done.returncode == 0, done.stderr
    assert done.stdout == "" and done.stderr == ""
    check = run_cli("check", "phones/mi_a2.yaml", "--set", "design.mirror.angle_deg=58")
    assert check.returncode == 1
    assert "FAILED optics.d_min:" in check.stderr and "pass  occlusion.front" in check.stdout
