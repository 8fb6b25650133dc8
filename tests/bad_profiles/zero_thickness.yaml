extends: _good.yaml
design:
  mirror:
    thickness_mm: 0
