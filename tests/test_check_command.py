"""`check`: its `--out` holds only the verdict `phones` reads (honoured, not ignored)."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.cad


def test_check_out_holds_only_the_verdict_for_phones(tmp_path, cli):
    """`check --out` is honoured, not ignored: the verdict goes to DIR/.status/ (what
    `phones` reads) and nothing else is written. In this process (`cli`): test_report runs
    `check` in a fresh one."""
    result = cli("check", "phones/mi_a2.yaml", "--quiet", "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    assert [p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*") if p.is_file()] == [
        ".status/check.json"
    ]
    listed = cli("phones", "phones", "--out", str(tmp_path))
    [line] = [x for x in listed.stdout.splitlines() if x.split()[:1] == ["mi_a2"]]
    assert "passes check" in line
