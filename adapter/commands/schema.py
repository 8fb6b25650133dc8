"""`schema`: print the profile's JSON Schema."""

from __future__ import annotations

import argparse
import json

from adapter.commands.common import sentence

HELP = "print the JSON Schema of a phone profile"


def register(sub) -> None:
    p = sub.add_parser(
        "schema",
        help=HELP,
        description=sentence(HELP),
        epilog="example:\n  python -m adapter schema > profile.schema.json",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.set_defaults(run=run)


def run(args) -> int:
    from adapter.profile.schema import profile_json_schema

    print(json.dumps(profile_json_schema(), indent=2, sort_keys=True))
    return 0
