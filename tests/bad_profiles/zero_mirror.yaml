extends: _good.yaml
design:
  mirror:
    side_mm: 0
