"""The resolved design: every pose and derived size computed once from a validated profile.

Phone frame (all poses here, mm): origin at the centre of the clamped end face of the body;
+y points out of the clamped end (the mirrors fold both views past it); +z is the screen's
normal (the front camera looks along +z, the back camera along -z); +x completes a right-handed
frame (to the right seen from the screen when the top is clamped). The body occupies
x in [-W/2, W/2], y in [-H, 0], z in [-t/2, t/2].

Nothing here imports build123d; the part builders take a `ResolvedDesign` and nothing else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from adapter.profile.loader import LoadedProfile, origin_in
from adapter.profile.schema import Profile
from adapter.profile.schema_design import Fasteners, Fits, Hood, MirrorMount, Printer, Targets
from adapter.profile.schema_phone import Camera
from analysis.metrics import focal_px
from analysis.vectors import unit

CameraName = Literal["front", "back"]
CAMERA_NAMES: tuple[CameraName, CameraName] = ("front", "back")


@dataclass(frozen=True)
class BumpDesign:
    """A camera bump in the phone frame: centre on the face, sizes along x and y, height."""

    centre_mm: np.ndarray
    size_x_mm: float
    size_y_mm: float
    height_mm: float
    corner_radius_mm: float


@dataclass(frozen=True)
class CameraDesign:
    """One real camera in the phone frame.

    `centre_mm` is the lens's outer surface on the optical axis (on the bump's top where there is
    a bump): the point b_m is measured from. `image_x`/`image_y` are the directions of the image's
    +x (along its width) and +y (down) axes; (image_x, image_y, axis) is right-handed.
    """

    name: CameraName
    centre_mm: np.ndarray
    axis: np.ndarray
    image_x: np.ndarray
    image_y: np.ndarray
    hfov_deg: float
    vfov_deg: float
    width_px: int
    height_px: int
    face_z_mm: float
    bump: BumpDesign | None

    @property
    def focal_px(self) -> float:
        """Focal length in pixels, from the horizontal FOV and the image width (pinhole)."""
        return focal_px(self.width_px, self.hfov_deg)

    @property
    def figure_plane_fov_deg(self) -> float:
        """FOV in the paper's figure plane (the phone's length and normal)."""
        return self.hfov_deg if abs(self.image_x[1]) > 0.5 else self.vfov_deg

    @property
    def across_fov_deg(self) -> float:
        """FOV across the figure plane (along the phone's width)."""
        return self.vfov_deg if abs(self.image_x[1]) > 0.5 else self.hfov_deg


@dataclass(frozen=True)
class MirrorDesign:
    """A mirror's reflecting plane as designed, in the phone frame, at slider offset 0.

    (u, v, normal) is a right-handed orthonormal frame: `normal` points to the reflective side
    (toward its camera), `v` lies in the figure plane pointing away from the phone's face,
    `u` is along the phone's width. `centre_mm` is the centre of the reflecting plane.
    """

    camera: CameraName
    centre_mm: np.ndarray
    normal: np.ndarray
    u: np.ndarray
    v: np.ndarray
    side_mm: float
    thickness_mm: float
    kind: Literal["first_surface", "back_surface"]

    def mirror2phone(
        self, slider_offset_mm: float = 0.0, axis: np.ndarray | None = None
    ) -> np.ndarray:
        """4x4 transform from the mirror frame (u, v, normal, centre) to the phone frame, with
        the slider moved `slider_offset_mm` along `axis` (the camera's optical axis)."""
        out = np.eye(4)
        out[:3, 0], out[:3, 1], out[:3, 2] = self.u, self.v, self.normal
        shift = np.zeros(3) if axis is None else slider_offset_mm * np.asarray(axis, float)
        out[:3, 3] = self.centre_mm + shift
        return out


@dataclass(frozen=True)
class MirrorStock:
    """The glass both arms hold: one stock for both cameras (`design.mirror` in the profile)."""

    side_mm: float
    thickness_mm: float
    kind: Literal["first_surface", "back_surface"]

    @property
    def seat_n_mm(self) -> float:
        """Where the glass's rear face (the seat it rests on) lies along the mirror normal n,
        from the reflecting plane: a first-surface mirror reflects at its front face, so the
        glass lies behind the plane (-thickness); a back-surface one at its rear face (0)."""
        return -self.thickness_mm if self.kind == "first_surface" else 0.0


@dataclass(frozen=True)
class KeepOutDesign:
    """A side-edge zone to leave free, in the phone frame: which face of the body's outline
    (+x, -x, or the clamped end +y / the far end -y) and its span along that edge."""

    name: str
    edge: Literal["+x", "-x", "+y", "-y"]
    span_mm: tuple[float, float]


@dataclass(frozen=True)
class ResolvedDesign:
    """Everything the part builders, the optics and the checks need, computed once."""

    name: str
    phone_name: str
    profile_digest: str
    body_height_mm: float
    body_width_mm: float
    body_thickness_mm: float
    body_corner_radius_mm: float
    case_thickness_mm: float
    phone_mass_g: float | None
    screen_top_bezel_mm: float | None
    screen_y_mm: tuple[float, float]  # the screen's span along y (below the top bezel)
    keep_out: tuple[KeepOutDesign, ...]
    cameras: dict[CameraName, CameraDesign]
    mirrors: dict[CameraName, MirrorDesign]
    mirror_angle_deg: float
    mirror_distance_mm: float
    slider_travel_mm: float
    slider_tick_pitch_mm: float
    fits: Fits
    fasteners: Fasteners
    wall_thickness_mm: float
    mirror_lip_mm: float
    mirror_lip_thickness_mm: float
    camera_window_margin_mm: float
    mount: MirrorMount
    hood: Hood
    targets: Targets
    printer: Printer
    profile_file: str = ""
    origins: dict[str, str] = field(default_factory=dict, compare=False, repr=False)

    def origin_of(self, dotted_path: str) -> str:
        """The file (or `FILE (--set)`) that set a profile value, for messages about it."""
        return origin_in(self.origins, self.profile_file or self.name, dotted_path)

    @property
    def mirror_stock(self) -> MirrorStock:
        """The mirror glass (side, thickness, kind), the same for both arms; a mirror's pose is
        `mirrors[camera]`."""
        m = self.mirrors["front"]  # both are cut from the one stock (resolve() makes both)
        return MirrorStock(m.side_mm, m.thickness_mm, m.kind)

    @property
    def cavity_clearance_mm(self) -> float:
        """Gap from the bare body to the cradle's cavity, per side (mm): the sliding fit plus
        the case's wall, when the phone stays in a case."""
        return self.fits.phone_clearance_mm + self.case_thickness_mm


class _Frame:
    """Maps upright measurements (from the top edge; x from the left seen from the screen) into
    the phone frame, whichever end is clamped."""

    def __init__(self, profile: Profile):
        body = profile.phone.body
        self.h, self.w = body.height_mm, body.width_mm
        self.top = profile.phone.clamp_end == "top"

    def point(self, from_top_mm: float, x_upright_mm: float) -> tuple[float, float]:
        """(x, y) in the phone frame of a point `from_top_mm` below the top edge and at
        `x_upright_mm` right of the centre seen from the screen, phone upright."""
        if self.top:
            return x_upright_mm, -from_top_mm
        return -x_upright_mm, -(self.h - from_top_mm)  # turned 180 deg about z

    def x_upright(self, face: CameraName, from_left_mm: float) -> float:
        """x right of centre seen from the screen, for `from_left_mm` seen from `face`."""
        if face == "front":
            return -self.w / 2 + from_left_mm
        return self.w / 2 - from_left_mm  # seen from the back, left and right swap


def _camera(name: CameraName, cam: Camera, frame: _Frame, t: float) -> CameraDesign:
    sign = 1.0 if name == "front" else -1.0
    face_z = sign * t / 2
    x, y = frame.point(
        cam.optical_centre.from_top_mm, frame.x_upright(name, cam.optical_centre.from_left_mm)
    )
    bump = None
    lens_z = face_z
    if cam.bump is not None:
        bx, by = frame.point(
            cam.bump.centre_from_top_mm, frame.x_upright(name, cam.bump.centre_from_left_mm)
        )
        bump = BumpDesign(
            np.array([bx, by, face_z]),
            cam.bump.width_mm,
            cam.bump.length_mm,
            cam.bump.height_mm,
            cam.bump.corner_radius_mm,
        )
        lens_z = face_z + sign * cam.bump.height_mm
    axis = np.array([0.0, 0.0, sign])
    along_length = cam.sensor_long_side_along == "phone_length"
    image_x = np.array([0.0, 1.0, 0.0]) if along_length else np.array([1.0, 0.0, 0.0])
    image_y = np.cross(axis, image_x)
    hfov, vfov = cam.fov.angles_deg(cam.image.width_px / cam.image.height_px)
    return CameraDesign(
        name,
        np.array([x, y, lens_z]),
        axis,
        image_x,
        image_y,
        hfov,
        vfov,
        cam.image.width_px,
        cam.image.height_px,
        face_z,
        bump,
    )


def design_mirror(
    camera: CameraDesign,
    angle_deg: float,
    distance_mm: float,
    side_mm: float,
    thickness_mm: float,
    kind: Literal["first_surface", "back_surface"],
) -> MirrorDesign:
    """The mirror for `camera` at angle beta = `angle_deg` to the phone plane, its reflecting
    plane's centre `distance_mm` along the optical axis, folding the view toward +y."""
    beta = math.radians(angle_deg)
    y_hat = np.array([0.0, 1.0, 0.0])
    normal = unit(math.sin(beta) * y_hat - math.cos(beta) * camera.axis)
    v = unit(math.cos(beta) * y_hat + math.sin(beta) * camera.axis)
    u = np.cross(v, normal)
    return MirrorDesign(
        camera.name,
        camera.centre_mm + distance_mm * camera.axis,
        normal,
        u,
        v,
        side_mm,
        thickness_mm,
        kind,
    )


def resolve(loaded: LoadedProfile) -> ResolvedDesign:
    """Compute the resolved design of a validated profile (pure arithmetic, no CAD)."""
    p = loaded.profile
    frame = _Frame(p)
    body = p.phone.body
    cams = {n: _camera(n, getattr(p.cameras, n), frame, body.thickness_mm) for n in CAMERA_NAMES}
    m = p.design.mirror
    mirrors = {
        n: design_mirror(cams[n], m.angle_deg, m.distance_mm, m.side_mm, m.thickness_mm, m.kind)
        for n in CAMERA_NAMES
    }
    keep = []
    for zone in p.phone.keep_out:
        start, end = zone.start_mm, zone.start_mm + zone.length_mm
        if zone.side in ("left", "right"):
            x_up = body.width_mm / 2 * (1 if zone.side == "right" else -1)
            xa, ya = frame.point(start, x_up)
            _, yb = frame.point(end, x_up)
            edge = "+x" if xa > 0 else "-x"
            keep.append(KeepOutDesign(zone.name, edge, (min(ya, yb), max(ya, yb))))
        else:
            from_top = 0.0 if zone.side == "top" else body.height_mm
            xa, ya = frame.point(from_top, -body.width_mm / 2 + start)
            xb, _ = frame.point(from_top, -body.width_mm / 2 + end)
            edge = "+y" if ya > -body.height_mm / 2 else "-y"
            keep.append(KeepOutDesign(zone.name, edge, (min(xa, xb), max(xa, xb))))
    bezel = p.phone.screen_top_bezel_mm or 0.0
    ys = sorted((frame.point(bezel, 0.0)[1], frame.point(body.height_mm, 0.0)[1]))
    screen_y = (float(ys[0]), float(ys[1]))
    d = p.design
    return ResolvedDesign(
        name=loaded.name,
        phone_name=p.phone.name,
        profile_digest=loaded.digest(),
        body_height_mm=body.height_mm,
        body_width_mm=body.width_mm,
        body_thickness_mm=body.thickness_mm,
        body_corner_radius_mm=body.corner_radius_mm,
        case_thickness_mm=p.phone.case_thickness_mm,
        phone_mass_g=p.phone.mass_g,
        screen_top_bezel_mm=p.phone.screen_top_bezel_mm,
        screen_y_mm=screen_y,
        keep_out=tuple(keep),
        cameras=cams,
        mirrors=mirrors,
        mirror_angle_deg=m.angle_deg,
        mirror_distance_mm=m.distance_mm,
        slider_travel_mm=d.slider.travel_mm,
        slider_tick_pitch_mm=d.slider.tick_pitch_mm,
        fits=d.fits,
        fasteners=d.fasteners,
        wall_thickness_mm=d.wall_thickness_mm,
        mirror_lip_mm=d.mirror_lip_mm,
        mirror_lip_thickness_mm=d.mirror_lip_thickness_mm,
        camera_window_margin_mm=d.camera_window_margin_mm,
        mount=d.mount,
        hood=d.hood,
        targets=p.targets,
        printer=p.printer,
        profile_file=loaded.shown,
        origins=dict(loaded.origins),
    )
