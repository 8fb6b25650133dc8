extends: _good.yaml
design:
  mirror:
    angle_deg: 50
    angle_deg: 60
