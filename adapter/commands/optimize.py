"""`optimize`: search beta, b_m, the mirror stock and the slider travel for the best design the
sizing stage accepts (no CAD, unless `--write-overlay` runs the gate on the overlay). Writes
(through the same staging as `build`) to DIR/<profile name>.optimize/, never into a build's
folder; `--write-overlay` never replaces the profile or a file the tool did not write."""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path

from adapter.commands.common import add_profile_args, output_dir, sentence, write_json

HELP = (
    "search the mirror angle, distance, size and the slider travel for the best design "
    "that meets the targets and builds"
)
EXAMPLES = """examples:
  python -m adapter optimize phones/mi_a2.yaml
  python -m adapter optimize phones/mi_a2.yaml --sizes 20,25,30,40 --top 3
  python -m adapter optimize phones/mi_a2.yaml --objective depth_error --distance-m 3
  python -m adapter optimize phones/mi_a2.yaml --write-overlay phones/mi_a2_mine.yaml

The search uses the 3D model (analysis/) with each mirror cut to the clear aperture its pocket
leaves, at the design b_m and at both ends of the slider travel, and tries the layouts best
first through the same sizing rules as a build, so every candidate listed is one `build`
accepts. Objectives: d_min (the nearest distance at which the subject fits in both views), or
depth_error (depth per pixel of disparity at the working distance, dZ = Z^2 / (f B): the
longest baseline whose d_min is within the working distance). The table shows the best layout
of each stock size (the profile's search.stock_sides_mm, or --sizes). Writes
out/<name>.optimize/: optimize.json, optimized.yaml (an overlay extending the profile by file
name) and pareto.svg; --write-overlay also places the overlay next to the profile after
the design gate passes on it (this imports the CAD and takes about a minute).
"""
OBJECTIVES = ("d_min", "depth_error")


def register(sub) -> None:
    p = sub.add_parser(
        "optimize",
        help=HELP,
        description=sentence(HELP),
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p)
    p.add_argument(
        "--sizes",
        default=None,
        metavar="MM,MM,...",
        help="stock square mirror sides to choose from (default: the profile's "
        "search.stock_sides_mm)",
    )
    p.add_argument(
        "--objective",
        choices=OBJECTIVES,
        default="d_min",
        help="what to minimise: d_min (default) or depth_error at the working distance",
    )
    p.add_argument(
        "--distance-m",
        type=float,
        default=None,
        metavar="M",
        help="working distance for the depth error (default: targets.max_d_min_m)",
    )
    p.add_argument(
        "--top", type=int, default=5, metavar="N", help="how many candidates to show (default 5)"
    )
    p.add_argument(
        "--write-overlay",
        metavar="PATH",
        default=None,
        help="also write the overlay at PATH (in the profile's folder, so that its `extends` "
        "is accepted), after the design gate passes on it; never overwrites the profile or "
        "a file optimize did not write",
    )
    p.add_argument("--json", action="store_true", help="also print the JSON to stdout")
    p.set_defaults(run=run)


def _entry(e) -> dict:
    return {
        "angle_deg": e.angle_deg,
        "distance_mm": e.distance_mm,
        "side_mm": e.side_mm,
        "travel_mm": e.travel_mm,
        "meets_targets": e.meets_targets,
        "failed_targets": list(e.failed_targets),
        "refused": e.refused,
        "depth_error_m_per_px": e.depth_error_m_per_px,
        "d_min_m_at_ends": list(e.end_d_mins_m),
        **e.result.as_dict(),
    }


def _check_args(args) -> list[float] | None:
    from adapter.design_search import parse_sizes
    from adapter.errors import ProfileError

    if args.top < 1:
        raise ProfileError.single(
            "optimize", "--top", "must be at least 1", value=args.top, has_value=True
        )
    if args.distance_m is not None and not 0.1 <= args.distance_m <= 100:
        raise ProfileError.single(
            "optimize",
            "--distance-m",
            "must be a working distance between 0.1 and 100 m",
            value=args.distance_m,
            has_value=True,
        )
    return None if args.sizes is None else parse_sizes(args.sizes, "optimize")


def _pareto(result, folder: Path) -> dict:
    from adapter.design_search import pareto_points
    from analysis.pareto_plot import pareto

    pts = pareto_points(result)
    marks = [
        (e.label, e.result.d_min_m, 1000 * e.depth_error_m_per_px)
        for e in (result.current, *result.candidates)
        if e.result.d_min_m is not None
    ]
    g = result.setup.goal
    pareto(
        pts["d_min_m"],
        1000 * pts["depth"],
        pts["front"],
        marks,
        folder / "pareto",
        f"{result.setup.design.phone_name}: d_min against depth error (objective {g.objective})",
        g.working_distance_m,
    )
    f = pts["front"]
    return {
        "d_min_m": pts["d_min_m"][f].tolist(),
        "depth_error_m_per_px": pts["depth"][f].tolist(),
        "baseline_mm": pts["baseline_mm"][f].tolist(),
        "side_mm": pts["side_mm"][f].tolist(),
        "note": "optics only (the sizing checks the candidates, not every front point)",
    }


def _check_targets(args) -> Path | None:
    """The output root and the overlay target, checked before the search (milliseconds): the
    overlay never replaces the profile it is computed from, a file it extends, or a file the
    tool did not write. Returns the overlay's path (None without --write-overlay)."""
    from adapter.outputs import check_output_root, check_own_file_target
    from adapter.profile import load_profile

    check_output_root(args.out)
    if not args.write_overlay:
        return None
    loaded = load_profile(args.profile, args.overrides)
    protected = [Path(f) for f in loaded.chain]
    return check_own_file_target(args.write_overlay, "--write-overlay", protected)


def run(args) -> int:
    from adapter.design_search import mirror_overrides, run_search
    from adapter.design_search_text import format_report
    from adapter.errors import printable
    from adapter.outputs import staged_dir

    sizes = _check_args(args)
    overlay_target = _check_targets(args)
    result = run_search(
        args.profile, args.overrides, sizes, args.top, args.objective, args.distance_m
    )
    loaded, chosen = result.setup.loaded, result.candidates
    folder = output_dir(args.out, f"{loaded.name}.optimize")
    command = "python -m adapter optimize " + printable(
        shlex.join(sys.argv[2:] if len(sys.argv) > 2 else [args.profile])
    )
    g = result.setup.goal
    data = {
        "profile": loaded.shown,
        "profile_sha256": loaded.digest(),
        "overrides": list(loaded.overrides),
        "objective": g.objective,
        "working_distance_m": g.working_distance_m,
        "focal_px": g.focal_px,
        "sizes_mm": list(result.setup.sizes_mm),
        "travels_mm": list(g.travels_mm),
        "max_end_growth_pct": g.max_end_growth_pct,
        "subject_along": loaded.profile.targets.subject_along,
        "current": _entry(result.current),
        "candidates": [_entry(c) for c in chosen],
        "sizes": [
            {"side_mm": o.side_mm, "found": o.best is not None, "refused": o.refused}
            | {"most_often_refused": o.top_reason()}
            for o in result.sizes
        ],
        "sensitivity": result.sensitivity,
    }
    with staged_dir(folder) as stage:
        data["pareto_front"] = _pareto(result, stage)
        write_json(stage / "optimize.json", data)
        if chosen:
            _write_local_overlay(args, result, stage, command)
    if args.json:
        print(json.dumps(data, indent=2, sort_keys=True))
    else:
        print(format_report(result))
    out = sys.stderr if args.json else sys.stdout
    print(f"\nwritten: {folder / 'optimize.json'}, {folder / 'pareto.svg'}", file=out)
    if not chosen:
        return 0
    best = chosen[0]
    print(
        f"written: {folder / 'optimized.yaml'} (extends: {Path(args.profile).name}; copy it "
        f"next to {args.profile} to use it)",
        file=out,
    )
    if overlay_target is not None:
        _write_checked_overlay(args, result, overlay_target, command, out)
    flags = " ".join(
        f"--set {x}"
        for x in mirror_overrides(best.angle_deg, best.distance_mm, best.side_mm, best.travel_mm)
    )
    extra = " ".join(f"--set {shlex.quote(o)}" for o in args.overrides)
    print(
        f"or apply #1 directly: python -m adapter check {args.profile} "
        f"{(extra + ' ') if extra else ''}{flags}",
        file=out,
    )
    return 0


def _write_local_overlay(args, result, folder: Path, command: str) -> None:
    from adapter.design_search_text import overlay_text

    travel = result.setup.design.slider_travel_mm
    (folder / "optimized.yaml").write_text(
        overlay_text(
            Path(args.profile).name, result.candidates[0], command, travel, tuple(args.overrides)
        )
    )


def _write_checked_overlay(args, result, target: Path, command: str, out) -> None:
    from adapter.design_search_text import overlay_target, overlay_text
    from adapter.overlay_gate import write_checked_overlay

    best = result.candidates[0]
    travel = result.setup.design.slider_travel_mm
    rel = overlay_target(target, args.profile, result.setup.loaded.chain)
    text = overlay_text(rel, best, command, travel, tuple(args.overrides))
    n = write_checked_overlay(target, text, args.out)
    print(
        f"written: {target} (the design gate passed: {n} checks)\n"
        f"build it: python -m adapter build {target}",
        file=out,
    )
