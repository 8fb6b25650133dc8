"""Outputs that heal (issue 14): full disks, read-only folders, killed writers, the swap window,
concurrent writers, and commands that never write into another's folder. No CAD here (the real
builds are in test_reliability_build.py)."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from adapter.cli import main
from adapter.errors import OutputError
from adapter.outputs import (
    MIN_FREE_BYTES,
    check_output_root,
    heal,
    output_lock,
    staged_dir,
    swap_in,
)
from tests.conftest import ROOT

NO_CAD_BECAUSE = "every build here is refused at the output check, before the CAD import"

GOOD = ROOT / "tests" / "bad_profiles" / "_good.yaml"


def _previous(parent: Path, name: str = "phone") -> Path:
    final = parent / name
    final.mkdir(parents=True)
    (final / "part.stl").write_text("old build")
    return final


def _listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def _mount_tmpfs(where: Path, options: str) -> bool:
    where.mkdir(parents=True, exist_ok=True)
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)], capture_output=True
    )
    return done.returncode == 0


@pytest.fixture
def tmpfs(tmp_path):
    """Mount small tmpfs file systems under tmp_path (skipped where mounting is not allowed)."""
    mounted: list[Path] = []

    def mount(name: str, options: str) -> Path:
        where = tmp_path / name
        if not _mount_tmpfs(where, options):
            pytest.skip("cannot mount a tmpfs here (needs root)")
        mounted.append(where)
        return where

    yield mount
    for where in reversed(mounted):
        subprocess.run(["umount", "-l", str(where)], capture_output=True)


# --- a full disk ---


def test_enospc_from_a_writer_keeps_the_previous_output(tmp_path):
    final = _previous(tmp_path / "out")

    def writer(folder: Path) -> None:  # the injected seam: a writer whose disk is full
        (folder / "part.stl").write_text("half")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(folder / "part.stl"))

    with pytest.raises(OutputError) as info, staged_dir(final) as stage:
        writer(stage)
    [line] = info.value.lines()
    assert line == (
        f"{final}: cannot write the output: No space left on device (phone kept as it was)"
    )
    assert (final / "part.stl").read_text() == "old build"
    assert _listing(final.parent) == ["phone"]


def test_a_real_full_disk_mid_write(tmpfs):
    disk = tmpfs("small", "size=1m")
    final = _previous(disk)

    def fill(folder: Path) -> None:
        with open(folder / "big.step", "wb") as fh:
            while True:
                fh.write(b"x" * 65536)

    with pytest.raises(OutputError, match="No space left on device"), staged_dir(final) as stage:
        fill(stage)
    assert (final / "part.stl").read_text() == "old build"
    assert _listing(disk) == ["phone"]


def test_a_writer_that_hides_enospc_on_a_full_disk(tmpfs):
    disk = tmpfs("small", "size=1m")
    final = _previous(disk)
    with pytest.raises(OutputError, match="No space left"), staged_dir(final) as stage:
        try:
            with open(stage / "assembly.step", "wb") as fh:
                while True:
                    fh.write(b"x" * 65536)
        except OSError:
            raise RuntimeError("Failed to write STEP file") from None  # what OCCT says
    assert _listing(disk) == ["phone"]


def test_out_of_inodes(tmpfs):
    disk = tmpfs("inodes", "size=50m,nr_inodes=40")
    final = _previous(disk)
    with pytest.raises(OutputError, match="cannot write the output"), staged_dir(final) as stage:
        for i in range(100):
            (stage / f"f{i}").write_text("x")
    assert (final / "part.stl").read_text() == "old build"
    assert _listing(disk) == ["phone"]


def test_a_full_disk_is_refused_before_any_work(tmpfs, capsys):
    disk = tmpfs("small", "size=1m")
    t0 = time.perf_counter()
    assert main(["build", str(GOOD), "--out", str(disk)]) == 2
    assert time.perf_counter() - t0 < 5  # the CAD never runs (a build takes 15 s or more)
    [line] = capsys.readouterr().err.strip().splitlines()
    assert (
        line.startswith(f"{disk}: only ") and f"at least {MIN_FREE_BYTES // 10**6:.0f} MB" in line
    )
    assert _listing(disk) == []


def test_no_free_inodes_is_refused_before_any_work(tmpfs):
    disk = tmpfs("inodes", "size=50m,nr_inodes=10")
    for i in range(20):
        try:
            (disk / f"f{i}").write_text("")
        except OSError:
            break
    with pytest.raises(OutputError, match="cannot write here|free inodes"):
        check_output_root(disk)


def test_a_read_only_folder_is_refused_before_any_work(tmpfs, capsys):
    disk = tmpfs("ro", "size=50m,ro")
    for argv in (
        ["build", str(GOOD), "--out", str(disk)],
        ["analyze", str(GOOD), "--out", str(disk / "below")],
        ["new-phone", "my_phone", "--out", str(disk)],
    ):
        assert main(argv) == 2
        [line] = capsys.readouterr().err.strip().splitlines()
        assert line == f"{disk}: cannot write here: Read-only file system", argv


# --- healing what a killed writer leaves ---


def test_leftover_staging_is_removed_by_the_next_write(tmp_path):
    final = _previous(tmp_path)
    left = tmp_path / ".phone.new-abcd1234"
    left.mkdir()
    (left / "cradle.stl").write_text("partial")
    other = tmp_path / ".phone2.new-abcd1234"  # another profile's: not ours to touch
    other.mkdir()
    with staged_dir(final) as stage:
        (stage / "part.stl").write_text("new build")
    assert _listing(tmp_path) == [".phone2.new-abcd1234", "phone"]
    assert (final / "part.stl").read_text() == "new build"


@pytest.mark.parametrize("atomic", [True, False])
def test_swap_replaces_whole(tmp_path, atomic):
    final = _previous(tmp_path)
    new = tmp_path / ".phone.new-zzzzzzzz"
    new.mkdir()
    (new / "a.stl").write_text("new")
    swap_in(new, final, atomic=atomic)
    assert _listing(final) == ["a.stl"] and _listing(tmp_path) == ["phone"]


def test_a_crash_between_the_two_renames_is_healed(tmp_path):
    final = _previous(tmp_path)
    new = tmp_path / ".phone.new-zzzzzzzz"
    new.mkdir()
    (new / "part.stl").write_text("new build")

    def crash() -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        swap_in(new, final, atomic=False, between_renames=crash)
    assert not final.exists()  # the window the issue found
    done = heal(tmp_path, "phone")
    assert any(line.startswith("restored") for line in done)
    assert (final / "part.stl").read_text() == "old build"
    assert _listing(tmp_path) == ["phone"]


def test_sigkill_between_the_two_renames_then_a_build_heals(tmp_path):
    final = _previous(tmp_path)
    script = textwrap.dedent(f"""
        import os, signal, sys
        sys.path.insert(0, {str(ROOT)!r})
        from pathlib import Path
        from adapter.outputs import swap_in
        new = Path({str(tmp_path)!r}) / ".phone.new-zzzzzzzz"
        new.mkdir()
        (new / "part.stl").write_text("new build")
        swap_in(new, Path({str(final)!r}), atomic=False,
                between_renames=lambda: os.kill(os.getpid(), signal.SIGKILL))
    """)
    proc = subprocess.run([sys.executable, "-c", script], timeout=60)
    assert proc.returncode == -signal.SIGKILL
    assert not final.exists()
    with staged_dir(final) as stage:
        assert (final / "part.stl").read_text() == "old build"  # restored before writing
        (stage / "part.stl").write_text("third build")
    assert (final / "part.stl").read_text() == "third build"
    assert _listing(tmp_path) == ["phone"]


# --- concurrent writers of one name ---


def _writer_script(final: Path, text: str, hold_s: float) -> str:
    return textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(ROOT)!r})
        from pathlib import Path
        from adapter.outputs import staged_dir
        with staged_dir(Path({str(final)!r})) as tmp:
            print("in", time.monotonic(), flush=True)
            (tmp / "part.stl").write_text({text!r})
            time.sleep({hold_s})
        print("out", time.monotonic(), flush=True)
    """)


def test_two_writers_of_one_name_serialise(tmp_path):
    final = _previous(tmp_path)
    a = subprocess.Popen(
        [sys.executable, "-c", _writer_script(final, "A", 1.5)], stdout=subprocess.PIPE, text=True
    )
    assert a.stdout.readline().startswith("in")
    b = subprocess.Popen(
        [sys.executable, "-c", _writer_script(final, "B", 0.0)], stdout=subprocess.PIPE, text=True
    )
    out_a, _ = a.communicate(timeout=60)
    out_b, _ = b.communicate(timeout=60)
    assert a.returncode == 0 and b.returncode == 0
    a_out = float(out_a.split()[-1])
    b_in = float(out_b.split()[1])
    assert b_in >= a_out - 0.05  # B wrote only once A had swapped in
    assert (final / "part.stl").read_text() == "B"
    assert _listing(tmp_path) == ["phone"]  # no staging, no lock file left


def test_a_writer_that_cannot_get_the_lock_fails_cleanly(tmp_path):
    with (
        output_lock(tmp_path, "phone"),
        pytest.raises(OutputError) as info,
        output_lock(tmp_path, "phone", timeout_s=0.2),
    ):
        pass
    assert "another run is still writing it" in info.value.lines()[0]
    assert _listing(tmp_path) == []


def test_sigterm_mid_write_keeps_the_previous_output(tmp_path):
    final = _previous(tmp_path)
    script = textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(ROOT)!r})
        from pathlib import Path
        from adapter.cli import install_signal_handlers
        from adapter.outputs import staged_dir
        install_signal_handlers()
        with staged_dir(Path({str(final)!r})) as tmp:
            (tmp / "part.stl").write_text("half")
            print("writing", flush=True)
            time.sleep(30)
    """)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
        assert proc.stdout.readline().strip() == "writing"
        os.kill(proc.pid, sig)
        proc.wait(timeout=30)
        assert proc.returncode != 0
        assert (final / "part.stl").read_text() == "old build"
        assert _listing(tmp_path) == ["phone"]


# --- each command into its own folder ---


def test_analyze_never_writes_into_a_builds_folder(tmp_path):
    build = _previous(tmp_path, "_good")
    assert main(["analyze", str(GOOD), "--out", str(tmp_path), "--no-plots"]) == 0
    assert _listing(build) == ["part.stl"]
    assert _listing(tmp_path / "_good.analysis") == ["analysis.json"]
    assert _listing(tmp_path) == ["_good", "_good.analysis"]


def test_analyze_into_a_nearly_full_disk_that_holds_a_build(tmpfs, capsys):
    disk = tmpfs("small", "size=1m")
    build = _previous(disk, "_good")
    assert main(["analyze", str(GOOD), "--out", str(disk)]) == 2
    [line] = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"{disk}: only ")
    assert _listing(disk) == ["_good"] and _listing(build) == ["part.stl"]


def test_only_the_tools_own_single_files_may_be_replaced(tmp_path):
    from adapter.outputs import check_own_file_target

    profile = tmp_path / "p.yaml"
    profile.write_text("# Written by `python -m adapter optimize p.yaml`\nextends: q.yaml\n")
    ours = tmp_path / "overlay.yaml"
    ours.write_text("# Written by `python -m adapter optimize p.yaml`\nextends: p.yaml\n")
    assert check_own_file_target(ours, "--write-overlay", [profile]) == ours
    assert check_own_file_target(tmp_path / "new.yaml", "--write-overlay", [profile])
    with pytest.raises(OutputError, match="computed from"):  # even if the tool wrote it
        check_own_file_target(profile, "--write-overlay", [profile])
    link = tmp_path / "link.yaml"
    link.symlink_to(profile)
    with pytest.raises(OutputError, match="computed from"):
        check_own_file_target(link, "--write-overlay", [profile])
    theirs = tmp_path / "theirs.yaml"
    theirs.write_text("# my own notes\n")
    with pytest.raises(OutputError, match="not written by this tool"):
        check_own_file_target(theirs, "--write-overlay", [profile])
