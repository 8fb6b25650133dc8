"""Command line: `python -m adapter COMMAND ...`.

Each command lives in `adapter.commands.<name>` with `register(subparsers)` and `run(args)`;
command modules import nothing heavy at module level, so `--help`, `analyze`, `schema` and
`phones` never import build123d.

Exit status: 0 done, 1 a check failed, 2 bad input (a clear message, no traceback unless
--debug), 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from adapter.errors import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, CheckFailed, ProfileError

COMMANDS = (
    "build",
    "check",
    "coupon",
    "analyze",
    "optimize",
    "schema",
    "phones",
    "new-phone",
    "simulate",
    "calibrate",
    "measure",
)

EPILOG = """examples:
  python -m adapter analyze phones/mi_a2.yaml
  python -m adapter analyze phones/mi_a2.yaml --set design.mirror.angle_deg=50 --json
  python -m adapter build phones/mi_a2.yaml
  python -m adapter check phones/mi_a2.yaml --set design.mirror.angle_deg=50
  python -m adapter optimize phones/mi_a2.yaml --sizes 20,25,30,40
  python -m adapter schema > profile.schema.json
  python -m adapter phones --verbose
  python -m adapter new-phone google_pixel_9
"""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own exit status is 2 as well; keep it short
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="python -m adapter",
        description="Generate a 3D-printable front/back mirror adapter that turns a "
        "smartphone into a stereo camera, from a YAML phone profile.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--debug", action="store_true", help="show the full traceback of an error")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        # a command's module is its name with '-' as '_' (new-phone -> new_phone)
        importlib.import_module(f"adapter.commands.{name.replace('-', '_')}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not args.command:
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        return int(args.run(args) or 0)
    except ProfileError as exc:
        if args.debug:
            raise
        for problem in exc.problems:
            print(problem.render(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except CheckFailed as exc:
        if args.debug:
            raise
        for line in exc.failures:
            print(f"FAILED {line}", file=sys.stderr)
        return EXIT_CHECK_FAILED
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader closed the pipe (`... | head`): not an error; silence the final flush.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
