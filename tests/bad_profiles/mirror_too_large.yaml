extends: _good.yaml
design:
  mirror: {side_mm: 60, angle_deg: 75, distance_mm: 20}
