"""Papercuts of the command line (no CAD): help texts keep their capitals, `check` has no
`--out` to ignore, `phones` says what is wrong with its folder, the README's command table
names every command, option and the installed script."""

from __future__ import annotations

import re

import pytest

from adapter.cli import COMMANDS, build_parser
from tests.conftest import ROOT, run_cli


@pytest.mark.parametrize(("command", "words"), [("analyze", "(no CAD)"), ("schema", "JSON Schema")])
def test_help_keeps_the_capitals_of_its_words(command, words, cli):
    result = cli(command, "--help")
    assert result.returncode == 0
    assert words in result.stdout


def test_every_command_description_is_a_sentence():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")  # argparse's own API
    for name, p in sub.choices.items():
        assert p.description[0].isupper() and p.description.endswith("."), name


def test_phones_says_what_is_wrong_with_its_folder(tmp_path, cli):
    missing = cli("phones", str(tmp_path / "nope"))
    assert missing.returncode == 2
    assert missing.stderr.strip() == f"{tmp_path / 'nope'}: no such folder"
    a_file = cli("phones", "phones/mi_a2.yaml")
    assert a_file.returncode == 2
    assert "is a file, not a folder of profiles" in a_file.stderr
    empty = cli("phones", str(tmp_path))
    assert empty.returncode == 2 and "no *.yaml profiles in this folder" in empty.stderr


def _readme_table() -> str:
    text = (ROOT / "README.md").read_text()
    return re.search(r"## Commands\n(.*?)\n## ", text, re.S).group(1)


def test_readme_command_table_names_every_command_and_option():
    table = _readme_table()
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name in COMMANDS:
        row = next((r for r in table.splitlines() if re.search(rf"adapter {name}[ `]", r)), None)
        assert row is not None, f"README has no row for {name}"
        for action in sub.choices[name]._actions:
            long = [o for o in action.option_strings if o.startswith("--") and o != "--help"]
            if long:
                assert long[0] in row, f"README's {name} row lacks {long[0]}"
    assert "catadioptric-adapter" in (ROOT / "README.md").read_text()


def test_the_installed_script_names_itself_in_its_usage(tmp_path):
    """`catadioptric-adapter --help` says `usage: catadioptric-adapter`, not `python -m`."""
    import subprocess
    import sys

    script = tmp_path / "catadioptric-adapter"
    script.write_text(
        f"#!{sys.executable}\nimport sys\nsys.path.insert(0, {str(ROOT)!r})\n"
        "from adapter.cli import main\nraise SystemExit(main())\n"
    )
    script.chmod(0o755)
    done = subprocess.run([str(script), "--help"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0
    assert done.stdout.startswith("usage: catadioptric-adapter ")
    assert run_cli("--help").stdout.startswith("usage: python -m adapter ")
