extends: _good.yaml
cameras:
  back:
    fov: {diagonal_deg: 80}
