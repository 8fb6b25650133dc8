"""`build`: build the adapter from a profile, run the design gate, export the printable parts
(STL per part, a 3MF plate, a STEP assembly) and the design-review report to DIR/<name>/.
Several profiles build in parallel processes; one failing profile does not stop the others."""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed

from adapter import check_status
from adapter.commands.common import add_profile_args, located, output_dir, sentence
from adapter.errors import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, EXIT_INTERNAL

HELP = "build the adapter, check it (design gate) and export the parts and the report"
EXAMPLES = """examples:
  python -m adapter build phones/mi_a2.yaml
  python -m adapter build phones/mi_a2.yaml --out /tmp/out --set design.mirror.angle_deg=50
  python -m adapter build phones/mi_a2.yaml --force     # export even if a check fails
  python -m adapter build phones/*.yaml --jobs 2        # several phones in parallel
"""


def register(sub) -> None:
    p = sub.add_parser(
        "build",
        help=HELP,
        description=sentence(HELP),
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p, many=True)
    p.add_argument(
        "--force",
        action="store_true",
        help="write the printable files even when a check fails (exit status 1 all the same)",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.add_argument(
        "--jobs",
        type=int,
        default=os.cpu_count() or 1,
        metavar="N",
        help="parallel processes for several profiles (default: the CPU count)",
    )
    p.set_defaults(run=run)


OPTIMIZE_HINT = (
    "hint: an optics target fails; `python -m adapter optimize {path}` searches the mirror "
    "angle, distance and size for a layout that meets it"
)


def _build_one(
    path: str,
    overrides: list[str],
    out: str,
    force: bool,
    quiet: bool,
    show_progress: bool,
    debug: bool = False,
    aside: bool = False,
) -> tuple[int, list[str]]:
    """Build one profile; returns (exit status, the lines to print). Runs in a worker process
    for several profiles, so it reports instead of raising (unless `debug`). With
    `show_progress` each stage is shown on stderr as it runs; `aside` draws the report's
    pictures in a second process while the files are written (a single build)."""
    from adapter.design import resolve
    from adapter.errors import CheckFailed, ProfileError
    from adapter.profile import load_profile
    from adapter.progress import Progress

    shown = Progress(show_progress)
    lines: list[str] = []
    loaded = None
    try:
        loaded = load_profile(path, overrides)
        resolve(loaded)  # bad input is reported before the 3 s CAD import
        target = output_dir(out, loaded.name)
        shown.say(f"{path}: building into {target}/")
        shown.started("loading the CAD kernel")
        t0 = time.perf_counter()
        from adapter.cad_import import import_cad
        from adapter.cli import raise_if_stopped

        kernel = import_cad()
        raise_if_stopped()  # a Ctrl-C the imports swallowed
        from adapter.build import build_adapter  # imported above (build123d with it)

        shown.done("", time.perf_counter() - t0)
        outcome = build_adapter(
            loaded,
            target,
            force=force,
            progress=shown.done,
            started=shown.started,
            draw_aside=aside,
            kernel=kernel,
        )
    except ProfileError as exc:
        if debug:
            raise
        return EXIT_BAD_INPUT, located(exc, loaded).lines()
    except CheckFailed as exc:
        check_status.record(out, loaded, False, exc.failures)
        if debug:
            raise
        rejected = target.with_name(target.name + ".rejected")
        where = target if force else rejected
        tail = "" if force else f" (nothing printable written; {target} is as it was)"
        out_lines = [f"FAILED {f}" for f in exc.failures]
        if any(f.startswith("optics.") for f in exc.failures):
            out_lines.append(OPTIMIZE_HINT.format(path=path))
        return EXIT_CHECK_FAILED, [
            *out_lines,
            f"{path}: design gate failed; report: {where}/report.html{tail}",
        ]
    check_status.record(out, loaded, True)  # for `phones`: passes check
    if not quiet:
        m = outcome.gate.model
        d_min = "never" if m.d_min_m is None else f"{m.d_min_m:.2f} m"
        checks = outcome.gate.checks
        warned = [c.name for c in checks if not c.passed]  # advisory: reported, not blocking
        verdict = (
            f"all {len(checks)} checks pass"
            if not warned
            else f"{len(checks) - len(warned)} of {len(checks)} checks pass, "
            f"{len(warned)} advisory not yet met ({', '.join(warned)})"
        )
        lines.append(
            f"{path} ({loaded.profile.phone.name}): {verdict}; d_min {d_min}, "
            f"baseline {m.baseline_mm:.1f} mm"
        )
        for name, part in outcome.facts["parts"].items():
            supports = "needs supports" if part["supports_needed"] else "no supports"
            size = " x ".join(f"{x:g}" for x in part["print_size_mm"])
            lines.append(
                f"  {name:10s} {part['volume_mm3'] / 1000:6.2f} cm^3  "
                f"{outcome.facts['bom']['filament_g'][name]:5.1f} g  {size} mm  "
                f"{supports}"
            )
        lines.append(f"written: {outcome.folder}/ (report.html, STL, 3MF, STEP)")
    return 0, lines


def _expected_cost(path: str) -> float:
    """A rough build cost for scheduling: the mirror's area (0 for a profile that does not
    load: it fails at once)."""
    from adapter.errors import ProfileError
    from adapter.profile import load_profile

    try:
        return load_profile(path).profile.design.mirror.side_mm ** 2
    except ProfileError:
        return 0.0


def _emit(code: int, lines: list[str], quiet: bool) -> None:
    for line in lines:
        if code == 0:
            print(line)
        elif not (quiet and "design gate failed" in line):
            print(line, file=sys.stderr)


def _refuse_shared_folders(profiles: list[str], out: str) -> None:
    """Two profiles with one file stem (phones/a.yaml, mine/a.yaml) would write one folder of
    DIR: the second would silently replace the first. Refused before any work (exit 2)."""
    from pathlib import Path

    from adapter.errors import ProfileError, printable

    seen: dict[str, str] = {}
    for path in profiles:
        stem = Path(path).stem.casefold()  # one folder on a case-insensitive file system too
        if stem in seen and Path(seen[stem]).resolve() != Path(path).resolve():
            raise ProfileError.single(
                printable(path),
                "",
                f"has the same name as {printable(seen[stem])}: both would write "
                f"{printable(out)}/{printable(Path(path).stem)}/ (build them into different --out)",
            )
        seen.setdefault(stem, path)


def _stop_workers(pool) -> None:
    """Send SIGTERM to the pool's workers (each removes its staging folder on the way out, see
    `adapter.cli.Stopped`) and drop the jobs not started."""
    import multiprocessing

    pool.shutdown(wait=False, cancel_futures=True)
    for child in multiprocessing.active_children():
        child.terminate()


def _one_blas_thread() -> None:
    """One BLAS thread per process where the processes fill the cores: a batch's workers, or
    a single build and its two forked children. OpenBLAS's own threads then only spin against
    the other processes (measured: a batch 1.49x -> 1.55x on 2 cores; the stiffness model
    2.0-2.4 s -> 1.5-1.8 s of user CPU). It must be set before numpy is first imported, which
    is after this (a setting the user made is kept)."""
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def run(args) -> int:
    if args.jobs < 1:
        from adapter.errors import ProfileError

        raise ProfileError.single(
            "build", "--jobs", "must be at least 1", value=args.jobs, has_value=True
        )
    _refuse_shared_folders(args.profiles, args.out)
    show = not args.quiet
    if len(args.profiles) == 1:
        aside = (os.cpu_count() or 1) > 1
        if aside:  # the build and its two children share the cores (see _one_blas_thread)
            _one_blas_thread()
        code, lines = _build_one(
            args.profiles[0],
            args.overrides,
            args.out,
            args.force,
            args.quiet,
            show,
            args.debug,
            aside=aside,
        )
        _emit(code, lines, args.quiet)
        return code
    jobs = min(args.jobs, len(args.profiles))
    from adapter.progress import Progress

    shown = Progress(show)
    n = len(args.profiles)
    shown.say(f"building {n} profiles in {jobs} process{'es' if jobs > 1 else ''}")
    results = {}
    if jobs > 1:
        _one_blas_thread()
    # Import the CAD once here: forked workers inherit it instead of each paying the 3 s.
    shown.started("loading the CAD kernel")
    t0 = time.perf_counter()
    from adapter.cad_import import import_cad

    import_cad()
    from adapter.cli import environment_error_line, internal_error_line, raise_if_stopped

    raise_if_stopped()  # a Ctrl-C the imports swallowed
    from adapter.errors import printable

    shown.done("", time.perf_counter() - t0)

    with ProcessPoolExecutor(max_workers=jobs) as pool:
        # Longest first (a larger mirror means larger arms and more to trace), so the last job
        # left running alone is a short one; each result is shown as it ends, with a counter.
        ordered = sorted(args.profiles, key=_expected_cost, reverse=True)
        submitted = {
            p: pool.submit(_build_one, p, args.overrides, args.out, args.force, args.quiet, False)
            for p in ordered
        }
        by_future = {f: p for p, f in submitted.items()}
        try:
            for done, future in enumerate(as_completed(by_future), 1):
                path = by_future[future]
                try:
                    results[path] = future.result()
                except OSError as exc:  # the environment (a disk, a permission)
                    results[path] = (EXIT_BAD_INPUT, [environment_error_line(exc)])
                except Exception as exc:  # a crashed worker must not hide the other profiles
                    line = f"{printable(path)}: {internal_error_line(exc)}"
                    results[path] = (EXIT_INTERNAL, [line])
                code = results[path][0]
                shown.say(f"[{done}/{n}] {printable(path)}: {'done' if code == 0 else 'FAILED'}")
                _emit(*results[path], args.quiet)
        except BaseException:  # Ctrl-C, SIGTERM: stop the workers too (they clean up)
            _stop_workers(pool)
            raise
        results = {p: results[p] for p in args.profiles}
    failed = [p for p, (code, _) in results.items() if code]
    codes = {results[p][0] for p in failed}
    if not args.quiet or failed:
        print(
            f"built {len(results) - len(failed)} of {len(results)} profiles"
            + (f"; failed: {', '.join(failed)}" if failed else ""),
            file=sys.stderr if failed else sys.stdout,
        )
    if not failed:
        return 0
    # an error of ours first, then a failed check (as before), then bad input
    for code in (EXIT_INTERNAL, EXIT_CHECK_FAILED, EXIT_BAD_INPUT):
        if code in codes:
            return code
    return max(codes)
