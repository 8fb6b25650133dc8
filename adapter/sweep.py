"""The design-space sweep: build random valid profiles and sort each outcome.

Every profile must either pass every check and write valid files, or be refused with a named
reason: a failed gate check (`CheckFailed`, each line starting with its check's name) or a size
the CAD cannot meet (`ProfileError` naming the YAML path). Anything else is an error of ours.
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh
import yaml

from adapter.errors import CheckFailed, ProfileError
from adapter.sweep_profiles import random_profile

CHECK_PREFIXES = (
    "geometry.",
    "optics.",
    "assembly.",
    "occlusion.",
    "print.",
    "slider.",
    "structure.",
)
"""The gate's check families: a `CheckFailed` line starting with one is a named refusal
(tests/test_sweep.py checks every check of a real gate is in one)."""


@dataclass(frozen=True)
class SweepOutcome:
    index: int
    kind: str  # "pass", "gate", "refused", "error"
    reasons: tuple[str, ...] = field(default_factory=tuple)


def run_one(index: int, data: dict, folder: Path, aside: bool = False) -> SweepOutcome:
    """Build one sweep profile under `folder`; never raises. `aside`: the stiffness model and
    the report's pictures run in forked children alongside the rest (`build_adapter`'s
    `draw_aside`, as `build` runs a single profile with a core to spare)."""
    from adapter.build import build_adapter
    from adapter.profile import load_profile

    path = folder / f"sweep_{index:03d}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    try:
        loaded = load_profile(path)
        outcome = build_adapter(loaded, folder / "out" / loaded.name, draw_aside=aside)
    except CheckFailed as exc:
        bad = [f for f in exc.failures if not f.startswith(CHECK_PREFIXES)]
        if bad or not exc.failures:
            return SweepOutcome(index, "error", tuple(bad) or ("CheckFailed without lines",))
        return SweepOutcome(index, "gate", tuple(exc.failures))
    except ProfileError as exc:
        lines = tuple(p.render() for p in exc.problems)
        if not all(p.path and p.rule for p in exc.problems):
            return SweepOutcome(index, "error", lines)
        return SweepOutcome(index, "refused", lines)
    except Exception:  # the sweep exists to find these
        return SweepOutcome(index, "error", (traceback.format_exc(),))
    for stl in sorted(outcome.folder.glob("*.stl")):
        mesh = trimesh.load_mesh(stl, file_type="stl")
        if not (mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume):
            return SweepOutcome(index, "error", (f"{stl.name}: not a valid closed mesh",))
    return SweepOutcome(index, "pass")


def sweep(
    count: int, seed: int, folder: Path, start: int = 0, aside: bool = False
) -> list[SweepOutcome]:
    """`count` seeded random profiles built one after another (profile i is the same for a
    given seed whatever `count` is), each with `aside` (see `run_one`)."""
    rng = np.random.default_rng(seed)
    drawn = [random_profile(rng).data for _ in range(start + count)]
    return [run_one(i, drawn[i], folder, aside) for i in range(start, start + count)]
