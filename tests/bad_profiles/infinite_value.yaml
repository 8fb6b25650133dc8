extends: _good.yaml
phone:
  body:
    width_mm: .inf
