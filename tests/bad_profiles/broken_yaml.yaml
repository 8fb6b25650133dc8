extends: _good.yaml
design:
  mirror: {angle_deg: 50, distance_mm: 25
