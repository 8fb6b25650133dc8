"""The `optimize` logic: search the mirror layout for a profile, validate the winners against
the profile's own rules, compare them with the current design, and write a profile overlay.

No CAD. The search screens with `analysis.layout_search` (vectorised full model) and a buildability
mask that mirrors `adapter.profile.rules`; every reported candidate is then loaded through
`load_profile` with `--set` overrides (so the real rules decide) and evaluated one at a time
with the full model.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from adapter.checks import target_checks
from adapter.design import CAMERA_NAMES, ResolvedDesign, resolve
from adapter.errors import ProfileError
from adapter.optics import (
    body_edge_occluders,
    camera_pose,
    design_rig,
    search_space,
    subject_direction,
)
from adapter.outputs import write_text_atomic
from adapter.profile.loader import LoadedProfile, load_profile
from adapter.profile.ranges import schema_range
from analysis import layout_search, model

ANGLE_KEY, DISTANCE_KEY, SIDE_KEY = (
    "design.mirror.angle_deg",
    "design.mirror.distance_mm",
    "design.mirror.side_mm",
)
SIDE_LIMITS_MM = schema_range(SIDE_KEY)


def parse_sizes(text: str, shown: str) -> list[float]:
    """'20,25,30' -> [20.0, 25.0, 30.0]. Raises ProfileError for anything else."""
    try:
        sizes = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        sizes = []
    lo, hi = SIDE_LIMITS_MM
    if not sizes or any(not lo <= s <= hi for s in sizes):
        raise ProfileError.single(
            shown,
            "--sizes",
            f"expected mirror sides in mm between "
            f"{lo:g} and {hi:g}, separated by commas (e.g. 20,25,30,40)",
            value=text,
            has_value=True,
        )
    return sorted(set(sizes))


def buildable_mask(design: ResolvedDesign, gap_mm: float = 0.0):
    """Vectorised pre-screen equal to the mirror rules of adapter/profile/rules.py: 2 b_m >
    l_m sin(beta), and the near edge clears each camera's bump (glass counted for a back-surface
    mirror) by more than `gap_mm` extra (0: the rules exactly). The real rules re-check every
    reported candidate."""
    mirror = design.mirrors["front"]
    bumps = [
        design.cameras[n].bump.height_mm if design.cameras[n].bump else 0.0 for n in CAMERA_NAMES
    ]

    def mask(a, d, s):
        sb = np.sin(np.radians(a))
        glass = (
            mirror.thickness_mm * np.cos(np.radians(a)) if mirror.kind == "back_surface" else 0.0
        )
        near = d - s * sb / 2 - glass
        return (2 * d > s * sb) & (near > max(bumps) + gap_mm)

    return mask


@dataclass(frozen=True)
class Evaluated:
    """A design as the full model sees it."""

    label: str
    angle_deg: float
    distance_mm: float
    side_mm: float
    overrides: tuple[str, ...]
    result: model.ModelResult
    failed_targets: tuple[str, ...]

    @property
    def meets_targets(self) -> bool:
        return not self.failed_targets


def _evaluate(label: str, loaded: LoadedProfile) -> Evaluated:
    design = resolve(loaded)
    r = model.evaluate(design_rig(design), subject_direction(design))
    failed = [c.line() for c in target_checks(r, design.targets) if not c.passed]
    m = design.mirror_stock
    return Evaluated(
        label,
        design.mirror_angle_deg,
        design.mirror_distance_mm,
        m.side_mm,
        loaded.overrides,
        r,
        tuple(failed),
    )


def mirror_overrides(angle_deg: float, distance_mm: float, side_mm: float) -> list[str]:
    return [
        f"{ANGLE_KEY}={angle_deg:g}",
        f"{DISTANCE_KEY}={distance_mm:g}",
        f"{SIDE_KEY}={side_mm:g}",
    ]


def run_search(
    path: str, overrides: list[str], sizes: list[float], top: int, gap_mm: float = 0.0
) -> tuple[Evaluated, list[Evaluated], dict, LoadedProfile]:
    """(current design, validated candidates best first (the best layout of each stock size),
    sensitivity {"current": ..., "best": ...}, profile). `gap_mm`: extra clearance between the
    mirror's near edge and the camera (beyond the rules). The subject's direction is the
    profile's `targets.subject_along`. Raises ProfileError for a bad profile."""
    loaded = load_profile(path, overrides)
    design = resolve(loaded)
    direction = subject_direction(design)
    cams = tuple(camera_pose(design.cameras[n]) for n in CAMERA_NAMES)
    t = design.targets
    found = layout_search.search(
        cams,
        t.subject_height_m,
        sizes,
        min_baseline_mm=t.min_baseline_mm,
        min_common_fov_pct=t.min_common_fov_pct,
        mask=buildable_mask(design, gap_mm),
        space=search_space(),
        occluders=body_edge_occluders(design),
        subject_direction=direction,
    )
    current = _evaluate("current", loaded)
    chosen: list[Evaluated] = []
    for cand in found:
        extra = mirror_overrides(cand.angle_deg, cand.distance_mm, cand.side_mm)
        try:
            cand_loaded = load_profile(path, [*overrides, *extra])
            chosen.append(_evaluate(f"#{len(chosen) + 1}", cand_loaded))
        except ProfileError:
            continue  # the pre-screen let through something the real rules refuse
        if len(chosen) >= top:
            break
    occ = body_edge_occluders(design)
    sens = {
        "current": layout_search.sensitivity(
            cams,
            t.subject_height_m,
            current.angle_deg,
            current.distance_mm,
            current.side_mm,
            occluders=occ,
            subject_direction=direction,
        )
    }
    if chosen:
        b = chosen[0]
        sens["best"] = layout_search.sensitivity(
            cams,
            t.subject_height_m,
            b.angle_deg,
            b.distance_mm,
            b.side_mm,
            occluders=occ,
            subject_direction=direction,
        )
    return current, chosen, sens, loaded


def overlay_text(
    extends: str, best: Evaluated, command: str, overrides: tuple[str, ...] = ()
) -> str:
    """A profile overlay that `build`/`analyze` accept, setting the optimized mirror. The
    search's own --set overrides are listed in a comment (the overlay sets only the mirror)."""
    note = "".join(f"# searched with --set {o} (not part of this overlay)\n" for o in overrides)
    return (
        f"# Written by `{command}`.\n{note}"
        f"# d_min {best.result.d_min_m:.3f} m ({best.result.d_min_bound}), baseline "
        f"{best.result.baseline_mm:.1f} mm.\n"
        f"extends: {extends}\n"
        "design:\n"
        "  mirror:\n"
        f"    angle_deg: {best.angle_deg:g}\n"
        f"    distance_mm: {best.distance_mm:g}\n"
        f"    side_mm: {best.side_mm:g}\n"
    )


def write_overlay(
    target: Path, profile_path: str, best: Evaluated, command: str, must_load: bool, overrides=()
) -> Path:
    """Write the overlay at `target`, extending the profile by a relative path. With
    `must_load`, the overlay must be loadable where it is (its `extends` stays inside its own
    folder) and is loaded back as a check; raises ProfileError if it cannot be."""
    profile = Path(profile_path).resolve()
    target.parent.mkdir(parents=True, exist_ok=True)
    rel = os.path.relpath(profile, target.parent.resolve())
    if must_load and rel.startswith(".."):
        raise ProfileError.single(
            str(target),
            "extends",
            f"the overlay must be in the folder of "
            f"{profile_path} (or below it) to extend it: the loader "
            "refuses an `extends` that leaves the overlay's folder",
        )
    extends = rel if must_load else profile.name
    write_text_atomic(target, overlay_text(extends, best, command, tuple(overrides)))
    if must_load:
        load_profile(target)
    return target


def _f(x, digits=3, unit=""):
    return "never" if x is None else f"{x:.{digits}f}{unit}"


def format_report(
    name: str, current: Evaluated, chosen: list[Evaluated], sens: dict, sizes: list[float]
) -> str:
    """The comparison table and the sensitivity, as text."""
    head = (
        f"{'design':8s} {'beta':>6s} {'b_m':>6s} {'l_m':>5s} {'d_min':>8s} "
        f"{'free':>7s} {'baseline':>9s} {'common':>7s} {'targets':>7s}  bound"
    )
    units = (
        f"{'':8s} {'deg':>6s} {'mm':>6s} {'mm':>5s} {'m':>8s} {'m':>7s} {'mm':>9s} "
        f"{'%':>7s} {'':>7s}"
    )
    lines = [
        f"{name}: mirror sizes searched {', '.join(f'{s:g}' for s in sizes)} mm",
        "",
        head,
        units,
    ]
    for e in [current, *chosen]:
        r = e.result
        lines.append(
            f"{e.label:8s} {e.angle_deg:6.1f} {e.distance_mm:6.1f} {e.side_mm:5g} "
            f"{_f(r.d_min_m, 3):>8s} {_f(r.d_min_free_m, 2):>7s} "
            f"{r.baseline_mm:9.1f} {_f(r.common_fov_pct, 1):>7s} "
            f"{'yes' if e.meets_targets else 'no':>7s}  "
            f"{r.d_min_bound or r.d_min_reason}"
        )
        if e.failed_targets:
            lines.append(f"{'':8s} misses: {', '.join(e.failed_targets)}")
    if not chosen:
        lines.append("\nno layout meets the targets and the profile's rules with these sizes")
        return "\n".join(lines)
    lines.append("")
    for label, e, key in (("#1", chosen[0], "best"), ("current", current, "current")):
        lines += _sensitivity_lines(label, e, sens[key])
    return "\n".join(lines)


def _sensitivity_lines(label: str, e: Evaluated, s: dict) -> list[str]:
    out = [
        f"sensitivity at {label} (beta {e.angle_deg:g} deg, b_m {e.distance_mm:g} mm), "
        "for printing errors:"
    ]
    for key, unit, what in (("angle", "deg", "deg of beta"), ("distance", "mm", "mm of b_m")):
        x = s[key]
        below, above = x[f"d_min_m_per_{unit}_below"], x[f"d_min_m_per_{unit}_above"]
        if x["kink"] and below is not None and above is not None:
            rate = (
                f"d_min changes {-below:+.3f} m per {unit} lower, {above:+.3f} m per {unit} "
                "higher (a kink: the binding bound changes here)"
            )
        else:
            rate = (
                f"d_min {_f(x[f'd_min_m_per_{unit}'], 3)} m ({_f(x[f'd_min_pct_per_{unit}'], 1)} %)"
            )
        out.append(
            f"  per {what}: {rate}, baseline {x[f'baseline_mm_per_{unit}']:.2f} mm; "
            f"at -1/+1 {unit}: d_min {_f(x[f'd_min_m_at_minus_1{unit}'])} / "
            f"{_f(x[f'd_min_m_at_plus_1{unit}'])} m"
        )
    return out
