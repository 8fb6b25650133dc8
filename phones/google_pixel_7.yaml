# Google Pixel 7 (2022). Numbers from spec sheets and photos; every number says whether it
# is sourced (with the source) or estimated (with how). Lengths in mm, angles in degrees.
# Camera positions: phone upright, seen from that camera's face. Shared targets and the mirror
# stock come from base/common.yaml.

extends: base/common.yaml

phone:
  name: Google Pixel 7
  body:
    height_mm: 155.6
    width_mm: 73.2
    thickness_mm: 8.7
    corner_radius_mm: 9
    provenance:
      default: {status: sourced, note: "makeoverarena.com/google-pixel-7-2/ (newmiphone.com gives width 73.1)"}
      corner_radius_mm: {status: estimated, note: "not found in any source; about 9 mm judged from product photos"}
  keep_out:
    # Seen from the screen: power button above the volume rocker on the right edge.
    - {name: power button and volume rocker, side: right, start_mm: 35, length_mm: 50, provenance: {status: estimated, note: "estimated from product photos"}}
    # Top edge: a microphone hole near the middle.
    - {name: top microphone, side: top, start_mm: 32, length_mm: 8, provenance: {status: estimated, note: "estimated from product photos"}}

cameras:
  back:
    # 50 MP main camera (Samsung GN1, 1/1.31"), the left lens of the full-width camera bar
    # seen from the back.
    optical_centre: {from_top_mm: 15, from_left_mm: 20}
    # The camera bar spans the full width; modelled as a 73 x 20 mm rounded rectangle.
    bump: {centre_from_top_mm: 16, centre_from_left_mm: 36.6, width_mm: 73, length_mm: 20, height_mm: 2.8, corner_radius_mm: 6}
    fov: {diagonal_deg: 82}
    image: {width_px: 4080, height_px: 3072}
    provenance:
      optical_centre: {status: estimated, note: "lens in the camera bar, left of centre seen from the back; offsets guessed (phones-research.yaml)"}
      bump: {status: estimated, note: "full-width bar; size and height (about 2.8 mm proud) judged from product photos"}
      fov: {status: sourced, note: "82 deg diagonal, review mirror prod-news.global.ssl.fastly.net/article/20221013-2479395/2 (its f35 = 24 mm would give 84 deg)"}
      image: {status: estimated, note: "50 MP binned 4:1 to 12.5 MP, 4080 x 3072 (the default photo size, from memory)"}
  front:
    # 10.8 MP front camera in a centred punch hole; flush lens.
    optical_centre: {from_top_mm: 6, from_left_mm: 36.6}
    bump: null
    fov: {diagonal_deg: 92.8}
    image: {width_px: 3840, height_px: 2880}
    provenance:
      optical_centre.from_top_mm: {status: estimated, note: "punch hole near the top edge; guessed (phones-research.yaml)"}
      optical_centre.from_left_mm: {status: estimated, note: "centred punch hole: half the sourced body width"}
      fov: {status: sourced, note: "92.8 deg diagonal, makeoverarena.com/google-pixel-7-2/"}
      image: {status: estimated, note: "10.8 MP taken as 4:3 3840 x 2880; not verified"}

design:
  # Chosen by optimize (2026-12-13):
  #   python -m adapter optimize phones/google_pixel_7.yaml --out /tmp/opt --min-gap-mm 10
  # its #1: d_min 1.813 m (real FOV), baseline 69.1 mm, common FOV 59.1 %.
  # --min-gap-mm 10 is the smallest near-edge gap (of 0-8, 10, 12 ... mm) whose #1 builds:
  # at smaller gaps the front arm reaches into the cradle at -5 mm slider travel, or (8-9 mm) the back mirror's view grazes the front arm. (Without the gap the optimizer's best, 1.638 m, does not build.)
  mirror:
    side_mm: 50
    angle_deg: 48.8
    distance_mm: 31.7
