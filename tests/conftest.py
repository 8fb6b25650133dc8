"""Shared fixtures. Tests run from any folder: paths are resolved from the repository root.

The CAD is the slow part of the suite, so each profile is built and gated at most once per run:
`builds` (session scope) hands out one `PhoneBuild` per profile path, made on first use, and
`mi_a2_outputs` is one real `build` of the Mi A2 into a session folder (its parts and gate are
the ones `builds` hands out for the Mi A2). Tests must not change what they are given: copy
(`dataclasses.replace`, `dict(...)`) before altering a build.
"""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
MI_A2 = ROOT / "phones" / "mi_a2.yaml"


@pytest.fixture
def in_root(monkeypatch):
    """Run with the repository root as the working folder (messages show relative paths)."""
    monkeypatch.chdir(ROOT)
    return ROOT


def run_cli(*args: str, cwd: Path = ROOT, env: dict | None = None) -> subprocess.CompletedProcess:
    """Run `python -m adapter ARGS` in a fresh interpreter and capture its output."""
    full_env = {**os.environ, **(env or {})}
    full_env["PYTHONPATH"] = str(ROOT) + os.pathsep + full_env.get("PYTHONPATH", "")
    return subprocess.run(
        [sys.executable, "-m", "adapter", *args],
        cwd=cwd,
        env=full_env,
        capture_output=True,
        text=True,
        timeout=300,
    )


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
