"""`check`: run the design gate on the geometry a build would print, without writing files."""

from __future__ import annotations

import argparse

from adapter.commands.common import add_profile_args

HELP = "run the design gate (poses, optics, interference, occlusion, printability); no files"
EXAMPLES = """examples:
  python -m adapter check phones/mi_a2.yaml
  python -m adapter check phones/mi_a2.yaml --set design.mirror.angle_deg=50
"""


def register(sub) -> None:
    p = sub.add_parser(
        "check",
        help=HELP,
        description=HELP.capitalize() + ".",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p)
    p.set_defaults(run=run)


def run(args) -> int:
    from adapter.design import resolve
    from adapter.profile import load_profile

    loaded = load_profile(args.profile, args.overrides)
    design = resolve(loaded)
    from adapter.build import build_and_gate  # imports build123d
    from adapter.errors import CheckFailed

    _, _, gate = build_and_gate(design)
    for c in gate.checks:
        print(f"{'pass' if c.passed else 'warn' if c.advisory else 'FAIL'}  {c.line()}")
    if not gate.passed:
        raise CheckFailed(gate.failures())
    return 0
