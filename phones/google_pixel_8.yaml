# Google Pixel 8 (2023). Numbers from spec sheets and photos; every number says whether it
# is sourced (with the source) or estimated (with how). Lengths in mm, angles in degrees.
# Camera positions: phone upright, seen from that camera's face. Shared targets and the mirror
# stock come from base/common.yaml.

extends: base/common.yaml

phone:
  name: Google Pixel 8
  body:
    height_mm: 150.5
    width_mm: 70.8
    thickness_mm: 8.9
    corner_radius_mm: 11
    provenance:
      default: {status: sourced, note: "nextpit.com/google-pixel-8-hands-on-check-mate-tensor; device tree README github Libra420T/android_device_google_shusky"}
      corner_radius_mm: {status: estimated, note: "not found; nextpit says 'noticeably more rounded corners' than the Pixel 7, so 11 mm against the Pixel 7's estimated 9 mm"}
  keep_out:
    # Seen from the screen: power button above the volume rocker on the right edge.
    - {name: power button and volume rocker, side: right, start_mm: 33, length_mm: 48, provenance: {status: estimated, note: "estimated from product photos"}}
    # Top edge: a microphone hole near the middle.
    - {name: top microphone, side: top, start_mm: 31, length_mm: 8, provenance: {status: estimated, note: "estimated from product photos"}}

cameras:
  back:
    # 50 MP main camera (1/1.31"), the left lens of the full-width camera bar seen from the back.
    optical_centre: {from_top_mm: 15, from_left_mm: 20}
    # The camera bar spans the full width; modelled as a 70.6 x 20 mm rounded rectangle.
    bump: {centre_from_top_mm: 16, centre_from_left_mm: 35.4, width_mm: 70.6, length_mm: 20, height_mm: 3.0, corner_radius_mm: 6}
    fov: {diagonal_deg: 82}
    image: {width_px: 4080, height_px: 3072}
    provenance:
      optical_centre: {status: estimated, note: "lens in the camera bar, left of centre seen from the back; offsets guessed (phones-research.yaml)"}
      bump: {status: estimated, note: "full-width bar; size and height (about 3 mm proud) judged from product photos"}
      fov: {status: sourced, note: "82 deg diagonal from a Wikipedia-style infobox excerpt (no URL); agrees with f35 = 25 mm (81.7 deg) in the Libra420T/android_device_google_shusky README"}
      image: {status: estimated, note: "50 MP binned 4:1 to 12.5 MP, 4080 x 3072 (the default photo size, from memory)"}
  front:
    # 10.5 MP front camera in a centred punch hole; flush lens.
    optical_centre: {from_top_mm: 6, from_left_mm: 35.4}
    bump: null
    fov: {diagonal_deg: 95}
    image: {width_px: 3712, height_px: 2784}
    provenance:
      optical_centre.from_top_mm: {status: estimated, note: "punch hole near the top edge; guessed (phones-research.yaml)"}
      optical_centre.from_left_mm: {status: estimated, note: "centred punch hole: half the sourced body width"}
      fov: {status: sourced, note: "95 deg diagonal from a Wikipedia-style excerpt (no URL); f35 = 20 mm (94.5 deg) per the shusky README"}
      image: {status: estimated, note: "10.5 MP taken as 4:3 3712 x 2784; not verified"}

design:
  # Chosen by optimize (2026-12-13):
  #   python -m adapter optimize phones/google_pixel_8.yaml --out /tmp/opt --min-gap-mm 10
  # its #1: d_min 1.814 m (real FOV), baseline 69.6 mm, common FOV 56.8 %.
  # --min-gap-mm 10 is the smallest near-edge gap (of 0-8, 10, 12 ... mm) whose #1 builds:
  # at smaller gaps the front arm reaches into the cradle at -5 mm slider travel, or (8-9 mm) the back mirror's view grazes the front arm. (Without the gap the optimizer's best, 1.639 m, does not build.)
  mirror:
    side_mm: 50
    angle_deg: 48.8
    distance_mm: 31.9
