extends: _good.yaml
camera:
  front: {}
