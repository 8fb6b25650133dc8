extends: _good.yaml
design:
  mirror:
    angle_deg: yes
