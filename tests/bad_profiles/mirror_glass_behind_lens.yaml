extends: _good.yaml
design:
  mirror: {side_mm: 40, angle_deg: 60, distance_mm: 18, kind: back_surface, thickness_mm: 6}
