extends: _good.yaml
design:
  mirror: {side_mm: 40, angle_deg: 60, distance_mm: 18}
cameras:
  back:
    bump: {height_mm: 2.5}
