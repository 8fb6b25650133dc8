"""The paper's closed forms reproduce its own numbers (section III, "Selecting parameters"),
and the places where the paper's printed numbers do not follow from its equations are recorded.

Reference values (the project's optics notes), computed independently from the paper's equations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis import paper

# From the optics note (independent evaluation of the paper's equations).
REFERENCE = dict(
    alpha_l_deg=12.993,
    alpha_r_deg=34.089,
    alpha_virtual_deg=47.082,
    alpha_in_deg=14.089,
    d_min_m=3.6855,
    common_fov_pct=29.10,
)


def sig4(x: float) -> float:
    return float(f"{x:.4g}")


@pytest.fixture(scope="module")
def result():
    return paper.evaluate(**paper.PAPER_INPUTS)


@pytest.mark.parametrize("key", sorted(REFERENCE))
def test_reproduces_reference_to_4_significant_digits(result, key):
    assert sig4(getattr(result, key)) == sig4(REFERENCE[key])


def test_matches_paper_printed_numbers_where_they_follow(result):
    printed = paper.PAPER_PRINTED
    assert round(result.alpha_virtual_deg, 2) == printed["alpha_virtual_deg"]
    assert round(result.alpha_r_deg, 2) == printed["alpha_r_deg"]
    assert round(result.single_fov_pct) == printed["single_fov_pct"]
    assert round(result.d_min_m, 2) == printed["d_min_m"]


def test_paper_alpha_in_is_truncated_not_rounded(result):
    # The paper prints 14.08; its own equation gives 14.089, which rounds to 14.09.
    assert round(result.alpha_in_deg, 2) == 14.09
    assert math.floor(result.alpha_in_deg * 100) / 100 == paper.PAPER_PRINTED["alpha_in_deg"]


def test_paper_common_fov_does_not_follow_from_its_equation(result):
    # The paper prints 29.4 %; its equation gives 29.10 %. 29.4 % appears only if tan(40 deg)
    # is rounded to 0.83.
    assert abs(result.common_fov_pct - paper.PAPER_PRINTED["common_fov_pct"]) > 0.25
    rounded_tan = 100 * 1.8 / (2 * result.d_min_m * 0.83)
    assert round(rounded_tan, 1) == paper.PAPER_PRINTED["common_fov_pct"]


def test_alpha_in_is_90_plus_alpha_r_minus_2_beta(result):
    assert result.alpha_in_deg == pytest.approx(90 + result.alpha_r_deg - 2 * 55)


def test_vectorised_matches_scalar():
    rng = np.random.default_rng(1)
    beta = rng.uniform(46, 70, 50)
    bm = rng.uniform(20, 40, 50)
    side = rng.uniform(15, 35, 50)
    vec = paper.d_min_m(side, beta, bm, 50.0, 1.8)
    for i in range(50):
        one = paper.evaluate(side[i], beta[i], bm[i], 50.0, 80.0, 1.8).d_min_m
        assert vec[i] == pytest.approx(one, nan_ok=True)


def test_mirror_behind_camera_gives_nan_not_an_error():
    # 2 b_m <= l_m sin(beta): the closed form has no answer.
    assert np.isnan(paper.alpha_r_deg(60, 75, 20))
    assert np.isnan(paper.d_min_m(60, 75, 20, 50, 1.8))
