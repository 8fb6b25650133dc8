"""The `optimize` logic: search beta, b_m, the mirror stock and the slider travel for the best
design that the sizing stage accepts, with the optics on the clear apertures as built over the
whole slider travel.

No CAD. Per stock size, `analysis.layout_search.grid` scores a coarse grid of (beta, b_m) with
the full model (each mirror cut to the clear aperture `adapter.optics.mirror_openings` leaves,
at b_m and both ends of each travel); the layouts are then tried best first through the same
rules as a build (`adapter.profile.rules`, `adapter.sizing.parts.resolve_dims`, the clear
apertures of `adapter.optics.design_rig` at the slider's ends) until one is accepted, and the
search is refined around it at the printing resolution (0.1 deg, 0.1 mm). Every candidate
returned is accepted by all of those and re-evaluated one rig at a time with `analysis.model`.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field

import numpy as np

from adapter.checks import target_checks
from adapter.design import CAMERA_NAMES, ResolvedDesign, resolve
from adapter.design_candidate import (  # noqa: F401  (re-exported for the command and tests)
    ANGLE_KEY,
    DISTANCE_KEY,
    SIDE_KEY,
    SIDE_LIMITS_MM,
    TRAVEL_KEY,
    aperture,
    design_aperture,
    mirror_overrides,
    parse_sizes,
    refusal,
    stock_refusal,
    with_layout,
)
from adapter.optics import (
    body_edge_occluders,
    camera_pose,
    design_rig,
    subject_direction,
)
from adapter.profile.loader import LoadedProfile, load_profile
from adapter.profile.ranges import schema_range
from analysis import layout_search, model
from analysis.layout_search import Goal, Objective, Scene

ANGLE_RANGE_DEG = schema_range(ANGLE_KEY)  # the search covers the schema's whole range
DISTANCE_RANGE_MM = schema_range(DISTANCE_KEY)
COARSE_ANGLE_STEP_DEG = 1.0
"""Coarse grid step of beta; the refinement then searches +/- one step around the seed at
0.1 deg, so a valley narrower than a degree is still found if it lies next to a coarse point."""
COARSE_DISTANCE_STEP_MM = 1.0
"""Coarse grid step of b_m; a whole millimetre, so the ends of whole-millimetre travels are
points of the same grid (one evaluation serves all three slider positions)."""
FINE_STEP_DEG, FINE_STEP_MM = 0.1, 0.1
"""The printing resolution of the answer: a print holds beta and b_m no better than this."""
TRAVEL_STEP_MM = 1.0
"""The travels tried: the profile's, then this much less each time down to the search's
`min_travel_mm` (whole millimetres match the rail's 1 mm ticks)."""
MAX_TRIES_PER_SIZE = 150
"""How many optically better layouts of one size the sizing stage may refuse (each try costs
about 1 ms) before the size is given up: the library's phones need at most 80, and a size whose
150 best layouts are all refused is nearly always one the phone cannot take at all (a cradle
longer than half the phone, a window into its walls)."""
_DIGITS = re.compile(r"\d")
NEARER_REMEDY = "increase distance_mm"
"""The remedy the sizing rules name when a mirror or its arm sits too near its camera."""


@dataclass(frozen=True)
class Evaluated:
    """A design as the full model sees it, one rig at a time, at the design b_m and both ends
    of its slider travel."""

    label: str
    angle_deg: float
    distance_mm: float
    side_mm: float
    travel_mm: float
    overrides: tuple[str, ...]
    result: model.ModelResult
    end_d_mins_m: tuple[float | None, float | None]  # at -travel, +travel (None: never)
    depth_error_m_per_px: float
    failed_targets: tuple[str, ...]
    refused: str | None = None

    @property
    def meets_targets(self) -> bool:
        return not self.failed_targets

    @property
    def end_d_min_m(self) -> float | None:
        ends = self.end_d_mins_m
        return None if any(d is None for d in ends) else max(ends)  # type: ignore[type-var]


@dataclass(frozen=True)
class SearchSetup:
    """Everything the search needs from the profile."""

    loaded: LoadedProfile
    design: ResolvedDesign
    scene: Scene
    goal: Goal
    sizes_mm: tuple[float, ...]


def focal_px(design: ResolvedDesign) -> float:
    """The coarser of the two cameras' focal lengths (px): the depth error per pixel of the
    pair is set by it once both images are rectified to a common focal length."""
    return min(design.cameras[n].focal_px for n in CAMERA_NAMES)


def setup(
    loaded: LoadedProfile,
    sizes_mm: list[float] | None,
    objective: Objective = "d_min",
    distance_m: float | None = None,
) -> SearchSetup:
    """The scene, the goal and the sizes (`sizes_mm`, else the profile's search.stock_sides_mm,
    with the profile's own side added)."""
    design = resolve(loaded)
    p = loaded.profile
    t = design.targets
    travels = []
    x = design.slider_travel_mm
    while x >= p.search.min_travel_mm - 1e-9:
        travels.append(round(x, 6))
        x -= TRAVEL_STEP_MM
    if not travels:  # a profile travel below the least: keep the profile's
        travels = [design.slider_travel_mm]
    goal = Goal(
        objective,
        t.max_d_min_m,
        t.min_baseline_mm,
        t.min_common_fov_pct,
        distance_m if distance_m is not None else t.max_d_min_m,
        focal_px(design),
        tuple(travels),
        p.search.max_end_growth_pct,
    )
    scene = Scene(
        tuple(camera_pose(design.cameras[n]) for n in CAMERA_NAMES),
        t.subject_height_m,
        subject_direction(design),
        body_edge_occluders(design),
    )
    sizes = sizes_mm if sizes_mm is not None else list(p.search.stock_sides_mm)
    sizes = sorted({*sizes, design.mirror_stock.side_mm})
    return SearchSetup(loaded, design, scene, goal, tuple(sizes))


@dataclass
class SizeOutcome:
    """What the search found for one stock size: the accepted layout (angle, distance,
    travel) or None, and how many optically better layouts the sizing refused (with the most
    frequent reason)."""

    side_mm: float
    best: tuple[float, float, float] | None = None
    refused: int = 0
    reasons: dict[str, int] = field(default_factory=dict)
    examples: dict[str, str] = field(default_factory=dict)
    coarse: layout_search.Grid | None = None

    def note(self, why: str) -> None:
        """Count a refusal; the first of each rule is kept as its example."""
        self.refused += 1
        k = _reason_key(why)
        self.reasons[k] = self.reasons.get(k, 0) + 1
        self.examples.setdefault(k, why)

    def top_reason(self) -> str | None:
        """The most frequent refusal (its first instance, numbers and all)."""
        if not self.reasons:
            return None
        return self.examples[max(self.reasons, key=self.reasons.__getitem__)]


def _reason_key(text: str) -> str:
    """A refusal without its numbers, so the same rule counts once."""
    return _DIGITS.sub("#", text)


def _walk(
    s: SearchSetup, g: layout_search.Grid, out: SizeOutcome, limit: int
) -> tuple[float, float, float] | None:
    """The first layout of `g`, best first, that the sizing accepts, with the largest allowed
    travel it accepts.

    Each layout is first asked at its smallest allowed travel (the sizing's rules only get
    harder with travel: the arms reach further in). A refusal whose remedy is "increase
    distance_mm" (the mirror or its arm too near the camera: every such rule gets only easier
    with b_m) also settles every nearer b_m at that angle, which is then not asked again."""
    too_near: dict[float, float] = {}
    tries = 0
    travels = s.goal.travels_mm
    for i in g.order():
        a, d = float(g.angle_deg[i]), float(g.distance_mm[i])
        allowed = [j for j in range(len(travels)) if g.travel_ok[i, j]]
        if d <= too_near.get(a, -np.inf):
            out.refused += 1
            continue
        if tries >= limit:
            return None
        tries += 1
        j0 = allowed[-1]
        why = refusal(
            with_layout(s.loaded, a, d, g.side_mm, travels[j0]),
            False,
            g.d_min_by_offset(i, j0, travels[j0]),
        )
        if why is not None:
            out.note(why)
            if NEARER_REMEDY in why:
                too_near[a] = max(d, too_near.get(a, -np.inf))
            continue
        for j in allowed[:-1]:  # largest first
            cand = with_layout(s.loaded, a, d, g.side_mm, travels[j])
            if refusal(cand, False, g.d_min_by_offset(i, j, travels[j])) is None:
                return a, d, travels[j]
        return a, d, travels[allowed[-1]]
    return None


def search_size(s: SearchSetup, side_mm: float) -> SizeOutcome:
    """The best accepted layout of one stock size (coarse grid, then refined)."""
    ap = aperture(s.loaded, side_mm)
    out = SizeOutcome(side_mm)
    angles = layout_search.axis(*ANGLE_RANGE_DEG, COARSE_ANGLE_STEP_DEG)
    dists = layout_search.axis(*DISTANCE_RANGE_MM, COARSE_DISTANCE_STEP_MM)
    out.coarse = layout_search.grid(s.scene, angles, dists, side_mm, ap, s.goal)
    why = stock_refusal(s.loaded, side_mm)  # the glass's mount refuses every layout alike
    if why is not None:
        out.note(why)
        return out
    seed = _walk(s, out.coarse, out, MAX_TRIES_PER_SIZE)
    if seed is None:
        return out
    ca, cd, _ = seed
    fa = layout_search.axis(
        max(ANGLE_RANGE_DEG[0], ca - COARSE_ANGLE_STEP_DEG),
        min(ANGLE_RANGE_DEG[1], ca + COARSE_ANGLE_STEP_DEG),
        FINE_STEP_DEG,
    )
    fd = layout_search.axis(
        max(DISTANCE_RANGE_MM[0], cd - COARSE_DISTANCE_STEP_MM),
        min(DISTANCE_RANGE_MM[1], cd + COARSE_DISTANCE_STEP_MM),
        FINE_STEP_MM,
    )
    fine = layout_search.grid(s.scene, fa, fd, side_mm, ap, s.goal)
    out.best = _walk(s, fine, SizeOutcome(side_mm), MAX_TRIES_PER_SIZE) or seed
    return out


def evaluate(label: str, s: SearchSetup, cand: LoadedProfile) -> Evaluated:
    """The full model, one rig at a time at b_m, and at both ends of the travel; the targets
    at b_m (as the gate checks them)."""
    design = resolve(cand)
    direction = subject_direction(design)
    t = design.slider_travel_mm
    # raises ProfileError where the lips hide a mirror (the gate would refuse it too)
    r0 = model.evaluate(design_rig(design, 0.0), direction)
    # the ends by the vectorised model (tested equal to the one-rig model, 5x cheaper)
    ends = layout_search.evaluate(
        s.scene,
        [design.mirror_angle_deg] * 2,
        [design.mirror_distance_mm - t, design.mirror_distance_mm + t],
        design.mirror_stock.side_mm,
        design_aperture(design),
    ).d_min_m
    lo, hi = (float(x) if np.isfinite(x) else None for x in ends)
    why = refusal(cand, d_min_by_offset={0.0: r0.d_min_m, -t: lo, t: hi})
    failed = [c.line() for c in target_checks(r0, design.targets) if not c.passed]
    depth = float(
        layout_search.depth_error_m_per_px(
            s.goal.working_distance_m, s.goal.focal_px, r0.baseline_mm
        )
    )
    return Evaluated(
        label,
        design.mirror_angle_deg,
        design.mirror_distance_mm,
        design.mirror_stock.side_mm,
        t,
        cand.overrides,
        r0,
        (lo, hi),
        depth,
        tuple(failed),
        why,
    )


@dataclass(frozen=True)
class SearchResult:
    """The current design, the candidates best first (the best layout of each stock size) and
    what each size's search found."""

    setup: SearchSetup
    current: Evaluated
    candidates: tuple[Evaluated, ...]
    sizes: tuple[SizeOutcome, ...]
    sensitivity: dict


def _score(s: SearchSetup, e: Evaluated) -> float:
    return e.result.d_min_m if s.goal.objective == "d_min" else e.depth_error_m_per_px


def run_search(
    path: str,
    overrides: list[str],
    sizes: list[float] | None,
    top: int,
    objective: Objective = "d_min",
    distance_m: float | None = None,
) -> SearchResult:
    """Search the profile at `path` (with `--set` overrides). Raises ProfileError for a bad
    profile."""
    loaded = load_profile(path, overrides)
    s = setup(loaded, sizes, objective, distance_m)
    current = evaluate("current", s, loaded)
    outcomes = tuple(search_size(s, side) for side in s.sizes_mm)
    found = []
    for o in outcomes:
        if o.best is not None:
            a, d, t = o.best
            found.append(evaluate("", s, with_layout(loaded, a, d, o.side_mm, t)))
    found.sort(key=lambda e: (_score(s, e), -e.result.baseline_mm))
    chosen = tuple(dataclasses.replace(e, label=f"#{i + 1}") for i, e in enumerate(found[:top]))
    sens = {"current": sensitivity(s, current)}
    if chosen:
        sens["best"] = sensitivity(s, chosen[0])
    return SearchResult(s, current, chosen, outcomes, sens)


def sensitivity(s: SearchSetup, e: Evaluated) -> dict:
    """`analysis.layout_search.sensitivity` at a design (clear apertures), and what the sizing
    says of its -1/+1 neighbours (None where it accepts them; the cradle-edge clearance, which
    needs the model at both ends of the travel, is not asked here)."""
    out = layout_search.sensitivity(
        s.scene.cameras,
        s.scene.subject_height_m,
        e.angle_deg,
        e.distance_mm,
        e.side_mm,
        subject_direction=s.scene.subject_direction,
        occluders=s.scene.occluders,
        aperture=aperture(s.loaded, e.side_mm),
    )
    for key, unit in (("angle", "deg"), ("distance", "mm")):
        for sign, word in ((-1, "minus"), (1, "plus")):
            a = e.angle_deg + (sign if key == "angle" else 0)
            d = e.distance_mm + (sign if key == "distance" else 0)
            ok_range = (
                ANGLE_RANGE_DEG[0] <= a <= ANGLE_RANGE_DEG[1]
                and DISTANCE_RANGE_MM[0] <= d <= DISTANCE_RANGE_MM[1]
            )
            why = (
                refusal(with_layout(s.loaded, a, d, e.side_mm, e.travel_mm), edge=False)
                if ok_range
                else "outside the schema's range"
            )
            out[key][f"refused_at_{word}_1{unit}"] = why
    return out


def pareto_points(result: SearchResult) -> dict[str, np.ndarray]:
    """All layouts of the coarse grids that meet the targets with an allowed travel: d_min (m),
    depth error (m per px), baseline (mm), side (mm), and which of them form the Pareto front
    of (d_min, depth error). Optics only: the sizing checks only the candidates."""
    cols: dict[str, list] = {k: [] for k in ("d_min_m", "depth", "baseline_mm", "side_mm")}
    for o in result.sizes:
        g = o.coarse
        if g is None:
            continue
        ok = g.meets_targets & g.travel_ok.any(axis=1)
        cols["d_min_m"].append(g.d_min_m[ok])
        cols["depth"].append(g.depth_error_m_per_px[ok])
        cols["baseline_mm"].append(g.baseline_mm[ok])
        cols["side_mm"].append(np.full(int(ok.sum()), g.side_mm))
    arr = {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}
    arr["front"] = layout_search.pareto_front(arr["d_min_m"], arr["depth"])
    return arr
