# Samsung Galaxy S23 (2023). Numbers from spec sheets and photos; every number says whether
# it is sourced (with the source) or estimated (with how). Lengths in mm, angles in degrees.
# Camera positions: phone upright, seen from that camera's face. Shared targets and the mirror
# stock come from base/common.yaml.

extends: base/common.yaml

phone:
  name: Samsung Galaxy S23
  body:
    height_mm: 146.3
    width_mm: 70.9
    thickness_mm: 7.6
    corner_radius_mm: 9
    provenance:
      default: {status: sourced, note: "gtlast.com/samsung-galaxy-s23-full-review-now/; relliw.com/?p=9444"}
      corner_radius_mm: {status: estimated, note: "not found; about 9 mm judged from product photos"}
  keep_out:
    # Seen from the screen: volume rocker above the side key on the right edge.
    - {name: volume rocker and side key, side: right, start_mm: 45, length_mm: 40, provenance: {status: estimated, note: "estimated from product photos"}}
    # Top edge: a microphone hole.
    - {name: top microphone, side: top, start_mm: 45, length_mm: 8, provenance: {status: estimated, note: "estimated from product photos"}}

cameras:
  back:
    # 50 MP wide camera in the vertical three-lens column on the left seen from the back. Each
    # lens has its own raised ring (no island): the bump is the main lens's ring.
    optical_centre: {from_top_mm: 23, from_left_mm: 12}
    bump: {centre_from_top_mm: 23, centre_from_left_mm: 12, width_mm: 10.5, length_mm: 10.5, height_mm: 1.5, corner_radius_mm: 5.25}
    fov: {diagonal_deg: 85}
    image: {width_px: 4080, height_px: 3060}
    provenance:
      optical_centre.from_left_mm: {status: estimated, note: "lens column near the left edge seen from the back; guessed (phones-research.yaml)"}
      optical_centre.from_top_mm: {status: estimated, note: "phones-research.yaml guessed the top lens at 12 mm; from memory the 50 MP wide is the MIDDLE lens (ultra-wide above, telephoto below), about 11 mm lower: 23 mm"}
      bump: {status: estimated, note: "round lens ring about 10.5 mm across and 1.5 mm proud, centred on the lens; judged from photos"}
      fov: {status: estimated, note: "85 deg diagonal, Samsung spec from memory (not found in the store)"}
      image: {status: estimated, note: "50 MP binned 4:1 to 12.5 MP, 4080 x 3060 (from memory)"}
  front:
    # 12 MP front camera in a centred punch hole; flush lens.
    optical_centre: {from_top_mm: 6, from_left_mm: 35.45}
    bump: null
    fov: {diagonal_deg: 80}
    image: {width_px: 3968, height_px: 2976}
    provenance:
      optical_centre.from_top_mm: {status: estimated, note: "punch hole near the top edge; guessed (phones-research.yaml)"}
      optical_centre.from_left_mm: {status: estimated, note: "centred punch hole: half the sourced body width"}
      fov: {status: estimated, note: "80 deg diagonal, Samsung spec from memory (not found in the store)"}
      image: {status: estimated, note: "12 MP 4:3, 3968 x 2976 (from memory)"}

design:
  # Chosen by optimize (2026-12-13):
  #   python -m adapter optimize phones/samsung_galaxy_s23.yaml --out /tmp/opt --min-gap-mm 18
  # its #1: d_min 1.958 m (outer rays), baseline 80.6 mm, common FOV 62.7 %.
  # --min-gap-mm 18 is the smallest near-edge gap whose #1 builds and passes the design gate:
  # at smaller gaps the front arm reaches into the cradle at -5 mm slider travel, or (10-17 mm)
  # the back mirror's view grazes the cradle at -5 mm (the gate's occlusion check). Without
  # the gap the optimizer's best, 1.788 m, does not build.
  mirror:
    side_mm: 50
    angle_deg: 49
    distance_mm: 38.4
