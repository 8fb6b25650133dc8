"""`check`: run the design gate on the geometry a build would print, without writing files."""

from __future__ import annotations

import argparse
import os
import sys

from adapter.commands.common import add_profile_args, located

HELP = "run the design gate (poses, optics, interference, occlusion, printability); no files"
EXAMPLES = """examples:
  python -m adapter check phones/mi_a2.yaml
  python -m adapter check phones/mi_a2.yaml --set design.mirror.angle_deg=50
"""


def register(sub) -> None:
    p = sub.add_parser(
        "check",
        help=HELP,
        description="Run the design gate (poses, optics, interference, occlusion, "
        "printability) on the parts a build would print; writes no files.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p, with_out=False)
    p.add_argument(
        "--out",
        default="out",
        metavar="DIR",
        help="output root whose .status/ records the verdict for `phones` (default: out); "
        "check writes nothing else",
    )
    p.add_argument("--quiet", action="store_true", help="print only the failures")
    p.set_defaults(run=run)


def run(args) -> int:
    """Each passing check on stdout; each failure once, on stderr (`FAILED ...`), then a hint
    to `optimize` when an optics target fails (exit status 1).
    Stages on stderr as they run unless --quiet."""
    import time

    from adapter.design import resolve
    from adapter.profile import load_profile
    from adapter.progress import Progress

    loaded = load_profile(args.profile, args.overrides)
    design = resolve(loaded)
    shown = Progress(not args.quiet)
    shown.say(f"{args.profile}: checking")
    shown.started("loading the CAD kernel")
    t0 = time.perf_counter()
    from adapter.cad_import import import_cad
    from adapter.cli import raise_if_stopped

    kernel = import_cad()
    raise_if_stopped()  # a Ctrl-C the imports swallowed
    from adapter.build import build_and_gate  # imported above (build123d with it)
    from adapter.commands.build import OPTIMIZE_HINT
    from adapter.errors import EXIT_CHECK_FAILED

    shown.done("", time.perf_counter() - t0)
    from adapter.errors import ProfileError

    try:
        # a second core builds the arms while the cradle is built here, then runs the
        # stiffness model alongside the other checks
        aside = (os.cpu_count() or 1) > 1
        _, _, gate = build_and_gate(design, shown.step, aside=aside, kernel=kernel)
    except ProfileError as exc:
        raise located(exc, loaded) from exc
    from adapter import check_status

    check_status.record(args.out, loaded, gate.passed, gate.failures())  # for `phones`
    if not args.quiet:
        for c in gate.checks:
            if c.passed or c.advisory:  # a failed advisory check is reported, not blocking
                print(f"{'pass' if c.passed else 'warn'}  {c.line()}")
    if gate.passed:
        return 0
    failures = gate.failures()
    for line in failures:
        print(f"FAILED {line}", file=sys.stderr)
    if any(f.startswith("optics.") for f in failures):
        print(OPTIMIZE_HINT.format(path=args.profile), file=sys.stderr)
    return EXIT_CHECK_FAILED
