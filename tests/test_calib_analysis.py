"""Projection, triangulation, the body model and the predicted measurement error (no CAD)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adapter.calibration.predicted import design_pair, mirror_dihedral_deg
from adapter.design import resolve
from adapter.measurement_prediction import predicted_errors, virtual_cameras
from adapter.profile import load_profile
from analysis.body import (
    BODY_25,
    PAPER_PERSON_CM,
    PAPER_SEGMENT,
    segment_lengths_mm,
    standing_keypoints,
)
from analysis.measurement_error import segment_errors
from analysis.pinhole import Camera, flip_x, pose_from_rt, rotation_about, triangulate
from tests.conftest import MI_A2, ROOT

MI_A2_OPTIMIZED = ROOT / "phones" / "mi_a2_optimized.yaml"


def _pair():
    k = np.array([[800.0, 0, 320], [0, 800.0, 240], [0, 0, 1]])
    r = rotation_about(np.array([0.0, 1.0, 0.0]), math.radians(-3))
    cam2 = Camera(k, pose_from_rt(r, np.array([-60.0, 0, 0])), 640, 480)
    return Camera(k, np.eye(4), 640, 480), cam2


def test_triangulation_inverts_projection():
    c1, c2 = _pair()
    rng = np.random.default_rng(1)
    pts = rng.uniform([-500, -400, 1500], [500, 400, 4000], (50, 3))
    got = triangulate(c1.projection(), c2.projection(), c1.project(pts), c2.project(pts))
    assert np.allclose(got, pts, atol=1e-6 * 4000)
    assert np.all(np.isnan(triangulate(c1.projection(), c2.projection(),
                                       np.full((2, 2), np.nan), c2.project(pts[:2]))))  # fmt: skip


def test_triangulation_of_noisy_pixels_does_not_depend_on_the_frame():
    """The same noisy pixels give the same points whether the world is camera 1's frame or a
    frame 2 m away (reprojection error refined: frame-invariant); the linear estimate alone
    does not (its algebraic error depends on the frame), and it reprojects worse."""
    from analysis.pinhole import linear_triangulation

    c1, c2 = _pair()
    rng = np.random.default_rng(2)
    pts = rng.uniform([-500, -400, 1500], [500, 400, 4000], (200, 3))
    uv1 = c1.project(pts) + rng.normal(0, 3.0, (200, 2))
    uv2 = c2.project(pts) + rng.normal(0, 3.0, (200, 2))
    moved = pose_from_rt(rotation_about(np.array([1.0, 0, 0]), 0.4), np.array([0, 2000.0, 0]))
    cams_moved = [Camera(c.k, moved @ c.camera2world, 640, 480) for c in (c1, c2)]
    here = triangulate(c1.projection(), c2.projection(), uv1, uv2)
    there = triangulate(cams_moved[0].projection(), cams_moved[1].projection(), uv1, uv2)
    back = (here @ moved[:3, :3].T) + moved[:3, 3]
    assert np.abs(there - back).max() < 1e-6 * 4000

    def reproj(x, a, b):
        return np.mean(np.linalg.norm(a.project(x) - uv1, axis=1) ** 2
                       + np.linalg.norm(b.project(x) - uv2, axis=1) ** 2)  # fmt: skip

    lin_here = linear_triangulation(c1.projection(), c2.projection(), uv1, uv2)
    lin_there = linear_triangulation(
        cams_moved[0].projection(), cams_moved[1].projection(), uv1, uv2
    )
    assert np.abs(lin_there - (lin_here @ moved[:3, :3].T + moved[:3, 3])).max() > 1.0
    assert reproj(here, c1, c2) < reproj(lin_here, c1, c2)


def test_flip_is_an_involution():
    uv = np.array([[0.0, 1.0], [639.0, 5.0], [100.25, 3.0]])
    assert np.allclose(flip_x(flip_x(uv, 640), 640), uv)
    assert flip_x(uv, 640)[0, 0] == 639.0


def test_body_model_has_the_papers_lengths():
    lengths = segment_lengths_mm(standing_keypoints(1800.0))
    for seg, mm in lengths.items():
        assert mm / 10 == pytest.approx(PAPER_PERSON_CM[PAPER_SEGMENT[seg]], abs=1e-9)
    tall = segment_lengths_mm(standing_keypoints(1900.0))
    assert tall["upper_leg_left"] / lengths["upper_leg_left"] == pytest.approx(1900 / 1800)
    assert len(standing_keypoints(1700.0)) == len(BODY_25) == 25


def test_monte_carlo_error_scales_with_noise_and_vanishes_without_it():
    c1, c2 = _pair()
    pts = np.array([standing_keypoints(1800.0)[n] for n in BODY_25])
    pts = pts[:, [0, 2, 1]] * [1, -1, 1] + [0, 900, 3000]  # upright in front of the cameras
    zero = segment_errors(c1, c2, pts, 0.0, 10, 0)
    assert all(abs(e.rms_mm) < 1e-6 for e in zero.values())
    one = segment_errors(c1, c2, pts, 0.02, 4000, 0)
    two = segment_errors(c1, c2, pts, 0.04, 4000, 0)  # small: linear
    for n in one:  # depth errors enter a length across the view at second order: not linear
        assert one[n].rms_mm < two[n].rms_mm < 4.5 * one[n].rms_mm
    assert segment_errors(c1, c2, pts, 1.0, 200, 7) == segment_errors(c1, c2, pts, 1.0, 200, 7)


def test_segment_errors_equal_a_triangulation_of_every_keypoint():
    """Only the keypoints a segment joins are triangulated: the errors are exactly those of
    triangulating all 25 from the same seeded noise."""
    from analysis.measurement_error import segment_index_pairs

    c1, c2 = _pair()
    pts = np.array([standing_keypoints(1800.0)[n] for n in BODY_25])
    pts = pts[:, [0, 2, 1]] * [1, -1, 1] + [0, 900, 3000]
    got = segment_errors(c1, c2, pts, 1.5, 300, 4)
    rng = np.random.default_rng(4)
    uv = [c.project(pts) for c in (c1, c2)]
    noisy = [u[None] + rng.normal(0.0, 1.5, (300, *u.shape)) for u in uv]
    xyz = triangulate(c1.projection(), c2.projection(), noisy[0], noisy[1])
    for name, (a, b) in segment_index_pairs(BODY_25).items():
        err = np.linalg.norm(xyz[:, a] - xyz[:, b], axis=-1) - np.linalg.norm(pts[a] - pts[b])
        assert got[name].rms_mm == float(np.sqrt(np.mean(err**2)))
        assert got[name].bias_mm == float(np.mean(err))


def test_predicted_error_grows_with_distance_and_shrinks_with_the_optimized_design():
    paper = predicted_errors(resolve(load_profile(str(MI_A2), [])), trials=400)
    opt = resolve(load_profile(str(ROOT / "phones" / "mi_a2_optimized.yaml"), []))
    better = predicted_errors(opt, trials=400)
    assert paper["at"]["d_min"]["distance_m"] < paper["at"]["working_distance"]["distance_m"]
    assert paper["at"]["d_min"]["mean_abs_cm"] < paper["at"]["working_distance"]["mean_abs_cm"]
    # larger baseline and a nearer d_min: the optimized Mi A2 measures far better at its d_min
    assert better["at"]["d_min"]["mean_abs_cm"] < 0.2 * paper["at"]["d_min"]["mean_abs_cm"]
    assert set(paper["at"]["d_min"]["segments"]) == set(PAPER_SEGMENT)


def test_dihedral_from_the_relative_rotation_is_the_mirrors_angle():
    for angle in (50.0, 55.0):
        design = resolve(load_profile(str(MI_A2), [f"design.mirror.angle_deg={angle}"]))
        n1, n2 = (design.mirrors[n].normal for n in ("front", "back"))
        want = math.degrees(math.acos(abs(float(n1 @ n2))))
        assert mirror_dihedral_deg(design, design_pair(design).rotation) == pytest.approx(want)
    cams = virtual_cameras(design)
    assert np.linalg.det(cams["back"].camera2world[:3, :3]) == pytest.approx(1.0)


def test_calibrate_measure_and_the_prediction_do_not_import_the_cad():
    import subprocess
    import sys

    code = (
        "import sys, adapter.calibration.run, adapter.calibration.keypoints, adapter.simulation, "
        "adapter.measurement_prediction, adapter.report.measurement, adapter.commands.calibrate, "
        "adapter.commands.measure, adapter.commands.simulate; "
        "assert 'build123d' not in sys.modules and 'OCP' not in sys.modules, 'CAD imported'"
    )
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_analyze_gives_the_predicted_error(tmp_path):
    import json

    from tests.conftest import run_cli

    r = run_cli("analyze", str(MI_A2), "--no-plots", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "predicted body-length error (3 px keypoint noise" in r.stdout
    data = json.loads((tmp_path / "mi_a2.analysis" / "analysis.json").read_text())
    pred = data["predicted_measurement_error"]
    assert set(pred["at"]) == {"d_min", "working_distance"}
    assert pred["at"]["working_distance"]["distance_m"] == 5.0


def test_analyze_takes_the_keypoint_noise(tmp_path):
    """The option reaches the prediction and is recorded: three times the noise gives between
    three and nine times the error (the spread grows with the noise, the bias with its
    square)."""
    import json

    from tests.conftest import run_cli

    r = run_cli(
        "analyze", str(MI_A2_OPTIMIZED), "--no-plots", "--keypoint-noise-px", "1",
        "--out", str(tmp_path),
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "predicted body-length error (1 px keypoint noise" in r.stdout
    pred = json.loads((tmp_path / "mi_a2_optimized.analysis" / "analysis.json").read_text())[
        "predicted_measurement_error"
    ]
    assert pred["keypoint_noise_px"] == 1.0
    design = resolve(load_profile(str(MI_A2_OPTIMIZED), []))
    default = predicted_errors(design, trials=pred["trials"])
    assert default["keypoint_noise_px"] == 3.0
    for at in ("d_min", "working_distance"):
        ratio = default["at"][at]["mean_abs_cm"] / pred["at"][at]["mean_abs_cm"]
        assert 2.7 < ratio < 9.0, (at, ratio)


@pytest.mark.parametrize("value", ["-1", "101", "nan"])
def test_analyze_refuses_a_bad_keypoint_noise(tmp_path, value):
    from tests.conftest import run_cli

    r = run_cli("analyze", str(MI_A2), "--keypoint-noise-px", value, "--out", str(tmp_path))
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("--keypoint-noise-px") and "Traceback" not in r.stderr
    assert not any(tmp_path.iterdir())


def test_report_section_of_the_predicted_error():
    from adapter.report.document import Table
    from adapter.report.measurement import measurement_section

    pred = predicted_errors(resolve(load_profile(str(MI_A2), [])), trials=100)
    section = measurement_section({"predicted_measurement_error": pred})
    table = next(b for b in section.blocks if isinstance(b, Table))
    assert len(table.rows) == len(PAPER_SEGMENT) + 1 and len(table.headers) == 3
    assert "d min 4.50 m" in table.headers[1]
    empty = measurement_section({"predicted_measurement_error": {**pred, "at": {}}})
    assert "No prediction" in empty.blocks[0].text
