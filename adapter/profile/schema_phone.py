"""Schema of the phone: body, keep-out zones and the two cameras.

Positions are measured the way a user measures with calipers: phone upright, looking at the
face that carries the camera, from the top edge and from the left edge as seen from that face.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from adapter.profile.fields import Strict, choice, quantity
from adapter.profile.provenance import Provenance, Sourced


def _given(value: float | None) -> float:
    """A value the model's validator has already required (None here is a bug of ours)."""
    if value is None:
        raise ValueError("a required field of this form is missing")
    return value


class Body(Sourced):
    """The phone's outer body, without case."""

    height_mm: float = quantity("Body length, top edge to bottom edge.", ge=80, le=260)
    width_mm: float = quantity("Body width, left edge to right edge.", ge=40, le=200)
    thickness_mm: float = quantity("Body thickness without the camera bumps.", ge=4, le=20)
    corner_radius_mm: float = quantity(
        "Radius of the body's corners seen from the screen (0 for square corners).", ge=0, le=40
    )


class KeepOut(Strict):
    """A stretch of one side edge the cradle must leave free (a button, a port, a speaker)."""

    name: str = Field(min_length=1, description="What it is, e.g. 'power button'.")
    side: Literal["left", "right", "top", "bottom"] = Field(
        description="Which edge, seen from the screen with the phone upright."
    )
    start_mm: float = quantity(
        "Where it starts: from the top edge on the left and right sides, "
        "from the left edge (seen from the screen) on top and bottom.",
        ge=0,
        le=260,
    )
    length_mm: float = quantity("Its length along the edge.", gt=0, le=260)
    provenance: Provenance = Field(description="Where the zone's position and length came from.")


class Phone(Strict):
    """The phone the adapter is made for."""

    name: str = Field(min_length=1, max_length=80, description="Display name, e.g. 'Xiaomi Mi A2'.")
    body: Body = Field(description="The body's size and corner radius.")
    clamp_end: Literal["top", "bottom"] = choice(
        "Which end of the phone the cradle clamps; the mirrors sit past that end.",
        default="top",
        reason="on nearly every phone both cameras sit near the top edge, and the cradle must "
        "hold the end that carries the cameras.",
    )
    keep_out: list[KeepOut] = Field(
        description="Side-edge zones the cradle leaves free (may be an empty list)."
    )
    case_thickness_mm: float = quantity(
        "Thickness of the case the phone stays in while in the cradle (per face and edge); the "
        "cradle's cavity grows by it on every side.",
        ge=0,
        le=3,
        default=0.0,
        reason="the cradle locates on the bare body (a case's own play would let the phone "
        "rock); give the case's wall thickness to keep a thin case on.",
    )
    mass_g: float | None = quantity(
        "The phone's mass, for the rig's centre of mass over the tripod socket.",
        gt=20,
        le=1000,
        default=None,
        reason="most profiles do not weigh the phone: the body's volume at 2.0 g/cm^3 (the "
        "library phones' published masses give 1.9-2.2) places the centre within a few mm.",
    )
    screen_top_bezel_mm: float | None = quantity(
        "Distance from the top edge to the top of the screen, when the front camera sits in a "
        "bezel above the screen (the cradle may cover the bezel freely, the screen below it "
        "counts as covered).",
        ge=0,
        le=60,
        default=None,
        reason="most current phones have the front camera inside the screen (a punch hole, "
        "notch or island): the screen reaches the top edge.",
    )


class OpticalCentre(Strict):
    """Where the lens's optical centre is on its face."""

    from_top_mm: float = quantity("From the top edge.", ge=0, le=260)
    from_left_mm: float = quantity(
        "From the left edge, seen looking at this camera's face with the phone upright.",
        ge=0,
        le=200,
    )


class Bump(Strict):
    """The raised camera island around the lens (a rounded rectangle)."""

    centre_from_top_mm: float = quantity("Its centre, from the top edge.", ge=0, le=260)
    centre_from_left_mm: float = quantity(
        "Its centre, from the left edge seen looking at this face.", ge=0, le=200
    )
    width_mm: float = quantity("Its size across the phone.", gt=0, le=200)
    length_mm: float = quantity("Its size along the phone.", gt=0, le=260)
    height_mm: float = quantity("How far it stands proud of the face.", ge=0, le=6)
    corner_radius_mm: float = quantity("Its corner radius.", ge=0, le=50)


class FieldOfView(Strict):
    """The camera's field of view, given one of three ways: horizontal and vertical angles;
    the diagonal angle alone (split by the image's aspect ratio); or the focal length with the
    sensor size. 'Horizontal' is across the sensor's long side."""

    horizontal_deg: float | None = quantity(
        "FOV across the sensor's long side.",
        gt=5,
        lt=170,
        default=None,
        reason="give it or another form",
    )
    vertical_deg: float | None = quantity(
        "FOV across the sensor's short side.",
        gt=5,
        lt=170,
        default=None,
        reason="give it or another form",
    )
    diagonal_deg: float | None = quantity(
        "Diagonal FOV (a spec sheet's usual number).",
        gt=5,
        lt=175,
        default=None,
        reason="give it or another form",
    )
    focal_length_mm: float | None = quantity(
        "True (not 35 mm equivalent) focal length.",
        gt=0.5,
        le=30,
        default=None,
        reason="give it or another form",
    )
    sensor_width_mm: float | None = quantity(
        "Active sensor size along its long side.",
        gt=0.5,
        le=40,
        default=None,
        reason="give it or another form",
    )
    sensor_height_mm: float | None = quantity(
        "Active sensor size along its short side.",
        gt=0.5,
        le=40,
        default=None,
        reason="give it or another form",
    )

    @model_validator(mode="after")
    def _one_form(self) -> FieldOfView:
        given = {k for k in type(self).model_fields if getattr(self, k) is not None}
        forms = (
            {"horizontal_deg", "vertical_deg"},
            {"diagonal_deg"},
            {"focal_length_mm", "sensor_width_mm", "sensor_height_mm"},
        )
        if given not in forms:
            raise ValueError(
                "give exactly one of: horizontal_deg and vertical_deg; diagonal_deg alone; or "
                "focal_length_mm with sensor_width_mm and sensor_height_mm "
                f"(given: {', '.join(sorted(given)) or 'nothing'})"
            )
        if given == forms[0] and _given(self.vertical_deg) > _given(self.horizontal_deg):
            raise ValueError(
                "vertical_deg is larger than horizontal_deg: 'horizontal' is "
                "across the sensor's long side"
            )
        if given == forms[2] and _given(self.sensor_height_mm) > _given(self.sensor_width_mm):
            raise ValueError(
                "sensor_height_mm is larger than sensor_width_mm: width is the sensor's long side"
            )
        return self

    def angles_deg(self, aspect: float) -> tuple[float, float]:
        """(horizontal, vertical) FOV in degrees; `aspect` = image width / height (>= 1) splits a
        diagonal FOV by the pinhole model."""
        if self.horizontal_deg is not None:
            return self.horizontal_deg, _given(self.vertical_deg)
        if self.diagonal_deg is not None:
            half_diag = math.tan(math.radians(self.diagonal_deg) / 2)
            half_h = half_diag * aspect / math.hypot(aspect, 1.0)
            half_v = half_diag / math.hypot(aspect, 1.0)
        else:
            f = _given(self.focal_length_mm)
            half_h = _given(self.sensor_width_mm) / (2 * f)
            half_v = _given(self.sensor_height_mm) / (2 * f)
        return 2 * math.degrees(math.atan(half_h)), 2 * math.degrees(math.atan(half_v))


class Image(Strict):
    """The image the camera app records (the resolution you will calibrate at)."""

    width_px: int = quantity("Pixels along the sensor's long side.", ge=160, le=20000)
    height_px: int = quantity("Pixels along the sensor's short side.", ge=120, le=20000)

    @model_validator(mode="after")
    def _landscape(self) -> Image:
        if self.height_px > self.width_px:
            raise ValueError("height_px is larger than width_px: width is the sensor's long side")
        return self


class Camera(Sourced):
    """One camera (front or back): where it is, its bump, its field of view and image."""

    optical_centre: OpticalCentre = Field(description="Where the lens's centre is on its face.")
    bump: Bump | None = Field(
        description="The raised camera island, or null for a flush lens (most front cameras)."
    )
    fov: FieldOfView = Field(description="Its field of view, in one of three forms.")
    image: Image = Field(description="The recorded image size.")
    sensor_long_side_along: Literal["phone_length", "phone_width"] = choice(
        "Which way the sensor's long side lies on the phone.",
        default="phone_length",
        reason="phones mount the sensor with its long side along the body's length "
        "(Android camera_config MountAngle 90/270, sourced for the Mi A2).",
    )


class Cameras(Strict):
    """The two cameras the mirrors fold into one stereo pair."""

    front: Camera = Field(description="The camera on the screen side.")
    back: Camera = Field(description="The main camera on the back.")
