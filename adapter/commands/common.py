"""Arguments and helpers shared by the commands."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from adapter.errors import Problem, ProfileError


def sentence(text: str) -> str:
    """`text` as a sentence: its first letter upper case, the rest as written ("no CAD"
    stays), a final full stop."""
    return text[:1].upper() + text[1:] + ("" if text.endswith(".") else ".")


def add_profile_args(
    parser: argparse.ArgumentParser,
    *,
    many: bool = False,
    with_out: bool = True,
    folder: str = "<profile name>",
) -> None:
    """The profile path(s), `--set key=value` overrides and (unless `with_out` is off, for a
    command that writes nothing) `--out DIR`; `folder` names the folder in DIR the help says
    the files go to."""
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
    if not with_out:
        return
    parser.add_argument(
        "--out",
        default="out",
        metavar="DIR",
        help=f"output root; files go to DIR/{folder}/ (default: out)",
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


def located(exc: ProfileError, loaded) -> ProfileError:
    """`exc` with the value at each problem's YAML path filled in from the loaded profile, for
    the refusals of the design stages (they name the file that set a value, `FILE` or
    `FILE (--set)`, but not the value): `phones/x.yaml: design.mirror.side_mm = 30: rule`.
    Problems that already carry a value, or whose path holds no scalar, pass unchanged."""
    if loaded is None:
        return exc
    data = loaded.profile.model_dump(mode="json")
    out = []
    for p in exc.problems:
        if not p.has_value and p.path:
            value, found = _at(data, p.path)
            if found:
                p = Problem(p.file, p.path, p.rule, value, True, p.line)
        out.append(p)
    return ProfileError(out)


def _at(data: object, path: str) -> tuple[object, bool]:
    """(value, True) of the scalar at dotted `path` of `data`, else (None, False)."""
    node = data
    for key in path.split(".") if path else []:
        if not isinstance(node, dict) or key not in node:
            return None, False
        node = node[key]
    if isinstance(node, dict | list) or not path:
        return None, False
    return node, True
