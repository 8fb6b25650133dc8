"""Calibrate and measure on simulated images of the paper's design (no CAD: the designed rig,
rendered in numpy), and their bad input. Small images, seeded."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from adapter.calibration.boards import parse_board
from adapter.design import resolve
from adapter.errors import ProfileError
from adapter.optics import design_rig
from adapter.profile import load_profile
from adapter.simulation import openpose_json, simulate
from tests.conftest import MI_A2, ROOT, run_cli

SCALE = 0.15
PAIRS = 6


@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    """Simulated pairs and figure of the Mi A2 written as a user's folder, once per module."""
    loaded = load_profile(str(MI_A2), [])
    design = resolve(loaded)
    board = parse_board("chessboard:9x6:40")
    images, truth = simulate(design, design_rig(design), board, PAIRS, 3, SCALE, 3)
    root = tmp_path_factory.mktemp("sim")
    for rel, img in images.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(img).save(root / rel)
    fig = truth["figure"]
    for n in ("front", "back"):
        data = openpose_json(fig[f"keypoints_{n}_px"], fig[f"keypoints_{n}_visible"])
        (root / "figure" / f"{n}.json").write_text(json.dumps(data))
    return root, truth, design


@pytest.fixture(scope="module")
def calibrated(sim, tmp_path_factory):
    root, truth, _ = sim
    out = tmp_path_factory.mktemp("out")
    r = run_cli("calibrate", str(MI_A2), str(root / "pairs"), "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out / "mi_a2.calibration", r


def test_ground_truth_corners_are_where_the_detector_finds_them(sim):
    """The renderer and the ground-truth projection agree to a fraction of a pixel."""
    import cv2

    from adapter.calibration.boards import detect

    root, truth, _ = sim
    board = parse_board(truth["board"])
    name = "pair01"
    for cam in ("back", "front"):
        gray = np.asarray(Image.open(root / "pairs" / f"{name}_{cam}.png").convert("L"))
        det = detect(board, np.ascontiguousarray(gray[:, ::-1]))
        assert det is not None
        true = np.array(truth["pairs"][name][f"corners_{cam}_px"])
        true[:, 0] = gray.shape[1] - 1 - true[:, 0]
        err = min(np.abs(det.image_px - true).max(), np.abs(det.image_px[::-1] - true).max())
        assert err < 0.6, (cam, err)
        assert cv2 is not None


def _corner_bias(sim, refine: bool) -> tuple[np.ndarray, float]:
    """(mean detected - true corner (2,), mean outward scale of the detected board) over every
    view of the simulated pairs, in the flipped images' pixels."""
    from adapter.calibration.boards import detect

    root, truth, _ = sim
    board = parse_board(truth["board"])
    errs, scales = [], []
    for name, entry in truth["pairs"].items():
        for cam in ("back", "front"):
            gray = np.asarray(Image.open(root / "pairs" / f"{name}_{cam}.png").convert("L"))
            det = detect(board, np.ascontiguousarray(gray[:, ::-1]), refine=refine)
            true = np.array(entry[f"corners_{cam}_px"])
            true[:, 0] = gray.shape[1] - 1 - true[:, 0]
            px = det.image_px
            if np.abs(px[::-1] - true).max() < np.abs(px - true).max():
                px = px[::-1]  # the chessboard's other order
            rel = true - true.mean(axis=0)
            errs.append(px - true)
            scales.append(float(np.sum((px - true) * rel) / np.sum(rel * rel)))
    return np.concatenate(errs).mean(axis=0), float(np.mean(scales))


def test_refined_corners_have_no_bias(sim):
    """The chessboard detector alone finds every board about 0.1 % too large (0.07 deg of the
    virtual axes' angle at this size, 0.15 deg at a tenth); cornerSubPix at full size does
    not."""
    mean, scale = _corner_bias(sim, refine=True)
    assert np.abs(mean).max() < 0.006 and abs(scale) < 1.5e-4, (mean, scale)
    raw_mean, raw_scale = _corner_bias(sim, refine=False)
    # the bias the refinement removes
    assert np.abs(raw_mean).max() > 0.008 and raw_scale > 2e-4, (raw_mean, raw_scale)


def test_calibration_recovers_the_design_noise_free(calibrated):
    folder, _ = calibrated
    cal = json.loads((folder / "calibration.json").read_text())
    vs = cal["vs_design"]
    # the targets are 0.5 mm and 0.1 deg; unrefined corners gave -0.12 mm, -0.067 deg here
    assert abs(vs["baseline_mm"]["measured"] - vs["baseline_mm"]["design"]) < 0.1
    axes = vs["virtual_axes_angle_deg"]
    assert abs(axes["measured"] - axes["design"]) < 0.04
    assert abs(vs["mirror_dihedral_deg"]["measured"] - vs["mirror_dihedral_deg"]["design"]) < 0.1
    est = vs["equal_mirrors_estimate"]
    assert abs(est["angle_deg"] - 55) < 0.2 and abs(est["distance_mm"] - 25) < 1.0
    assert cal["rms_px"] < 0.5
    assert sorted(cal["per_pair_rms_px"]) == sorted(cal["plane_distance_mm"])
    assert len(cal["pairs_used"]) == PAIRS
    assert (folder / "reprojection_errors.png").stat().st_size > 1000


def test_stereo_calibration_yml_reads_with_opencv(calibrated, sim):
    import cv2

    folder, _ = calibrated
    _, truth, _ = sim
    fs = cv2.FileStorage(str(folder / "stereo_calibration.yml"), cv2.FILE_STORAGE_READ)
    t = fs.getNode("T").mat().ravel()
    r = fs.getNode("R").mat()
    assert np.allclose(r.T @ r, np.eye(3), atol=1e-9)
    assert fs.getNode("camera_1").string() == "back"
    assert int(fs.getNode("image_width_1").real()) == truth["image_size_px"]["back"][0]
    assert fs.getNode("profile_sha256").string() == load_profile(str(MI_A2), []).digest()
    e, f = fs.getNode("E").mat(), fs.getNode("F").mat()
    assert e.shape == f.shape == (3, 3)
    assert 40 < np.linalg.norm(t) < 50
    fs.release()


def test_measure_recovers_the_figure(calibrated, sim, tmp_path):
    folder, _ = calibrated
    root, truth, _ = sim
    r = run_cli(
        "measure", str(MI_A2), "--calibration", str(folder / "stereo_calibration.yml"),
        "--front", str(root / "figure" / "front.json"),
        "--back", str(root / "figure" / "back.json"),
        "--keypoint-noise-px", "0.3", "--out", str(tmp_path),
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "mi_a2.measure" / "measure.json").read_text())
    true = truth["figure"]["segments_cm"]
    errs = [abs(s["length_cm"] - true[n]) for n, s in m["segments_cm"].items()]
    # noise-free keypoints: only the calibration's own error (sub-pixel at a 0.15 scale)
    assert np.mean(errs) < 3.0, errs
    pts = np.array(truth["figure"]["keypoints_back_mm"])
    got = np.array([m["keypoints_3d_mm"][k] for k in truth["figure"]["keypoints"]])
    assert np.median(np.linalg.norm(got - pts, axis=1)) < 0.03 * np.median(pts[:, 2])
    assert all(s["uncertainty_cm"] > 0 for s in m["segments_cm"].values())


def _write_kp(path, count):
    path.write_text(json.dumps({"people": [{"pose_keypoints_2d": [1.0] * (3 * count)}]}))


@pytest.mark.parametrize(
    "case, needle",
    [
        ("wrong_length", "75 values"),
        ("other_phone", "not of"),
        ("missing_file", "no such keypoint file"),
    ],
)
def test_measure_bad_input_exits_2_and_writes_nothing(calibrated, tmp_path, case, needle, cli):
    folder, _ = calibrated
    cal = folder / "stereo_calibration.yml"
    front, back = tmp_path / "f.json", tmp_path / "b.json"
    _write_kp(front, 25)
    _write_kp(back, 24 if case == "wrong_length" else 25)
    profile = str(ROOT / "phones" / "google_pixel_7.yaml") if case == "other_phone" else str(MI_A2)
    if case == "missing_file":
        back.unlink()
    out = tmp_path / "out"
    r = cli("measure", profile, "--calibration", str(cal), "--front", str(front),
            "--back", str(back), "--out", str(out))  # fmt: skip
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_calibrate_bad_input(sim, tmp_path, cli):
    root, _, _ = sim
    out = tmp_path / "out"
    # a wrong board spec
    r = cli("calibrate", str(MI_A2), str(root / "pairs"), "--board", "chess:9x6", "--out", str(out))
    assert r.returncode == 2 and "unknown board kind" in r.stderr
    # a missing partner, an unreadable image
    bad = tmp_path / "bad"
    bad.mkdir()
    for p in sorted((root / "pairs").iterdir())[:4]:
        (bad / p.name).write_bytes(p.read_bytes())
    (bad / "lonely_front.png").write_bytes((root / "pairs" / "pair01_front.png").read_bytes())
    r = cli("calibrate", str(MI_A2), str(bad), "--out", str(out))
    assert r.returncode == 2 and "lonely_back" in r.stderr
    (bad / "lonely_back.png").write_bytes(b"not a png")
    r = cli("calibrate", str(MI_A2), str(bad), "--out", str(out))
    assert r.returncode == 2 and "cannot read the image" in r.stderr
    # too few pairs (two), a pair whose board is missing in one view named and skipped
    (bad / "lonely_front.png").unlink()
    (bad / "lonely_back.png").unlink()
    r = cli("calibrate", str(MI_A2), str(bad), "--out", str(out))
    assert r.returncode == 2 and "at least 3" in r.stderr
    assert not out.exists()


def test_board_specs():
    b = parse_board("charuco:8x6:40:30:5X5_100")
    assert b.dictionary == "DICT_5X5_100" and b.object_points().shape == (35, 3)
    assert parse_board("chessboard:9x6:25").object_points().shape == (54, 3)
    for spec, rule in [
        ("chessboard:9x6", "expected chessboard"),
        ("chessboard:9by6:25", "COLSxROWS"),
        ("chessboard:9x6:-1", "positive"),
        ("charuco:8x6:40:50:5X5_100", "smaller than SQUARE_MM"),
        ("charuco:8x6:40:30:NOPE", "unknown ArUco dictionary"),
        ("charuco:30x30:40:30:4X4_50", "needs"),
    ]:
        with pytest.raises(ProfileError) as exc:
            parse_board(spec)
        assert rule in str(exc.value)


def test_charuco_markers_catch_an_app_that_mirrors_its_front_images(tmp_path):
    """A front camera app that saves mirrored images: the markers decode only unflipped, so
    that view is not flipped again, and the calibration still finds the design."""
    from adapter.calibration.run import run_calibration

    loaded = load_profile(str(MI_A2), [])
    design = resolve(loaded)
    board = parse_board("charuco:8x6:50:37:DICT_5X5_100")
    images, _ = simulate(design, design_rig(design), board, 4, 2, SCALE, 3)
    (tmp_path / "pairs").mkdir()
    for rel, img in images.items():
        if rel.startswith("pairs/"):
            img = img[:, ::-1] if rel.endswith("_front.png") else img
            Image.fromarray(np.ascontiguousarray(img)).save(tmp_path / rel)
    out = run_calibration(
        loaded, lambda extra: load_profile(str(MI_A2), extra), tmp_path / "pairs", board,
        tmp_path / "cal",
    )  # fmt: skip
    assert (
        out["flips"]["front"]["axis"] == "none"
        and "already mirrored" in out["flips"]["front"]["why"]
    )
    assert out["flips"]["back"]["axis"] == "x"
    vs = out["vs_design"]
    assert abs(vs["baseline_mm"]["measured"] - vs["baseline_mm"]["design"]) < 3.0
    assert abs(vs["mirror_dihedral_deg"]["measured"] - vs["mirror_dihedral_deg"]["design"]) < 0.5


def test_exif_orientation_is_applied_and_reported(tmp_path):
    from adapter.calibration.images import load_image

    upright = np.zeros((30, 40), np.uint8)
    upright[:5, :5] = 255  # a white top-left corner
    im = Image.fromarray(upright[::-1, ::-1].copy())  # stored rotated by 180 deg
    exif = Image.Exif()
    exif[0x0112] = 3
    im.save(tmp_path / "x.jpg", exif=exif, quality=100)
    got = load_image(tmp_path / "x.jpg")
    assert got.orientation_applied == "rotated 180 deg"
    assert got.gray[:5, :5].mean() > 200 and got.gray[-5:, -5:].mean() < 50


def test_measure_reads_coco17_as_well(calibrated, sim):
    """The same figure's keypoints in COCO-17 order give the same lengths as in BODY_25."""
    from adapter.calibration.files import read_calibration
    from adapter.calibration.keypoints import measure
    from analysis.body import BODY_25, COCO_17

    folder, _ = calibrated
    _, truth, _ = sim
    loaded = load_profile(str(MI_A2), [])
    cal = read_calibration(folder / "stereo_calibration.yml", loaded.name, loaded.digest())
    fig = truth["figure"]
    kp = {
        n: np.hstack([np.array(fig[f"keypoints_{n}_px"]), np.ones((25, 1))])
        for n in ("front", "back")
    }
    body = measure(cal, kp["front"], kp["back"], BODY_25, 0.3, 0.3, 50, 0)
    order = [BODY_25.index(n) for n in COCO_17]
    coco = measure(cal, kp["front"][order], kp["back"][order], COCO_17, 0.3, 0.3, 50, 0)
    for seg, s in body["segments_cm"].items():
        assert coco["segments_cm"][seg]["length_cm"] == pytest.approx(s["length_cm"], abs=1e-6)
    # a keypoint under the threshold in one view drops the segments through it
    kp["front"][BODY_25.index("LKnee"), 2] = 0.1
    low = measure(cal, kp["front"], kp["back"], BODY_25, 0.3, 0.3, 50, 0)
    assert low["keypoints_3d_mm"]["LKnee"] is None
    assert low["segments_cm"]["lower_leg_left"]["length_cm"] is None
    assert low["segments_cm"]["lower_leg_right"]["length_cm"] is not None


def test_a_pair_without_the_board_in_one_view_is_named_and_skipped(sim, tmp_path):
    from adapter.calibration.run import run_calibration

    root, _, _ = sim
    pairs = tmp_path / "pairs"
    pairs.mkdir()
    for p in (root / "pairs").iterdir():
        (pairs / p.name).write_bytes(p.read_bytes())
    blank = np.full_like(np.asarray(Image.open(pairs / "pair02_front.png")), 128)
    Image.fromarray(blank).save(pairs / "pair02_front.png")
    loaded = load_profile(str(MI_A2), [])
    out = run_calibration(
        loaded, lambda extra: load_profile(str(MI_A2), extra), pairs,
        parse_board("chessboard:9x6:40"), tmp_path / "cal",
    )  # fmt: skip
    assert out["pairs_skipped"] == {"pair02": "no board found in the front view"}
    assert "pair02" not in out["pairs_used"] and len(out["pairs_used"]) == PAIRS - 1


def test_tracing_only_the_boards_window_changes_no_pixel():
    """`render_over` on the empty room's image, in `object_window`, gives `render`'s image of
    the whole scene pixel for pixel, tracing a fraction of it; a window that cuts the board
    does not."""
    from adapter.calibration.boards import BOARD_MARGIN_SQUARES, pattern_image
    from adapter.simulation import PATTERN_PX_PER_MM, object_window, scaled_cameras
    from analysis.render import Board, Scene, render, render_over
    from analysis.scenes import board_poses
    from analysis.views import rig_views

    design = resolve(load_profile(str(MI_A2), []))
    rig = design_rig(design)
    board = parse_board("chessboard:9x6:40")
    pose = board_poses(rig_views(rig), board.outline_mm(), 1, 5)[0]
    margin = BOARD_MARGIN_SQUARES * board.square_mm
    pattern = pattern_image(board, PATTERN_PX_PER_MM)
    up = design.cameras["front"].axis
    scene = Scene(up, boards=(Board(pattern, board.extent_mm(), (-margin, -margin), pose),))
    outline = board.outline_mm() @ pose[:3, :3].T + pose[:3, 3]
    for cam in scaled_cameras(design, rig, 0.05).values():
        args = (cam["k"], cam["real"].camera2phone)
        w, h = cam["size"]
        full, _ = render(*args, cam["size"], cam["mirror"], scene, supersample=3)
        room, _ = render(*args, cam["size"], cam["mirror"], Scene(up), supersample=3)
        x0, y0, x1, y1 = window = object_window(cam, outline)
        assert (x1 - x0) * (y1 - y0) < 0.3 * w * h
        part = render_over(room, *args, window, cam["mirror"], scene, supersample=3)
        assert np.array_equal(part, full) and not np.array_equal(room, full)
        cut = (x0, y0, (x0 + x1) // 2, y1)
        assert not np.array_equal(render_over(room, *args, cut, cam["mirror"], scene), full)
