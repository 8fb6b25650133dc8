extends: _good.yaml
phone:
  body:
    width_mm: 1.0e9
