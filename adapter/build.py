"""`build`: profile -> resolved design -> parts -> design gate -> exports and report.

Everything is written through a staging folder (`adapter.outputs.staged_dir`), so a failure or
Ctrl-C leaves the previous `out/<phone>/` as it was. When the gate fails (and `force` is off)
no printable file is written: the report, marked failing, goes to `out/<phone>.rejected/`
beside the untouched output folder, and `CheckFailed` lists the failures. Imports build123d.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from adapter.cad import stages
from adapter.cad.assembly import PRINTED_PARTS, build_parts, tessellate_all
from adapter.design import resolve
from adapter.errors import CheckFailed
from adapter.gate.run import GateResult, run_gate
from adapter.outputs import staged_dir
from adapter.profile.loader import LoadedProfile

FIGURE_DIR = "report_files"


@dataclass(frozen=True)
class BuildOutcome:
    folder: Path
    gate: GateResult
    facts: dict
    printed: bool
    seconds: dict[str, float]


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _figures(design, built, gate, stage: Path) -> dict:
    """Ray diagram and d_min plot (of the rig as built), part and assembly pictures."""
    from adapter.optics_pictures import write_pictures
    from adapter.report.document import Figure
    from adapter.report.part_pictures import render_png

    figures: dict[str, Figure] = {}
    tmp = stage / ".figures"
    tmp.mkdir()
    try:
        write_pictures(design, tmp, gate.rig, gate.model)
        captions = {
            "ray_diagram": "Side view: the phone, the mirrors as built, the real and "
            "virtual cameras, both views and the subject at d_min",
            "dmin_vs_beta": "d_min against the mirror angle beta (3D model and the "
            "paper's closed form), the design and the optimum marked",
        }
        for name, caption in captions.items():
            figures[name] = Figure(
                name,
                caption,
                png=(tmp / f"{name}.png").read_bytes(),
                svg=(tmp / f"{name}.svg").read_text(),
            )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print_meshes = stages.print_meshes(built)
    for n in PRINTED_PARTS:
        figures[f"part_{n}"] = Figure(
            f"part_{n}",
            f"{n}, in its print orientation on the bed",
            png=render_png({n: print_meshes[n]}, n),
        )
    placed = built.placed_meshes(0.0)
    figures["assembly"] = Figure(
        "assembly",
        "The assembly at the design b_m, with the phone dummy",
        png=render_png(placed, "assembly"),
    )
    return figures


def _write_report(stage: Path, loaded, design, built, gate, meshes, files: dict[str, str]) -> dict:
    from adapter.report.facts import collect
    from adapter.report.html import render_html
    from adapter.report.markdown import render_markdown
    from adapter.report.opencv_yaml import stereo_yaml
    from adapter.report.review import review_document

    cad = stages.build_report(built, meshes)
    facts, pair = collect(loaded, design, gate, gate.views, cad, files)
    figures = _figures(design, built, gate, stage)
    doc = review_document(facts, figures)
    (stage / "report.html").write_text(render_html(doc))
    text, fig_files = render_markdown(doc, FIGURE_DIR)
    (stage / "report.md").write_text(text)
    for rel, data in fig_files.items():
        (stage / rel).parent.mkdir(parents=True, exist_ok=True)
        (stage / rel).write_bytes(data)
    (stage / "report.json").write_text(json.dumps(facts, indent=2, sort_keys=True) + "\n")
    (stage / "stereo_pair.yml").write_text(
        stereo_yaml(
            pair,
            [
                f"Predicted stereo pair of {design.phone_name} "
                f"(profile sha256 {loaded.digest()[:16]})",
                "camera 1 = back, camera 2 = front; x2 = R x1 + T (mm); flip each image along "
                f"{facts['stereo_pair']['flip_image_axis']} first",
            ],
        )
    )
    return facts


def _untimed(name: str, fn, *args):
    return fn(*args)


def build_and_gate(design, step=_untimed):
    """Parts, their print meshes and validity, then the design gate; `step(name, fn, *args)`
    runs (and may time) each stage. Returns (built, print meshes, gate). Raises CheckFailed
    when a boolean does not give one valid solid, ProfileError for a size that cannot be met."""
    try:
        built = step("parts", build_parts, design)
    except ValueError as exc:  # a boolean that did not give one valid solid
        raise CheckFailed([f"print.solid: {exc} (target one valid solid per part)"]) from exc
    step("tessellate", tessellate_all, built)
    meshes = stages.print_meshes(built)
    print_failures = step("print-checks", stages.part_failures, built, meshes)
    return built, meshes, step("gate", run_gate, built, print_failures)


def build_adapter(
    loaded: LoadedProfile,
    out_dir: Path,
    *,
    force: bool = False,
    progress: Callable[[str, float], None] | None = None,
) -> BuildOutcome:
    """Build, gate, export and report one profile into `out_dir` (see the module docstring).
    Raises CheckFailed (exit 1) for a failed check, ProfileError (exit 2) for bad input."""
    seconds: dict[str, float] = {}

    def step(name: str, fn, *args):
        t0 = time.perf_counter()
        out = fn(*args)
        seconds[name] = time.perf_counter() - t0
        if progress:
            progress(name, seconds[name])
        return out

    design = resolve(loaded)
    built, meshes, gate = build_and_gate(design, step)
    printed = gate.passed or force
    folder = out_dir if printed else out_dir.with_name(out_dir.name + ".rejected")
    timer = stages.Timer()
    with staged_dir(folder) as stage:
        files = {}
        if printed:
            names = step("exports", stages.export_printables, built, meshes, stage, timer)
            files = {n: _sha256(stage / n) for n in names}
        facts = step("report", _write_report, stage, loaded, design, built, gate, meshes, files)
    seconds.update({f"  {k}": v for k, v in timer.seconds.items()})
    if gate.passed:
        shutil.rmtree(out_dir.with_name(out_dir.name + ".rejected"), ignore_errors=True)
    outcome = BuildOutcome(folder, gate, facts, printed, seconds)
    if not gate.passed:
        raise CheckFailed(gate.failures())
    return outcome
