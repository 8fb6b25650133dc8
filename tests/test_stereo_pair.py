"""The predicted stereo pair and its OpenCV YAML file."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from adapter.report.opencv_yaml import stereo_yaml
from analysis.reflection import virtual_camera
from analysis.stereo import Intrinsics, predicted_pair, relative_pose


def _random_pose(rng) -> np.ndarray:
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = q, rng.normal(scale=50, size=3)
    return m


def test_relative_pose_maps_points_between_cameras():
    rng = np.random.default_rng(7)
    for _ in range(20):
        a, b = _random_pose(rng), _random_pose(rng)
        r, t = relative_pose(a, b)
        p_world = rng.normal(scale=100, size=3)
        x1 = np.linalg.inv(a) @ np.append(p_world, 1)
        x2 = np.linalg.inv(b) @ np.append(p_world, 1)
        assert r @ x1[:3] + t == pytest.approx(x2[:3], abs=1e-9)


def test_raw_reflection_is_refused():
    raw = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="not a proper rotation"):
        relative_pose(raw, np.eye(4))


def test_virtual_cameras_of_a_symmetric_rig_are_parallel_at_45_deg():
    # Two cameras back to back along z, mirrors at 45 deg: both virtual axes point along +y and
    # the baseline is along the phone normal. With both sensors' x along +y, the image y axes
    # are opposite (y = axis x image_x), so after the flip the images differ by a half turn
    # about the shared axis: the paper's "flip and rotate the images" before calibrating.
    beta = math.radians(45)
    cams, virtuals = [], []
    for sign in (-1.0, 1.0):
        cam = np.eye(4)
        axis = np.array([0, 0, sign])
        x = np.array([0, 1.0, 0])
        cam[:3, 0], cam[:3, 1], cam[:3, 2] = x, np.cross(axis, x), axis
        cam[:3, 3] = [0, 0, sign * 4]
        m = cam[:3, 3] + 25 * axis
        n = np.array([0, math.sin(beta), -sign * math.cos(beta)])
        virt, flip = virtual_camera(cam, m, n)
        cams.append(cam)
        virtuals.append(virt)
    intr = Intrinsics(4000, 3000, 65.0)
    pair = predicted_pair(virtuals[0], intr, virtuals[1], intr, flip)
    assert pair.rotation == pytest.approx(np.diag([-1.0, -1.0, 1.0]), abs=1e-12)
    assert pair.rotation_angle_deg == pytest.approx(180)
    assert pair.baseline_mm == pytest.approx(8 + 4 * 25 * math.cos(beta) ** 2)


def _read_opencv_yaml(text: str) -> dict:
    class Loader(yaml.SafeLoader):
        pass

    def matrix(loader, node):
        m = loader.construct_mapping(node, deep=True)
        return np.array(m["data"], dtype=float).reshape(m["rows"], m["cols"])

    Loader.add_constructor("tag:yaml.org,2002:opencv-matrix", matrix)
    assert text.startswith("%YAML:1.0\n")
    return yaml.load(text.split("\n", 1)[1], Loader=Loader)  # noqa: S506 - own loader


def test_opencv_yaml_round_trips():
    rng = np.random.default_rng(3)
    a, b = _random_pose(rng), _random_pose(rng)
    pair = predicted_pair(a, Intrinsics(4000, 3000, 63.1), b, Intrinsics(5184, 3880, 67.8), 0)
    data = _read_opencv_yaml(stereo_yaml(pair, ["predicted from the design"]))
    assert data["K1"] == pytest.approx(pair.camera1.matrix())
    assert data["K2"][0, 0] == pytest.approx(pair.camera2.focal_px)
    assert data["R"] == pytest.approx(pair.rotation, abs=1e-9)
    assert data["T"].ravel() == pytest.approx(pair.translation_mm, abs=1e-8)
    assert data["D1"].shape == (1, 5) and not data["D1"].any()
    assert (data["image_width_2"], data["image_height_2"]) == (5184, 3880)


def test_opencv_reads_it_if_installed(tmp_path):
    cv2 = pytest.importorskip("cv2", reason="OpenCV is optional; PyYAML checks the format")
    rng = np.random.default_rng(4)
    pair = predicted_pair(
        _random_pose(rng),
        Intrinsics(4000, 3000, 63.1),
        _random_pose(rng),
        Intrinsics(4000, 3000, 63.1),
        0,
    )
    path = tmp_path / "stereo.yml"
    path.write_text(stereo_yaml(pair, ["x"]))
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    assert fs.getNode("R").mat() == pytest.approx(pair.rotation, abs=1e-9)
