"""`optimize`: search beta, b_m and the mirror size for the smallest d_min (no CAD)."""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path

from adapter.commands.common import add_profile_args, output_dir, sentence, write_json

HELP = "search the mirror angle, distance and size for the smallest d_min that meets the targets"
EXAMPLES = """examples:
  python -m adapter optimize phones/mi_a2.yaml
  python -m adapter optimize phones/mi_a2.yaml --sizes 20,25,30,40 --top 3
  python -m adapter optimize phones/mi_a2.yaml --write-overlay phones/mi_a2_optimized.yaml
  python -m adapter analyze phones/mi_a2_optimized.yaml

The search uses the 3D model (analysis/): the subject must fit in both views, bounded by the
inner and outer rays, the real fields of view, the mirror edges and the phone's clamped end
edge (which can block the inner rays of a mirror close to the face). Every reported candidate is
re-validated by the profile's rules. The table shows the best layout of each stock size.
out/<name>/optimized.yaml extends the profile by file name:
copy it next to the profile (or use --write-overlay there), or pass the printed --set flags.
"""
DEFAULT_SIZES = "20,25,30,40,50"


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
        default=DEFAULT_SIZES,
        metavar="MM,MM,...",
        help=f"stock square mirror sides to choose from (default {DEFAULT_SIZES})",
    )
    p.add_argument(
        "--top", type=int, default=5, metavar="N", help="how many candidates to show (default 5)"
    )
    p.add_argument(
        "--write-overlay",
        metavar="PATH",
        default=None,
        help="also write the overlay at PATH (in the profile's folder, so that its "
        "`extends` is accepted) and check that it loads",
    )
    p.add_argument(
        "--min-gap-mm",
        type=float,
        default=0.0,
        metavar="MM",
        help="extra clearance between each mirror's near edge and its camera, beyond "
        "the profile's rules (e.g. room for the pocket's lip; default 0)",
    )
    p.add_argument("--json", action="store_true", help="also print the JSON to stdout")
    p.set_defaults(run=run)


def _entry(e) -> dict:
    return {
        "angle_deg": e.angle_deg,
        "distance_mm": e.distance_mm,
        "side_mm": e.side_mm,
        "meets_targets": e.meets_targets,
        "failed_targets": list(e.failed_targets),
        **e.result.as_dict(),
    }


def run(args) -> int:
    from adapter.design_search import (
        format_report,
        mirror_overrides,
        parse_sizes,
        run_search,
        write_overlay,
    )
    from adapter.errors import ProfileError

    sizes = parse_sizes(args.sizes, "optimize")
    if args.top < 1:
        raise ProfileError.single(
            "optimize", "--top", "must be at least 1", value=args.top, has_value=True
        )
    if not 0 <= args.min_gap_mm <= 50:
        raise ProfileError.single(
            "optimize",
            "--min-gap-mm",
            "must be between 0 and 50 mm",
            value=args.min_gap_mm,
            has_value=True,
        )
    current, chosen, sens, loaded = run_search(
        args.profile, args.overrides, sizes, args.top, args.min_gap_mm
    )
    folder = output_dir(args.out, loaded.name)
    command = "python -m adapter optimize " + shlex.join(
        sys.argv[2:] if len(sys.argv) > 2 else [args.profile]
    )
    result = {
        "profile": loaded.shown,
        "profile_sha256": loaded.digest(),
        "overrides": list(loaded.overrides),
        "sizes_mm": sizes,
        "min_gap_mm": args.min_gap_mm,
        "subject_along": loaded.profile.targets.subject_along,
        "current": _entry(current),
        "candidates": [_entry(c) for c in chosen],
        "sensitivity": sens,
    }
    write_json(folder / "optimize.json", result)
    if args.json:
        print(json.dumps(result, indent=2, sort_keys=True))
    else:
        print(format_report(loaded.profile.phone.name, current, chosen, sens, sizes))
    if not chosen:
        return 0
    best = chosen[0]
    overlay = write_overlay(
        folder / "optimized.yaml", args.profile, best, command, False, args.overrides
    )
    flags = " ".join(
        f"--set {s}" for s in mirror_overrides(best.angle_deg, best.distance_mm, best.side_mm)
    )
    out = sys.stderr if args.json else sys.stdout
    print(f"\nwritten: {folder / 'optimize.json'}", file=out)
    print(
        f"written: {overlay} (extends: {Path(args.profile).name}; copy it next to "
        f"{args.profile} to use it)",
        file=out,
    )
    if args.write_overlay:
        placed = write_overlay(
            Path(args.write_overlay), args.profile, best, command, True, args.overrides
        )
        print(f"written: {placed}\napply it: python -m adapter analyze {placed}", file=out)
    extra = " ".join(f"--set {shlex.quote(o)}" for o in args.overrides)
    print(
        f"or apply #1 directly: python -m adapter analyze {args.profile} "
        f"{(extra + ' ') if extra else ''}{flags}",
        file=out,
    )
    return 0
