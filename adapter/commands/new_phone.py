"""`new-phone NAME`: write a commented profile to fill in for a new phone.

The file extends `base/common.yaml` in the same folder. When that folder has no base yet (a
new library outside `phones/`), the library's base is copied there first, because `extends`
may not leave the profile's folder.
"""

from __future__ import annotations

import argparse
import re
import shlex
from pathlib import Path

from adapter.commands.common import sentence

HELP = "write a commented profile for a new phone, with every value to fill in"

#: A simple file stem: letters, digits, '_' and '-', starting with a letter or digit (no path,
#: no dots, so the profile lands in the folder asked for and `phones` lists it).
NAME_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]{0,63}$")
BASE_RELATIVE = Path("base") / "common.yaml"
#: The library's shared base, next to the package in the repository.
LIBRARY_BASE = Path(__file__).resolve().parents[2] / "phones" / BASE_RELATIVE


def register(sub) -> None:
    p = sub.add_parser(
        "new-phone",
        help=HELP,
        description=sentence(HELP) + " The file "
        "fails validation, naming each field, until every null is filled in.",
        epilog="examples:\n  python -m adapter new-phone google_pixel_9\n"
        "  python -m adapter new-phone my_phone --out my_phones/\n"
        "then fill it in (docs/adding-a-phone.md) and check it with\n"
        "  python -m adapter phones --verbose",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "name",
        metavar="NAME",
        help="file stem of the profile, e.g. google_pixel_9 (letters, digits, '_' and '-')",
    )
    p.add_argument(
        "--out",
        default="phones",
        metavar="DIR",
        help="folder to write NAME.yaml into (default: phones)",
    )
    p.set_defaults(run=run)


def check_name(name: str) -> None:
    """Raise ProfileError unless `name` is a simple file stem."""
    from adapter.errors import ProfileError

    if NAME_PATTERN.fullmatch(name):  # not match: '$' also matches before a final newline
        return
    hint = ""
    if name.endswith((".yaml", ".yml")):
        hint = " (give it without the .yaml ending)"
    elif "/" in name or "\\" in name:
        hint = " (no folders: use --out DIR for the folder)"
    raise ProfileError.single(
        "new-phone",
        "NAME",
        "must be a simple file stem: letters, digits, "
        f"'_' and '-', starting with a letter or digit, at most 64 "
        f"characters{hint}",
        value=name,
        has_value=True,
    )


def write_new_phone(name: str, out_dir: str | Path) -> tuple[Path, Path | None]:
    """Write `<out_dir>/<name>.yaml` from the template, never overwriting a file.

    Returns (the profile written, the base copied into `out_dir` or None if it was there).
    Raises ProfileError for a bad name, an existing file or a missing library base.
    """
    from adapter.commands.new_phone_template import render
    from adapter.errors import ProfileError
    from adapter.outputs import check_output_root

    check_name(name)
    out = Path(out_dir)
    check_output_root(out, "--out")
    target = out / f"{name}.yaml"
    if target.exists():
        raise ProfileError.single(
            str(target),
            "",
            "already exists; new-phone never overwrites a "
            "profile (edit it, delete it, or choose another NAME)",
        )
    if out.exists() and not out.is_dir():
        raise ProfileError.single(str(out), "", "is not a folder (--out must name a folder)")
    try:
        return _write(name, out, target, render)
    except OSError as exc:  # raced by another writer, or the disk filled meanwhile
        raise ProfileError.single(str(target), "", f"cannot write it: {exc.strerror}") from None


def _write(name: str, out: Path, target: Path, render) -> tuple[Path, Path | None]:
    from adapter.errors import ProfileError

    base = out / BASE_RELATIVE
    copied = None
    if not base.exists():
        if not LIBRARY_BASE.is_file():
            raise ProfileError.single(
                str(LIBRARY_BASE),
                "",
                f"the library base profile is missing, so {base} cannot be created",
            )
        base.parent.mkdir(parents=True, exist_ok=True)
        with base.open("x", encoding="utf-8") as fh:
            fh.write(LIBRARY_BASE.read_text(encoding="utf-8"))
        copied = base
    out.mkdir(parents=True, exist_ok=True)
    try:
        # "x": exclusive creation, so a file that appeared since the check is not overwritten.
        fh = target.open("x", encoding="utf-8")
    except FileExistsError:
        raise ProfileError.single(
            str(target), "", "already exists; new-phone never overwrites a profile"
        ) from None
    try:
        with fh:
            fh.write(render(name))
    except BaseException:
        target.unlink(missing_ok=True)  # ours, half written (a full disk): not left behind
        raise
    return target, copied


def run(args) -> int:
    target, copied = write_new_phone(args.name, args.out)
    if copied is not None:
        print(f"copied the shared base to {copied} (extends must stay inside {args.out})")
    print(f"wrote {target}: fill in every null (see docs/adding-a-phone.md), then run")
    for command in next_commands(target, args.out):
        print(f"  {command}")
    return 0


def next_commands(target: Path, folder: str) -> list[str]:
    """What to run once the profile at `target` (written into `folder`) is filled in: list the
    folder's profiles (the default folder needs no argument), then analyze this one."""
    listing = "python -m adapter phones --verbose"
    if Path(folder) != Path("phones"):
        listing = f"python -m adapter phones {shlex.quote(folder)} --verbose"
    return [listing, f"python -m adapter analyze {shlex.quote(str(target))}"]
