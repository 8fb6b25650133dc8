"""The independent checks of the exported files (bench/verify_exports.py, which reads only the
files) pass on the Mi A2's real build and on every library phone's files, and fail on files
broken the ways they could be: the free spring tongue in the assembly (reaching into the
phone by its preload), an arm turned off its pose, a part lifted off the bed, a 3MF whose
settings are not the ones the report lists."""

from __future__ import annotations

import copy
import importlib.util
import json
import shutil
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import trimesh

from tests.conftest import MI_A2, ROOT

pytestmark = pytest.mark.cad

LIBRARY = sorted(p for p in (ROOT / "phones").glob("*.yaml") if p.resolve() != MI_A2.resolve())


def _load_verifier():
    spec = importlib.util.spec_from_file_location(
        "verify_exports", ROOT / "bench/verify_exports.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


verify_exports = _load_verifier()


def _failures(results) -> list[str]:
    return [r.line() for r in results if not r.passed]


def _names(results) -> set[str]:
    return {r.name for r in results if not r.passed}


def write_exports(build, folder: Path) -> Path:
    """The printable files of a session build (the build's own export step) and its
    report.json (the build's own facts), without the report's pictures."""
    from adapter.cad import stages
    from adapter.report.facts import collect

    folder.mkdir(parents=True, exist_ok=True)
    stages.export_printables(build.built, build.meshes, folder, stages.Timer())
    cad = stages.build_report(build.built, build.meshes)
    facts, _ = collect(build.loaded, build.design, build.gate, build.gate.views, cad, {})
    (folder / "report.json").write_text(json.dumps(facts))
    return folder


@pytest.fixture(scope="module")
def mi_a2_results(mi_a2_outputs):
    return verify_exports.verify(mi_a2_outputs.folder)


def test_the_mi_a2s_files_pass_every_independent_check(mi_a2_results):
    assert not _failures(mi_a2_results)
    names = {r.name for r in mi_a2_results}
    # each kind of check ran on each file
    for part in ("cradle", "arm_front", "arm_back"):
        for kind in ("closed", "bodies", "volume", "genus"):
            assert f"stl.{part}.{kind}" in names and f"3mf.{part}.{kind}" in names
        assert f"3mf.{part}.same_as_stl" in names and f"3mf.settings.{part}" in names
    assert "step.interference.cradle.phone_dummy" in names
    assert {"step.mirror_plane.front", "step.mirror_plane.back", "step.phone_dummy.size"} <= names


def test_the_mirror_planes_read_off_the_step_are_the_designed_ones(mi_a2_results):
    by_name = {r.name: r for r in mi_a2_results}
    for cam in ("front", "back"):
        value = by_name[f"step.mirror_plane.{cam}"].value
        assert value.startswith("beta 55.0000 deg, b_m 25.0000 mm from 3 datum faces"), value


@pytest.fixture(scope="module")
def broken(mi_a2, mi_a2_outputs, tmp_path_factory):
    """A copy of the Mi A2's build folder with its files broken: the STEP with the free
    (printed) tongue and the front arm turned 0.05 deg about its mirror's u axis, the back
    arm's STL lifted 0.1 mm, the 3MF's perimeters changed."""
    from adapter.cad.export import write_step
    from adapter.cad.geom import loc

    folder = tmp_path_factory.mktemp("broken") / "mi_a2"
    shutil.copytree(mi_a2_outputs.folder, folder)
    built = mi_a2.built
    solids = built.assembly_solids(0.0)
    free = built.cradle.moved(loc(np.eye(4)))
    free.label = "cradle"
    front = built.arms["arm_front"]
    mirror2phone = front.dims.arm2phone(0.0) @ front.dims.mirror_in_k
    turn = trimesh.transformations.rotation_matrix(
        np.radians(0.05), mirror2phone[:3, 0], mirror2phone[:3, 3]
    )
    arm = copy.deepcopy(front.part)
    arm.location = loc(turn @ front.dims.arm2phone(0.0))
    arm.label = "arm_front"
    write_step([free, arm, *solids[2:]], folder / "assembly.step")
    stl = trimesh.load_mesh(folder / "arm_back.stl", file_type="stl")
    stl.apply_translation((0, 0, 0.1))
    stl.export(folder / "arm_back.stl")
    plate = folder / "plate.3mf"
    with zipfile.ZipFile(plate) as z:
        files = {n: z.read(n) for n in z.namelist()}
    files["Metadata/Slic3r_PE.config"] = files["Metadata/Slic3r_PE.config"].replace(
        b"; perimeters = 4", b"; perimeters = 2"
    )
    with zipfile.ZipFile(plate, "w") as z:
        for n, data in files.items():
            z.writestr(n, data)
    return verify_exports.verify(folder)


def test_the_free_tongue_in_the_assembly_is_an_interference(broken):
    by_name = {r.name: r for r in broken}
    r = by_name["step.interference.cradle.phone_dummy"]
    assert not r.passed
    assert float(r.value.split()[0]) > 1.0  # the dome's 0.5 mm reach over its 2.5 mm crown


def test_an_arm_off_its_pose_a_lifted_part_and_other_settings_fail(broken):
    failed = _names(broken)
    assert "step.mirror_plane.front" in failed
    assert "step.mirror_plane.back" not in failed
    assert "stl.arm_back.on_bed" in failed and "stl.arm_front.on_bed" not in failed
    assert "3mf.arm_back.same_as_stl" not in failed  # same triangles, only moved
    assert "3mf.settings.global" in failed


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: p.stem)
def test_every_library_phones_stl_and_3mf_pass(builds, path, tmp_path):
    from adapter.cad import stages
    from adapter.cad.printables import FileWriters, write_printables
    from adapter.report.facts import collect

    build = builds.get(path)
    laid = stages.plate(build.built, build.meshes)
    items = stages.printables(build.built, build.meshes)
    slicer = stages.slicer_files(build.built, laid)
    write_printables(items, laid, tmp_path, stages.PLATE_FILE, FileWriters(), None, slicer)
    cad = stages.build_report(build.built, build.meshes)
    facts, _ = collect(build.loaded, build.design, build.gate, build.gate.views, cad, {})
    (tmp_path / "report.json").write_text(json.dumps(facts))
    assert not _failures(verify_exports.verify(tmp_path, with_step=False))


@pytest.mark.slow
@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: p.stem)
def test_every_library_phones_step_passes(builds, path, tmp_path):
    folder = write_exports(builds.get(path), tmp_path / path.stem)
    results = verify_exports.verify(folder)
    assert not _failures(results)
    assert "step.interference.cradle.phone_dummy" in {r.name for r in results}
