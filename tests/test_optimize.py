"""The optimizer without CAD: every candidate is one the sizing stage accepts, meets the targets
over its slider travel, is the best accepted layout near it; the depth objective, the Pareto
front, the sensitivity's own numbers, the overlay's refusals and the check-status cache."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from adapter import check_status
from adapter.design import resolve
from adapter.design_search import (
    aperture,
    refusal,
    run_search,
    with_layout,
)
from adapter.design_search_text import OVERLAY_MARK, format_report, overlay_target
from adapter.errors import ProfileError
from adapter.optics import clear_aperture, design_rig, mirror_openings, subject_direction
from adapter.profile import load_profile
from adapter.sweep_profiles import random_profile
from analysis import layout_search, model

ROOT = Path(__file__).resolve().parent.parent
MI_A2 = ROOT / "phones" / "mi_a2.yaml"


@pytest.fixture(scope="module")
def mi_a2():
    return run_search(str(MI_A2), [], None, 5)


def _assert_sound(result):
    s = result.setup
    assert result.candidates, "no candidate"
    for e in result.candidates:
        cand = with_layout(s.loaded, e.angle_deg, e.distance_mm, e.side_mm, e.travel_mm)
        assert refusal(cand) is None and e.refused is None
        assert e.meets_targets, e.failed_targets
        assert s.loaded.profile.search.min_travel_mm <= e.travel_mm <= s.design.slider_travel_mm
        limit = (1 + s.goal.max_end_growth_pct / 100) * e.result.d_min_m
        assert all(d is not None and d <= limit + 1e-9 for d in e.end_d_mins_m)


def test_every_candidate_builds_by_the_sizing_rules_and_meets_the_targets(mi_a2):
    _assert_sound(mi_a2)
    scores = [e.result.d_min_m for e in mi_a2.candidates]
    assert scores == sorted(scores)
    assert mi_a2.candidates[0].result.d_min_m < mi_a2.current.result.d_min_m


def test_the_vectorised_numbers_are_the_one_rig_model_on_the_clear_apertures(mi_a2):
    s = mi_a2.setup
    for e in mi_a2.candidates:
        ap = aperture(s.loaded, e.side_mm)
        t = e.travel_mm
        got = layout_search.evaluate(
            s.scene,
            [e.angle_deg] * 3,
            [e.distance_mm, e.distance_mm - t, e.distance_mm + t],
            e.side_mm,
            ap,
        )
        d = resolve(with_layout(s.loaded, e.angle_deg, e.distance_mm, e.side_mm, t))
        for k, off in enumerate((0.0, -t, t)):
            r = model.evaluate(design_rig(d, off), subject_direction(d))
            assert got.d_min_m[k] == pytest.approx(r.d_min_m, rel=1e-9)
            assert got.baseline_mm[k] == pytest.approx(r.baseline_mm, rel=1e-12)
            assert got.common_fov_pct[k] == pytest.approx(r.common_fov_pct, rel=1e-9)
        assert e.end_d_mins_m == pytest.approx(list(got.d_min_m[1:]), rel=1e-12)


def test_the_layout_the_old_optimizer_proposed_is_refused():
    # issue 12: its #1 (46.3 deg, 18.9 mm, 50 mm, +/-5 mm) did not build
    loaded = load_profile(MI_A2)
    why = refusal(with_layout(loaded, 46.3, 18.9, 50.0, 5.0))
    assert why is not None and "into the cradle" in why


def test_no_accepted_neighbour_is_better(mi_a2):
    s, best = mi_a2.setup, mi_a2.candidates[0]
    ap = aperture(s.loaded, best.side_mm)
    g = layout_search.grid(
        s.scene,
        np.round(best.angle_deg + np.arange(-3, 4) * 0.1, 6),
        np.round(best.distance_mm + np.arange(-3, 4) * 0.1, 6),
        best.side_mm,
        ap,
        s.goal,
    )
    better = [i for i in g.order() if g.score[i] < best.result.d_min_m - 1e-9]
    for i in better:
        allowed = [t for j, t in enumerate(s.goal.travels_mm) if g.travel_ok[i, j]]
        cand = with_layout(
            s.loaded, float(g.angle_deg[i]), float(g.distance_mm[i]), best.side_mm, allowed[-1]
        )
        assert refusal(cand) is not None


def test_clear_spans_are_the_adapters_clear_aperture():
    rng = np.random.default_rng(3)
    loaded = load_profile(MI_A2)
    design = resolve(loaded)
    bounds = mirror_openings(design).bounds()
    (uh, uz), (vh, vz) = bounds
    ap = layout_search.Aperture(15.0, uh, uz, vh, vz)
    pose = np.eye(4)
    rel = np.stack([rng.uniform(-20, 20, 200), rng.uniform(-20, 20, 200), rng.uniform(-2, 40, 200)])
    spans, ok = layout_search.clear_spans(*rel, ap)
    n_ok = 0
    for i in range(200):
        try:
            m = clear_aperture("m", pose, 15.0, bounds, rel[:, i])
        except ValueError:
            assert not ok[i]
            continue
        n_ok += 1
        assert ok[i]
        u0, u1, v0, v1 = spans[i]
        assert m.size_u_mm == pytest.approx(u1 - u0) and m.size_v_mm == pytest.approx(v1 - v0)
        assert m.centre_mm[:2] == pytest.approx([(u0 + u1) / 2, (v0 + v1) / 2])
    assert 50 < n_ok < 200


def test_depth_objective_takes_the_longest_baseline_within_the_working_distance(mi_a2):
    z = 3.0
    r = run_search(str(MI_A2), [], None, 5, "depth_error", z)
    _assert_sound(r)
    best = r.candidates[0]
    f = min(c.focal_px for c in r.setup.design.cameras.values())
    assert best.depth_error_m_per_px == pytest.approx(z**2 / (f * best.result.baseline_mm / 1000))
    assert best.result.d_min_m <= z
    assert all(e.depth_error_m_per_px >= best.depth_error_m_per_px for e in r.candidates)
    for e in mi_a2.candidates:  # d_min's own candidates that also fit at z do no better
        if e.result.d_min_m <= z:
            err = z**2 / (f * e.result.baseline_mm / 1000)
            assert err >= best.depth_error_m_per_px - 1e-12


def test_pareto_front_is_the_set_no_point_beats():
    rng = np.random.default_rng(7)
    x, y = rng.uniform(0, 1, 300), rng.uniform(0, 1, 300)
    front = set(layout_search.pareto_front(x, y).tolist())
    for i in range(300):
        beaten = np.any((x <= x[i]) & (y <= y[i]) & ((x < x[i]) | (y < y[i])))
        assert (i in front) == (not beaten)


def test_a_stock_its_mount_cannot_hold_is_refused_once_not_layout_by_layout(mi_a2):
    from adapter.design_candidate import stock_refusal

    (small,) = [o for o in mi_a2.sizes if o.side_mm == 20.0]
    # 20 mm glass: its springs would bend 4.5 % as it slides in, whatever the layout
    assert small.best is None and small.refused == 1 and "slides in" in small.top_reason()
    assert small.coarse is not None  # its optics still join the Pareto cloud
    assert stock_refusal(mi_a2.setup.loaded, 25.0) is None
    assert any(o.best is not None for o in mi_a2.sizes if o.side_mm == 25.0)


def test_pareto_picture_draws_every_layout_the_front_and_the_marks():
    from xml.etree import ElementTree

    from analysis.pareto_plot import MAX_CLOUD_POINTS, pareto_svg

    rng = np.random.default_rng(4)
    for n in (300, 4 * MAX_CLOUD_POINTS):
        d, e = rng.uniform(1, 5, n), rng.uniform(50, 250, n)
        front = layout_search.pareto_front(d, e)
        marks = [("current", 4.5, 170.0), ("#1", 1.8, 120.0)]
        root = ElementTree.fromstring(pareto_svg(d, e, front, marks, "t", 5.0))
        ns = "{http://www.w3.org/2000/svg}"
        (cloud,) = [g for g in root.iter(f"{ns}g") if g.get("class") == "cloud"]
        assert len(cloud) == len(d[:: max(1, n // MAX_CLOUD_POINTS)])
        (line,) = [p for p in root.iter(f"{ns}polyline") if p.get("class") == "front"]
        xy = np.array([p.split(",") for p in line.get("points").split()], float)
        assert len(xy) == len(front)
        # the front runs to larger d_min (right) and smaller error (down the picture: larger y)
        assert np.all(np.diff(xy[:, 0]) >= 0) and np.all(np.diff(xy[:, 1]) >= 0)
        labels = {t.text: float(t.get("x")) for t in root.iter(f"{ns}text") if t.get("class")}
        assert labels["#1"] < labels["current"]


def test_sensitivity_lines_quote_rates_computed_from_their_own_values(mi_a2):
    text = format_report(mi_a2)
    lines = text.splitlines()
    for i, line in enumerate(lines):
        m = re.match(
            r"\s+(beta|b_m) -1 / -0\.1 / design / \+0\.1 / \+1 (deg|mm): d_min (.*) m;", line
        )
        if not m:
            continue
        vals = [float(v) for v in m.group(3).split(" / ")]
        rate = re.search(r"d_min ([+-][\d.]+) m per \w+ lower, ([+-][\d.]+) m per", lines[i + 1])
        assert rate, lines[i + 1]
        assert float(rate.group(1)) == pytest.approx((vals[1] - vals[2]) / 0.1, abs=0.011)
        assert float(rate.group(2)) == pytest.approx((vals[3] - vals[2]) / 0.1, abs=0.011)
    assert text.count("-1 / -0.1 / design / +0.1 / +1") == 4


def test_overlay_target_refuses_the_profile_its_bases_and_foreign_files(tmp_path):
    phones = tmp_path / "phones"
    (phones / "base").mkdir(parents=True)
    (phones / "base" / "common.yaml").write_text((ROOT / "phones/base/common.yaml").read_text())
    (phones / "p.yaml").write_text(MI_A2.read_text())
    loaded = load_profile(phones / "p.yaml")
    for bad in (phones / "p.yaml", phones / "base" / "common.yaml"):
        with pytest.raises(ProfileError, match="overwrite the profile"):
            overlay_target(bad, str(phones / "p.yaml"), loaded.chain)
    (phones / "mine.yaml").write_text("# my own notes\n")
    with pytest.raises(ProfileError, match="not written by `optimize`"):
        overlay_target(phones / "mine.yaml", str(phones / "p.yaml"), loaded.chain)
    (phones / "ours.yaml").write_text(OVERLAY_MARK + " ...`\n")
    assert overlay_target(phones / "ours.yaml", str(phones / "p.yaml"), loaded.chain) == "p.yaml"
    with pytest.raises(ProfileError, match="folder of"):
        overlay_target(phones / "sub" / "o.yaml", str(phones / "p.yaml"), loaded.chain)


def test_check_status_is_per_profile_digest_and_code(tmp_path):
    loaded = load_profile(MI_A2)
    other = load_profile(MI_A2, ["design.mirror.angle_deg=50"])
    assert check_status.lookup(tmp_path, loaded) is None
    check_status.record(tmp_path, loaded, True)
    check_status.record(tmp_path, other, False, ["optics.d_min: 9 m (target <= 5 m)"])
    assert check_status.lookup(tmp_path, loaded).passed
    st = check_status.lookup(tmp_path, other)
    assert not st.passed and st.failures == ("optics.d_min: 9 m (target <= 5 m)",)
    assert check_status.lookup(tmp_path, loaded, code="other code") is None  # stale
    assert check_status.lookup(tmp_path, load_profile(MI_A2, ["targets.max_d_min_m=4"])) is None


def test_phones_says_passes_fails_or_not_checked(tmp_path, capsys):
    from adapter.cli import main

    phones = tmp_path / "phones"
    (phones / "base").mkdir(parents=True)
    (phones / "base" / "common.yaml").write_text((ROOT / "phones/base/common.yaml").read_text())
    for name in ("a", "b", "c"):
        (phones / f"{name}.yaml").write_text(MI_A2.read_text())
    (phones / "b.yaml").write_text(MI_A2.read_text().replace("angle_deg: 55", "angle_deg: 50"))
    (phones / "c.yaml").write_text(MI_A2.read_text().replace("angle_deg: 55", "angle_deg: 52"))
    out = tmp_path / "out"
    check_status.record(out, load_profile(phones / "a.yaml"), True)
    check_status.record(out, load_profile(phones / "b.yaml"), False, ["occlusion.front: x"])
    assert main(["phones", str(phones), "--out", str(out)]) == 0
    lines = {ln.split()[0]: ln for ln in capsys.readouterr().out.splitlines()[1:]}
    assert "passes check" in lines["a"]
    assert "FAILS check" in lines["b"] and "occlusion.front" in lines["b"]
    assert lines["c"].rstrip().endswith("not checked")


@pytest.mark.parametrize(
    "seed",
    # seed 1: about 900 layouts refused, most by the cradle's end edge (asked before the seat)
    [1, 2, 3],
)
def test_random_phones_get_candidates_the_sizing_accepts(random_phone_search, seed):
    r = random_phone_search(seed)  # the session's search (tests/conftest.py)
    if not r.candidates:  # said in words, per size
        assert all(o.best is None for o in r.sizes)
        assert "no layout meets the targets" in format_report(r)
        return
    _assert_sound(r)
    d = resolve(with_layout(r.setup.loaded, *_layout(r.candidates[0])))
    res = model.evaluate(design_rig(d), subject_direction(d))
    assert res.d_min_m == pytest.approx(r.candidates[0].result.d_min_m, rel=1e-12)


def _layout(e):
    return e.angle_deg, e.distance_mm, e.side_mm, e.travel_mm


def test_the_cradle_edge_check_refuses_a_view_the_gate_found_blocked():
    # found by bench/bench_optimize.py before this check: the Galaxy S23's #1 then, whose back
    # view the gate's ray trace found 0.38 % blocked by the cradle at -3 mm slider travel
    loaded = load_profile(ROOT / "phones" / "samsung_galaxy_s23.yaml")
    why = refusal(with_layout(loaded, 48.1, 27.3, 50.0, 3.0))
    assert why is not None and "cradle's end edge" in why
    from adapter.design_clearance import cradle_edge_problem, cradle_edges
    from adapter.sizing.parts import resolve_dims

    design = resolve(loaded)  # the paper-like design the library ships: its views clear it
    dims = resolve_dims(design)
    assert cradle_edge_problem(design, dims.section) is None
    edges = cradle_edges(design, dims.section)
    for e in edges.values():
        assert e.point_mm[1] == dims.cradle.outer_y_max_mm  # the end wall's outer face
        assert abs(e.point_mm[2]) >= dims.cradle.inner_half_z_mm


def test_the_edge_asked_before_the_seat_refuses_what_it_refuses_after_the_sizing():
    # the search asks the cradle's edge inside the sizing (before the costly seat): the same
    # layouts must be refused as by the whole sizing followed by the edge
    from adapter.design_clearance import cradle_edge_problem
    from adapter.sizing.parts import resolve_dims

    loaded = load_profile(ROOT / "phones" / "samsung_galaxy_s23.yaml")
    design = resolve(loaded)
    seen = []
    dims = resolve_dims(design, seen.append)
    assert seen == [dims.section]  # the section the cradle is built with
    rng = np.random.default_rng(8)
    kinds = set()
    for a, d in zip(
        rng.uniform(46, 50, 16).round(1), rng.uniform(20, 36, 16).round(1), strict=True
    ):
        cand = with_layout(loaded, float(a), float(d), 50.0, 3.0)
        sizing = refusal(cand, edge=False)
        if sizing is None:
            cd = resolve(cand)
            edge = cradle_edge_problem(cd, resolve_dims(cd).section)
            assert refusal(cand) == edge
            kinds.add("edge" if edge else "accepted")
        else:
            assert refusal(cand) is not None
            kinds.add("sizing")
    assert kinds == {"edge", "accepted", "sizing"}  # the sample meets all three


def test_the_cradle_edge_probes_a_long_thin_sliver_the_gate_found_blocked(tmp_path):
    # bench_optimize's random_12_12: its #1 passed the edge check (a lattice of 12 probes per
    # edge of the blocked sliver, 4 mm apart along it) and the gate found 0.01 % of the front
    # view's common field blocked by the cradle at -2 mm; probes at the gate's ray pitch find it
    rng = np.random.default_rng(12)
    for _ in range(13):
        data = random_profile(rng).data
    path = tmp_path / "random_12_12.yaml"
    path.write_text(yaml.safe_dump(data))
    why = refusal(with_layout(load_profile(path), 47.0, 58.3, 50.0, 2.0))
    assert why is not None and "at slider -2 mm the front view" in why and "end edge" in why


@pytest.mark.parametrize("command", [["optimize", "phones/mi_a2.yaml"], ["phones"]])
def test_optimize_and_phones_do_not_import_the_cad(tmp_path, command):
    import subprocess
    import sys

    code = (
        "import sys; from adapter.cli import main; "
        f"rc = main({[*command, '--out', str(tmp_path)]!r}); "
        "assert 'build123d' not in sys.modules and 'OCP' not in sys.modules, 'CAD imported'; "
        "assert 'manifold3d' not in sys.modules, 'CAD imported'; "
        "raise SystemExit(rc)"
    )
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_optimize_refuses_min_gap_and_bad_distance(tmp_path, capsys):
    from adapter.cli import main

    assert main(["optimize", str(MI_A2), "--distance-m", "0", "--out", str(tmp_path)]) == 2
    assert "--distance-m" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # argparse: the folklore option is gone
        main(["optimize", str(MI_A2), "--min-gap-mm", "12", "--out", str(tmp_path)])
    assert exc.value.code == 2
