"""Shared fixtures. Tests run from any folder: paths are resolved from the repository root.

The CAD is the slow part of the suite, so each profile is built and gated at most once per run:
`builds` (session scope) hands out one `PhoneBuild` per profile path, made on first use, and
`mi_a2_outputs` is one real `build` of the Mi A2 into a session folder (its parts and gate are
the ones `builds` hands out for the Mi A2). Tests must not change what they are given: copy
(`dataclasses.replace`, `dict(...)`) before altering a build.

A command's exit status and messages are `adapter.cli.main`'s: `cli` runs it in this process
(no interpreter start, no second CAD import); `run_cli` runs `python -m adapter` in a fresh one,
for what only a real process shows (its exit on a signal, what it imports, the installed
script, a rebuild from scratch). Keep at least one `run_cli` test per command.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from tests.slicer import SLICER

ROOT = Path(__file__).resolve().parents[1]
MI_A2 = ROOT / "phones" / "mi_a2.yaml"


@pytest.fixture
def in_root(monkeypatch):
    """Run with the repository root as the working folder (messages show relative paths)."""
    monkeypatch.chdir(ROOT)
    return ROOT


def run_cli(
    *args: str, cwd: Path = ROOT, env: dict | None = None, python_options: tuple[str, ...] = ()
) -> subprocess.CompletedProcess:
    """Run `python [python_options] -m adapter ARGS` in a fresh interpreter and capture its
    output."""
    full_env = {**os.environ, **(env or {})}
    full_env["PYTHONPATH"] = str(ROOT) + os.pathsep + full_env.get("PYTHONPATH", "")
    return subprocess.run(
        [sys.executable, *python_options, "-m", "adapter", *args],
        cwd=cwd,
        env=full_env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def _no_stiffness_model(built, poses) -> tuple[list, None]:
    return [], None


def gate_without_stiffness(built, print_failures: list[str] | None = None):
    """The design gate of a built (tessellated) adapter without its stiffness model
    (`start_gate`'s `structure_model` seam: no `structure.*` check, `structure` None), for a
    test of a modified layout that reads none of the model's figures (one model is several
    seconds; the model's own tests are test_structure_gate and test_arm_stiffness)."""
    from adapter.gate.run import start_gate

    return start_gate(built, print_failures or [], structure_model=_no_stiffness_model).result()


@dataclass(frozen=True)
class CliResult:
    """What a command run in this process returned and printed (as `run_cli`'s result)."""

    returncode: int
    stdout: str
    stderr: str


@pytest.fixture
def cli(capsys, monkeypatch):
    """`cli(*args)`: `python -m adapter ARGS` run in this process from the repository root
    (`adapter.cli.main`, which installs no signal handler when given its arguments), with its
    exit status (argparse's own `SystemExit` included) and its captured stdout and stderr."""
    from adapter.cli import main

    monkeypatch.chdir(ROOT)

    def run(*args: str) -> CliResult:
        capsys.readouterr()  # only this command's output
        try:
            code = main(list(args))
        except SystemExit as exc:  # --help, an unknown command or option
            code = 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 1
        printed = capsys.readouterr()
        return CliResult(code, printed.out, printed.err)

    return run


@dataclass(frozen=True)
class AnalyzeRun:
    """`python -X importtime -m adapter analyze phones/mi_a2.yaml --out DIR` in a fresh
    process: its exit status, stdout, stderr without the import timings, the modules it
    imported and the folder it wrote (DIR/mi_a2.analysis)."""

    returncode: int
    stdout: str
    stderr: str
    imported: frozenset[str]
    folder: Path


@pytest.fixture(scope="session")
def mi_a2_analysis(tmp_path_factory) -> AnalyzeRun:
    """`analyze` of the Mi A2 (with its pictures) run once per session as a user runs it."""
    out = tmp_path_factory.mktemp("mi_a2_analyze")
    done = run_cli("analyze", str(MI_A2), "--out", str(out), python_options=("-X", "importtime"))
    lines = done.stderr.splitlines(keepends=True)
    timings = [line for line in lines if line.startswith("import time:")]
    imported = frozenset(line.rsplit("|", 1)[-1].strip() for line in timings[1:])  # 1: header
    stderr = "".join(line for line in lines if not line.startswith("import time:"))
    return AnalyzeRun(done.returncode, done.stdout, stderr, imported, out / "mi_a2.analysis")


@dataclass(frozen=True)
class PhoneBuild:
    """One profile built, tessellated and gated, as `adapter build` does before exporting."""

    loaded: Any  # adapter.profile.loader.LoadedProfile
    design: Any  # adapter.design.ResolvedDesign
    built: Any  # adapter.cad.assembly.BuiltAdapter (tessellated)
    meshes: dict  # printed part name -> mesh in print orientation
    gate: Any  # adapter.gate.run.GateResult, with the print checks' failures


@dataclass(frozen=True)
class OutputsBuild:
    """A real `build` into a session folder: the outcome and the progress stages it named."""

    outcome: Any  # adapter.build.BuildOutcome
    stages: list[str]

    @property
    def folder(self) -> Path:
        return self.outcome.folder


class BuildCache:
    """Each profile built and gated once per test session (keyed by its resolved path).
    Imports the CAD only when first asked, so the fast lane never pays for it."""

    def __init__(self, tmp_path_factory: pytest.TempPathFactory) -> None:
        self._tmp = tmp_path_factory
        self._builds: dict[Path, PhoneBuild] = {}
        self._outputs: OutputsBuild | None = None

    def get(self, path: Path) -> PhoneBuild:
        """The build of the profile at `path` (built on first use)."""
        key = Path(path).resolve()
        if key == MI_A2.resolve():
            self.outputs()  # the Mi A2's parts come from its real build
        if key not in self._builds:
            from adapter.build import build_and_gate
            from adapter.design import resolve
            from adapter.profile import load_profile

            loaded = load_profile(key)
            design = resolve(loaded)
            built, meshes, gate = build_and_gate(design)
            self._builds[key] = PhoneBuild(loaded, design, built, meshes, gate)
        return self._builds[key]

    def outputs(self) -> OutputsBuild:
        """`build phones/mi_a2.yaml` run once (in this process) into a session folder."""
        if self._outputs is None:
            from adapter.build import build_adapter
            from adapter.profile import load_profile

            stages: list[str] = []
            folder = self._tmp.mktemp("mi_a2_build") / "mi_a2"
            loaded = load_profile(MI_A2)
            outcome = build_adapter(loaded, folder, progress=lambda name, s: stages.append(name))
            self._outputs = OutputsBuild(outcome, stages)
            self._builds[MI_A2.resolve()] = PhoneBuild(
                loaded, outcome.built.design, outcome.built, outcome.meshes, outcome.gate
            )
        return self._outputs


@pytest.fixture(scope="session")
def builds(tmp_path_factory) -> BuildCache:
    """Every profile's build, made once per session on first use (see `BuildCache`)."""
    return BuildCache(tmp_path_factory)


@pytest.fixture(scope="session")
def mi_a2(builds) -> PhoneBuild:
    """The Mi A2 (phones/mi_a2.yaml), built and gated once per session."""
    return builds.get(MI_A2)


@pytest.fixture(scope="session")
def mi_a2_outputs(builds) -> OutputsBuild:
    """The Mi A2's written build folder (STL, 3MF, STEP, report), made once per session."""
    return builds.outputs()


@pytest.fixture(scope="session")
def mi_a2_structure(mi_a2):
    """`mi_a2_structure(**options)`: the stiffness model (`adapter.structure.model.analyse`)
    of the session's Mi A2 at the design slider position, its mirrors where the gate reads
    them, with `options` (`rigid=("arms",)`, `handling_load_n=...`), run once per session per
    options (one analysis is several seconds): the stiffness tests of several modules read the
    same ones. With no options it is the gate's own analysis of that build."""
    results: dict[tuple, Any] = {}

    def structure(**options):
        key = tuple(sorted(options.items()))
        if key not in results:
            if not options and mi_a2.gate.structure is not None:
                results[key] = mi_a2.gate.structure
            else:
                from adapter.design import CAMERA_NAMES
                from adapter.gate.poses import built_rig
                from adapter.structure.model import analyse

                built = mi_a2.built
                _, poses = built_rig(built, 0.0)
                results[key] = analyse(
                    built.placed_meshes(0.0, with_phone=False),
                    built.dims,
                    built.design,
                    {n: poses[n].mirror2phone for n in CAMERA_NAMES},
                    **options,
                )
        return results[key]

    return structure


@pytest.fixture(scope="session")
def random_phone_search(tmp_path_factory):
    """`random_phone_search(seed)`: the optimizer's search (`run_search`, top 3) on the seeded
    random phone `random_profile(np.random.default_rng(seed))`, run once per session (the
    optimizer's tests and its gate test read the same search). No CAD."""
    results: dict[int, Any] = {}

    def search(seed: int):
        if seed not in results:
            import numpy as np
            import yaml

            from adapter.design_search import run_search
            from adapter.sweep_profiles import random_profile

            path = tmp_path_factory.mktemp(f"random_{seed}") / f"r{seed}.yaml"
            path.write_text(yaml.safe_dump(random_profile(np.random.default_rng(seed)).data))
            results[seed] = run_search(str(path), [], None, 3)
        return results[seed]

    return search


@dataclass(frozen=True)
class Sliced:
    """PrusaSlicer's command line run on one file: the finished process and its G-code."""

    done: subprocess.CompletedProcess
    gcode: str


@pytest.fixture(scope="session")
def mi_a2_plate_sliced(mi_a2_outputs, tmp_path_factory) -> Sliced:
    """The Mi A2's plate.3mf sliced once per session, its positions kept (--dont-arrange, so
    a brim can be matched to its part). Skips where PrusaSlicer is not installed."""
    if SLICER is None:
        pytest.skip("prusa-slicer is not installed (.ci/run installs it)")
    gcode = tmp_path_factory.mktemp("plate_gcode") / "plate.gcode"
    plate = mi_a2_outputs.folder / "plate.3mf"
    done = subprocess.run(
        [SLICER, "--export-gcode", "--dont-arrange", str(plate), "--output", str(gcode)],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    return Sliced(done, gcode.read_text(errors="replace") if gcode.is_file() else "")
