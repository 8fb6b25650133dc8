"""Grammar-based YAML fuzzing (tests/yaml_grammar.py): whatever document the grammar builds, the
profile reader answers with plain data or ProfileError lines (one line each, naming the file),
fast, and never builds an object; also as a profile's `extends` base and through `--set`. A
short budget here (derandomized, so CI is reproducible); bench/bench_fuzz.py runs long."""

from __future__ import annotations

import time

from hypothesis import HealthCheck, given, settings

from adapter.errors import ProfileError
from adapter.profile import load_profile
from adapter.profile.yaml_strict import read_yaml_text
from tests.conftest import ROOT
from tests.yaml_grammar import yaml_documents

FUZZ = settings(
    max_examples=120,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
SLOWEST_S = 2.0
"""One document may take at most this much CPU time to answer (the grammar's largest is a few
kB and takes about 0.1 s): CPU, not wall-clock, time, as the test machines are shared."""
PLAIN = (dict, list, str, int, float, bool, type(None))


def _plain(value: object, depth: int = 0) -> None:
    assert depth < 64 and isinstance(value, PLAIN), type(value)
    if isinstance(value, dict):
        for k, v in value.items():
            assert isinstance(k, str)
            _plain(v, depth + 1)
    elif isinstance(value, list):
        for v in value:
            _plain(v, depth + 1)


def _answered(error: ProfileError, shown: str) -> None:
    for line in error.lines():
        assert "\n" not in line and line.startswith(shown), line


def check_document(text: str, shown: str = "fuzz.yaml") -> None:
    """The invariant, for the bench as well."""
    t0 = time.process_time()
    try:
        _plain(read_yaml_text(text, shown))
    except ProfileError as exc:
        _answered(exc, shown)
    assert time.process_time() - t0 < SLOWEST_S


@FUZZ
@given(text=yaml_documents())
def test_any_grammar_document_is_answered(text):
    check_document(text)


@settings(FUZZ, max_examples=30)
@given(text=yaml_documents())
def test_a_grammar_document_as_a_profile_and_its_base(tmp_path_factory, text):
    folder = tmp_path_factory.mktemp("g")
    (folder / "base.yaml").write_text(text, encoding="utf-8")
    (folder / "child.yaml").write_text("extends: base.yaml\nnotes: hi\n")
    for name in ("base.yaml", "child.yaml"):
        try:
            load_profile(folder / name)
        except ProfileError as exc:
            for line in exc.lines():
                assert "\n" not in line and str(folder) in line


@settings(FUZZ, max_examples=40)
@given(text=yaml_documents())
def test_a_grammar_document_through_set(text):
    flat = " ".join(text.split())  # --set takes one line
    try:
        load_profile(ROOT / "tests" / "bad_profiles" / "_good.yaml", [f"notes={flat}"])
    except ProfileError as exc:
        for line in exc.lines():
            assert "\n" not in line and "(--set)" in line
