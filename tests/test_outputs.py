"""All-or-nothing output folders: failures and Ctrl-C leave the previous build intact."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest

from adapter.outputs import staged_dir
from tests.conftest import ROOT


def _previous(tmp_path):
    final = tmp_path / "out" / "phone"
    final.mkdir(parents=True)
    (final / "part.stl").write_text("old build")
    return final


def test_success_replaces_the_folder(tmp_path):
    final = _previous(tmp_path)
    with staged_dir(final) as tmp:
        (tmp / "part.stl").write_text("new build")
        assert (final / "part.stl").read_text() == "old build"
    assert (final / "part.stl").read_text() == "new build"
    assert sorted(p.name for p in final.parent.iterdir()) == ["phone"]


@pytest.mark.parametrize("error", [RuntimeError("mid-export"), KeyboardInterrupt()])
def test_failure_mid_export_keeps_the_previous_build(tmp_path, error):
    final = _previous(tmp_path)
    with pytest.raises(type(error)), staged_dir(final) as tmp:
        (tmp / "part.stl").write_text("half")
        raise error
    assert (final / "part.stl").read_text() == "old build"
    assert sorted(p.name for p in final.parent.iterdir()) == ["phone"]


def test_first_build_creates_the_folder(tmp_path):
    final = tmp_path / "out" / "new"
    with staged_dir(final) as tmp:
        (tmp / "a").write_text("x")
    assert (final / "a").read_text() == "x"
    assert oct(final.stat().st_mode & 0o777) == oct(0o755)


def test_sigint_mid_write_keeps_the_previous_build(tmp_path):
    final = _previous(tmp_path)
    script = textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(ROOT)!r})
        from pathlib import Path
        from adapter.outputs import staged_dir
        with staged_dir(Path({str(final)!r})) as tmp:
            (tmp / "part.stl").write_text("half")
            print("writing", flush=True)
            time.sleep(30)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    os.kill(proc.pid, signal.SIGINT)
    proc.wait(timeout=30)
    assert proc.returncode != 0
    assert (final / "part.stl").read_text() == "old build"
    assert sorted(p.name for p in final.parent.iterdir()) == ["phone"]
