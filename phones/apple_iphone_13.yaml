# Apple iPhone 13 (2021). Numbers from spec sheets and photos; every number says whether it
# is sourced (with the source) or estimated (with how). Lengths in mm, angles in degrees.
# Camera positions: phone upright, seen from that camera's face. Shared targets and the mirror
# stock come from base/common.yaml.

extends: base/common.yaml

phone:
  name: Apple iPhone 13
  body:
    height_mm: 146.71
    width_mm: 71.52
    thickness_mm: 7.65
    corner_radius_mm: 10
    provenance:
      default: {status: sourced, note: "ARHeadsetKit DeviceMeasurements.swift (github philipturner/ARHeadsetKit), from Apple's Accessory Design Guidelines; Apple lists 146.7 x 71.5 x 7.65"}
      corner_radius_mm: {status: estimated, note: "body radius not found; the display's 47.33 pt corner (about 7.8 mm) plus the bezel gives about 10 mm"}
  keep_out:
    # Seen from the screen: ring/silent switch and volume buttons on the left edge, the side
    # button on the right edge.
    - {name: ring/silent switch and volume buttons, side: left, start_mm: 24, length_mm: 42, provenance: {status: estimated, note: "estimated from product photos"}}
    - {name: side button, side: right, start_mm: 34, length_mm: 22, provenance: {status: estimated, note: "estimated from product photos"}}

cameras:
  back:
    # 12 MP wide camera: the lower-right lens of the diagonal pair in the top-left island seen
    # from the back.
    optical_centre: {from_top_mm: 24.24, from_left_mm: 24.24}
    # The square camera island in the top-left corner (seen from the back).
    bump: {centre_from_top_mm: 18.5, centre_from_left_mm: 18.5, width_mm: 29, length_mm: 29, height_mm: 2.5, corner_radius_mm: 7}
    fov: {diagonal_deg: 79.5}
    image: {width_px: 4032, height_px: 3024}
    provenance:
      optical_centre: {status: sourced, note: "ARHeadsetKit DeviceMeasurements.swift wideCameraOffset; CONFLICT: HoloKit iOSPhoneModelList.asset puts the AR camera about 12 mm from the top (the other lens); uncertain"}
      bump: {status: estimated, note: "island about 29 mm square, 4 mm from the edges, standing about 2.5 mm proud with the lens rings (10.2 mm total thickness at the lens, from memory)"}
      fov: {status: estimated, note: "from f35 = 26 mm (Apple spec from memory, not in the store): 2 atan(43.27 / 52) = 79.5 deg"}
      image: {status: estimated, note: "12 MP 4:3, 4032 x 3024 (from memory)"}
  front:
    # 12 MP TrueDepth camera in the notch; flush lens.
    optical_centre: {from_top_mm: 5, from_left_mm: 35.76}
    bump: null
    fov: {diagonal_deg: 86.5}
    image: {width_px: 4032, height_px: 3024}
    provenance:
      optical_centre.from_top_mm: {status: estimated, note: "in the notch, guessed (phones-research.yaml)"}
      optical_centre.from_left_mm: {status: estimated, note: "taken as centred (half the body width); the lens is really off-centre in the notch by up to about 10 mm, side not confirmed"}
      fov: {status: estimated, note: "from f35 = 23 mm (from memory): 2 atan(43.27 / 46) = 86.5 deg"}
      image: {status: estimated, note: "12 MP 4:3, 4032 x 3024 (from memory)"}

design:
  # Chosen by optimize (2026-12-13):
  #   python -m adapter optimize phones/apple_iphone_13.yaml --out /tmp/opt --min-gap-mm 16
  # its #1: d_min 1.939 m (outer rays), baseline 78.1 mm, common FOV 61.7 %.
  # --min-gap-mm 16 is the smallest near-edge gap (of 0-8, 10, 12 ... mm) whose #1 builds:
  # at smaller gaps there is no room for the phone clamp (both plates cut back by the corner), or the keep-out notches on both edges cut the back plate loose. (Without the gap the optimizer's best, 1.777 m, does not build.)
  mirror:
    side_mm: 50
    angle_deg: 48.9
    distance_mm: 37.4
