"""Property-based fuzzing of the profile loader and of `--set`: whatever the input, the loader
either returns a validated profile or raises ProfileError with one-line messages that name the
YAML path; nothing else ever escapes (so the CLI never shows a traceback)."""

from __future__ import annotations

import copy
import io
import math
from contextlib import redirect_stderr, redirect_stdout

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from adapter.cli import main
from adapter.errors import ProfileError
from adapter.profile import load_profile
from tests.conftest import ROOT

GOOD_TEXT = (ROOT / "tests" / "bad_profiles" / "_good.yaml").read_text()
GOOD = yaml.safe_load(GOOD_TEXT)
FUZZ = settings(
    max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)


def _leaf_paths(data, prefix=()):
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _leaf_paths(v, (*prefix, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _leaf_paths(v, (*prefix, i))
    else:
        yield prefix


LEAVES = [p for p in _leaf_paths(GOOD) if "provenance" not in p]
SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**12), 10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
    st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


def _check(error: ProfileError) -> None:
    for problem in error.problems:
        line = problem.render()
        assert "\n" not in line and line.strip()
        assert problem.file


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@FUZZ
@given(text=st.text(max_size=300))
def test_any_text_is_answered(folder, text):
    path = folder / "p.yaml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    try:
        load_profile(path)
    except ProfileError as exc:
        _check(exc)


@FUZZ
@given(data=st.binary(max_size=200))
def test_any_bytes_are_answered(folder, data):
    path = folder / "b.yaml"
    path.write_bytes(data)
    try:
        load_profile(path)
    except ProfileError as exc:
        _check(exc)


@FUZZ
@given(index=st.integers(0, len(LEAVES) - 1), value=SCALARS)
def test_mutated_leaf_is_validated_and_named(folder, index, value):
    data = copy.deepcopy(GOOD)
    node = data
    path = LEAVES[index]
    for key in path[:-1]:
        node = node[key]
    original = node[path[-1]]
    node[path[-1]] = value
    target = folder / "m.yaml"
    target.write_text(yaml.safe_dump(data, allow_unicode=True))
    dotted = ""
    for key in path:
        dotted += f"[{key}]" if isinstance(key, int) else (f".{key}" if dotted else key)
    try:
        loaded = load_profile(target)
    except ProfileError as exc:
        _check(exc)
        named = " ".join(p.path for p in exc.problems)
        parent = dotted.rsplit(".", 1)[0]
        assert parent.split("[")[0].split(".")[0] in named or dotted in named, (dotted, named)
        return
    same_type = isinstance(value, type(original)) or (
        isinstance(original, float) and isinstance(value, int) and not isinstance(value, bool)
    )
    numbers = all(isinstance(v, int | float) and not isinstance(v, bool) for v in (value, original))
    if numbers and not same_type:  # a float for a number written as an int: kept as given
        stored = loaded.profile.model_dump()
        for key in path:
            stored = stored[key]
        assert stored == value, f"{dotted} = {value!r} was read as {stored!r}"
        same_type = True
    assert same_type or value is None, f"{dotted} accepted {value!r} for {original!r}"
    if isinstance(value, float):
        assert math.isfinite(value)
    assert loaded.profile is not None


KEYS = st.one_of(
    st.sampled_from(
        [".".join(map(str, p)) for p in LEAVES if all(isinstance(k, str) for k in p)]
        + ["design.mirror", "design", "phone.keep_out", "x", "design.mirror.x.y"]
    ),
    st.text(max_size=30),
)


@FUZZ
@given(key=KEYS, value=st.text(max_size=20))
def test_set_is_answered(key, value):
    try:
        load_profile(ROOT / "tests" / "bad_profiles" / "_good.yaml", [f"{key}={value}"])
    except ProfileError as exc:
        _check(exc)
        assert all(p.path or p.file.endswith("(--set)") for p in exc.problems)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(key=KEYS, value=st.text(max_size=10))
def test_cli_set_exits_0_or_2_without_traceback(tmp_path_factory, key, value):
    out = tmp_path_factory.mktemp("out")
    err, std = io.StringIO(), io.StringIO()
    with redirect_stderr(err), redirect_stdout(std):
        try:
            code = main(
                [
                    "analyze",
                    "tests/bad_profiles/_good.yaml",
                    "--out",
                    str(out),
                    "--set",
                    f"{key}={value}",
                ]
            )
        except SystemExit as exc:  # argparse: e.g. a value that looks like an option
            code = exc.code
    assert code in (0, 2)
    assert "Traceback" not in err.getvalue()
    if code == 2:
        assert err.getvalue().strip()
        assert not any(out.iterdir())
