extends: _good.yaml
phone:
  body:
    height_mm: [150, 160]
