"""Shared fixtures. Tests run from any folder: paths are resolved from the repository root."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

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
