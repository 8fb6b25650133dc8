"""Stray view: the share of each real camera's picture that looks straight past its mirror.

Each camera's picture is sampled on a grid of pixel rays (`STRAY_GRID_COLUMNS` across its
width). A ray that meets the mirror's clear aperture (from its reflective side) carries the
stereo view; one that meets a part of the adapter or the phone first shows that part; the rest
look straight past the mirror into the room (the ceiling for the front camera, the floor for the
back one, with the phone held flat): that is the stray view. It brings flare from lamps and
windows and pulls the camera's automatic exposure and focus away from the subject seen in the
mirror. The optional hood (`adapter.sizing.hood`) is the part of the arm that stops it.

Units mm, phone frame (the assembled pose at a slider offset).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d
import numpy as np

from adapter.checks import Check
from adapter.gate.occlusion import LENS_CLEARANCE_MM, segments_blocked
from analysis.render import mirror_hit
from analysis.rig import CameraPose, MirrorPose

STRAY_GRID_COLUMNS = 64
"""Pixel rays across the picture's width (rows in proportion): each ray stands for 0.03 % or
less of the picture, far finer than the figure's one decimal."""
STRAY_REACH_MM = 2000.0
"""How far a direct ray is followed: well past the whole adapter and the phone."""
STRAY_TARGET_PCT = 5.0
"""Largest share of the picture that may look past the mirror with the hood on: a strip this
thin at the picture's edge is cropped away with the mirror's edge in any case."""


@dataclass(frozen=True)
class StrayView:
    """One camera's picture at one slider offset: how many sampled rays see what."""

    camera: str
    slider_offset_mm: float
    rays: int
    mirror: int
    adapter: int

    @property
    def stray(self) -> int:
        return self.rays - self.mirror - self.adapter

    @property
    def stray_pct(self) -> float:
        return 100.0 * self.stray / self.rays


def pixel_directions(camera: CameraPose, columns: int = STRAY_GRID_COLUMNS) -> np.ndarray:
    """Unit directions (N, 3) in the phone frame of rays through a grid of pixel centres spread
    evenly over the picture (pinhole, the camera's FOVs)."""
    rows = max(2, round(columns * camera.height_px / camera.width_px))
    tx = math.tan(math.radians(camera.hfov_deg) / 2)
    ty = math.tan(math.radians(camera.vfov_deg) / 2)
    gx = ((np.arange(columns) + 0.5) / columns * 2 - 1) * tx
    gy = ((np.arange(rows) + 0.5) / rows * 2 - 1) * ty
    x, y = np.meshgrid(gx, gy)
    local = np.stack([x.ravel(), y.ravel(), np.ones(x.size)], axis=1)
    d = local @ camera.camera2phone[:3, :3].T
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def stray_view(
    camera: CameraPose,
    mirror: MirrorPose,
    obstacles: list[manifold3d.Manifold],
    slider_offset_mm: float = 0.0,
) -> StrayView:
    """Classify `camera`'s pixel rays: on the mirror's clear aperture, on an obstacle (the
    placed parts and the phone, phone frame), or past both (stray)."""
    dirs = pixel_directions(camera)
    origin = camera.centre_mm
    on_mirror, _, _ = mirror_hit(origin, dirs, mirror)
    off = dirs[~on_mirror]
    starts, ends = origin + LENS_CLEARANCE_MM * off, origin + STRAY_REACH_MM * off
    blocked = np.zeros(len(off), bool)
    for solid in obstacles:  # a ray already blocked is not cast again
        rest = np.flatnonzero(~blocked)
        blocked[rest] = segments_blocked(solid, starts[rest], ends[rest])
    return StrayView(
        camera.name, slider_offset_mm, len(dirs), int(on_mirror.sum()), int(blocked.sum())
    )


def stray_checks(
    readings: dict[float, dict[str, StrayView]], hood_enabled: bool, cameras: tuple[str, ...]
) -> list[Check]:
    """`optics.stray_view.<camera>`: the worst stray share over the slider offsets, against
    `STRAY_TARGET_PCT`. Advisory: stray light spoils pictures, not the geometry, and without
    the hood (`design.hood.enabled`) about a third of each picture is stray by design."""
    out = []
    for cam in cameras:
        views = [r[cam] for r in readings.values() if cam in r]
        if not views:
            continue
        worst = max(views, key=lambda v: v.stray_pct)
        per_offset = ", ".join(f"{v.stray_pct:.1f} % at {v.slider_offset_mm:+g} mm" for v in views)
        hood = "with the hood" if hood_enabled else "no hood (design.hood.enabled: false)"
        out.append(
            Check(
                f"optics.stray_view.{cam}",
                worst.stray_pct <= STRAY_TARGET_PCT,
                f"{worst.stray_pct:.1f} % of the picture looks past the mirror",
                f"<= {STRAY_TARGET_PCT:g} %",
                f"{hood}; {per_offset}; mirror {100 * worst.mirror / worst.rays:.1f} %, "
                f"adapter and phone {100 * worst.adapter / worst.rays:.1f} % "
                f"({worst.rays} pixel rays)",
                worst.stray_pct,
                STRAY_TARGET_PCT,
                advisory=True,
            )
        )
    return out


def stray_readings(built, rigs: dict) -> dict[float, dict[str, StrayView]]:
    """Each camera's stray view at each slider offset of `rigs` ({offset: Rig as built}),
    against the adapter's placed parts and the phone (`built`: a tessellated BuiltAdapter)."""
    out: dict[float, dict[str, StrayView]] = {}
    for off, rig in rigs.items():
        solids = list(built.placed_manifolds(off).values())
        out[off] = {
            cam.name: stray_view(cam, mirror, solids, off)
            for cam, mirror in zip(rig.cameras, rig.mirrors, strict=True)
        }
    return out
