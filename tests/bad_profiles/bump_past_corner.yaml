# A bump whose square footprint fits the body's bounding box but not its rounded corner: it
# would hang in the air past the corner (found as a cradle/phone-dummy interference, issue 12).
extends: _good.yaml
cameras:
  back:
    optical_centre: {from_top_mm: 6, from_left_mm: 6}
    bump: {centre_from_top_mm: 6, centre_from_left_mm: 6, width_mm: 12, length_mm: 12, height_mm: 1, corner_radius_mm: 1}
