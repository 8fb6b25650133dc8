"""`simulate` through the built adapter (CAD): images and ground truth a user can calibrate."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from PIL import Image

from tests.conftest import MI_A2, run_cli

pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    r = run_cli("simulate", str(MI_A2), "--pairs", "3", "--scale", "0.08", "--seed", "4",
                "--supersample", "2", "--out", str(out))  # fmt: skip
    assert r.returncode == 0, r.stderr
    return out / "mi_a2.simulated"


def test_simulate_writes_images_as_the_phone_saves_them(simulated):
    truth = json.loads((simulated / "truth.json").read_text())
    assert truth["mirrors"] == "read off the built arms"
    assert truth["image_size_px"] == {"back": [320, 240], "front": [415, 310]}
    for name in truth["pairs"]:
        for cam in ("front", "back"):
            img = np.asarray(Image.open(simulated / "pairs" / f"{name}_{cam}.png"))
            assert img.shape[:2][::-1] == tuple(truth["image_size_px"][cam])
            # the adapter shows flat grey (R = G = B) beside the mirror's view
            grey = (img[..., 0] == img[..., 1]) & (img[..., 1] == img[..., 2])
            assert grey.mean() > 0.02
    fig = truth["figure"]
    assert len(fig["keypoints_back_mm"]) == 25 and all(fig["keypoints_back_visible"])
    kp = json.loads((simulated / "figure" / "figure_back_keypoints.json").read_text())
    assert len(kp["people"][0]["pose_keypoints_2d"]) == 75


def test_simulate_refuses_a_bad_scale(tmp_path):
    r = run_cli("simulate", str(MI_A2), "--scale", "3", "--no-cad", "--out", str(tmp_path))
    assert r.returncode == 2 and "--scale" in r.stderr
    assert not any(tmp_path.iterdir())


def test_simulated_camera_views_for_the_report(built_mi_a2_for_views):
    from adapter.report.simulated_views import CAMERA_VIEW_NAMES, simulated_view_figures

    design, rig, meshes = built_mi_a2_for_views
    figs = simulated_view_figures(design, rig, meshes)
    assert set(figs) == set(CAMERA_VIEW_NAMES.values())
    back = np.asarray(Image.open(io.BytesIO(figs["camera_sim_back"].png)))
    assert back.shape[:2] == (180, 240)
    grey = (back[..., 0] == back[..., 1]) & (back[..., 1] == back[..., 2])
    figure = back[..., 0] > back[..., 2] + 60  # the orange figure in the mirror
    # the arm in grey beside the mirror (the slide-in pocket has no lips standing proud)
    assert grey.mean() > 0.01 and figure.sum() > 20


@pytest.fixture(scope="module")
def built_mi_a2_for_views(mi_a2):
    from adapter.gate.poses import built_rig

    design, built = mi_a2.design, mi_a2.built  # the session's build (tests/conftest.py)
    rig, _ = built_rig(built)
    return design, rig, built.placed_meshes(0.0)
