"""Bridge from the resolved design to the optics model in `analysis` (pure numpy, no CAD).

The rig is built from poses only: camera poses from `CameraDesign`, mirror poses from
`MirrorDesign.mirror2phone()` (the reflecting plane: for a back-surface mirror its rear face;
refraction in the glass is ignored). Views are (front camera in front mirror, back camera in
back mirror), in that order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adapter.design import CAMERA_NAMES, CameraDesign, ResolvedDesign
from adapter.errors import ProfileError
from adapter.sizing.mount import mount_dims
from analysis.rig import CameraPose, MirrorPose, Occluder, Rig


@dataclass(frozen=True)
class MirrorOpenings:
    """What stands proud of a mirror's reflecting plane in its pocket (mm, in the mirror frame,
    heights along the normal from the reflecting plane): the datum pads on the +/-u edges
    (modelled as lips along the whole edge: a conservative bound) and the pocket's rim, flush
    with the glass's front face, on the +/-v edges. The arm is built from the same mount sizes
    (`adapter.sizing.mount`)."""

    seat_n_mm: float
    lip_inner_half_mm: float
    lip_under_mm: float
    lip_top_mm: float
    pocket_half_mm: float
    v_wall_half_mm: float

    @property
    def rim_top_mm(self) -> float:
        return self.lip_under_mm  # the rim stops flush with the pads' underside

    def bounds(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """(half-size, height) of the opening that bounds the view along u and along v."""
        return (self.lip_inner_half_mm, self.lip_top_mm), (self.v_wall_half_mm, self.rim_top_mm)


def mirror_openings(design: ResolvedDesign) -> MirrorOpenings:
    """The pocket's pads and rim around the reflecting plane: a first-surface mirror reflects
    at its front face (the glass lies behind it), a back-surface one at its rear face (the glass
    lies in front of it, toward the camera); either way the pads touch the front face."""
    m = design.mirror_stock
    mount = mount_dims(design, "front")
    return MirrorOpenings(
        mount.floor_n_mm,
        m.side_mm / 2 - design.mirror_lip_mm,
        mount.datum_n_mm,
        mount.pad_top_n_mm,
        mount.pocket_u_half_mm,
        -mount.pocket_v0_mm,
    )


def clear_aperture(
    name: str,
    mirror2phone: np.ndarray,
    glass_half_mm: float,
    openings: tuple[tuple[float, float], tuple[float, float]],
    camera_mm: np.ndarray,
) -> MirrorPose:
    """The rectangle of the reflecting plane that `camera_mm` sees past the pocket's openings.

    `openings` gives, for the u and the v axis, (half-size, height above the reflecting plane)
    of what bounds the view along that axis. In mirror coordinates, with the camera at height
    c_z and k = h / c_z, a point p of the plane is seen iff the incoming ray, which crosses the
    opening's plane at (1 - k) p + k c, and the outgoing one, at (1 + k) p - k c, both pass the
    opening: per axis, the intersection of two intervals, and of the glass itself. Raises
    ValueError if the camera is below an opening or nothing is clear.
    """
    u, v, n, m = (mirror2phone[:3, i] for i in range(4))
    rel = camera_mm - m
    cz = rel @ n
    spans = []
    for c, (a, h) in zip((rel @ u, rel @ v), openings, strict=True):
        k = h / cz if cz > 0 else math.inf
        if not k < 1:
            raise ValueError(f"{name}: its camera sits below the top of its lips")
        lo = max(-glass_half_mm, (-a - k * c) / (1 - k), (-a + k * c) / (1 + k))
        hi = min(glass_half_mm, (a - k * c) / (1 - k), (a + k * c) / (1 + k))
        if not hi > lo:
            raise ValueError(f"{name}: its lips leave none of it clear, seen from its camera")
        spans.append((lo, hi))
    (u0, u1), (v0, v1) = spans
    pose = mirror2phone.copy()
    pose[:3, 3] = m + (u0 + u1) / 2 * u + (v0 + v1) / 2 * v
    return MirrorPose(name, pose, u1 - u0, v1 - v0)


def camera_pose(cam: CameraDesign) -> CameraPose:
    """The analysis pose of a designed camera (phone frame, mm)."""
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = cam.image_x, cam.image_y, cam.axis, cam.centre_mm
    return CameraPose(cam.name, m, cam.hfov_deg, cam.vfov_deg, cam.width_px, cam.height_px)


def body_edge_occluders(design: ResolvedDesign) -> tuple[tuple[Occluder, ...], ...]:
    """For each view, the edge where its camera's face meets the clamped end face (y = 0):
    reflected rays heading back toward the phone's face must clear it."""
    out = []
    for n in CAMERA_NAMES:
        z = design.cameras[n].face_z_mm
        inward = -np.sign(z)
        out.append(
            (
                Occluder(
                    f"phone edge at the clamped end ({n} face)",
                    np.array([0.0, 0.0, z]),
                    np.array([1.0, 0.0, 0.0]),
                    np.array([0.0, -1.0, z + inward * 1.0]),
                ),
            )
        )
    return tuple(out)


PHONE_NORMAL = np.array([0.0, 0.0, 1.0])


def subject_direction(design: ResolvedDesign) -> np.ndarray | None:
    """The subject's height direction the profile asks for (phone frame), or None for the
    model's own choice: the baseline projected across the mean view."""
    return PHONE_NORMAL if design.targets.subject_along == "phone_normal" else None


def rig_from_mirror_poses(design: ResolvedDesign, mirror2phone: dict[str, np.ndarray]) -> Rig:
    """The rig with each mirror at the given reflecting-plane pose, cut to the part its lips and
    rim leave clear (`clear_aperture`). Raises ProfileError if a mirror has no clear part."""
    openings = mirror_openings(design).bounds()
    cams = tuple(camera_pose(design.cameras[n]) for n in CAMERA_NAMES)
    try:
        mirrors = tuple(
            clear_aperture(
                f"{n} mirror",
                mirror2phone[n],
                design.mirrors[n].side_mm / 2,
                openings,
                design.cameras[n].centre_mm,
            )
            for n in CAMERA_NAMES
        )
    except ValueError as exc:  # a design that cannot work: bad input, said in words
        raise ProfileError.single(
            design.origin_of("design.mirror_lip_mm"),
            "design.mirror_lip_mm",
            f"the {exc}; use a larger mirror, a larger "
            "angle_deg or distance_mm, or narrower and thinner lips (mirror_lip_mm, "
            "mirror_lip_thickness_mm)",
            value=design.mirror_lip_mm,
            has_value=True,
        ) from None
    return Rig(cams, mirrors, design.targets.subject_height_m, body_edge_occluders(design))


def design_rig(design: ResolvedDesign, slider_offset_mm: float = 0.0) -> Rig:
    """The optical rig of a resolved design, both sliders moved `slider_offset_mm` along their
    camera's optical axis (0: as designed), each mirror cut to its clear aperture. Each view is
    cut by the phone's clamped end edge on its camera's face (`body_edge_occluders`); the
    adapter's own parts are not modelled here (the design gate traces them)."""
    poses = {
        n: design.mirrors[n].mirror2phone(slider_offset_mm, design.cameras[n].axis)
        for n in CAMERA_NAMES
    }
    return rig_from_mirror_poses(design, poses)
