"""CAD stages of the build: parts, print meshes and their validity, exports and the checks of
the written files, each step timed. `adapter.build` runs them with the design gate in between
and writes everything through a staging folder."""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from pathlib import Path

import trimesh

from adapter.cad.assembly import (
    PRINTED_PARTS,
    BuiltAdapter,
    bed_layout,
    supports,
)
from adapter.cad.export import transformed
from adapter.cad.print_settings import model_config_text, plate_settings, print_config_text
from adapter.cad.printables import FileWriters, Printable, write_printables, written_failures
from adapter.cad.validity import mesh_failures, overhang_area_mm2
from adapter.errors import CheckFailed

PLATE_FILE = "plate.3mf"
STEP_FILE = "assembly.step"


class Timer:
    """Wall-clock seconds per named step."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}

    def run(self, name: str, fn: Callable, *args):
        t0 = time.perf_counter()
        out = fn(*args)
        self.seconds[name] = self.seconds.get(name, 0.0) + time.perf_counter() - t0
        return out


def print_meshes(built: BuiltAdapter) -> dict[str, trimesh.Trimesh]:
    """Each printed part's mesh in its print orientation (on z = 0)."""
    return {n: transformed(built.meshes[n], built.part2print(n)) for n in PRINTED_PARTS}


def part_failures(built: BuiltAdapter, meshes: dict[str, trimesh.Trimesh]) -> list[str]:
    p = built.design.printer
    out = []
    for n in PRINTED_PARTS:
        out += mesh_failures(
            n,
            meshes[n],
            built.volume_mm3(n),
            built.genus(n),
            (p.bed_x_mm, p.bed_y_mm),
            p.max_height_mm,
        )
    return out


def plate(
    built: BuiltAdapter, meshes: dict[str, trimesh.Trimesh]
) -> list[tuple[str, trimesh.Trimesh]]:
    """Printed parts arranged on the bed (3MF coordinates: bed corner at the origin)."""
    p = built.design.printer
    sizes = {n: tuple(meshes[n].extents[:2]) for n in PRINTED_PARTS}
    centres = bed_layout(sizes, (p.bed_x_mm, p.bed_y_mm))
    if centres is None:
        raise CheckFailed(
            [
                f"print.bed_layout: parts {sizes} (target on a {p.bed_x_mm:g} x "
                f"{p.bed_y_mm:g} mm bed)"
            ]
        )
    out = []
    for n in PRINTED_PARTS:
        m = meshes[n].copy()
        m.apply_translation((centres[n][0], centres[n][1], 0.0))
        out.append((n, m))
    return out


def printables(built: BuiltAdapter, meshes: dict[str, trimesh.Trimesh]) -> list[Printable]:
    """The printed parts with their designed volume (the B-rep solid's) and genus."""
    return [Printable(n, meshes[n], built.volume_mm3(n), built.genus(n)) for n in PRINTED_PARTS]


def file_failures(built: BuiltAdapter, folder: Path) -> list[str]:
    """The checks of a written build folder, reloaded: the STL files and the 3MF plate
    (`written_failures`) and the STEP assembly (`step_failures`)."""
    p = built.design.printer
    items = printables(built, built.meshes)  # only the designed volume and genus are read
    out = written_failures(items, folder, PLATE_FILE, (p.bed_x_mm, p.bed_y_mm), p.max_height_mm)
    return out + step_failures(folder / STEP_FILE)


_STEP_PRODUCT = re.compile(r"\bPRODUCT\('([^']*)'")
STEP_ROOT_LABEL = "adapter"
"""The label of the STEP assembly's root (`adapter.cad.export.write_step`)."""


def step_failures(path: Path) -> list[str]:
    """The STEP file is complete and names every part once. Read as text: re-importing it
    with OCCT took 0.54 s of a 4 s build, and the solids it holds are the ones checked above
    (test_cad_export re-imports it and checks the names and volumes)."""
    text = path.read_text(errors="replace")
    out = []
    if not text.startswith("ISO-10303-21;") or not text.rstrip().endswith("END-ISO-10303-21;"):
        out.append("step-complete: the file is cut short")
    names = sorted(n for n in _STEP_PRODUCT.findall(text) if n != STEP_ROOT_LABEL)
    want = sorted([*PRINTED_PARTS, "phone_dummy"])
    if names != want:
        out.append(f"step-names: {names} vs {want}")
    return out


def slicer_files(built: BuiltAdapter, laid: list[tuple[str, trimesh.Trimesh]]) -> dict[str, str]:
    """PrusaSlicer's settings files for the plate (`adapter.cad.print_settings`)."""
    settings = plate_settings(built.design)
    return {
        "Metadata/Slic3r_PE.config": print_config_text(settings),
        "Metadata/Slic3r_PE_model.config": model_config_text(
            settings, [(n, len(m.faces)) for n, m in laid]
        ),
    }


def export_printables(
    built: BuiltAdapter,
    meshes: dict[str, trimesh.Trimesh],
    folder: Path,
    timer: Timer,
    writers: FileWriters | None = None,
) -> list[str]:
    """Write the STL per part, the 3MF plate and the STEP assembly into `folder`, then reload
    and check them (`writers`: the real writers and `file_failures` unless a test passes its
    own); the 3MF plate carries PrusaSlicer's settings (`slicer_files`). Returns the names
    written; raises CheckFailed if a written file fails."""
    writers = writers or FileWriters()
    laid = plate(built, meshes)
    names = write_printables(
        printables(built, meshes),
        laid,
        folder,
        PLATE_FILE,
        writers,
        timer,
        slicer_files(built, laid),
    )
    timer.run("export-step", writers.step, built.assembly_solids(0.0), folder / STEP_FILE)
    failures = timer.run("check-files", writers.check or file_failures, built, folder)
    if failures:
        raise CheckFailed([f"print.files: {f}" for f in failures])
    return [*names, STEP_FILE]


def build_report(built: BuiltAdapter, meshes: dict[str, trimesh.Trimesh]) -> dict:
    """Per part: volume, triangles, genus, print size, supports; per mirror: the reflecting
    plane read back off the built arm at offset 0."""
    from adapter.cad.arm import reflecting_plane_pose

    parts = {}
    for n in PRINTED_PARTS:
        m = meshes[n]
        parts[n] = {
            "volume_mm3": round(built.volume_mm3(n), 3),
            "triangles": int(len(m.faces)),
            "genus": built.genus(n),
            "print_size_mm": [round(float(x), 2) for x in m.extents],
            "supports_needed": supports(n, built.design)[0],
            "supports_note": supports(n, built.design)[1],
            "overhang_area_mm2_gt45deg": round(overhang_area_mm2(m), 1),
        }
    mirrors = {}
    for cam in ("front", "back"):
        pose = reflecting_plane_pose(built.arms[f"arm_{cam}"], 0.0)
        mirrors[cam] = {
            "centre_mm": [round(float(x), 6) for x in pose[:3, 3]],
            "normal": [round(float(x), 9) for x in pose[:3, 2]],
        }
    return {
        "phone": built.design.phone_name,
        "profile_sha256": built.design.profile_digest,
        "parts": parts,
        "mirrors_at_design_b_m": mirrors,
        "slider_travel_mm": built.design.slider_travel_mm,
        "cradle_length_mm": round(built.dims.cradle.length_mm, 3),
        "chord_tolerance_mm": built.dims.chord_tolerance_mm,
    }
