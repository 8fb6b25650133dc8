"""The design gate: checks of the geometry that will be printed, before anything is exported.

1. The mirrors' reflecting planes are read off the built arms (`adapter.gate.poses`) at the
   design b_m and at both ends of the slider travel, and compared with the design.
2. The full optics model runs on those poses (clear apertures as built) and is compared with
   the targets (`adapter.checks`).
3. Interference between all parts and the phone dummy at both ends of the slider travel; the
   mirror mounts: the glass's way in and its capture at the seat (`adapter.gate.mirror_mount`).
4. Occlusion: each view's rays against every part, the phone dummy and the other mirror
   (`adapter.gate.occlusion`), at the design b_m and both ends of the travel.
5. Stiffness: a voxel finite-element model of the load path from the phone to each mirror
   (`adapter.gate.structure`): each mirror's tilt and the peak stress.
6. Printability: one valid solid per part, watertight meshes of the designed genus on the bed.

Every check becomes a `Check`; a failed one is one line naming it, the number and the target.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import manifold3d
import numpy as np

from adapter.cad.assembly import PRINTED_PARTS, BuiltAdapter
from adapter.cad.validity import INTERFERENCE_LIMIT_MM3, interference_failures
from adapter.checks import Check, target_checks
from adapter.design import CAMERA_NAMES, MirrorStock
from adapter.forked import Forked
from adapter.gate import structure as structure_gate
from adapter.gate.chamfers import chamfer_checks
from adapter.gate.hood import hood_checks
from adapter.gate.mirror_mount import mount_checks
from adapter.gate.occlusion import Bundle, BundleResult, trace
from adapter.gate.phone_seat import relieved_meshes, seat_checks
from adapter.gate.poses import PoseReading, built_rig
from adapter.gate.slider import slider_checks
from adapter.gate.stray import StrayView, stray_checks, stray_readings
from adapter.gate.structure import structure_checks
from adapter.gate.tripod import tripod_checks
from adapter.optics import subject_direction
from adapter.structure.model import StructureResult
from analysis import model
from analysis.model import ModelResult
from analysis.rig import Rig
from analysis.views import BASE_ROWS, View, clip_polygon, rig_views

POSE_TOLERANCE_MM = 0.01
"""Largest allowed distance between a read-back reflecting plane centre and the design's."""
POSE_TOLERANCE_DEG = 0.01
"""Largest allowed angle between a read-back mirror normal and the design's."""
SCENE_REACH_MM = 400.0
"""How far past the mirror the view's rays are followed: well beyond the whole adapter."""


@dataclass(frozen=True)
class GateResult:
    """Everything the gate found; `checks` in the order run."""

    checks: tuple[Check, ...]
    model: ModelResult
    model_by_offset: dict[float, ModelResult]
    poses: dict[float, dict[str, PoseReading]]
    occlusion: dict[float, dict[str, BundleResult]]
    rig: Rig
    views: tuple[View, View]
    seconds: dict[str, float] = field(default_factory=dict)

    structure: StructureResult | None = None
    stray: dict[float, dict[str, StrayView]] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return not any(c.blocks for c in self.checks)

    def failures(self) -> list[str]:
        return [c.line() for c in self.checks if c.blocks]


def offsets(built: BuiltAdapter) -> tuple[float, float, float]:
    t = built.design.slider_travel_mm
    return (-t, 0.0, t)


def _pose_checks(poses: dict[float, dict[str, PoseReading]]) -> list[Check]:
    out = []
    for cam in CAMERA_NAMES:
        worst_mm = max(p[cam].offset_from_design_mm for p in poses.values())
        worst_deg = max(p[cam].tilt_from_design_deg for p in poses.values())
        brep_mm = max(p[cam].joint_vs_brep_mm for p in poses.values())
        brep_deg = max(p[cam].joint_vs_brep_deg for p in poses.values())
        ok = (
            worst_mm <= POSE_TOLERANCE_MM
            and worst_deg <= POSE_TOLERANCE_DEG
            and brep_mm <= POSE_TOLERANCE_MM
            and brep_deg <= POSE_TOLERANCE_DEG
        )
        out.append(
            Check(
                f"geometry.mirror_pose.{cam}",
                ok,
                f"{worst_mm:.4f} mm, {worst_deg:.4f} deg off",
                f"<= {POSE_TOLERANCE_MM:g} mm, <= {POSE_TOLERANCE_DEG:g} deg",
                f"reflecting plane read off the built arm at the slider's ends and middle; "
                f"joint vs "
                f"seat-face B-rep {brep_mm:.1e} mm, {brep_deg:.1e} deg",
                worst_mm,
                POSE_TOLERANCE_MM,
            )
        )
    return out


def usable_aperture(view: View) -> np.ndarray:
    """The view's mirror polygon (mirror inside the real FOV) cut by its occluder planes (the
    rows past `BASE_ROWS`: the phone's clamped end edge, which bounds the aperture too)."""
    poly, labels = view.polygon_mm, list(view.polygon_labels)
    for row in view.halfspaces[BASE_ROWS:]:
        if np.linalg.norm(row[:3]) > 0:
            poly, labels = clip_polygon(poly, labels, row[:3], view.centre_mm, "occluder")
    return poly


def glass_solid(pose: np.ndarray, stock: MirrorStock) -> manifold3d.Manifold:
    """The mirror's glass at a read-back pose: from its seat (`MirrorStock.seat_n_mm`: behind
    the reflecting plane for a first-surface mirror, on it for a back-surface one) toward the
    camera."""
    side, t = stock.side_mm, stock.thickness_mm
    box = manifold3d.Manifold.cube([side, side, t]).translate(
        [-side / 2, -side / 2, stock.seat_n_mm]
    )
    return box.transform(pose[:3, :4])


def view_bundle(built: BuiltAdapter, view: View) -> Bundle:
    """The ray bundle of a usable view (its camera's centre, the usable aperture)."""
    centre = built.design.cameras[view.name].centre_mm
    return Bundle(view.name, centre, usable_aperture(view), view.centre_mm, SCENE_REACH_MM)


def _occlusion(
    built: BuiltAdapter,
    offset: float,
    views: tuple[View, View],
    poses: dict[str, PoseReading],
    d_min_m: float | None,
) -> dict[str, BundleResult]:
    design = built.design
    placed = built.placed_manifolds(offset)
    glass = {
        f"mirror_{n}": glass_solid(poses[n].mirror2phone, design.mirror_stock) for n in CAMERA_NAMES
    }
    out = {}
    for i, cam in enumerate(CAMERA_NAMES):
        view, other = views[i], views[1 - i]
        if view.empty_reason is not None:
            continue
        obstacles = {**placed, **{k: v for k, v in glass.items() if k != f"mirror_{cam}"}}
        # assembled, the glass presses its springs out of its own volume (the insertion check
        # proves only flexures reach into it): the own arm as assembled is the arm less it
        own = f"arm_{cam}"
        obstacles[own] = placed[own] - glass[f"mirror_{cam}"]
        bundle = view_bundle(built, view)
        reach = 1000.0 * d_min_m if d_min_m is not None else None

        def in_common(points, dirs, _c=view.centre_mm, _o=other, _r=reach):
            if _r is None:
                return np.ones(len(points), bool)
            start = points - _c
            ahead = _c + dirs * (_r + np.einsum("ij,ij->i", start, dirs))[:, None]
            return _o.contains(ahead)

        out[cam] = trace(bundle, obstacles, in_common)
    return out


def _occlusion_checks(occ: dict[float, dict[str, BundleResult]]) -> list[Check]:
    out = []
    for cam in CAMERA_NAMES:
        results = [(off, r[cam]) for off, r in occ.items() if cam in r]
        if not results:
            out.append(Check(f"occlusion.{cam}", False, "no usable view", "0 % blocked"))
            continue
        worst_off, worst = max(
            results, key=lambda x: (x[1].common_blocked_fraction, x[1].blocked_fraction)
        )
        blockers = sorted({b for _, r in results for b in r.blockers()})
        # the own arm bounds the clear aperture by construction: the nearest *other* part
        gaps = [
            o.clearance_mm for _, r in results for o in r.obstructions if o.obstacle != f"arm_{cam}"
        ]
        clear = min(gaps) if gaps else float("inf")
        ok = all(r.common_blocked == 0 for _, r in results)
        rays = sum(r.rays for _, r in results)
        if not ok:
            value = (
                f"{100 * worst.common_blocked_fraction:.2f} % of the common view blocked "
                f"(slider {worst_off:+g} mm)"
            )
        elif blockers:
            value = (
                f"common view clear; {100 * worst.blocked_fraction:.2f} % of the rest of "
                f"the view blocked (slider {worst_off:+g} mm)"
            )
        else:
            value = f"clear ({rays} rays; nearest part {clear:.2f} mm from the rays)"
        out.append(
            Check(
                f"occlusion.{cam}",
                ok,
                value,
                "nothing in the common view",
                f"blocked by {', '.join(blockers)}" if blockers else "",
                100 * worst.common_blocked_fraction,
                0.0,
            )
        )
    return out


def print_check(print_failures: list[str]) -> Check:
    """The printability check from the printed parts' mesh failures (empty when valid)."""
    return Check(
        "print.parts",
        not print_failures,
        "valid" if not print_failures else f"{len(print_failures)} problems",
        f"one valid watertight solid of the designed genus per part "
        f"({', '.join(PRINTED_PARTS)}), on the bed",
        "; ".join(print_failures),
    )


def run_gate(built: BuiltAdapter, print_failures: list[str]) -> GateResult:
    """Run every check on a built (and tessellated) adapter. `print_failures` are the mesh
    validity failures already found for the printed parts (empty when valid)."""
    return start_gate(built, print_failures).result()


class PendingGate:
    """A gate whose every check but the stiffness model's has run; the model may still be
    running in a forked child (`adapter.forked`). `verdict` is the gate's pass or fail as soon
    as it is known without the model (the other checks failed, or the model's checks are
    advisory: `STRUCTURE_BLOCKING`, `STRESS_BLOCKING`), else None; `provisional` the verdict
    of the other checks; `result()` waits for the model and gives the whole
    `GateResult`, its checks in the order of the module docstring."""

    def __init__(self, parts: dict, checks: list[Check], structure: Forked, print_ok: Check):
        self._parts, self._checks, self._structure, self._print = parts, checks, structure, print_ok
        self._result: GateResult | None = None

    @property
    def provisional(self) -> bool:
        """Whether every check but the model's passed (the model can only add failures)."""
        return not any(c.blocks for c in (*self._checks, self._print))

    @property
    def verdict(self) -> bool | None:
        if self._result is not None:
            return self._result.passed
        if not self.provisional:
            return False
        if structure_gate.STRUCTURE_BLOCKING or structure_gate.STRESS_BLOCKING:
            return None
        return True

    @property
    def rig(self) -> Rig:
        return self._parts["rig"]

    @property
    def model(self) -> ModelResult:
        return self._parts["model"]

    @property
    def views(self) -> tuple[View, View]:
        """The views at the design b_m (what the report's pictures draw)."""
        return self._parts["views"]

    def cancel(self) -> None:
        """Stop the stiffness model's child, if any (the build stopped before the report)."""
        self._structure.cancel()

    def result(self) -> GateResult:
        if self._result is None:
            found, structure = self._structure.result()
            parts = dict(self._parts)
            seconds = {**parts.pop("seconds"), "structure": self._structure.seconds}
            checks = (*self._checks, *found, self._print)
            self._result = GateResult(checks, seconds=seconds, structure=structure, **parts)
        return self._result


@dataclass(frozen=True)
class OpticsAsBuilt:
    """The optics read off the built parts at the design b_m: what the report's pictures draw
    (`GateResult` and `PendingGate` carry the same three)."""

    rig: Rig
    model: ModelResult
    views: tuple[View, View]


def start_structure(
    built: BuiltAdapter,
    aside: bool,
    structure_model: Callable[..., tuple[list[Check], StructureResult | None]] = structure_checks,
) -> Forked:
    """The stiffness model started before the rest of the gate, as soon as the parts are
    tessellated (it needs only their meshes and the mirrors' poses at the design b_m): in a
    forked child with `aside`, so the print checks, the scenes and the other checks run
    beside it. `start_gate(structure=...)` takes it; `structure_model` as there."""
    _, poses = built_rig(built, 0.0)
    return Forked(structure_model, built, poses, in_child=aside)


def start_gate(
    built: BuiltAdapter,
    print_failures: list[str],
    aside: bool = False,
    on_optics: Callable[[OpticsAsBuilt], None] | None = None,
    structure_model: Callable[..., tuple[list[Check], StructureResult | None]] = structure_checks,
    structure: Forked | None = None,
) -> PendingGate:
    """Run the gate on a built (and tessellated) adapter (see `run_gate`); with `aside` the
    stiffness model runs in a forked child while the other checks run here, and may still be
    running when this returns (a single build with a core to spare). `on_optics` is called
    with the optics as built as soon as they are read, before the other checks (the build
    starts drawing the report's pictures then). `structure_model(built, poses)` gives the
    stiffness checks (a seam: a test gives a model that rejects); `structure`, the model
    started already (`start_structure`), replaces both."""
    seconds: dict[str, float] = {}
    t0 = time.perf_counter()
    design = built.design
    direction = subject_direction(design)
    poses, by_offset, views_at, rigs = {}, {}, {}, {}
    for off in offsets(built):
        rigs[off], poses[off] = built_rig(built, off)
        by_offset[off] = model.evaluate(rigs[off], direction)
        views_at[off] = rig_views(rigs[off])
    checks = _pose_checks(poses)
    result = by_offset[0.0]
    checks += target_checks(result, design.targets)
    seconds["poses-and-optics"] = time.perf_counter() - t0
    if on_optics is not None:
        on_optics(OpticsAsBuilt(rigs[0.0], result, views_at[0.0]))
    # the slowest check and independent of the others: started first, so a child runs it
    # alongside them (numpy and scipy only: no CAD kernel call in the child)
    if structure is None:
        structure = Forked(structure_model, built, poses[0.0], in_child=aside)
    t0 = time.perf_counter()
    interference = []
    for off in offsets(built):
        if off != 0.0:
            placed = relieved_meshes(built, built.placed_meshes(off))
            interference += interference_failures(placed, f"at-{off:+g}mm")
    checks.append(
        Check(
            "assembly.interference",
            not interference,
            "none" if not interference else f"{len(interference)} overlaps",
            f"<= {INTERFERENCE_LIMIT_MM3:g} mm^3 between any two parts",
            "; ".join(interference),
        )
    )
    seconds["interference"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    checks += seat_checks(built, rigs[0.0])
    seconds["phone-seat"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    checks += mount_checks(built)
    checks += slider_checks(built)
    checks += tripod_checks(built)
    checks += chamfer_checks(built)
    seconds["mirror-mount"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    occ = {
        off: _occlusion(built, off, views_at[off], poses[off], by_offset[off].d_min_m)
        for off in offsets(built)
    }
    checks += _occlusion_checks(occ)
    seconds["occlusion"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    stray = stray_readings(built, rigs)
    checks += stray_checks(stray, design.hood.enabled, CAMERA_NAMES)
    usable = {
        off: [view_bundle(built, v) for v in views_at[off] if v.empty_reason is None]
        for off in offsets(built)
    }
    checks += hood_checks(built, usable, CAMERA_NAMES)
    seconds["stray-view"] = time.perf_counter() - t0

    parts = {
        "model": result,
        "model_by_offset": by_offset,
        "poses": poses,
        "occlusion": occ,
        "rig": rigs[0.0],
        "views": views_at[0.0],
        "seconds": seconds,
        "stray": stray,
    }
    return PendingGate(parts, checks, structure, print_check(print_failures))
