"""The commented profile that `python -m adapter new-phone NAME` writes.

Every number the user must supply is `null`, so the loader refuses the file ("must be a
number", "must be one of ...", "give exactly one of ...") at each path still to fill in, and
a half-filled profile never builds a wrong phone. Lengths in mm, angles in degrees.

The values that are the same for every phone (targets, mirror stock) come from
`base/common.yaml` through `extends`; the template names them in comments so the user knows
where they are. `tests/test_new_phone.py` checks that every schema field without a default is
either in this template or in the base.

`@NAME@` is replaced by the profile's file stem.
"""

from __future__ import annotations

NAME_TOKEN = "@NAME@"

TEMPLATE = """\
# @NAME@.yaml: a new phone profile, written by `python -m adapter new-phone @NAME@`.
#
# Fill in every `null` below. Until then loading this file fails and names each field still
# to fill in. Then check it with
#   python -m adapter phones --verbose      (valid, and which numbers are estimates)
#   python -m adapter analyze <folder>/@NAME@.yaml
# How to measure each value, step by step: docs/adding-a-phone.md.
#
# Conventions: lengths in mm, angles in degrees. Hold the phone upright (camera end up) and
# look at the face that carries the camera: positions are measured from the TOP edge and from
# the LEFT edge as seen from that face. The back camera's "left" is therefore the screen's
# right. A centred front camera has from_left_mm = width_mm / 2.
#
# Provenance: every number needs a status and a note saying where it came from:
#   sourced   - from a citable document (give its URL or title)
#   measured  - by you, with a tool (say which: calipers, a photo of a ruler)
#   estimated - a guess (say how you guessed)
# A group's `provenance` maps a number (e.g. optical_centre.from_top_mm) or a sub-group
# (e.g. bump) to its entry; `default` covers the group's other numbers.
#
# Inherited from base/common.yaml (repeat one here only if this phone needs a different
# value): targets.subject_height_m, targets.max_d_min_m, targets.min_common_fov_pct,
# targets.min_baseline_mm, and the mirror stock design.mirror.kind and
# design.mirror.thickness_mm. Fits, fasteners, slider and printer have schema defaults with
# reasons (`python -m adapter schema`).

extends: base/common.yaml

phone:
  # Display name, e.g. "Google Pixel 7".
  name: null
  body:
    # Calipers on the bare phone (no case), at the middle of each side, not over a button
    # or the camera bump. Spec sheets give the same three numbers (mark them sourced).
    height_mm: null            # top edge to bottom edge
    width_mm: null             # left edge to right edge
    thickness_mm: null         # screen to back, away from the camera bump
    # Corner radius seen from the screen: trace a corner on paper and fit a circle, or hold
    # coins against it (a coin that matches the curve has the corner's radius as its
    # radius). 0 for square corners.
    corner_radius_mm: null
    provenance:
      default: {status: null, note: null}
      # Give single numbers their own entry when they differ, e.g.
      # corner_radius_mm: {status: estimated, note: "traced corner, compared with a coin"}
  # case_thickness_mm: 0       # schema default (bare phone); the case's wall thickness
  #                            # to keep a thin case on (the cavity grows by it)
  # screen_top_bezel_mm: null  # schema default (screen to the top edge); the top edge to the
  #                            # screen's top when the front camera sits in a bezel above it
  # mass_g: null               # schema default (the body's volume at 2.0 g/cm^3); the
  #                            # phone's mass, for the balance over the tripod socket
  # clamp_end: top             # schema default (the end that carries the cameras); set
  #                            # `bottom` only if the cameras are at the bottom end
  # Stretches of the side edges the cradle must leave free (buttons, ports, speakers), seen
  # from the SCREEN with the phone upright. side: left, right, top or bottom. start_mm is
  # measured from the top edge on the left and right sides, from the left edge on the top and
  # bottom. One line per zone; write `keep_out: []` if there is none.
  keep_out:
    - name: null
      side: null
      start_mm: null
      length_mm: null
      provenance: {status: null, note: null}

cameras:
  back:
    # The main camera on the back, seen looking at the back with the phone upright.
    optical_centre:
      # The centre of the main lens's glass. With several lenses, find the main one by
      # covering each with a finger while the camera app shows the default (1x) view.
      from_top_mm: null
      from_left_mm: null
    # The raised camera island around the lens, as a rounded rectangle: its centre, its size
    # across (width) and along (length) the phone, how far it stands proud of the back
    # (calipers over the bump minus thickness_mm) and its corner radius. Write `bump: null`
    # for a flush lens, and then drop `bump` from the provenance below.
    bump:
      centre_from_top_mm: null
      centre_from_left_mm: null
      width_mm: null
      length_mm: null
      height_mm: null
      corner_radius_mm: null
    # Field of view: give ONE of three forms and delete the other lines.
    #   diagonal_deg alone: a spec sheet's FOV, or from the 35 mm-equivalent focal length
    #     f35: diagonal_deg = 2 atan(43.27 / (2 f35)).
    #   horizontal_deg and vertical_deg (across the sensor's long and short side): photograph
    #     a ruler at a known distance, FOV = 2 atan(visible length / (2 distance)).
    #   focal_length_mm (the TRUE focal length, e.g. EXIF FocalLength) with sensor_width_mm
    #     and sensor_height_mm (the active sensor area).
    fov:
      diagonal_deg: null
      # horizontal_deg: null
      # vertical_deg: null
      # focal_length_mm: null
      # sensor_width_mm: null
      # sensor_height_mm: null
    # The size of the photos you will calibrate with (EXIF PixelXDimension x
    # PixelYDimension of a photo from the camera app), long side as width_px.
    image:
      width_px: null
      height_px: null
    # sensor_long_side_along: phone_length   # schema default; set phone_width if the
    #                                        # image's long side runs across the upright phone
    provenance:
      optical_centre: {status: null, note: null}
      bump: {status: null, note: null}
      fov: {status: null, note: null}
      image: {status: null, note: null}
  front:
    # The camera on the screen side, seen looking at the screen with the phone upright.
    optical_centre:
      from_top_mm: null
      from_left_mm: null         # width_mm / 2 for a centred punch hole
    # Front cameras are nearly always flush with the glass. If this one stands proud, give a
    # mapping like the back camera's bump (and a `bump` provenance entry).
    bump: null
    fov:                         # one of the three forms, as for the back camera
      diagonal_deg: null
    image:
      width_px: null
      height_px: null
    # sensor_long_side_along: phone_length   # schema default, as for the back camera
    provenance:
      optical_centre: {status: null, note: null}
      fov: {status: null, note: null}
      image: {status: null, note: null}

design:
  mirror:
    # Not measurements: the paper's design (beta 55 deg, b_m 25 mm, 30 mm square mirrors) as
    # a starting point. `analyze` shows what it gives; `optimize` chooses them for this phone.
    # If a rule rejects them (a tall camera bump), raise distance_mm.
    side_mm: 30
    angle_deg: 55
    distance_mm: 25
"""


def render(name: str) -> str:
    """The template text for the profile file `<name>.yaml`."""
    return TEMPLATE.replace(NAME_TOKEN, name)
