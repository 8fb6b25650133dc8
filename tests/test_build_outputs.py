"""Nothing lost, nothing outside --out: an interrupt in the middle of exporting keeps the
previous build, names cannot leave the output root, and several profiles build side by side
with one failure not stopping the others."""

from __future__ import annotations

import pytest

from adapter.build import write_outputs
from adapter.cad.printables import FileWriters
from adapter.commands.common import output_dir
from adapter.errors import ProfileError
from tests.conftest import run_cli

pytestmark = pytest.mark.cad


def test_interrupt_mid_export_keeps_the_previous_build(mi_a2, tmp_path):
    out = tmp_path / "mi_a2"
    out.mkdir()
    (out / "report.html").write_text("previous")

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    writers = FileWriters(step=interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_outputs(mi_a2.loaded, mi_a2.built, mi_a2.meshes, mi_a2.gate, out, writers=writers)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mi_a2"]  # no temporary folder left
    assert [p.name for p in out.iterdir()] == ["report.html"]
    assert (out / "report.html").read_text() == "previous"


@pytest.mark.parametrize("name", ["..", ".", "", "a/b", "../evil"])
def test_names_cannot_leave_the_output_root(tmp_path, name):
    with pytest.raises(ProfileError):
        output_dir(str(tmp_path), name)


def test_a_normal_name_stays_inside(tmp_path):
    assert output_dir(str(tmp_path), "mi_a2") == tmp_path / "mi_a2"


def test_several_profiles_one_failing(tmp_path):
    bad = tmp_path / "profiles" / "bad.yaml"
    bad.parent.mkdir()
    bad.write_text("phone: 1\n")
    done = run_cli(
        "build", "phones/mi_a2.yaml", str(bad), "--out", str(tmp_path / "out"), "--jobs", "2"
    )
    assert done.returncode == 2
    assert (tmp_path / "out" / "mi_a2" / "cradle.stl").is_file()
    assert "cradle" in done.stdout and "arm_front" in done.stdout  # the parts, one a line
    assert "bad.yaml: phone = 1: must be a mapping" in done.stderr
    assert "built 1 of 2 profiles; failed: " in done.stderr


def test_sigint_during_a_real_build_keeps_the_previous_build(tmp_path):
    """A real SIGINT while a build is exporting (held there by a slow STEP writer) leaves the
    previous out/mi_a2/ exactly as it was and no temporary folder. The build runs its
    stiffness model and pictures aside, as `build` does with a core to spare (its exports
    start without waiting for the model, and its children are stopped too)."""
    import os
    import signal
    import subprocess
    import sys
    import textwrap

    from tests.conftest import ROOT

    out = tmp_path / "out"
    (out / "mi_a2").mkdir(parents=True)
    (out / "mi_a2" / "report.html").write_text("previous")
    driver = textwrap.dedent(f"""
        import sys, time
        sys.path.insert(0, {str(ROOT)!r})
        from adapter.build import build_adapter
        from adapter.cad.printables import FileWriters
        from adapter.profile import load_profile
        def slow_step(*args, **kwargs):
            print("exporting", flush=True)
            time.sleep(60)
        try:
            build_adapter(
                load_profile("phones/mi_a2.yaml"),
                __import__("pathlib").Path({str(out / "mi_a2")!r}),
                writers=FileWriters(step=slow_step),
                draw_aside=True,
            )
        except KeyboardInterrupt:
            sys.exit(130)
    """)
    proc = subprocess.Popen(
        [sys.executable, "-c", driver],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout.readline().strip() == "exporting"
    os.kill(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    assert sorted(p.name for p in out.iterdir()) == ["mi_a2"]
    assert [p.name for p in (out / "mi_a2").iterdir()] == ["report.html"]
    assert (out / "mi_a2" / "report.html").read_text() == "previous"
