"""CAD stages of the build: parts, print meshes and their validity, exports and the checks of
the written files, each step timed. `adapter.build` runs them with the design gate in between
and writes everything through a staging folder."""

from __future__ import annotations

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
from adapter.cad.export import (
    read_3mf_objects,
    transformed,
    write_3mf,
    write_step,
    write_stl,
)
from adapter.cad.print_settings import model_config_text, plate_settings, print_config_text
from adapter.cad.validity import mesh_failures, overhang_area_mm2
from adapter.errors import CheckFailed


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
            built.solid(n).volume,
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


def _file_failures(built: BuiltAdapter, stage: Path) -> list[str]:
    """The checks on the written files, reloaded."""
    from build123d import import_step

    out = []
    p = built.design.printer
    for n in PRINTED_PARTS:
        mesh = trimesh.load_mesh(stage / f"{n}.stl", file_type="stl")
        out += [
            f"file-{f}"
            for f in mesh_failures(
                n,
                mesh,
                built.solid(n).volume,
                built.genus(n),
                (p.bed_x_mm, p.bed_y_mm),
                p.max_height_mm,
            )
        ]
    objects = read_3mf_objects(stage / "plate.3mf")
    if sorted(objects) != sorted(PRINTED_PARTS):
        out.append(f"3mf-names: {sorted(objects)} vs {sorted(PRINTED_PARTS)}")
    for n, mesh in objects.items():
        lo, hi = mesh.bounds
        if lo[0] < 0 or lo[1] < 0 or hi[0] > p.bed_x_mm or hi[1] > p.bed_y_mm:
            out.append(
                f"3mf-{n}-on-bed: {lo[:2]}..{hi[:2]} vs 0..({p.bed_x_mm:g}, {p.bed_y_mm:g}) mm"
            )
        if n in PRINTED_PARTS:
            out += [
                f"3mf-{f}"
                for f in mesh_failures(n, mesh, built.solid(n).volume, built.genus(n), None, None)
            ]
    step = import_step(stage / "assembly.step")
    names = sorted(c.label for c in step.children)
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
    built: BuiltAdapter, meshes: dict[str, trimesh.Trimesh], folder: Path, timer: Timer
) -> list[str]:
    """Write the STL per part, the 3MF plate and the STEP assembly into `folder`, then reload
    and check them. Returns the names written; raises CheckFailed if a written file fails."""
    laid = plate(built, meshes)
    names = []
    for n in PRINTED_PARTS:
        timer.run("export-stl", write_stl, meshes[n], folder / f"{n}.stl")
        names.append(f"{n}.stl")
    timer.run("export-3mf", write_3mf, laid, folder / "plate.3mf", slicer_files(built, laid))
    timer.run("export-step", write_step, built.assembly_solids(0.0), folder / "assembly.step")
    failures = timer.run("check-files", _file_failures, built, folder)
    if failures:
        raise CheckFailed([f"print.files: {f}" for f in failures])
    return [*names, "plate.3mf", "assembly.step"]


def build_report(built: BuiltAdapter, meshes: dict[str, trimesh.Trimesh]) -> dict:
    """Per part: volume, triangles, genus, print size, supports; per mirror: the reflecting
    plane read back off the built arm at offset 0."""
    from adapter.cad.arm import reflecting_plane_pose

    parts = {}
    for n in PRINTED_PARTS:
        m = meshes[n]
        parts[n] = {
            "volume_mm3": round(built.solid(n).volume, 3),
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
