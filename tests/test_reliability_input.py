"""Hostile input (issue 14): the reproducers that are not corpus files. Each is refused with one
line naming the file and the limit, exit status 2, in milliseconds and before any CAD; nothing
is written. The corpus files (tests/bad_profiles/) hold the rest."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import adapter.commands.schema
from adapter.cli import main
from adapter.errors import EXIT_BAD_INPUT, EXIT_INTERNAL, ProfileError
from adapter.limits import MAX_EXTENDS_DEPTH, MAX_NAME_BYTES, MAX_PROFILE_BYTES
from adapter.profile import load_profile
from adapter.profile.rules import MIN_ROUND_RADIUS_MM
from adapter.sizing.base import fail
from tests.conftest import ROOT

GOOD = ROOT / "tests" / "bad_profiles" / "_good.yaml"
BOMB_SET = (
    "notes=[&a0 [x, x, x, x, x, x, x, x, x, x], "
    + ", ".join(f"&a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 10))
    + "]"
)


def _refused(capsys, *argv: str) -> list[str]:
    """Run the CLI in-process; assert exit 2 with one-line messages; return the lines."""
    code = main(list(argv))
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT, err
    lines = err.strip().splitlines()
    assert lines and "Traceback" not in err
    return lines


def _good_copy(folder: Path, stem: str = "good") -> Path:
    path = folder / f"{stem}.yaml"
    path.write_text(GOOD.read_text())
    return path


def _refusal(fn) -> tuple[float, ProfileError]:
    """(CPU seconds, the ProfileError) of a call that must be refused."""
    t0 = time.process_time()
    with pytest.raises(ProfileError) as info:
        fn()
    return time.process_time() - t0, info.value


def _seconds(fn) -> float:
    """CPU seconds `fn` takes (not wall-clock: the test machines are shared)."""
    t0 = time.process_time()
    fn()
    return time.process_time() - t0


# --- limits: alias bomb, nesting, numbers, extends, size, files that are not files ---


def test_alias_bomb_through_set_is_refused_in_milliseconds():
    def load():
        with pytest.raises(ProfileError) as info:
            load_profile(GOOD, [BOMB_SET])
        assert "more than 20,000 values once aliases are expanded" in info.value.lines()[0]
        assert "(--set)" in info.value.lines()[0]

    assert _seconds(load) < 0.5


def test_deep_nesting_through_set(capsys, tmp_path):
    [line] = _refused(
        capsys,
        "analyze",
        str(GOOD),
        "--out",
        str(tmp_path),
        "--set",
        "notes=" + "[" * 500 + "]" * 500,
    )
    assert "nested more than 32 levels deep" in line
    assert not any(tmp_path.iterdir())


def test_huge_integer_through_set(capsys, tmp_path):
    [line] = _refused(
        capsys,
        "analyze",
        str(GOOD),
        "--out",
        str(tmp_path),
        "--set",
        "design.mirror.angle_deg=" + "9" * 4301,
    )
    assert "design.mirror.angle_deg" in line and "more than 100 characters" in line


def test_deep_nesting_does_not_stop_phones_listing_the_others(capsys, tmp_path):
    _good_copy(tmp_path, "fine")
    (tmp_path / "deep.yaml").write_text("notes: " + "[" * 500 + "]" * 500 + "\n")
    assert main(["phones", str(tmp_path)]) == 1  # one invalid profile listed
    out = capsys.readouterr().out
    assert "fine" in out and "valid" in out and "nested more than 32" in out


def test_long_extends_chain_is_refused_at_the_limit(tmp_path):
    _good_copy(tmp_path, "p0")
    for i in range(1, 1000):
        (tmp_path / f"p{i}.yaml").write_text(f"extends: p{i - 1}.yaml\n")
    with pytest.raises(ProfileError) as info:
        load_profile(tmp_path / "p999.yaml")
    assert f"longer than {MAX_EXTENDS_DEPTH} files" in info.value.lines()[0]
    # a chain at the limit loads
    load_profile(tmp_path / f"p{MAX_EXTENDS_DEPTH - 1}.yaml")


def test_a_44_mb_file_is_refused_before_reading(tmp_path):
    big = tmp_path / "big.yaml"
    with big.open("wb") as fh:
        fh.truncate(44_000_000)  # sparse: nothing is written, the size is what is checked
    seconds, error = _refusal(lambda: load_profile(big))
    assert seconds < 0.1
    assert error.lines() == [
        f"{big}: larger than {MAX_PROFILE_BYTES:,} bytes (the limit for a profile)"
    ]


def test_a_keep_out_list_past_the_size_limit(tmp_path):
    zone = (
        "  - {name: b, side: right, start_mm: 40, length_mm: 2, provenance: {status: measured}}\n"
    )
    path = tmp_path / "long.yaml"
    n = MAX_PROFILE_BYTES // len(zone)
    path.write_text("extends: x.yaml\nphone:\n  keep_out:\n" + zone * (n + 1))
    with pytest.raises(ProfileError, match="larger than"):
        load_profile(path)
    path.write_text("extends: x.yaml\nphone:\n  keep_out:\n" + zone * (n - 1))
    seconds, error = _refusal(lambda: load_profile(path))
    assert "more than 20,000 values" in error.lines()[0] and seconds < 3


def test_dev_zero_and_a_fifo_are_refused_without_reading(tmp_path, capsys):
    [line] = _refused(capsys, "check", "/dev/zero")
    assert line == "/dev/zero: is not a regular file (a profile is a regular YAML file)"
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    t0 = time.perf_counter()
    _refused(capsys, "analyze", str(fifo), "--out", str(tmp_path / "o"))
    assert time.perf_counter() - t0 < 10  # opened without blocking: no writer ever comes
    [line] = _refused(capsys, "analyze", str(tmp_path), "--out", str(tmp_path / "o"))
    assert "is a folder" in line


# --- names that become paths or enter files ---


def test_a_long_profile_stem_is_refused_before_any_cad(tmp_path):
    long = _good_copy(tmp_path, "a" * 242)
    code = (
        "import sys; from adapter.cli import main; "
        f"rc = main(['build', {str(long)!r}, '--out', {str(tmp_path / 'out')!r}]); "
        "assert 'build123d' not in sys.modules, 'CAD imported'; raise SystemExit(rc)"
    )
    t0 = time.perf_counter()
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert time.perf_counter() - t0 < 30  # a build takes longer; 'CAD imported' is the proof
    assert result.returncode == 2, result.stderr
    assert f"longer than {MAX_NAME_BYTES} bytes" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_file_name_that_is_not_utf8(tmp_path):
    raw = os.fsencode(tmp_path) + b"/\xff.yaml"
    with open(raw, "w") as fh:
        fh.write(GOOD.read_text())
    result = subprocess.run(
        [sys.executable.encode(), b"-m", b"adapter", b"analyze", raw, b"--out", b"out"],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
    )
    err = result.stderr.decode()
    assert result.returncode == 2, err
    assert "Traceback" not in err and "not valid UTF-8" in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("stem", ["good.rejected", "good.coupon", "x.ANALYSIS", ".hidden"])
def test_stems_that_would_collide_with_the_tools_folders(tmp_path, capsys, stem):
    profile = _good_copy(tmp_path, stem)
    [line] = _refused(capsys, "analyze", str(profile), "--out", str(tmp_path / "out"))
    assert "the profile's file name" in line
    assert not (tmp_path / "out").exists()


def test_set_with_a_newline_cannot_smuggle_keys(capsys, tmp_path):
    [line] = _refused(
        capsys,
        "analyze",
        str(GOOD),
        "--out",
        str(tmp_path),
        "--set",
        "design.mirror.angle_deg=50\nanything: at all",
    )
    assert "U+000A" in line and "(--set)" in line


def test_set_key_with_a_trailing_newline(capsys, tmp_path):
    [line] = _refused(capsys, "analyze", str(GOOD), "--out", str(tmp_path), "--set", "notes\n=x")
    assert "the key holds the control character U+000A" in line and "(--set)" in line


def test_phone_name_with_a_newline_through_set():
    with pytest.raises(ProfileError) as info:
        load_profile(GOOD, ['phone.name="x\\nimage_width_1: 1"'])
    [line] = info.value.lines()
    assert line.startswith(f"{GOOD} (--set): phone.name") and "one line" in line


@pytest.mark.parametrize("name", ["abc\n", "abc\x00", "a" * 65, "../x", "\u202eabc"])
def test_new_phone_names(capsys, tmp_path, name):
    _refused(capsys, "new-phone", name, "--out", str(tmp_path))
    assert not any(tmp_path.iterdir())


# --- output paths, checked before any work ---


@pytest.mark.parametrize("command", ["analyze", "build", "coupon", "optimize"])
def test_out_that_is_a_file(capsys, tmp_path, command):
    afile = tmp_path / "afile"
    afile.write_text("mine")
    [line] = _refused(capsys, command, str(GOOD), "--out", str(afile))
    assert line == f"{afile}: is not a folder (--out must name a folder)"
    assert afile.read_text() == "mine"
    [line] = _refused(capsys, command, str(GOOD), "--out", str(afile / "below"))
    assert "is not a folder" in line


def test_out_dev_null(capsys):
    [line] = _refused(capsys, "build", str(GOOD), "--out", "/dev/null")
    assert line == "/dev/null: is not a folder (--out must name a folder)"


def test_write_overlay_naming_a_folder(capsys, tmp_path):
    [line] = _refused(
        capsys,
        "optimize",
        str(GOOD),
        "--out",
        str(tmp_path / "o"),
        "--write-overlay",
        str(tmp_path),
    )
    assert "is a folder" in line
    assert not (tmp_path / "o").exists()


def test_optimize_never_overwrites_its_own_profile(capsys, tmp_path):
    victim = _good_copy(tmp_path, "victim")
    before = victim.read_bytes()
    [line] = _refused(
        capsys,
        "optimize",
        str(victim),
        "--out",
        str(tmp_path / "o"),
        "--write-overlay",
        str(victim),
    )
    assert "is the profile this was computed from" in line
    assert victim.read_bytes() == before


def test_optimize_never_overwrites_a_file_it_did_not_write(capsys, tmp_path):
    _good_copy(tmp_path, "p")
    other = tmp_path / "notes.yaml"
    other.write_text("my notes\n")
    [line] = _refused(
        capsys,
        "optimize",
        str(tmp_path / "p.yaml"),
        "--out",
        str(tmp_path / "o"),
        "--write-overlay",
        str(other),
    )
    assert "was not written by this tool" in line
    assert other.read_text() == "my notes\n"


def test_optimize_never_overwrites_a_profile_its_profile_extends(capsys, tmp_path):
    base = _good_copy(tmp_path, "base")
    child = tmp_path / "child.yaml"
    child.write_text("extends: base.yaml\n")
    before = base.read_bytes()
    _refused(
        capsys, "optimize", str(child), "--out", str(tmp_path / "o"), "--write-overlay", str(base)
    )
    assert base.read_bytes() == before


# --- messages and exit statuses ---


def test_sizing_problems_name_the_file_or_the_set():
    from adapter.design import resolve

    plain = resolve(load_profile(GOOD))
    assert fail(plain, "design.mirror.side_mm", "r").lines() == [
        f"{GOOD}: design.mirror.side_mm: r"
    ]
    overridden = resolve(load_profile(GOOD, ["design.mirror.side_mm=25"]))
    assert fail(overridden, "design.mirror.side_mm", "r").problems[0].file == f"{GOOD} (--set)"
    assert fail(overridden, "phone.body.width_mm", "r").problems[0].file == str(GOOD)


@pytest.mark.parametrize(
    "key", ["phone.body.corner_radius_mm", "cameras.back.bump.corner_radius_mm"]
)
@pytest.mark.parametrize("radius", ["1e-7", "1e-6", "0.0999"])
def test_radii_the_cad_kernel_cannot_build_are_refused(key, radius):
    with pytest.raises(ProfileError) as info:
        load_profile(GOOD, [f"{key}={radius}"])
    [line] = info.value.lines()
    assert line.startswith(f"{GOOD} (--set): {key} = ") and "must be 0 (square corners)" in line


@pytest.mark.parametrize("radius", ["0", str(MIN_ROUND_RADIUS_MM)])
def test_square_and_the_smallest_round_load(radius):
    for key in ("phone.body.corner_radius_mm", "cameras.back.bump.corner_radius_mm"):
        load_profile(GOOD, [f"{key}={radius}"])


def test_problems_printed_are_capped(tmp_path, capsys):
    path = tmp_path / "many.yaml"
    path.write_text(GOOD.read_text() + "".join(f"unknown_{i}: 1\n" for i in range(5000)))
    lines = _refused(capsys, "analyze", str(path), "--out", str(tmp_path / "o"))
    assert len(lines) == 21 and lines[-1].endswith(
        "4980 more problems (only the first 20 are shown)"
    )


def test_an_unexpected_error_exits_3_with_one_line(monkeypatch, capsys):
    def boom(args):
        raise RuntimeError("a bug\nof ours")

    monkeypatch.setattr(adapter.commands.schema, "run", boom)
    assert main(["schema"]) == EXIT_INTERNAL
    [line] = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("internal error: RuntimeError: a bug of ours") and "report" in line
    with pytest.raises(RuntimeError):
        main(["--debug", "schema"])


def test_a_failing_check_and_bad_input_keep_their_statuses(cli):
    assert cli("analyze", "phones/nope.yaml").returncode == 2
    assert cli("frobnicate").returncode == 2


@pytest.mark.parametrize("out", ["out\nx", "out\udcff", "o" * 300, "out\x1b[31m"])
def test_out_names_that_cannot_be_folders(capsys, tmp_path, monkeypatch, out):
    monkeypatch.chdir(tmp_path)
    [line] = _refused(capsys, "analyze", str(GOOD), "--out", out)
    assert line.startswith("--out: ") and "\n" not in line
    assert not any(tmp_path.iterdir())


def test_two_profiles_of_one_name_in_one_build_are_refused(capsys, tmp_path):
    for folder in ("one", "two"):
        (tmp_path / folder).mkdir()
    a = _good_copy(tmp_path / "one", "p")
    b = _good_copy(tmp_path / "two", "P")  # one folder where case does not count
    [line] = _refused(capsys, "build", str(a), str(b), "--out", str(tmp_path / "out"))
    assert line.startswith(f"{b}: has the same name as {a}")
    assert not (tmp_path / "out").exists()
