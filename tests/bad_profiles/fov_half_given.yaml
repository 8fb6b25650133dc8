extends: _good.yaml
cameras:
  front:
    fov: {diagonal_deg: null, horizontal_deg: 70}
