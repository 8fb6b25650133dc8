"""Writing printable files and checking them reloaded: one flow for the build's parts and the
coupon's pieces. Each object is written as `<name>.stl` and laid on one 3MF plate; the written
files are then read back and checked against the *designed* volume and genus (the B-rep
solid's volume, the genus the sizing stage designed), never against the mesh's own."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import trimesh

from adapter.cad.export import read_3mf_objects, write_3mf, write_step, write_stl
from adapter.cad.validity import mesh_failures


@dataclass(frozen=True)
class Printable:
    """One object to print: `name` (its STL file's stem and its 3MF object's name), its mesh in
    print orientation (on z = 0) and the designed volume (mm^3) and genus it must have."""

    name: str
    mesh: trimesh.Trimesh
    volume_mm3: float
    genus: int


@dataclass(frozen=True)
class FileWriters:
    """The writers of the printable files and the check of the written build folder (a seam:
    a test passes its own to interrupt or fail an export; the defaults are the real ones).
    `check(built, folder)` returns failure lines; only the build uses `step` and `check`."""

    stl: Callable = write_stl
    three_mf: Callable = write_3mf
    step: Callable = write_step
    check: Callable | None = None


def write_printables(
    items: list[Printable],
    laid: list[tuple[str, trimesh.Trimesh]],
    folder: Path,
    plate_file: str,
    writers: FileWriters,
    timer=None,
    slicer_files: dict[str, str] | None = None,
) -> list[str]:
    """Write one STL per item and the 3MF plate `laid` (name, mesh on the bed) into `folder`;
    `timer.run(name, fn, *args)` (optional) times each writer; `slicer_files` are extra files
    of the 3MF (PrusaSlicer's settings, `adapter.cad.print_settings`). Returns the file
    names."""

    def run(name: str, fn, *args):
        return timer.run(name, fn, *args) if timer is not None else fn(*args)

    names = []
    for item in items:
        run("export-stl", writers.stl, item.mesh, folder / f"{item.name}.stl")
        names.append(f"{item.name}.stl")
    run("export-3mf", writers.three_mf, laid, folder / plate_file, slicer_files)
    return [*names, plate_file]


def written_failures(
    items: list[Printable],
    folder: Path,
    plate_file: str,
    bed_xy_mm: tuple[float, float],
    max_height_mm: float,
) -> list[str]:
    """The checks of the written STL files and 3MF plate, reloaded: each STL a valid print of
    its designed volume and genus on the bed; the plate names every item once, each object
    inside the bed and valid. Returns failure lines (empty when all pass)."""
    out = []
    for item in items:
        mesh = trimesh.load_mesh(folder / f"{item.name}.stl", file_type="stl")
        out += [
            f"file-{f}"
            for f in mesh_failures(
                item.name, mesh, item.volume_mm3, item.genus, bed_xy_mm, max_height_mm
            )
        ]
    objects = read_3mf_objects(folder / plate_file)
    by_name = {item.name: item for item in items}
    if sorted(objects) != sorted(by_name):
        out.append(f"3mf-names: {sorted(objects)} vs {sorted(by_name)}")
    bx, by = bed_xy_mm
    for n, mesh in objects.items():
        lo, hi = mesh.bounds
        if lo[0] < 0 or lo[1] < 0 or hi[0] > bx or hi[1] > by:
            out.append(f"3mf-{n}-on-bed: {lo[:2]}..{hi[:2]} vs 0..({bx:g}, {by:g}) mm")
        if n in by_name:
            item = by_name[n]
            out += [
                f"3mf-{f}" for f in mesh_failures(n, mesh, item.volume_mm3, item.genus, None, None)
            ]
    return out
