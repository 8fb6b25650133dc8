"""The design-review report of a real build: self-contained HTML that renders with its pictures
in Chromium, Markdown with its figure files, JSON with every number, the OpenCV stereo file,
and a failing build's report written beside the untouched output folder."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from adapter.cli import main
from adapter.report.facts import build_date
from tests import chromium
from tests.conftest import MI_A2, ROOT, run_cli
from tests.test_stereo_pair import _read_opencv_yaml

pytestmark = pytest.mark.cad

FIGURES = 16
"""ray diagram, d_min plot, what each camera sees (2 ray-traced, 2 drawn), three parts, the
assembly, its 3D view's fallback, the exploded view and the step pictures (screws twice: steps
2 and 4)."""


@pytest.fixture(scope="module")
def build(mi_a2_outputs):
    return mi_a2_outputs.outcome, mi_a2_outputs.stages


def _strict(text: str):
    def refuse(name):
        raise ValueError(f"{name} in report.json")

    return json.loads(text, parse_constant=refuse)


def test_progress_names_each_stage(build):
    _, stages = build
    assert stages == [
        "parts",
        "tessellate",
        "print-checks",
        "gate",
        "scenes",
        "exports",
        "stiffness",
        "report",
    ]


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


def test_maker_sections_come_first_then_the_evidence(build):
    outcome, _ = build
    heads = [
        line
        for line in (outcome.folder / "report.md").read_text().splitlines()
        if line.startswith("## ") or line.startswith("# ")
    ]
    maker, evidence = heads.index("# For the maker"), heads.index("# Engineering evidence")
    assert maker < evidence
    assert heads[maker + 1 : maker + 5] == [
        "## What you get",
        "## What to buy",
        "## Print the parts",
        "## Assemble it",
    ]
    assert "## What each camera will see" in heads[maker:evidence]
    assert heads[evidence + 1] == "## Checks and targets"


def test_evidence_lists_every_check_of_the_gate(build):
    outcome, _ = build
    text = (outcome.folder / "report.md").read_text()
    for c in outcome.gate.checks:
        verdict = "pass" if c.passed else "warn" if c.advisory else "FAIL"  # advisory: reported
        assert f"| {c.name} | {verdict} |" in text


def test_numbered_steps_each_with_a_picture(build):
    outcome, _ = build
    lines = (outcome.folder / "report.md").read_text().splitlines()
    steps = [i for i, line in enumerate(lines) if line.startswith("### Step ")]
    assert [lines[i].split(":")[0] for i in steps] == [f"### Step {n}" for n in range(1, 7)]
    for a, b in zip(steps, [*steps[1:], len(lines)], strict=True):
        assert any(line.startswith("![") for line in lines[a:b]), lines[a]


def test_depth_error_is_z_squared_over_f_b(build):
    outcome, _ = build
    facts = _strict((outcome.folder / "report.json").read_text())
    m = facts["model_as_built"]
    rows = facts["maker"]["measurement"]["depth_error"]
    assert rows[0]["what"] == "d_min"
    for r in rows:
        z_mm = r["distance_m"] * 1000
        assert r["dz_per_px_mm"] == pytest.approx(
            z_mm**2 / (m["focal_px"] * m["baseline_mm"]), rel=1e-3
        )
    # farther is worse, quadratically
    assert rows[-1]["dz_per_px_mm"] > rows[0]["dz_per_px_mm"]


def test_shopping_list_says_what_each_item_is_for(build):
    outcome, _ = build
    facts = _strict((outcome.folder / "report.json").read_text())
    items = facts["maker"]["shopping"]
    assert all(x["for"] and x["tolerance"] and x["search"] for x in items)
    assert "first surface mirror 30 x 30 mm" in items[0]["search"]
    screws = sum(x["count"] for x in facts["maker"]["screws"])
    assert screws == facts["bom"]["screws"]["count"] == 3
    assert facts["bom"]["tripod_nut"]["count"] == 1
    assert any('1/4"-20' in x["item"] and "tripod" in x["for"] for x in items)
    times = facts["maker"]["print_time"]
    assert set(times["minutes"]) == set(facts["parts"]) and "estimate" in times["source"]


def test_stereo_file_matches_the_report(build):
    outcome, _ = build
    data = _read_opencv_yaml((outcome.folder / "stereo_pair.yml").read_text())
    facts = _strict((outcome.folder / "report.json").read_text())
    assert data["R"].ravel() == pytest.approx(np.ravel(facts["stereo_pair"]["R"]), abs=1e-8)
    assert data["baseline_mm"] == pytest.approx(facts["stereo_pair"]["baseline_mm"], abs=1e-3)


@pytest.mark.browser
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


@pytest.mark.browser
@pytest.mark.skipif(
    chromium.CHROMIUM is None, reason="chromium not installed (.ci/run installs it)"
)
def test_3d_view_draws_the_assembly_offline_without_errors(build, tmp_path):
    outcome, _ = build
    dom, console = chromium.run_page(outcome.folder / "report.html", tmp_path / "chromium")
    viewer = chromium.attributes(dom, "viewer")
    assert viewer["data-viewer"] == "ready", viewer
    assert int(viewer["data-lit-pixels"]) > 20000  # the assembly fills a good part of it
    assert "data-errors" not in chromium.attributes(dom, "body")
    assert not console, console
    assert 'data-group="rays"' in dom and 'data-group="slider +5 mm"' in dom


def test_failing_gate_writes_only_a_report_beside_the_output(tmp_path, capsys):
    """A design that misses its targets (beta 58 deg: d_min too far), built by the command:
    exit 1 naming the check, the previous output untouched, only a report beside it."""
    out = tmp_path / "mi_a2"
    out.mkdir()
    (out / "cradle.stl").write_text("a previous, passing build")
    args = ["--out", str(tmp_path), "--set", "design.mirror.angle_deg=58"]
    assert main(["build", str(MI_A2), *args]) == 1
    err = capsys.readouterr().err
    assert "FAILED optics.d_min: " in err and "Traceback" not in err
    assert [p.name for p in out.iterdir()] == ["cradle.stl"]
    assert (out / "cradle.stl").read_text() == "a previous, passing build"
    rejected = tmp_path / "mi_a2.rejected"
    assert not list(tmp_path.rglob("*.3mf")) and not list(rejected.glob("*.stl"))
    facts = _strict((rejected / "report.json").read_text())
    assert facts["status"] == "FAIL" and facts["files_sha256"] == {}
    assert 'class="status FAIL"' in (rejected / "report.html").read_text()


def test_check_command_names_each_failure_once_and_hints_optimize(tmp_path):
    # `build --quiet` printing nothing: test_cad_export's rebuild in another process
    check = run_cli(
        "check", "phones/mi_a2.yaml", "--set", "design.mirror.angle_deg=58", "--out", str(tmp_path)
    )
    assert check.returncode == 1
    assert "pass  occlusion.front" in check.stdout
    # each failure once (not also as a FAIL line on stdout), then the hint to optimize
    assert check.stderr.count("optics.d_min:") == 1 and "FAIL " not in check.stdout
    assert "FAILED optics.d_min:" in check.stderr
    assert "python -m adapter optimize phones/mi_a2.yaml" in check.stderr.splitlines()[-1]
    # the stages ran, shown as they ran
    for stage in ("loading the CAD kernel...", "parts...", "gate..."):
        assert stage in check.stderr


def test_build_shows_its_stages_on_stderr_and_results_on_stdout(tmp_path):
    done = run_cli("build", "phones/mi_a2.yaml", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    stages = [line.strip() for line in done.stderr.splitlines()[1:]]
    names = [s.split("...")[0] for s in stages]
    # with a core to spare the pictures are drawn and the stiffness model runs alongside the
    # checks and the exports: their scenes are taken first, the model waited for at the end
    if (os.cpu_count() or 1) > 1:
        middle = ["scenes", "gate", "exports", "stiffness"]
    else:
        middle = ["gate", "scenes", "exports"]
    assert names == [
        "loading the CAD kernel",
        "parts",
        "tessellate",
        "print-checks",
        *middle,
        "report",
    ]
    assert all(s.endswith(" s") for s in stages)
    first = done.stdout.splitlines()[0]
    assert first.startswith("phones/mi_a2.yaml (Xiaomi Mi A2): ") and "checks pass" in first


def test_design_rule_refusal_names_the_file_the_value_and_the_camera(cli):
    """A camera moved to mid-body makes the cradle too long: the refusal blames that camera's
    position, in the user's file, with its value (not the body's height, not the profile's
    name)."""
    result = cli(
        "check", "phones/mi_a2.yaml", "--set", "cameras.front.optical_centre.from_top_mm=70"
    )
    assert result.returncode == 2
    assert result.stderr.splitlines()[-1].startswith(
        "phones/mi_a2.yaml (--set): cameras.front.optical_centre.from_top_mm = 70: the front "
        "camera sits too far from the clamped end"
    )


def test_batch_build_counts_and_names_each_profile_by_its_file(tmp_path):
    (tmp_path / "base").mkdir()
    (tmp_path / "base" / "common.yaml").write_text((ROOT / "phones/base/common.yaml").read_text())
    paths = []
    for name in ("a", "b"):
        (tmp_path / f"{name}.yaml").write_text((ROOT / "phones/mi_a2.yaml").read_text())
        paths.append(str(tmp_path / f"{name}.yaml"))
    over = ["--set", "cameras.front.optical_centre.from_top_mm=70"]
    result = run_cli("build", *paths, *over, "--out", str(tmp_path / "out"), "--jobs", "2")
    assert result.returncode == 2
    counted = [line for line in result.stderr.splitlines() if line.startswith("[")]
    assert [c.split("] ")[0] for c in counted] == ["[1/2", "[2/2"]
    assert sorted(c.split("] ")[1] for c in counted) == sorted(f"{p}: FAILED" for p in paths)
    assert all(
        f"{p} (--set): cameras.front.optical_centre.from_top_mm = 70" in result.stderr
        for p in paths
    )


def test_slider_section_warns_where_the_travel_misses_the_target(build):
    outcome, _ = build
    facts = _strict((outcome.folder / "report.json").read_text())
    target = facts["profile"]["resolved"]["targets"]["max_d_min_m"]
    rows = facts["maker"]["slider"]["over_travel"]
    assert [r["offset_mm"] for r in rows] == sorted(r["offset_mm"] for r in rows)
    missing = [r for r in rows if r["d_min_m"] is None or r["d_min_m"] > target]
    text = (outcome.folder / "report.md").read_text()
    assert ("Off the mark the design can miss its targets" in text) == bool(missing)
    for r in missing:
        assert f"at {r['offset_mm']:+g} mm d_min is {r['d_min_m']:.2f} m" in text


def test_camera_view_drawing_agrees_with_the_model(build):
    """The part of the mirror a camera sees, projected into its picture, lies inside the
    picture and covers the share of it the optics model reports."""
    from adapter.report.camera_views import project_px

    outcome, _ = build
    fill = {v["name"]: v["image_fill_pct"] for v in outcome.gate.model.as_dict()["views"]}
    for v in outcome.gate.views:
        px = project_px(v.camera, v.polygon_mm)
        w, h = v.camera.width_px, v.camera.height_px
        assert px[:, 0].min() >= -1 and px[:, 0].max() <= w + 1
        assert px[:, 1].min() >= -1 and px[:, 1].max() <= h + 1
        x, y = px[:, 0], px[:, 1]
        area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
        assert 100 * area / (w * h) == pytest.approx(fill[v.name], abs=1.0)
