"""What `optimize` prints and writes: the comparison table, the sensitivity in words (from the
same evaluations it quotes) and the profile overlay."""

from __future__ import annotations

import os
from pathlib import Path

from adapter.design_search import Evaluated, SearchResult
from adapter.errors import ProfileError

OVERLAY_MARK = "# Written by `python -m adapter optimize"
"""The first line of every overlay `optimize` writes: the only files it may overwrite."""


def _f(x, digits=3, unit=""):
    return "never" if x is None else f"{x:.{digits}f}{unit}"


def format_report(r: SearchResult) -> str:
    """The comparison table, what the sizing refused and the sensitivity, as text."""
    s, g = r.setup, r.setup.goal
    name = s.design.phone_name
    z_from = "--distance-m" if g.working_distance_m != g.max_d_min_m else "targets.max_d_min_m"
    lines = [
        f"{name}: objective {g.objective}; mirror sizes {', '.join(f'{x:g}' for x in s.sizes_mm)}"
        f" mm; slider travel {', '.join(f'{t:g}' for t in g.travels_mm)} mm tried (largest "
        f"whose ends keep d_min within +{g.max_end_growth_pct:g} %)",
        f"depth error dZ per pixel of disparity at the working distance "
        f"{g.working_distance_m:g} m ({z_from}), f = {g.focal_px:.0f} px",
        "",
        f"{'design':8s} {'beta':>5s} {'b_m':>5s} {'l_m':>4s} {'travel':>6s} {'d_min':>7s} "
        f"{'ends':>7s} {'baseline':>8s} {'common':>6s} {'dZ/px':>6s} {'targets':>7s}  bound",
        f"{'':8s} {'deg':>5s} {'mm':>5s} {'mm':>4s} {'+/-mm':>6s} {'m':>7s} {'m':>7s} "
        f"{'mm':>8s} {'%':>6s} {'mm':>6s}",
    ]
    for e in [r.current, *r.candidates]:
        res = e.result
        lines.append(
            f"{e.label:8s} {e.angle_deg:5.1f} {e.distance_mm:5.1f} {e.side_mm:4g} "
            f"{e.travel_mm:6g} {_f(res.d_min_m):>7s} {_f(e.end_d_min_m):>7s} "
            f"{res.baseline_mm:8.1f} {_f(res.common_fov_pct, 1):>6s} "
            f"{1000 * e.depth_error_m_per_px:6.1f} {'yes' if e.meets_targets else 'no':>7s}  "
            f"{res.d_min_bound or res.d_min_reason}"
        )
        if e.failed_targets:
            lines.append(f"{'':8s} misses: {', '.join(e.failed_targets)}")
        if e.refused:
            lines.append(f"{'':8s} refused by the sizing: {e.refused}")
    lines.append("")
    for o in r.sizes:
        if o.best is None:
            why = o.top_reason()
            lines.append(
                f"{o.side_mm:g} mm: no layout meets the targets and the sizing"
                + (f" (most often refused: {why})" if why else "")
            )
        elif o.refused:
            lines.append(
                f"{o.side_mm:g} mm: {o.refused} layouts with better optics refused by the "
                f"sizing, most often: {o.top_reason()}"
            )
    if not r.candidates:
        lines.append("no layout meets the targets and the sizing rules with these sizes")
        return "\n".join(lines)
    lines.append("")
    for label, e, key in (("#1", r.candidates[0], "best"), ("current", r.current, "current")):
        lines += sensitivity_lines(label, e, r.sensitivity[key])
    return "\n".join(lines)


def sensitivity_lines(label: str, e: Evaluated, s: dict) -> list[str]:
    """The values at -1, -0.1, +0.1 and +1 of beta and b_m, the rates computed from exactly
    those values, where the binding bound changes (a kink) and which neighbour the sizing
    refuses."""
    out = [
        f"sensitivity at {label} (beta {e.angle_deg:g} deg, b_m {e.distance_mm:g} mm), "
        "for printing errors:"
    ]
    for key, unit, what in (("angle", "deg", "beta"), ("distance", "mm", "b_m")):
        x = s[key]
        vals = [
            x[f"d_min_m_at_minus_1{unit}"],
            x[f"d_min_m_at_minus_0.1{unit}"],
            s["d_min_m"],
            x[f"d_min_m_at_plus_0.1{unit}"],
            x[f"d_min_m_at_plus_1{unit}"],
        ]
        out.append(
            f"  {what} -1 / -0.1 / design / +0.1 / +1 {unit}: d_min "
            + " / ".join(_f(v) for v in vals)
            + f" m; baseline {x[f'baseline_mm_at_minus_1{unit}']:.1f} / "
            f"{x[f'baseline_mm_at_plus_1{unit}']:.1f} mm at -1 / +1 {unit}"
        )
        below, above = x[f"d_min_m_per_{unit}_below"], x[f"d_min_m_per_{unit}_above"]
        if below is not None and above is not None:
            text = (
                f"    from the 0.1 {unit} values: d_min {-below:+.3f} m per {unit} lower, "
                f"{above:+.3f} m per {unit} higher"
            )
            if x["kink"]:
                where = ", ".join(f"{v:+g}" for v in x["bound_changes_at"])
                text += (
                    f"; the binding bound changes between the design and {where} {unit} "
                    "(a kink: a rate holds only on its own side)"
                )
            out.append(text)
        for word, sign in (("minus", "-"), ("plus", "+")):
            why = x.get(f"refused_at_{word}_1{unit}")
            if why:
                out.append(f"    at {what} {sign}1 {unit} the sizing refuses it: {why}")
    return out


def overlay_text(
    extends: str, best: Evaluated, command: str, profile_travel_mm: float, searched=()
) -> str:
    """A profile overlay that `build`/`analyze` accept, setting the optimized mirror (and the
    slider travel where the search lowered it). The search's own --set overrides are listed in
    a comment (the overlay sets only what the search chose)."""
    note = "".join(f"# searched with --set {o} (not part of this overlay)\n" for o in searched)
    r = best.result
    slider = (
        f"  slider:\n    travel_mm: {best.travel_mm:g}\n"
        if abs(best.travel_mm - profile_travel_mm) > 1e-9
        else ""
    )
    return (
        f"{OVERLAY_MARK} ...` ({command}).\n{note}"
        f"# d_min {_f(r.d_min_m)} m ({r.d_min_bound}), {_f(best.end_d_min_m)} m at the worse end "
        f"of the +/-{best.travel_mm:g} mm slider travel; baseline {r.baseline_mm:.1f} mm; "
        f"{1000 * best.depth_error_m_per_px:.0f} mm of depth per pixel of disparity at the "
        "working distance.\n"
        f"extends: {extends}\n"
        "design:\n"
        "  mirror:\n"
        f"    angle_deg: {best.angle_deg:g}\n"
        f"    distance_mm: {best.distance_mm:g}\n"
        f"    side_mm: {best.side_mm:g}\n"
        f"{slider}"
    )


def overlay_target(target: Path, profile_path: str, chain: tuple[str, ...]) -> str:
    """The `extends` path for an overlay at `target` that must load where it is. Raises
    ProfileError (exit 2, nothing written) if the overlay would leave the profile's folder, or
    would overwrite the profile, a file of its `extends` chain or any file `optimize` did not
    write."""
    profile = Path(profile_path).resolve()
    where = target.resolve()
    if where == profile or any(where == Path(c).resolve() for c in chain):
        raise ProfileError.single(
            str(target),
            "--write-overlay",
            "would overwrite the profile it was searched from (or a file it extends); "
            "write the overlay to a new file",
        )
    if target.exists() and not target.read_text(errors="replace").startswith(OVERLAY_MARK):
        raise ProfileError.single(
            str(target),
            "--write-overlay",
            "exists and was not written by `optimize`; refusing to overwrite it",
        )
    rel = os.path.relpath(profile, where.parent)
    if rel.startswith(".."):
        raise ProfileError.single(
            str(target),
            "extends",
            f"the overlay must be in the folder of {profile_path} (or below it) to extend it: "
            "the loader refuses an `extends` that leaves the overlay's folder",
        )
    return rel
