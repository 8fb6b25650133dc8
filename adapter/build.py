"""`build`: profile -> resolved design -> parts -> design gate -> exports and report.

Everything is written through a staging folder (`adapter.outputs.staged_dir`), so a failure or
Ctrl-C leaves the previous `out/<phone>/` as it was. When the gate fails (and `force` is off)
no printable file is written: the report, marked failing, goes to `out/<phone>.rejected/`
beside the untouched output folder, and `CheckFailed` lists the failures. Imports build123d.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shutil
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import trimesh

from adapter.cad import stages
from adapter.cad.assembly import BuiltAdapter, build_parts, tessellate_all
from adapter.cad.parts_aside import PartsAside
from adapter.cad_import import KernelImport
from adapter.design import resolve
from adapter.errors import CheckFailed, printable
from adapter.forked import can_fork
from adapter.gate.run import GateResult, PendingGate, start_gate, start_structure
from adapter.outputs import remove_output, staged_dir
from adapter.profile.loader import LoadedProfile

FIGURE_DIR = "report_files"
PARTS_ASIDE_STAGE = "parts-aside"
"""The name, in `BuildOutcome.seconds`, of the time the arms and the phone dummy took in their
child (`parts_aside`), when they were built there."""


@dataclass(frozen=True)
class BuildOutcome:
    """What a build wrote (`folder`), what the gate found and the parts it was run on."""

    folder: Path
    gate: GateResult
    facts: dict
    printed: bool
    seconds: dict[str, float]
    built: BuiltAdapter
    meshes: dict[str, trimesh.Trimesh] = field(repr=False)
    """Each printed part's mesh in its print orientation (what the STL files hold)."""


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _write_report(
    stage: Path, loaded, design, built, gate, meshes, files: dict[str, str], pending
) -> dict:
    from adapter.report.facts import collect, maker_facts
    from adapter.report.html import render_html
    from adapter.report.markdown import render_markdown
    from adapter.report.opencv_yaml import stereo_yaml
    from adapter.report.review import review_document

    cad = stages.build_report(built, meshes)
    # drawn beside the pictures where they were (EarlyFigures), else predicted here
    early = getattr(pending, "prediction", None)
    facts, pair = collect(
        loaded, design, gate, gate.views, cad, files, early() if early is not None else None
    )
    figures, view = pending.result()
    facts["maker"] = maker_facts(design, facts, pending.screws)
    doc = review_document(facts, figures, view)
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
                # one line whatever the name holds: a newline would add keys to the file
                f"Predicted stereo pair of {printable(design.phone_name)} "
                f"(profile sha256 {loaded.digest()[:16]})",
                "camera 1 = back, camera 2 = front; x2 = R x1 + T (mm); flip each image along "
                f"{facts['stereo_pair']['flip_image_axis']} first",
            ],
        )
    )
    return facts


def _start_pictures(design, built, gate, stage: Path, aside: bool):
    """Take the scenes off the parts and start drawing them (see `PendingFigures`)."""
    from adapter.report.pictures import PendingFigures, prepare_scenes

    scenes = prepare_scenes(built)
    return PendingFigures(design, gate, scenes, stage / ".figures", aside)


def _untimed(name: str, fn, *args):
    return fn(*args)


def _gated(built, print_failures, aside: bool, model) -> GateResult:
    return start_gate(built, print_failures, aside, structure=model).result()


def build_and_gate(design, step=_untimed, aside: bool = False, kernel: KernelImport | None = None):
    """Parts, their print meshes and validity, then the design gate; `step(name, fn, *args)`
    runs (and may time) each stage; `aside` runs the stiffness model in a forked child
    alongside the other checks, and, where `kernel` (the CAD import of this process) says a
    child may still run OCCT, builds the arms and the phone dummy in another while the cradle
    is built here (`parts_aside`). Returns (built, print meshes, gate). Raises CheckFailed
    when a boolean does not give one valid solid, ProfileError for a size that cannot be met."""
    aside_parts = parts_aside(design, aside, kernel)
    built, meshes, print_failures, model = _parts(design, step, aside_parts, aside)
    return built, meshes, step("gate", _gated, built, print_failures, aside, model)


def start_build(design, step=_untimed, aside: bool = False):
    """`build_and_gate` up to the gate's stiffness model, which with `aside` may still be
    running in a forked child: returns (built, print meshes, `PendingGate`)."""
    built, meshes, print_failures, model = _parts(design, step, None, aside)
    return (
        built,
        meshes,
        step("gate", partial(start_gate, structure=model), built, print_failures, aside),
    )


def parts_aside(design, aside: bool, kernel: KernelImport | None) -> PartsAside | None:
    """The child building the arms and the phone dummy (`adapter.cad.parts_aside`), started
    when `aside` (a core to spare) and `kernel` says OCCT's thread pool is still unstarted
    here, else None (every part is built here)."""
    if aside and kernel is not None and can_fork() and kernel.pool_unused():
        return PartsAside(design)
    return None


def _tessellated(built: BuiltAdapter, model_aside: bool):
    """Tessellate the parts not made aside, then start the stiffness model on their meshes in
    a forked child with `model_aside` (None else: the gate runs it)."""
    tessellate_all(built, tuple(built.meshes))  # those made aside come with their meshes
    return start_structure(built, True) if model_aside else None


def _parts(design, step, aside: PartsAside | None = None, model_aside: bool = False):
    """Parts, tessellation, print meshes and their checks: (built, print meshes, failures,
    the stiffness model started in a forked child as soon as the meshes exist, with
    `model_aside`, else None: `start_structure`)."""
    try:
        built = step("parts", build_parts, design, aside)
    except ValueError as exc:  # a boolean that did not give one valid solid
        raise CheckFailed([f"print.solid: {exc} (target one valid solid per part)"]) from exc
    finally:
        if aside is not None:  # nothing once its result is in; else the child is stopped
            aside.cancel()
    model = step("tessellate", _tessellated, built, model_aside)
    try:
        meshes = stages.print_meshes(built)
        return built, meshes, step("print-checks", stages.part_failures, built, meshes), model
    except BaseException:
        if model is not None:
            model.cancel()
        raise


def build_adapter(
    loaded: LoadedProfile,
    out_dir: Path,
    *,
    force: bool = False,
    progress: Callable[[str, float | None], None] | None = None,
    started: Callable[[str], None] | None = None,
    draw_aside: bool = False,
    writers: stages.FileWriters | None = None,
    after_exports: Callable[[Path], None] | None = None,
    kernel: KernelImport | None = None,
) -> BuildOutcome:
    """Build, gate, export and report one profile into `out_dir` (see the module docstring).
    `draw_aside` runs the gate's stiffness model and draws the report's pictures in forked
    processes while the other checks run and the files are exported (a single build on a
    machine with a core to spare; a batch already keeps every core busy), and with `kernel`
    (what `import_cad` returned) builds the arms and the phone dummy in a third while the
    cradle is built here, if OCCT's thread pool has not started yet (`parts_aside`).
    `started(stage)` is called as each stage starts and `progress(stage, seconds)` as it ends
    (seconds None if it raised). `writers` are the file
    writers and the written files' check; `after_exports(stage)` runs once the printable files
    are in the staging folder (seams for tests: their own writers, a full disk, a kill).
    Raises CheckFailed (exit 1) for a failed check, ProfileError (exit 2) for bad input,
    OutputError (exit 2) for a disk that cannot take the files."""
    seconds: dict[str, float] = {}

    def step(name: str, fn, *args):
        if started:
            started(name)
        t0 = time.perf_counter()
        try:
            out = fn(*args)
        except BaseException:
            if progress:
                progress(name, None)
            raise
        seconds[name] = time.perf_counter() - t0
        if progress:
            progress(name, seconds[name])
        return out

    outcome = _build(loaded, out_dir, force, step, draw_aside, writers, after_exports, kernel)
    seconds.update(outcome.seconds)
    outcome = dataclasses.replace(outcome, seconds=seconds)
    if not outcome.gate.passed:
        raise CheckFailed(outcome.gate.failures())
    return outcome


def _build(
    loaded, out_dir, force, step, draw_aside, writers, after_exports, kernel=None
) -> BuildOutcome:
    design = resolve(loaded)
    jobs: list = []  # what runs in forked children, stopped if the build fails
    pictures = None
    scratch = Path(tempfile.mkdtemp(prefix="adapter-figures-"))
    try:
        if draw_aside:
            from adapter.report.pictures import EarlyFigures

            # forked before the parts: the child imports what drawing needs and predicts the
            # measurement error on the core the CAD leaves idle, then draws the pictures as
            # soon as the optics as built are read, alongside the other checks and the
            # exports
            pictures = EarlyFigures(design, in_child=True)
            jobs.append(pictures)
        aside = parts_aside(design, draw_aside, kernel)
        built, meshes, print_failures, model = _parts(design, step, aside, draw_aside)
        if model is not None:
            jobs.append(model)
        if draw_aside:
            # the scenes need the CAD kernel: taken here
            scenes = step("scenes", _scenes, built)

            def draw(optics) -> None:
                pictures.draw(optics, scenes, scratch / "figures")

        gate = step(
            "gate",
            partial(start_gate, structure=model),
            built,
            print_failures,
            draw_aside,
            draw if draw_aside else None,
        )
        jobs.append(gate)
        outcome = write_outputs(
            loaded,
            built,
            meshes,
            gate,
            out_dir,
            force=force,
            step=step,
            draw_aside=draw_aside,
            writers=writers,
            after_exports=after_exports,
            pictures=pictures,
        )
    except BaseException:
        for job in jobs:
            job.cancel()
        raise
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    if aside is not None:  # the child's own time (it ran beside the cradle's)
        outcome = dataclasses.replace(
            outcome, seconds={**outcome.seconds, f"  {PARTS_ASIDE_STAGE}": aside.seconds}
        )
    return outcome


def _scenes(built):
    from adapter.report.pictures import prepare_scenes

    return prepare_scenes(built)


class _ModelRejected(Exception):
    """The stiffness model rejected a build whose files were exported while it ran."""

    def __init__(self, gate: GateResult):
        super().__init__("rejected by the stiffness model")
        self.gate = gate


def write_outputs(
    loaded: LoadedProfile,
    built: BuiltAdapter,
    meshes: dict[str, trimesh.Trimesh],
    gate: GateResult | PendingGate,
    out_dir: Path,
    *,
    force: bool = False,
    step=_untimed,
    draw_aside: bool = False,
    writers: stages.FileWriters | None = None,
    after_exports: Callable[[Path], None] | None = None,
    pictures=None,
) -> BuildOutcome:
    """Export a built and gated adapter and write its report (the second half of
    `build_adapter`): the printable files into `out_dir` when the gate passed (or `force`),
    else only the report into `out_dir`.rejected/. A `PendingGate` whose verdict is known
    without its stiffness model (advisory) is finished while the files are exported.
    Does not raise for a failed gate (the caller does); raises CheckFailed when a written
    file fails its check. `pictures`: the report's pictures already being drawn
    (`PendingFigures`), else they are started here."""
    design = built.design
    writers = writers or stages.FileWriters()
    # a model that can still reject a build the other checks pass: the files are exported
    # into the staging folder meanwhile, and thrown away with it if the model rejects them
    speculative = isinstance(gate, PendingGate) and gate.verdict is None
    passed = gate.passed if isinstance(gate, GateResult) else bool(gate.verdict or speculative)
    printed = passed or force
    folder = out_dir if printed else out_dir.with_name(out_dir.name + ".rejected")
    timer = stages.Timer()
    try:
        with staged_dir(folder) as stage:
            pending = pictures or step(
                "scenes", _start_pictures, design, built, gate, stage, draw_aside
            )
            files = {}
            if printed:
                names = step(
                    "exports", stages.export_printables, built, meshes, stage, timer, writers
                )
                files = {n: _sha256(stage / n) for n in names}
            if after_exports is not None:
                after_exports(stage)
            if isinstance(gate, PendingGate):
                gate = step("stiffness", gate.result)
                if gate.passed != passed and not speculative:
                    raise RuntimeError("the stiffness model changed the gate's verdict")
                if gate.passed != passed and not force:
                    pending.cancel()
                    raise _ModelRejected(gate)
            facts = step(
                "report", _write_report, stage, loaded, design, built, gate, meshes, files, pending
            )
    except _ModelRejected as rejected:  # start over as a rejected build: the report only
        return write_outputs(
            loaded,
            built,
            meshes,
            rejected.gate,
            out_dir,
            step=step,
            draw_aside=draw_aside,
            writers=writers,
            after_exports=after_exports,
        )
    if gate.passed:
        remove_output(out_dir.with_name(out_dir.name + ".rejected"))
    seconds = {f"  {k}": v for k, v in timer.seconds.items()}
    return BuildOutcome(folder, gate, facts, printed, seconds, built, meshes)
