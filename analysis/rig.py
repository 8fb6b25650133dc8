"""The optical rig: two real cameras and their two planar mirrors, as poses.

Everything is in one right-handed frame (called "phone" here; any rigid frame works: every result
of the model is invariant under a rigid motion of the whole rig). Lengths in mm, angles in
degrees. The model takes poses, not the paper's beta and b_m, so the same code evaluates a
designed rig and, later, one measured from the generated geometry.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from analysis.metrics import focal_px

T = TypeVar("T")


def pair(items: Iterable[T]) -> tuple[T, T]:
    """The two items of a per-view sequence, as a pair (raises ValueError for any other count)."""
    first, second = items
    return first, second


def vec3(v) -> tuple[float, float, float]:
    """A 3-vector as a tuple of floats (for results that must not hold numpy scalars)."""
    x, y, z = (float(t) for t in v)
    return x, y, z


def _check_rigid(name: str, m: np.ndarray) -> np.ndarray:
    m = np.asarray(m, dtype=float)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise ValueError(f"{name}: expected a finite 4x4 transform")
    r = m[:3, :3]
    if not np.allclose(r.T @ r, np.eye(3), atol=1e-6) or np.linalg.det(r) < 0:
        raise ValueError(f"{name}: the rotation part must be a proper rotation")
    return m


@dataclass(frozen=True)
class CameraPose:
    """A real pinhole camera.

    `camera2phone` columns are the image's +x axis (along its width), +y axis (down the image),
    the optical axis (the looking direction) and the centre of projection, in mm. FOVs are the
    full angles across the image's width (h) and height (v), in degrees.
    Raises ValueError for a transform that is not a proper rigid motion or a FOV outside (0, 180).
    """

    name: str
    camera2phone: np.ndarray
    hfov_deg: float
    vfov_deg: float
    width_px: int
    height_px: int

    def __post_init__(self):
        object.__setattr__(self, "camera2phone", _check_rigid(self.name, self.camera2phone))
        for fov in (self.hfov_deg, self.vfov_deg):
            if not 0 < fov < 180:
                raise ValueError(f"{self.name}: a field of view must be in (0, 180) deg")

    @property
    def centre_mm(self) -> np.ndarray:
        return self.camera2phone[:3, 3]

    @property
    def image_x(self) -> np.ndarray:
        return self.camera2phone[:3, 0]

    @property
    def image_y(self) -> np.ndarray:
        return self.camera2phone[:3, 1]

    @property
    def axis(self) -> np.ndarray:
        return self.camera2phone[:3, 2]

    @property
    def focal_px(self) -> float:
        """Focal length in pixels (pinhole, square pixels), from the width and the hfov."""
        return focal_px(self.width_px, self.hfov_deg)

    def frustum_normals(self) -> np.ndarray:
        """(4, 3) inward normals n of the frustum's side planes through the centre: a direction d
        is inside the real FOV iff n . d >= 0 for all four (this also implies d . axis > 0)."""
        th = math.tan(math.radians(self.hfov_deg) / 2)
        tv = math.tan(math.radians(self.vfov_deg) / 2)
        a, x, y = self.axis, self.image_x, self.image_y
        return np.array([th * a - x, th * a + x, tv * a - y, tv * a + y])


FRUSTUM_LABELS = (
    "real FOV (image +x edge)",
    "real FOV (image -x edge)",
    "real FOV (image +y edge)",
    "real FOV (image -y edge)",
)


@dataclass(frozen=True)
class MirrorPose:
    """A rectangular planar mirror: its reflecting plane.

    `mirror2phone` columns are the in-plane axes u and v, the normal (pointing to the reflective
    side) and the centre of the reflecting plane, in mm. `size_u_mm` x `size_v_mm` are its sides.
    For a back-surface mirror the reflecting plane is the rear face; refraction in the glass in
    front of it is ignored (it shifts rays by a fraction of the glass thickness).
    Raises ValueError for a bad transform or a non-positive size.
    """

    name: str
    mirror2phone: np.ndarray
    size_u_mm: float
    size_v_mm: float

    def __post_init__(self):
        object.__setattr__(self, "mirror2phone", _check_rigid(self.name, self.mirror2phone))
        if not (self.size_u_mm > 0 and self.size_v_mm > 0):
            raise ValueError(f"{self.name}: mirror sides must be positive")

    @property
    def centre_mm(self) -> np.ndarray:
        return self.mirror2phone[:3, 3]

    @property
    def u(self) -> np.ndarray:
        return self.mirror2phone[:3, 0]

    @property
    def v(self) -> np.ndarray:
        return self.mirror2phone[:3, 1]

    @property
    def normal(self) -> np.ndarray:
        return self.mirror2phone[:3, 2]

    def corners_mm(self) -> np.ndarray:
        """(4, 3) corners, counter-clockwise seen from the reflective side:
        (+u,+v), (-u,+v), (-u,-v), (+u,-v)."""
        hu, hv = self.size_u_mm / 2, self.size_v_mm / 2
        c, u, v = self.centre_mm, self.u, self.v
        return np.array(
            [c + hu * u + hv * v, c - hu * u + hv * v, c - hu * u - hv * v, c + hu * u - hv * v]
        )


MIRROR_EDGE_LABELS = ("mirror edge +v", "mirror edge -u", "mirror edge -v", "mirror edge +u")
"""Edge i joins corner i and corner i+1 of `MirrorPose.corners_mm`."""


@dataclass(frozen=True)
class Occluder:
    """A straight edge of an opaque body that reflected rays must pass: the line through
    `point_mm` along `direction` (treated as infinitely long), with `blocked_mm` a point just
    inside the body next to it. A ray from the virtual centre is kept iff it passes the edge on
    the side away from `blocked_mm`. Exact for a convex body whose silhouette, seen from the
    virtual centre, is that edge, with the mirror outside the body (the phone's clamped end
    edge on the camera's face)."""

    name: str
    point_mm: np.ndarray
    direction: np.ndarray
    blocked_mm: np.ndarray

    def moved(self, motion: np.ndarray) -> Occluder:
        r, t = motion[:3, :3], motion[:3, 3]
        return Occluder(
            self.name, r @ self.point_mm + t, r @ self.direction, r @ self.blocked_mm + t
        )


@dataclass(frozen=True)
class Rig:
    """Two cameras, each seen in its own mirror (views[i] = cameras[i] in mirrors[i]), the
    height of the subject that must fit in both views, in metres, and for each view the edges
    that can block its reflected rays (`occluders[i]`; none by default)."""

    cameras: tuple[CameraPose, CameraPose]
    mirrors: tuple[MirrorPose, MirrorPose]
    subject_height_m: float
    occluders: tuple[tuple[Occluder, ...], tuple[Occluder, ...]] = ((), ())

    def __post_init__(self):
        if len(self.cameras) != 2 or len(self.mirrors) != 2:
            raise ValueError("a rig has exactly two cameras and two mirrors")
        if not self.subject_height_m > 0:
            raise ValueError("the subject height must be positive")
        if len(self.occluders) != 2:
            raise ValueError("occluders: one tuple per view")

    def moved(self, motion: np.ndarray) -> Rig:
        """The same rig after the rigid motion `motion` (4x4, new-frame-from-old)."""
        cams = pair(
            CameraPose(
                c.name, motion @ c.camera2phone, c.hfov_deg, c.vfov_deg, c.width_px, c.height_px
            )
            for c in self.cameras
        )
        mirs = pair(
            MirrorPose(m.name, motion @ m.mirror2phone, m.size_u_mm, m.size_v_mm)
            for m in self.mirrors
        )
        occ = pair(tuple(o.moved(motion) for o in per) for per in self.occluders)
        return Rig(cams, mirs, self.subject_height_m, occ)
