"""`build`: build the adapter from a profile, run the design gate, export the printable parts
(STL per part, a 3MF plate, a STEP assembly) and the design-review report to DIR/<name>/."""

from __future__ import annotations

import argparse
import sys

from adapter.commands.common import add_profile_args, output_dir

HELP = "build the adapter, check it (design gate) and export the parts and the report"
EXAMPLES = """examples:
  python -m adapter build phones/mi_a2.yaml
  python -m adapter build phones/mi_a2.yaml --out /tmp/out --set design.mirror.angle_deg=50
  python -m adapter build phones/mi_a2.yaml --force     # export even if a check fails
"""


def register(sub) -> None:
    p = sub.add_parser("build", help=HELP, description=HELP.capitalize() + ".",
                       epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_profile_args(p)
    p.add_argument("--force", action="store_true",
                   help="write the printable files even when a check fails (exit status 1 "
                        "all the same)")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(run=run)


def run(args) -> int:
    from adapter.design import resolve
    from adapter.profile import load_profile

    loaded = load_profile(args.profile, args.overrides)
    resolve(loaded)  # bad input is reported before the 3 s CAD import
    target = output_dir(args.out, loaded.name)
    show = not args.quiet and sys.stderr.isatty()

    def progress(stage: str, seconds: float) -> None:
        if show:
            print(f"  {stage:14s} {seconds:6.2f} s", file=sys.stderr, flush=True)

    if show:
        print(f"building {loaded.shown}", file=sys.stderr, flush=True)
    from adapter.build import build_adapter  # imports build123d
    from adapter.errors import CheckFailed

    try:
        outcome = build_adapter(loaded, target, force=args.force, progress=progress)
    except CheckFailed as exc:
        rejected = target.with_name(target.name + ".rejected")
        if not args.quiet:
            where = target if args.force else rejected
            print(f"design gate failed; report: {where}/report.html"
                  + ("" if args.force else f" (nothing printable written; {target} is as it "
                                           "was)"), file=sys.stderr)
        raise exc
    if not args.quiet:
        m = outcome.gate.model
        d_min = "never" if m.d_min_m is None else f"{m.d_min_m:.2f} m"
        print(f"{loaded.profile.phone.name}: all {len(outcome.gate.checks)} checks pass; "
              f"d_min {d_min}, baseline {m.baseline_mm:.1f} mm")
        for name, part in outcome.facts["parts"].items():
            supports = "needs supports" if part["supports_needed"] else "no supports"
            size = " x ".join(f"{x:g}" for x in part["print_size_mm"])
            print(f"  {name:10s} {part['volume_mm3'] / 1000:6.2f} cm^3  "
                  f"{outcome.facts['bom']['filament_g'][name]:5.1f} g  {size} mm  {supports}")
        print(f"written: {outcome.folder}/ (report.html, STL, 3MF, STEP)")
    return 0
