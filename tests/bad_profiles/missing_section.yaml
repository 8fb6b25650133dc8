phone:
  name: Half a phone
  body: {height_mm: 150, width_mm: 72, thickness_mm: 8, corner_radius_mm: 8, provenance: {default: {status: measured, note: calipers}}}
  keep_out: []
