# Apple iPhone 15 (2023). Numbers from spec sheets and photos; every number says whether it
# is sourced (with the source) or estimated (with how). Lengths in mm, angles in degrees.
# Camera positions: phone upright, seen from that camera's face. Shared targets and the mirror
# stock come from base/common.yaml.

extends: base/common.yaml

phone:
  name: Apple iPhone 15
  body:
    height_mm: 147.6
    width_mm: 71.6
    thickness_mm: 7.8
    corner_radius_mm: 11
    provenance:
      default: {status: sourced, note: "appledevice.in/iphone-15-full-specification/"}
      corner_radius_mm: {status: estimated, note: "not found; the iPhone 15's edges are rounder than the iPhone 13's (estimated 10 mm), so 11 mm"}
  keep_out:
    # The iPhone 15
    # keeps the ring/silent switch; the Pro models have an Action button instead).
    # Seen from the screen: switch and volume buttons on the left edge, side button on the right.
    - {name: ring/silent switch and volume buttons, side: left, start_mm: 24, length_mm: 42, provenance: {status: estimated, note: "estimated from product photos"}}
    - {name: side button, side: right, start_mm: 34, length_mm: 22, provenance: {status: estimated, note: "estimated from product photos"}}

cameras:
  back:
    # 48 MP main camera: the lower-right lens of the diagonal pair in the top-left island seen
    # from the back (the iPhone 13/14 layout).
    optical_centre: {from_top_mm: 24, from_left_mm: 24}
    bump: {centre_from_top_mm: 19, centre_from_left_mm: 19, width_mm: 30, length_mm: 30, height_mm: 2.7, corner_radius_mm: 7.5}
    fov: {diagonal_deg: 79.5}
    image: {width_px: 4032, height_px: 3024}
    provenance:
      optical_centre: {status: estimated, note: "diagonal layout like the iPhone 13/14; guessed from the iPhone 13's sourced 24.24 mm (phones-research.yaml)"}
      bump: {status: estimated, note: "island about 30 mm square, 4 mm from the edges, about 2.7 mm proud with the lens rings; judged from photos"}
      fov: {status: estimated, note: "from f35 = 26 mm (Apple spec, not in the store): 2 atan(43.27 / 52) = 79.5 deg"}
      image: {status: estimated, note: "48 MP sensor; 12 MP 4:3 4032 x 3024 output assumed (it can also save 24 and 48 MP)"}
  front:
    # 12 MP TrueDepth camera at the right end of the Dynamic Island seen from the screen; flush.
    optical_centre: {from_top_mm: 5, from_left_mm: 43.2}
    bump: null
    fov: {diagonal_deg: 86.5}
    image: {width_px: 4032, height_px: 3024}
    provenance:
      optical_centre.from_top_mm: {status: estimated, note: "Dynamic Island, guessed (phones-research.yaml)"}
      optical_centre.from_left_mm: {status: estimated, note: "lens at the right end of the about 21 mm wide Dynamic Island: half the width + 7.4 mm; from memory"}
      fov: {status: estimated, note: "from f35 = 23 mm (from memory): 2 atan(43.27 / 46) = 86.5 deg"}
      image: {status: estimated, note: "12 MP 4:3, 4032 x 3024 (from memory)"}

design:
  # Chosen by optimize (2026-12-13):
  #   python -m adapter optimize phones/apple_iphone_15.yaml --out /tmp/opt --min-gap-mm 16
  # its #1: d_min 1.943 m (outer rays), baseline 78.0 mm, common FOV 61.6 %.
  # --min-gap-mm 16 is the smallest near-edge gap (of 0-8, 10, 12 ... mm) whose #1 builds:
  # at smaller gaps there is no room for the phone clamp (both plates cut back by the corner), or the keep-out notches on both edges cut the back plate loose. (Without the gap the optimizer's best, 1.764 m, does not build.)
  mirror:
    side_mm: 50
    angle_deg: 48.9
    distance_mm: 37.6
