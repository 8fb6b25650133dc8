"""Real builds under stress (issue 14): the smallest radii the schema allows build, a disk that
fills while a real build writes its files keeps the previous output, and a build killed at a
random (seeded) moment leaves nothing a rebuild does not heal. The disk and the healing rebuild
write the session's Mi A2 build (`write_outputs`, the stage that writes: the parts and the gate
before it neither write nor heal). bench/bench_kill.py runs many more kills."""

from __future__ import annotations

import errno
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from adapter.build import write_outputs
from adapter.design import resolve
from adapter.errors import OutputError
from adapter.profile import load_profile
from adapter.profile.rules import MIN_ROUND_RADIUS_MM
from tests.conftest import MI_A2, ROOT

pytestmark = pytest.mark.cad

GOOD = ROOT / "tests" / "bad_profiles" / "_good.yaml"
KILL_SEED = 14
"""The kill moments are drawn from this seed: a failure is reproducible."""


def _listing(folder: Path) -> list[str]:
    """The folder's entries but the tool's check-verdict cache (`.status/`, for `phones`)."""
    return sorted(p.name for p in folder.iterdir() if p.name != ".status")


def test_the_smallest_radii_build_valid_parts():
    from adapter.cad import stages
    from adapter.cad.assembly import build_parts, tessellate_all

    loaded = load_profile(
        GOOD,
        [
            f"phone.body.corner_radius_mm={MIN_ROUND_RADIUS_MM}",
            f"cameras.back.bump.corner_radius_mm={MIN_ROUND_RADIUS_MM}",
        ],
    )
    built = build_parts(resolve(loaded))
    tessellate_all(built)
    meshes = stages.print_meshes(built)
    assert stages.part_failures(built, meshes) == []
    for mesh in meshes.values():
        assert mesh.is_watertight and mesh.volume > 0


def _mount_tmpfs(where: Path, size: str) -> bool:
    where.mkdir(parents=True, exist_ok=True)
    cmd = ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(where)]
    return subprocess.run(cmd, capture_output=True).returncode == 0


def test_a_disk_that_fills_during_a_real_build(tmp_path, mi_a2):
    disk = tmp_path / "disk"
    if not _mount_tmpfs(disk, "40m"):
        pytest.skip("cannot mount a tmpfs here (needs root)")
    try:
        previous = disk / "mi_a2"
        previous.mkdir()
        (previous / "report.html").write_text("previous")

        def fill_the_disk(stage: Path) -> None:  # the seam: the disk fills after the exports
            assert (stage / "cradle.stl").stat().st_size > 0
            with open(disk / "filler", "wb") as fh:
                try:
                    while True:
                        fh.write(b"\0" * (1 << 20))
                except OSError as exc:
                    assert exc.errno == errno.ENOSPC

        with pytest.raises(OutputError) as info:
            write_outputs(*_parts_and_gate(mi_a2), previous, after_exports=fill_the_disk)
        [line] = info.value.lines()
        assert line.startswith(f"{previous}: cannot write the output: ")
        assert "(mi_a2 kept as it was)" in line
        assert _listing(disk) == ["filler", "mi_a2"]  # no staging left
        assert _listing(previous) == ["report.html"]
        assert (previous / "report.html").read_text() == "previous"
    finally:
        subprocess.run(["umount", "-l", str(disk)], capture_output=True)


def _build(out: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen(
        [sys.executable, "-m", "adapter", "build", str(MI_A2), "--out", str(out), "--quiet"],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for(predicate, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def test_ctrl_c_while_the_cad_is_imported_is_an_interrupt_not_an_error(tmp_path):
    # Ctrl-C inside a C extension's import surfaced as "ImportError: initialization failed"
    # (exit 3); it must read as what it is.
    rng = random.Random(KILL_SEED)
    proc = _build(tmp_path / "out")
    time.sleep(rng.uniform(0.5, 3.0))
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode in (0, 128 + signal.SIGINT), err
    assert "internal error" not in err and "Traceback" not in err


def test_a_stop_an_import_swallowed_is_raised_at_the_next_checkpoint():
    """trimesh's optional imports catch BaseException: a Ctrl-C landing in one is lost (the
    build went on to its end, exit 0) but recorded; the command raises it once the imports
    are done (`raise_if_stopped`, after the commands' and the CAD kernel's imports)."""
    from adapter.cli import Stopped, raise_if_stopped

    raise_if_stopped([])  # nothing received: nothing raised
    with pytest.raises(KeyboardInterrupt):
        raise_if_stopped([signal.SIGINT])
    with pytest.raises(Stopped) as info:
        raise_if_stopped([signal.SIGTERM, signal.SIGINT])
    assert info.value.signum == signal.SIGTERM  # the first one received


def _parts_and_gate(build) -> tuple:
    """A session build as `write_outputs` takes it: (loaded, built, meshes, gate)."""
    return build.loaded, build.built, build.meshes, build.gate


def test_killed_builds_are_healed_by_the_next(tmp_path, mi_a2):
    out = tmp_path / "out"
    rng = random.Random(KILL_SEED)
    # 1: SIGTERM at a random moment of the run (import, CAD, gate or export)
    proc = _build(out)
    time.sleep(rng.uniform(1.0, 12.0))
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode in (0, 128 + signal.SIGTERM, -signal.SIGTERM), err
    assert "Traceback" not in err
    if proc.returncode != 0:  # handled: nothing of it stays
        assert not out.exists() or not [p for p in out.iterdir() if ".new-" in p.name]
    # 2: SIGKILL (no handler runs) once the STL files appear in the staging folder
    proc = _build(out)

    def staged_stl() -> bool:
        return out.exists() and any(out.glob(".mi_a2.new-*/*.stl"))

    assert _wait_for(staged_stl, 120), "the build never staged its files"
    proc.kill()
    proc.communicate(timeout=180)
    assert [p.name for p in out.iterdir() if p.name.startswith(".mi_a2.new-")]  # left behind
    # 3: the next build's writing stage heals: the leftovers go, the output is whole
    write_outputs(*_parts_and_gate(mi_a2), out / "mi_a2")
    assert _listing(out) == ["mi_a2"]
    files = _listing(out / "mi_a2")
    for name in ("cradle.stl", "arm_front.stl", "arm_back.stl", "plate.3mf", "assembly.step"):
        assert name in files and (out / "mi_a2" / name).stat().st_size > 0
    assert (out / "mi_a2" / "report.html").read_text().rstrip().endswith("</html>")
