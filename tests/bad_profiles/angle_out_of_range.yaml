extends: _good.yaml
design:
  mirror:
    angle_deg: 95
