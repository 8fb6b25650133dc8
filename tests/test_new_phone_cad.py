"""A profile made with `new-phone` and filled in builds valid parts (the CAD half of
tests/test_new_phone.py, in the cad lane)."""

from __future__ import annotations

import pytest

from adapter.cad.assembly import build_parts, tessellate_all
from adapter.cad.stages import part_failures, print_meshes
from adapter.design import resolve
from adapter.profile import load_profile
from tests.test_new_phone import fill_in_template

pytestmark = pytest.mark.cad


def test_filled_in_template_builds_valid_parts(tmp_path):
    """The gate's optics verdict depends on the mirror design the template pre-fills, so only
    the CAD's own checks are asserted."""
    built = build_parts(resolve(load_profile(fill_in_template(tmp_path / "phones"))))
    tessellate_all(built)
    assert part_failures(built, print_meshes(built)) == []
