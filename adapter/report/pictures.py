"""Every picture of the report of one build, and its 3D view: the optics plots (of the rig as
built), each part in its print orientation, the assembly with its mirrors and screws, the
exploded view and one picture per assembly step. Imports build123d (through the scene)."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from adapter.cad import stages
from adapter.cad.arm import reflecting_plane_pose
from adapter.cad.assembly import PRINTED_PARTS, BuiltAdapter
from adapter.design import CAMERA_NAMES
from adapter.forked import Forked, Primed
from adapter.report.document import Figure, Interactive
from adapter.report.part_pictures import View, render_png
from adapter.report.scene import (
    assembly_scene,
    exploded_scene,
    mirror_mesh,
    screw_holes,
    screw_mesh,
)
from adapter.report.viewer import viewer_html, viewer_items

ASSEMBLY_VIEW = View(toward=(1.0, 0.5, 0.6), up=(0.0, 1.0, 0.0))
"""The assembly seen from the phone's +x side, a little from above its clamped end and from
the screen side: both arms, their mirrors and the screws show."""
STEP_SIZE_PX = (640, 470)
"""Size of the step pictures (smaller than the assembly's: there are several)."""
PHONE_OUT_MM = 45.0
"""How far out of the cradle the phone is drawn in the "put the phone in" step."""
GLASS_OUT_MM = 18.0
"""How far above its pocket the glass is drawn in the "put the glass in" step."""
SCREW_OUT_MM = 10.0
"""How far out of their holes the screws are drawn in the clamp step."""

OPTICS_CAPTIONS = {
    "ray_diagram": "Side view: the phone, the mirrors as built, the real and virtual cameras, "
    "both views and the subject at d_min",
    "dmin_vs_beta": "d_min against the mirror angle beta at the design's b_m and mirror size "
    "(3D model and the paper's closed form), the design marked",
}


def optics_figures(design, gate, scratch: Path) -> dict[str, Figure]:
    """The ray diagram and the d_min plot of the rig as built (no optimizer search: the
    design's own curve is what the report shows)."""
    from adapter.optics_pictures import write_pictures

    scratch.mkdir()
    try:
        # SVG only: the HTML shows it and code forges show it in the Markdown (a PNG of
        # each costs about 0.4 s more)
        write_pictures(design, scratch, gate.rig, gate.model, formats=("svg",))
        return {
            name: Figure(name, caption, svg=(scratch / f"{name}.svg").read_text())
            for name, caption in OPTICS_CAPTIONS.items()
        }
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _moved(mesh, shift):
    m = mesh.copy()
    m.apply_translation(shift)
    return m


@dataclass(frozen=True)
class Scenes:
    """Every mesh the pictures and the 3D view draw (phone frame, mm), taken off the built
    parts beforehand: drawing them then needs no CAD kernel (it may run in a child process)."""

    print_meshes: dict
    assembly: dict
    exploded: dict
    screws_out: dict
    glass: dict
    glass_view: View
    phone_in: dict
    slider_ends: dict
    screws: list
    placed: dict  # the parts and the phone as assembled at slider 0 (the ray-traced views)


def prepare_scenes(built: BuiltAdapter) -> Scenes:
    """The scenes of one build (reads the mirror poses and the screw holes off the parts)."""
    holes = screw_holes(built, 0.0)
    scene = assembly_scene(built, 0.0, holes=holes)
    parts = {k: m for k, m in scene.items() if k in PRINTED_PARTS}
    screws = {
        f"screw_{i + 1}": screw_mesh(built, h, pulled_mm=SCREW_OUT_MM) for i, h in enumerate(holes)
    }
    arm = "arm_front"
    normal = reflecting_plane_pose(built.arms[arm])[:3, 2]
    glass = _moved(mirror_mesh(built, "front", 0.0), GLASS_OUT_MM * normal)
    travel = built.design.slider_travel_mm
    ends = {
        off: {
            f"arm_{c}": built.placed_meshes(off, with_phone=False)[f"arm_{c}"] for c in CAMERA_NAMES
        }
        for off in (-travel, travel)
    }
    counts: dict[str, int] = {}
    for h in holes:
        counts[h.part] = counts.get(h.part, 0) + 1
    return Scenes(
        placed=built.placed_meshes(0.0),
        print_meshes=stages.print_meshes(built),
        assembly=scene,
        exploded=exploded_scene(built, holes),
        screws_out={**parts, **{k: m for k, m in scene.items() if k.startswith("nut_")}, **screws},
        glass={arm: scene[arm], "mirror_front": glass},
        glass_view=View(toward=tuple(normal + [0.6, 0.4, 0.0]), up=(0.0, 1.0, 0.0)),
        phone_in={
            **scene,
            "phone_dummy": _moved(scene["phone_dummy"], (0.0, -PHONE_OUT_MM, 0.0)),
        },
        slider_ends=ends,
        screws=[{"part": p, "count": n} for p, n in counts.items()],
    )


def part_figures(sc: Scenes) -> dict[str, Figure]:
    return {
        f"part_{n}": Figure(
            f"part_{n}",
            f"{n}, as it lies on the bed (print orientation)",
            png=render_png({n: sc.print_meshes[n]}, n, size_px=STEP_SIZE_PX),
        )
        for n in PRINTED_PARTS
    }


def assembly_figures(sc: Scenes) -> dict[str, Figure]:
    """The assembly, the exploded view and the step pictures."""
    v = ASSEMBLY_VIEW
    return {
        "assembly": Figure(
            "assembly",
            "The assembled adapter at the design b_m (slider at its zero tick), with the "
            "mirrors, screws and nuts",
            png=render_png(sc.assembly, "assembly", view=v, legend=True),
        ),
        "exploded": Figure(
            "exploded",
            "Exploded view: the phone out of the cradle, each arm off its rail, each mirror "
            "out of its pocket, each screw out of its hole, each nut out of its slot",
            png=render_png(sc.exploded, "exploded view", view=v, legend=True),
        ),
        "step_screws": Figure(
            "step_screws",
            "Where each screw goes: one phone clamp in the cradle's side wall, one slider "
            "clamp in each arm (screws drawn half out, each nut in its slot)",
            png=render_png(sc.screws_out, "clamp screws", STEP_SIZE_PX, v, legend=True),
        ),
        "step_glass": Figure(
            "step_glass",
            "The glass goes into the arm's pocket, reflecting side out (the back arm is the same)",
            png=render_png(sc.glass, "glass into its pocket", STEP_SIZE_PX, sc.glass_view),
        ),
        "step_phone": Figure(
            "step_phone",
            "The phone slides into the cradle up to its end wall (drawn part way in)",
            png=render_png(sc.phone_in, "phone in", STEP_SIZE_PX, v),
        ),
    }


def live_view(sc: Scenes, gate, fallback: bytes) -> Interactive:
    html = viewer_html(viewer_items(sc.assembly, sc.slider_ends, gate.views), fallback)
    return Interactive(
        "assembly",
        html,
        Figure("assembly_3d", "The assembly (open report.html to turn it)", png=fallback),
        "The assembly in 3D, with both ray bundles and the arms at the slider's ends",
    )


def render_all(design, gate, sc: Scenes, scratch: Path) -> tuple[dict[str, Figure], Interactive]:
    """Draw every picture and the 3D view (numpy, Pillow, matplotlib: no CAD kernel)."""
    from adapter.report.camera_views import camera_view_png
    from adapter.report.simulated_views import simulated_view_figures

    figures = optics_figures(design, gate, scratch)
    fill = {v["name"]: v["image_fill_pct"] for v in gate.model.as_dict()["views"]}
    for v in gate.views:
        figures[f"camera_view_{v.name}"] = Figure(
            f"camera_view_{v.name}",
            f"What the {v.name} camera sees (optics model): its picture, the mirror's outline "
            "(dashed) and the part of the mirror it sees, where the scene appears",
            png=camera_view_png(v, fill.get(v.name)),
        )
    figures.update(simulated_view_figures(design, gate.rig, sc.placed))
    figures.update(part_figures(sc))
    figures.update(assembly_figures(sc))
    return figures, live_view(sc, gate, figures["assembly"].png)


class PendingFigures:
    """The pictures of a build being drawn, in a forked child process where the platform
    forks (they take about as long as the exports they overlap), else at once, here
    (`adapter.forked`)."""

    def __init__(self, design, gate, sc: Scenes, scratch: Path, in_child: bool):
        self.screws = sc.screws  # where the screws go: [{part, count}]
        self._job = Forked(render_all, design, gate, sc, scratch, in_child=in_child)

    def cancel(self) -> None:
        """Stop drawing (the build stopped before its report)."""
        self._job.cancel()

    def result(self) -> tuple[dict[str, Figure], Interactive]:
        """The figures and the 3D view; raises what drawing raised (`Forked.result`)."""
        return self._job.result()


def _prepare_drawing(design) -> dict:
    """What the pictures' child does before the parts exist, on a core the CAD leaves idle:
    import the drawing libraries (matplotlib alone takes about a second) and predict the
    measurement error (it needs only the design). Returns the prediction."""
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.backends.backend_svg  # noqa: F401
    import matplotlib.figure  # noqa: F401
    import matplotlib.patches  # noqa: F401

    import adapter.optics_pictures  # noqa: F401
    import adapter.report.camera_views  # noqa: F401
    import adapter.report.simulated_views  # noqa: F401
    import analysis.plots  # noqa: F401
    from adapter.measurement_prediction import predicted_errors

    return predicted_errors(design)


def _draw(prediction: dict, design, gate, sc: Scenes, scratch: Path):
    return (*render_all(design, gate, sc, scratch), prediction)


class EarlyFigures:
    """The report's pictures, their child forked before the parts are built (`Primed`): it
    imports what drawing needs and predicts the measurement error meanwhile, and draws once
    `draw` hands it the optics as built and the scenes. Where the platform does not fork or
    `in_child` is False, everything runs in `draw`."""

    def __init__(self, design, in_child: bool):
        self.screws: list = []
        self._job = Primed(_draw, design, prepare=_prepare_drawing, in_child=in_child)

    def draw(self, gate, sc: Scenes, scratch: Path) -> None:
        """Start drawing: `gate` the optics as built, `scratch` a folder of this build's."""
        self.screws = sc.screws
        scratch.mkdir(parents=True, exist_ok=True)
        self._job.give(scratch, gate, sc, scratch / "optics")

    def cancel(self) -> None:
        self._job.cancel()

    def result(self) -> tuple[dict[str, Figure], Interactive]:
        figures, view, _ = self._job.result()
        return figures, view

    def prediction(self) -> dict:
        """The predicted measurement error (`adapter.measurement_prediction.predicted_errors`)."""
        return self._job.result()[2]
