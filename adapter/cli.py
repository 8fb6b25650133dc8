"""Command line: `python -m adapter COMMAND ...`.

Each command lives in `adapter.commands.<name>` with `register(subparsers)` and `run(args)`;
command modules import nothing heavy at module level, so `--help`, `analyze`, `schema` and
`phones` never import build123d.

Exit status: 0 done (every check passed), 1 a design check failed, 2 bad input or environment
(a profile, a --set, a name, an output folder that cannot be written, a full disk: one line per
problem, no traceback unless --debug), 3 an unexpected error of ours (one line asking for a
report; the traceback with --debug), 128 + N stopped by signal N (130 Ctrl-C, 143 SIGTERM,
129 SIGHUP). A stopped build leaves its previous output as it was.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys

from adapter.errors import (
    EXIT_BAD_INPUT,
    EXIT_CHECK_FAILED,
    EXIT_INTERNAL,
    CheckFailed,
    ProfileError,
    printable,
)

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
REPORT_URL_HINT = "please report it with the command line and the profile"

EPILOG = """examples:
  python -m adapter analyze phones/mi_a2.yaml
  python -m adapter analyze phones/mi_a2.yaml --set design.mirror.angle_deg=50 --json
  python -m adapter build phones/mi_a2.yaml
  python -m adapter check phones/mi_a2.yaml --set design.mirror.angle_deg=50
  python -m adapter optimize phones/mi_a2.yaml --sizes 20,25,30,40
  python -m adapter schema > profile.schema.json
  python -m adapter phones --verbose
  python -m adapter new-phone google_pixel_9

exit status: 0 done, 1 a design check failed, 2 bad input or environment,
3 an unexpected error (please report it), 128+N stopped by signal N
"""


class Stopped(BaseException):
    """SIGTERM or SIGHUP arrived: unwinds like Ctrl-C (a BaseException, so no `except
    Exception` swallows it), removing staging folders on the way out."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


SIGNALS_RECEIVED: list[int] = []
"""The stop signals this process received. Process-wide by nature (a signal is): an interrupt
that lands inside a C extension's import surfaces as another error (measured: "ImportError:
initialization failed" when Ctrl-C hits the build123d import), so `main` checks this list
before calling an error ours."""


def _stop(signum, _frame):
    SIGNALS_RECEIVED.append(signum)
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise Stopped(signum)


def raise_if_stopped(received: list[int] = SIGNALS_RECEIVED) -> None:
    """Raise the stop a signal in `received` asked for (KeyboardInterrupt for SIGINT, else
    `Stopped`), if any: called where a stop may have been swallowed. A handler's exception
    raised inside an import can be caught there and lost (measured: trimesh's optional
    imports catch BaseException, so Ctrl-C landing in them let the build run to its end), but
    the signal is recorded in `received` all the same."""
    if received:
        signum = received[0]
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise Stopped(signum)


def install_signal_handlers() -> None:
    """SIGTERM and SIGHUP stop the command the way Ctrl-C does (see `Stopped`); all three are
    recorded in SIGNALS_RECEIVED."""
    for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        if signal.getsignal(sig) is signal.SIG_IGN:
            continue  # e.g. SIGINT in a background job: keep ignoring it, as asked
        signal.signal(sig, _stop)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own exit status is 2 as well; keep it short
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {printable(message)}\n")


SCRIPT = "catadioptric-adapter"
"""The installed script's name (pyproject.toml [project.scripts])."""


def _prog() -> str:
    """How the user called us: the installed script's name, else `python -m adapter`."""
    return SCRIPT if os.path.basename(sys.argv[0]) == SCRIPT else "python -m adapter"


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog=_prog(),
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


def internal_error_line(exc: BaseException) -> str:
    """The one line shown for an error of ours (exit status 3)."""
    text = printable(" ".join(str(exc).split()))[:300]
    return (
        f"internal error: {type(exc).__name__}: {text} ({REPORT_URL_HINT}; "
        "--debug shows the traceback)"
    )


def environment_error_line(exc: OSError) -> str:
    """One line for an operating-system error outside the tool's checks (exit status 2)."""
    where = f"{printable(os.fsdecode(exc.filename))}: " if exc.filename else ""
    return f"{where}{exc.strerror or exc}"


def _stopped(exc: BaseException) -> int:
    """Say what stopped the command (Ctrl-C or a stop signal) and give its exit status."""
    if isinstance(exc, Stopped):
        print(f"stopped by {signal.Signals(exc.signum).name}", file=sys.stderr)
        return 128 + exc.signum
    print("interrupted", file=sys.stderr)
    return 128 + signal.SIGINT


def main(argv: list[str] | None = None) -> int:
    if argv is None:  # the real command line (tests call main with a list)
        install_signal_handlers()
    try:
        # importing the commands takes a second or more on a busy machine: a stop signal
        # may land here, before the command's own handling below
        parser = build_parser()
        raise_if_stopped()  # one an import swallowed
    except (KeyboardInterrupt, Stopped) as exc:
        return _stopped(exc)
    args = parser.parse_args(argv)
    if not args.command:
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        return int(args.run(args) or 0)
    except ProfileError as exc:
        if args.debug:
            raise
        for line in exc.lines():
            print(line, file=sys.stderr)
        return EXIT_BAD_INPUT
    except CheckFailed as exc:
        if args.debug:
            raise
        for line in exc.failures:
            print(f"FAILED {printable(line)}", file=sys.stderr)
        return EXIT_CHECK_FAILED
    except (KeyboardInterrupt, Stopped) as exc:
        return _stopped(exc)
    except BrokenPipeError:
        # The reader closed the pipe (`... | head`): not an error; silence the final flush.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # the environment: a disk, a permission, a device
        if args.debug:
            raise
        if SIGNALS_RECEIVED:
            signum = SIGNALS_RECEIVED[0]
            print(f"stopped by {signal.Signals(signum).name}", file=sys.stderr)
            return 128 + signum
        print(environment_error_line(exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:
        if args.debug:
            raise
        if SIGNALS_RECEIVED:  # the interrupt, disguised by the code it interrupted
            signum = SIGNALS_RECEIVED[0]
            print(f"stopped by {signal.Signals(signum).name}", file=sys.stderr)
            return 128 + signum
        print(internal_error_line(exc), file=sys.stderr)
        return EXIT_INTERNAL
