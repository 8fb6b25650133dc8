"""Target checks: pass and fail at the limits, and an infinite d_min is a failure in words."""

from __future__ import annotations

import dataclasses

import pytest

from adapter.checks import target_checks
from adapter.design import resolve
from adapter.optics import design_rig, subject_direction
from adapter.profile import load_profile
from analysis import model
from tests.conftest import MI_A2


@pytest.fixture(scope="module")
def result_and_targets():
    design = resolve(load_profile(MI_A2))
    return model.evaluate(design_rig(design), subject_direction(design)), design.targets


def test_limits_are_inclusive(result_and_targets):
    result, targets = result_and_targets
    at_limit = targets.model_copy(
        update={
            "max_d_min_m": result.d_min_m,
            "min_baseline_mm": result.baseline_mm,
            "min_common_fov_pct": result.common_fov_pct,
        }
    )
    assert all(c.passed for c in target_checks(result, at_limit))
    just_past = targets.model_copy(
        update={
            "max_d_min_m": result.d_min_m - 1e-6,
            "min_baseline_mm": result.baseline_mm + 1e-6,
            "min_common_fov_pct": result.common_fov_pct + 1e-6,
        }
    )
    assert not any(c.passed for c in target_checks(result, just_past))


def test_never_overlapping_views_fail_in_words(result_and_targets):
    result, targets = result_and_targets
    never = dataclasses.replace(
        result, d_min_m=None, d_min_reason="the views diverge", common_fov_pct=None
    )
    d_min, fov, _ = target_checks(never, targets)
    assert not d_min.passed and d_min.value.startswith("never") and "diverge" in d_min.line()
    assert not fov.passed and fov.value == "n/a"


def test_an_advisory_check_is_reported_but_does_not_block():
    from adapter.checks import Check

    warn = Check("structure.mirror_tilt", False, "0.8 deg", "< 0.05 deg", "", 0.8, 0.05, True)
    fail = Check("structure.stress", False, "12 MPa", "< 10 MPa", "", 12.0, 10.0)
    ok = Check("optics.baseline", True, "1", ">= 1")
    assert not warn.blocks and fail.blocks and not ok.blocks
    assert warn.as_dict()["advisory"] is True and warn.as_dict()["passed"] is False
