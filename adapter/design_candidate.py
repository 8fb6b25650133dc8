"""One candidate design of the search: the profile with a mirror layout and slider travel set
(as `--set` would), and whether a build would refuse it before any CAD: the profile's rules
(`adapter.profile.rules`), the sizing stage (`adapter.sizing.parts.resolve_dims`), the clear
apertures (`adapter.optics`) and the cradle's end edge (`adapter.design_clearance`). No CAD.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from adapter.design import CAMERA_NAMES, ResolvedDesign, resolve
from adapter.design_clearance import cradle_edge_problem
from adapter.errors import ProfileError
from adapter.optics import design_rig, mirror_openings
from adapter.profile.loader import LoadedProfile
from adapter.profile.ranges import schema_range
from adapter.profile.rules import buildability_problems
from adapter.sizing.mount import check_mount, mount_dims
from adapter.sizing.parts import CradleSection, resolve_dims
from analysis.layout_search import Aperture

ANGLE_KEY, DISTANCE_KEY, SIDE_KEY, TRAVEL_KEY = (
    "design.mirror.angle_deg",
    "design.mirror.distance_mm",
    "design.mirror.side_mm",
    "design.slider.travel_mm",
)
SIDE_LIMITS_MM = schema_range(SIDE_KEY)


def parse_sizes(text: str, shown: str) -> list[float]:
    """'20,25,30' -> [20.0, 25.0, 30.0]. Raises ProfileError for anything else."""
    try:
        sizes = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        sizes = []
    lo, hi = SIDE_LIMITS_MM
    if not sizes or any(not lo <= s <= hi for s in sizes):
        raise ProfileError.single(
            shown,
            "--sizes",
            f"expected mirror sides in mm between "
            f"{lo:g} and {hi:g}, separated by commas (e.g. 20,25,30,40)",
            value=text,
            has_value=True,
        )
    return sorted(set(sizes))


def mirror_overrides(
    angle_deg: float, distance_mm: float, side_mm: float, travel_mm: float | None = None
) -> list[str]:
    out = [
        f"{ANGLE_KEY}={angle_deg:g}",
        f"{DISTANCE_KEY}={distance_mm:g}",
        f"{SIDE_KEY}={side_mm:g}",
    ]
    return out + ([f"{TRAVEL_KEY}={travel_mm:g}"] if travel_mm is not None else [])


def with_layout(
    loaded: LoadedProfile, angle_deg: float, distance_mm: float, side_mm: float, travel_mm: float
) -> LoadedProfile:
    """The profile with this mirror layout and slider travel, as `--set` would give it (the
    values lie inside the schema's ranges, so no validation is skipped that could fail)."""
    p = loaded.profile
    mirror = p.design.mirror.model_copy(
        update={"angle_deg": angle_deg, "distance_mm": distance_mm, "side_mm": side_mm}
    )
    slider = p.design.slider.model_copy(update={"travel_mm": travel_mm})
    design = p.design.model_copy(update={"mirror": mirror, "slider": slider})
    extra = mirror_overrides(angle_deg, distance_mm, side_mm, travel_mm)
    return dataclasses.replace(
        loaded,
        profile=p.model_copy(update={"design": design}),
        overrides=(*loaded.overrides, *extra),
    )


class _EdgeRefusal(Exception):
    """The cradle's end edge refused the layout (raised inside the sizing, before the seat)."""


def _edge_screen(design: ResolvedDesign, d_min_by_offset) -> Callable[[CradleSection], None]:
    """`resolve_dims`'s `before_seat`: raises _EdgeRefusal where the cradle's end edge would
    block a common view."""

    def screen(section: CradleSection) -> None:
        why = cradle_edge_problem(design, section, d_min_by_offset)
        if why is not None:
            raise _EdgeRefusal(why)

    return screen


def refusal(
    cand: LoadedProfile, apertures: bool = True, d_min_by_offset=None, edge: bool = True
) -> str | None:
    """Why a build of this profile would be refused (the profile's rules, the sizing stage,
    with `apertures` a mirror its lips hide at the design b_m or an end of the travel) or would
    fail the gate's occlusion check on the cradle's end edge (`adapter.design_clearance`), as
    the user would read it; None if it is accepted. The search passes
    `apertures=False` for layouts its grid scored: a finite d_min at b_m and both ends already
    means the clear apertures exist there (`layout_search.clear_spans`); `d_min_by_offset` as
    in `cradle_edge_problem`; `edge=False` leaves the cradle's edge out (the sizing's own
    words only).

    The edge is asked as soon as the sizing has the cradle's section, before the phone seat
    (most of the sizing's time; the edge refuses many of the layouts the search tries first),
    so a layout both would refuse is named by the edge."""
    problems = buildability_problems(cand.profile, lambda _path: cand.shown)
    if problems:
        return problems[0].render()
    try:
        design = resolve(cand)
        resolve_dims(design, _edge_screen(design, d_min_by_offset) if edge else None)
        for off in (-design.slider_travel_mm, 0.0, design.slider_travel_mm) if apertures else ():
            design_rig(design, off)
    except ProfileError as exc:
        return exc.problems[0].render()
    except _EdgeRefusal as exc:
        return str(exc)
    return None


def design_aperture(design: ResolvedDesign) -> Aperture:
    """The clear-aperture bounds of the design's mirrors (the pocket the arm builds)."""
    (uh, uz), (vh, vz) = mirror_openings(design).bounds()
    return Aperture(design.mirror_stock.side_mm / 2, uh, uz, vh, vz)


def aperture(loaded: LoadedProfile, side_mm: float) -> Aperture:
    """The clear-aperture bounds of a mirror of this side in this profile's pocket."""
    p = loaded.profile
    mirror = p.design.mirror.model_copy(update={"side_mm": side_mm})
    design = p.design.model_copy(update={"mirror": mirror})
    return design_aperture(
        resolve(dataclasses.replace(loaded, profile=p.model_copy(update={"design": design})))
    )


def stock_refusal(loaded: LoadedProfile, side_mm: float) -> str | None:
    """Why every layout with glass of this side would be refused, whatever its angle, distance
    and travel: the glass's mount (`adapter.sizing.mount`: room for the springs, their strain
    as the glass slides in and their preload depend on the glass alone), in the sizing's
    words; None if the mount holds it. The search asks it once per size instead of refusing
    every layout of the size in turn."""
    p = loaded.profile
    mirror = p.design.mirror.model_copy(update={"side_mm": side_mm})
    design = resolve(
        dataclasses.replace(
            loaded,
            profile=p.model_copy(update={"design": p.design.model_copy(update={"mirror": mirror})}),
        )
    )
    try:
        for n in CAMERA_NAMES:
            check_mount(design, mount_dims(design, n))
    except ProfileError as exc:
        return exc.problems[0].render()
    return None
