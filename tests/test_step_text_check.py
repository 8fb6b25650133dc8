"""The written STEP file's check (read as text): complete, and every part named once."""

from __future__ import annotations

import pytest

from adapter.cad.stages import step_failures

pytestmark = pytest.mark.cad

GOOD = """ISO-10303-21;
HEADER;
ENDSEC;
DATA;
#1 = PRODUCT('adapter','adapter','',(#2));
#3 = PRODUCT('cradle','cradle','',(#2));
#4 = PRODUCT('arm_front','arm_front','',(#2));
#5 = PRODUCT('arm_back','arm_back','',(#2));
#6 = PRODUCT('phone_dummy','phone_dummy','',(#2));
#7 = PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#3));
ENDSEC;
END-ISO-10303-21;
"""


def test_a_complete_step_with_every_part_passes(tmp_path):
    (tmp_path / "a.step").write_text(GOOD)
    assert step_failures(tmp_path / "a.step") == []


def test_a_cut_short_or_misnamed_step_fails(tmp_path):
    (tmp_path / "short.step").write_text(GOOD[: len(GOOD) // 2])
    assert any(f.startswith("step-complete") for f in step_failures(tmp_path / "short.step"))
    (tmp_path / "named.step").write_text(GOOD.replace("'arm_back','arm_back'", "'x','x'"))
    assert any(f.startswith("step-names") for f in step_failures(tmp_path / "named.step"))


def test_only_product_entities_give_names():
    """A type that only ends in PRODUCT (`XPRODUCT`, `APPLIED_PRODUCT`) names no part; a
    PRODUCT at the very start of the text or after a `#1=` does."""
    from adapter.cad.stages import step_product_names

    text = "PRODUCT('a','a');#2=XPRODUCT('b');#3=APPLIED_PRODUCT('c');\n#4 = PRODUCT('d',"
    assert step_product_names(text) == ["a", "d"]
    assert step_product_names(GOOD) == ["adapter", "cradle", "arm_front", "arm_back", "phone_dummy"]
