# A minimal valid profile that the bad cases beside it extend (not a real phone).
phone:
  name: Test phone
  body:
    height_mm: 150
    width_mm: 72
    thickness_mm: 8
    corner_radius_mm: 8
    provenance:
      default: {status: measured, note: "test data"}
  keep_out:
    - {name: power button, side: right, start_mm: 40, length_mm: 20, provenance: {status: measured, note: calipers}}
cameras:
  back:
    optical_centre: {from_top_mm: 12, from_left_mm: 12}
    bump: {centre_from_top_mm: 12, centre_from_left_mm: 12, width_mm: 12, length_mm: 12, height_mm: 1, corner_radius_mm: 3}
    fov: {horizontal_deg: 70, vertical_deg: 55}
    image: {width_px: 4000, height_px: 3000}
    provenance:
      default: {status: estimated, note: "test data"}
  front:
    optical_centre: {from_top_mm: 6, from_left_mm: 36}
    bump: null
    fov: {diagonal_deg: 80}
    image: {width_px: 4000, height_px: 3000}
    provenance:
      default: {status: estimated, note: "test data"}
design:
  mirror: {side_mm: 30, thickness_mm: 2, kind: first_surface, angle_deg: 55, distance_mm: 25}
targets:
  subject_height_m: 1.8
  max_d_min_m: 4.0
  min_common_fov_pct: 20
  min_baseline_mm: 30
