"""Arguments and helpers shared by the commands."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from adapter.errors import ProfileError


def add_profile_args(parser: argparse.ArgumentParser, *, many: bool = False) -> None:
    """The profile path(s), `--set key=value` overrides and `--out DIR`."""
    if many:
        parser.add_argument("profiles", nargs="+", metavar="PROFILE", help="phone profile(s)")
    else:
        parser.add_argument(
            "profile", metavar="PROFILE", help="phone profile, e.g. phones/mi_a2.yaml"
        )
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override one profile value, e.g. design.mirror.angle_deg=50 "
        "(repeatable; validated like the file)",
    )
    parser.add_argument(
        "--out",
        default="out",
        metavar="DIR",
        help="output root; files go to DIR/<profile name>/ (default: out)",
    )


def output_dir(out_root: str, name: str) -> Path:
    """DIR/<name>, refusing a name that would leave DIR and a DIR that cannot take the outputs
    (`adapter.outputs.check_output_root`: a file, read-only, a full disk), before any work.
    Raises ProfileError (exit status 2)."""
    from adapter.outputs import check_output_root

    check_output_root(out_root)
    root = Path(out_root)
    target = root / name
    if (
        os.sep in name
        or (os.altsep and os.altsep in name)
        or name in ("", ".", "..")
        or not target.resolve().is_relative_to(root.resolve())
    ):
        raise ProfileError.single(
            name, "", f"the profile name {name!r} cannot name a folder inside {out_root}"
        )
    return target


def write_json(path: Path, data: object) -> None:
    """Write JSON with sorted keys and a final newline (into a staging folder: see
    `adapter.outputs.staged_dir`)."""
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
