"""The sweep's random profiles are valid files, reproducible from the seed, and span the
schema's ranges."""

from __future__ import annotations

import numpy as np
import yaml

from adapter.profile import load_profile
from adapter.sweep_profiles import random_profile


def test_200_seeded_profiles_load_from_files(tmp_path):
    rng = np.random.default_rng(2026)
    angles = []
    for i in range(200):
        drawn = random_profile(rng)
        path = tmp_path / f"p{i}.yaml"
        path.write_text(yaml.safe_dump(drawn.data))
        angles.append(load_profile(path).profile.design.mirror.angle_deg)
    assert min(angles) < 35 and max(angles) > 70  # the whole 30..75 deg range is visited


def test_same_seed_same_profiles():
    a = [random_profile(np.random.default_rng(5)).data for _ in range(3)]
    b = [random_profile(np.random.default_rng(5)).data for _ in range(3)]
    assert a == b
