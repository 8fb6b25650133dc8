extends: _good.yaml
phone:
  body:
    corner_radius_mm: 38
