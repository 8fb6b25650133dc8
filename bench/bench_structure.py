"""Stiffness model benchmark: per library phone, the voxel finite-element model's time
(median of repeats) and figures; with --convergence, the figures against the voxel pitch.

    /tmp/v0/bin/python bench/bench_structure.py [--repeats 3] [--phones mi_a2,...]
    /tmp/v0/bin/python bench/bench_structure.py --convergence mi_a2 [--pitches 4,3,2.5,2,1.5]
    /tmp/v0/bin/python bench/bench_structure.py --rigid none --rigid arms --rigid cradle
    /tmp/v0/bin/python bench/bench_structure.py --reference [--repeats 3]

`--rigid` (repeatable; "none", or a comma list of the model's regions or groups, e.g. "arms",
"cradle", "front rail,back rail") makes those regions rigid in the model (`analyse(rigid=...)`):
with the arms rigid the tilt is the cradle side's own, with the cradle rigid the arms'. Each
phone is built once and modelled once per `--rigid` value (one row each).

`--reference` also times the model with SuperLU's plain LU (`analyse(reference_solve=True)`,
the solve before the nested-dissection Cholesky), the two alternating in the same run, and
prints the largest relative difference of the figures (tilts, stress, energy shares).

Target: under about 2.5 s per phone at the gate's pitch (on a 2-core machine). Wall and CPU
time are both printed: on a shared machine the wall time is mostly waiting for a core. The
phones are built first (not timed); the print mass is the printed parts' volume at the
profile's filament density (report.json's `filament_total_g`). No assertions: this is a
report, not a test.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from adapter.cad.assembly import PRINTED_PARTS, build_parts, tessellate_all  # noqa: E402
from adapter.design import CAMERA_NAMES, resolve  # noqa: E402
from adapter.gate.poses import read_pose  # noqa: E402
from adapter.profile import load_profile  # noqa: E402
from adapter.structure.model import MAX_ELEMENTS, PITCH_MM, analyse  # noqa: E402


def _inputs(name: str):
    built = build_parts(resolve(load_profile(ROOT / "phones" / f"{name}.yaml")))
    tessellate_all(built)
    poses = {n: read_pose(built, n, 0.0).mirror2phone for n in CAMERA_NAMES}
    density = built.design.printer.filament_density_g_cm3
    print_g = sum(built.solid(n).volume for n in PRINTED_PARTS) / 1000 * density
    return built.placed_meshes(0.0, with_phone=False), built.dims, built.design, poses, print_g


def _row(
    name: str,
    pitch: float,
    repeats: int,
    max_elements: int = MAX_ELEMENTS,
    rigid: tuple[str, ...] = (),
    inputs=None,
    fine: bool = False,
) -> str:
    meshes, dims, design, poses, print_g = inputs or _inputs(name)
    times, cpu, result = [], [], None
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        result = analyse(
            meshes, dims, design, poses, pitch, max_elements=max_elements, rigid=rigid, fine=fine
        )
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    m = result.mirrors
    shares = list(result.energy_share.items())
    # --fine: every piece with at least 1 % of the work; else the largest three regions
    shown = [kv for kv in shares if kv[1] >= 0.01] if fine else shares[:3]
    energy = ", ".join(f"{k} {100 * v:.0f} %" for k, v in shown)
    return (
        f"| {name} | {'+'.join(rigid) or 'none'} | {result.pitch_mm:g} | "
        f"{result.elements} | {result.dofs} | "
        f"{m['front'].tilt_deg:.3f} / {m['back'].tilt_deg:.3f} | "
        f"{m['front'].gravity_tilt_deg:.4f} / {m['back'].gravity_tilt_deg:.4f} | "
        f"{result.peak_stress_mpa:.2f} | {print_g:.1f} | {statistics.median(times):.2f} s | "
        f"{statistics.median(cpu):.2f} s | {energy} |"
    )


def _figures(result) -> np.ndarray:
    m = result.mirrors
    tilts = [v for c in CAMERA_NAMES for v in (m[c].tilt_deg, m[c].gravity_tilt_deg)]
    return np.array([*tilts, result.peak_stress_mpa, *result.energy_share.values()])


def _reference_row(name: str, repeats: int, inputs) -> str:
    """Both solves alternating `repeats` times: CPU medians and the figures' largest relative
    difference."""
    meshes, dims, design, poses, _ = inputs
    cpu: dict[bool, list[float]] = {False: [], True: []}
    out = {}
    for _ in range(repeats):
        for ref in (True, False):
            c = time.process_time()
            out[ref] = analyse(meshes, dims, design, poses, reference_solve=ref)
            cpu[ref].append(time.process_time() - c)
    a, b = _figures(out[False]), _figures(out[True])
    if list(out[False].energy_share) != list(out[True].energy_share):
        raise SystemExit(f"{name}: the energy regions differ in order between the solves")
    diff = float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))
    r = out[False]
    return (
        f"| {name} | {r.elements} | {r.dofs} | "
        f"{r.mirrors['front'].tilt_deg:.3f} / {r.mirrors['back'].tilt_deg:.3f} | "
        f"{r.peak_stress_mpa:.2f} | {statistics.median(cpu[True]):.2f} s | "
        f"{statistics.median(cpu[False]):.2f} s | {diff:.1e} |"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--phones", default="")
    ap.add_argument("--convergence", default="")
    ap.add_argument("--pitches", default="4,3,2.5,2,1.5")
    ap.add_argument("--rigid", action="append", default=[])
    ap.add_argument("--reference", action="store_true")
    ap.add_argument("--fine", action="store_true", help="split the rails and arms' energy")
    args = ap.parse_args()
    variants = [tuple(x for x in v.split(",") if x and x != "none") for v in args.rigid or ["none"]]
    print(f"load average before: {os.getloadavg()[0]:.1f}")
    names = (
        args.phones.split(",")
        if args.phones
        else sorted(p.stem for p in (ROOT / "phones").glob("*.yaml"))
    )
    if args.reference:
        print(
            "| phone | elements | unknowns | tilt front / back deg | peak stress MPa "
            "| FE CPU SuperLU | FE CPU Cholesky | largest figure difference |"
        )
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for name in names:
            print(_reference_row(name, args.repeats, _inputs(name)), flush=True)
        print(f"load average after: {os.getloadavg()[0]:.1f}")
        return
    print(
        "| phone | rigid | pitch mm | elements | unknowns | tilt front / back deg (weight + 2 N) "
        "| weight alone deg | peak stress MPa | print mass g | FEA wall time | FEA CPU time "
        "| strain energy (largest three) |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    if args.convergence:
        for p in (float(x) for x in args.pitches.split(",")):
            # no size cap: the study is about the pitch
            print(_row(args.convergence, p, 1, max_elements=10**9, rigid=variants[0]), flush=True)
        return
    for name in names:
        inputs = _inputs(name)
        for rigid in variants:
            print(
                _row(name, PITCH_MM, args.repeats, rigid=rigid, inputs=inputs, fine=args.fine),
                flush=True,
            )
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
