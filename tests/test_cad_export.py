"""The written files: STL per part (print orientation, validity on the reloaded file), the 3MF
plate, the STEP assembly and its names, byte-identical rebuilds, tessellation settings, the
CLI, and that a failed check writes nothing printable."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
import trimesh

from adapter.build import write_outputs
from adapter.cad.assembly import PRINTED_PARTS
from adapter.cad.export import read_3mf_objects, tessellate
from adapter.cad.printables import FileWriters
from adapter.cad.validity import genus, mesh_failures
from adapter.errors import CheckFailed
from adapter.gate.run import print_check
from adapter.sizing.parts import CHORD_TOLERANCE_MM
from tests.conftest import MI_A2, ROOT, run_cli

FILES = [
    *(f"{n}.stl" for n in PRINTED_PARTS),
    "plate.3mf",
    "assembly.step",
    "report.html",
    "report.md",
    "report.json",
    "stereo_pair.yml",
    "report_files",
]


pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def built(mi_a2):
    return mi_a2.built


@pytest.fixture(scope="module")
def out(mi_a2_outputs):
    return mi_a2_outputs.folder


def test_all_files_written(out):
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES)


@pytest.mark.parametrize("name", PRINTED_PARTS)
def test_reloaded_stl_is_a_valid_print(out, built, name):
    mesh = trimesh.load_mesh(out / f"{name}.stl", file_type="stl")
    p = built.design.printer
    assert (
        mesh_failures(
            name,
            mesh,
            built.solid(name).volume,
            built.genus(name),
            (p.bed_x_mm, p.bed_y_mm),
            p.max_height_mm,
        )
        == []
    )
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume
    assert mesh.volume == pytest.approx(built.solid(name).volume, rel=0.005)
    assert genus(mesh) == built.genus(name)
    assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-6)
    assert (out / f"{name}.stl").read_bytes()[:5] != b"solid"  # binary, not ASCII


def test_3mf_names_every_part_and_fits_the_bed(out, built):
    with zipfile.ZipFile(out / "plate.3mf") as z:
        model = z.read("3D/3dmodel.model").decode()
    assert 'unit="millimeter"' in model
    objects = read_3mf_objects(out / "plate.3mf")
    assert sorted(objects) == sorted(PRINTED_PARTS)
    p = built.design.printer
    for name, mesh in objects.items():
        lo, hi = mesh.bounds
        assert lo[0] >= 0 and lo[1] >= 0 and hi[0] <= p.bed_x_mm and hi[1] <= p.bed_y_mm
        assert lo[2] == pytest.approx(0.0, abs=1e-6)
        assert mesh.is_watertight and genus(mesh) == built.genus(name)
    # parts do not overlap on the plate
    boxes = [m.bounds for m in objects.values()]
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            a, b = boxes[i], boxes[j]
            assert (
                a[1][0] <= b[0][0] or b[1][0] <= a[0][0] or a[1][1] <= b[0][1] or b[1][1] <= a[0][1]
            )


def test_step_reimports_with_named_parts_in_the_assembled_pose(out, built):
    from build123d import import_step

    step = import_step(out / "assembly.step")
    names = {c.label: c for c in step.children}
    assert sorted(names) == sorted([*PRINTED_PARTS, "phone_dummy"])
    for n in PRINTED_PARTS:
        # the cradle as assembled: its tongue, bent back by the phone, sinks its root's edge
        # a few tenths of a mm^3 into the plate (adapter/cad/assembled_seat.py)
        rel = 1e-4 if n == "cradle" else 1e-6
        assert names[n].volume == pytest.approx(built.solid(n).volume, rel=rel)
        want = built.placed_meshes(0.0)[n].bounds
        bb = names[n].bounding_box()
        assert tuple(bb.min) == pytest.approx(tuple(want[0]), abs=0.05)
        assert tuple(bb.max) == pytest.approx(tuple(want[1]), abs=0.05)


def test_build_report(out, built):
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "PASS"
    assert set(report["parts"]) == set(PRINTED_PARTS)
    for n in PRINTED_PARTS:
        assert report["parts"][n]["genus"] == built.genus(n)
        assert isinstance(report["parts"][n]["supports_needed"], bool)
    front = report["mirror_poses"]["0.0"]["front"]
    assert front["centre_mm"] == pytest.approx(
        list(built.design.mirrors["front"].centre_mm), abs=1e-6
    )
    for name, digest in report["files_sha256"].items():
        assert hashlib.sha256((out / name).read_bytes()).hexdigest() == digest


def test_tessellation_is_set_for_fdm(built):
    """An absolute 0.02 mm chord error: far fewer triangles than the library default, with the
    volume still within a few hundredths of a percent."""
    cradle = built.solid("cradle")
    ours = tessellate(cradle)
    fine = tessellate(cradle, chord_mm=1e-3, angular_rad=0.1)
    assert CHORD_TOLERANCE_MM == 0.02
    assert len(ours.faces) < 0.5 * len(fine.faces)
    assert ours.volume == pytest.approx(cradle.volume, rel=5e-4)
    assert tessellate(cradle).faces.tolist() == ours.faces.tolist()  # no stale cached mesh


def test_rebuild_in_another_process_is_byte_identical_and_quiet(out, tmp_path):
    done = run_cli("build", str(MI_A2), "--out", str(tmp_path), "--quiet")
    assert done.returncode == 0, done.stderr
    assert done.stdout == "" and done.stderr == ""  # --quiet: nothing but errors
    ours = sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file())
    theirs = sorted(
        p.relative_to(tmp_path / "mi_a2") for p in (tmp_path / "mi_a2").rglob("*") if p.is_file()
    )
    assert ours == theirs
    for rel in ours:  # STL, 3MF, STEP and the report (no wall-clock time in any)
        a = hashlib.sha256((out / rel).read_bytes()).hexdigest()
        b = hashlib.sha256((tmp_path / "mi_a2" / rel).read_bytes()).hexdigest()
        assert a == b, rel


def test_cli_bad_input_exit_2(tmp_path):
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "adapter",
            "build",
            str(MI_A2),
            "--out",
            str(tmp_path),
            "--set",
            "design.mirror.distance_mm=12",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert "distance_mm" in done.stderr
    assert not (tmp_path / "mi_a2").exists()


def test_help_and_analyze_do_not_import_build123d():
    code = (
        "import sys; from adapter.cli import build_parser; build_parser(); "
        "import adapter.commands.build; "
        "print('build123d' in sys.modules or 'OCP' in sys.modules)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "False"


def _failing_print_check(gate, failures: list[str]):
    """`gate` with its print.parts check made from `failures` (as the gate makes it)."""
    checks = tuple(print_check(failures) if c.name == "print.parts" else c for c in gate.checks)
    return dataclasses.replace(gate, checks=checks)


def test_failed_check_writes_no_printable_file(mi_a2, tmp_path):
    gate = _failing_print_check(mi_a2.gate, ["cradle-genus: 7 vs 3"])
    [line] = gate.failures()
    assert line.startswith("print.parts: ") and line.endswith("cradle-genus: 7 vs 3")
    outcome = write_outputs(mi_a2.loaded, mi_a2.built, mi_a2.meshes, gate, tmp_path / "mi_a2")
    assert not outcome.printed
    assert not (tmp_path / "mi_a2").exists()
    rejected = tmp_path / "mi_a2.rejected"
    assert outcome.folder == rejected
    assert (rejected / "report.html").is_file() and not list(rejected.glob("*.stl"))
    assert json.loads((rejected / "report.json").read_text())["status"] == "FAIL"


def test_failed_file_check_leaves_the_previous_build(mi_a2, tmp_path):
    previous = tmp_path / "mi_a2"
    previous.mkdir()
    (previous / "cradle.stl").write_text("previous build")
    writers = FileWriters(check=lambda built, folder: ["file-x: 1 vs 0"])
    with pytest.raises(CheckFailed) as info:
        write_outputs(
            mi_a2.loaded, mi_a2.built, mi_a2.meshes, mi_a2.gate, previous, writers=writers
        )
    assert info.value.failures == ["print.files: file-x: 1 vs 0"]
    assert [p.name for p in tmp_path.iterdir()] == ["mi_a2"]
    assert [p.name for p in previous.iterdir()] == ["cradle.stl"]
    assert (previous / "cradle.stl").read_text() == "previous build"


def test_written_files_check_catches_a_broken_file(out, mi_a2, tmp_path):
    """The real check of the written folder fails when a file on disk is not what was built."""
    from adapter.cad.stages import file_failures

    folder = tmp_path / "copy"
    shutil.copytree(out, folder)
    assert file_failures(mi_a2.built, folder) == []
    stl = folder / "arm_back.stl"
    mesh = trimesh.load_mesh(stl, file_type="stl")
    mesh.update_faces(np.arange(len(mesh.faces)) > 0)  # one triangle missing: a hole
    mesh.export(stl)
    failures = file_failures(mi_a2.built, folder)
    assert "file-arm_back-watertight: open edges vs none" in failures


def test_step_exports_in_one_process_are_byte_identical(built, tmp_path):
    """A parallel build's worker exports several assemblies in one process: OCCT's occurrence
    counter must not leak into the file, nor into its line breaks (the fourth export's
    counter reaches two digits)."""
    from adapter.cad.export import write_step

    paths = [tmp_path / f"{i}.step" for i in range(4)]
    for path in paths:
        write_step(built.assembly_solids(0.0), path)
    assert len({p.read_bytes() for p in paths}) == 1
    assert "NEXT_ASSEMBLY_USAGE_OCCURRENCE('1','cradle'" in paths[0].read_text()
