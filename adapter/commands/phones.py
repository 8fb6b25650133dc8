"""`phones`: list the profiles in a folder with their status: whether each loads (validated
now) and whether it passes `check` (the design gate's last verdict on exactly this profile and
this code, from the cache `check` and `build` keep; never builds, never imports the CAD)."""

from __future__ import annotations

import argparse
from pathlib import Path

from adapter.commands.common import sentence

HELP = "list the phone profiles with their status and how much of each is estimated"


def register(sub) -> None:
    p = sub.add_parser(
        "phones",
        help=HELP,
        description=sentence(HELP),
        epilog="examples:\n  python -m adapter phones\n"
        "  python -m adapter phones --verbose\n"
        "  python -m adapter phones my_phones/",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "folder", nargs="?", default="phones", help="folder of profiles (default: phones)"
    )
    p.add_argument(
        "-v",
        "--verbose",
        action="store_true",
        help="also list each profile's estimated numbers (their YAML paths)",
    )
    p.add_argument(
        "--out",
        default="out",
        metavar="DIR",
        help="output root whose check cache to read (default: out, as for check and build)",
    )
    p.set_defaults(run=run)


def _gate_status(out_root: str, loaded, code: str) -> str:
    from adapter import check_status

    st = check_status.lookup(out_root, loaded, code)
    if st is None:
        return "not checked"
    if st.passed:
        return f"passes check ({st.when[:10]})"
    first = st.failures[0] if st.failures else "a check failed"
    return f"FAILS check ({st.when[:10]}): {first}"


def run(args) -> int:
    from adapter import check_status
    from adapter.errors import ProfileError
    from adapter.profile import load_profile
    from adapter.profile.summary import estimated_fields, estimated_pct

    folder = Path(args.folder)
    if not folder.exists():
        raise ProfileError.single(str(folder), "", "no such folder")
    if not folder.is_dir():
        raise ProfileError.single(
            str(folder), "", "is a file, not a folder of profiles (give its folder)"
        )
    files = sorted(folder.glob("*.yaml"))
    if not files:
        raise ProfileError.single(str(folder), "", "no *.yaml profiles in this folder")
    code = check_status.code_digest()
    print(f"{'profile':24s} {'phone':28s} {'estimated':>9s}  {'loads':7s}  check")
    bad = 0
    for path in files:
        try:
            loaded = load_profile(path)
        except ProfileError as exc:
            bad += 1
            print(f"{path.stem:24s} {'':28s} {'':>9s}  invalid: {exc.problems[0].render()}")
            continue
        p = loaded.profile
        print(
            f"{path.stem:24s} {p.phone.name:28s} {estimated_pct(p):8.0f}%  {'loads':7s}  "
            f"{_gate_status(args.out, loaded, code)}"
        )
        if args.verbose:
            # Indented under its profile so the table stays readable; one path a line so the
            # list can be grepped.
            for field in estimated_fields(p):
                print(f"    estimated: {field}")
    return 1 if bad else 0
