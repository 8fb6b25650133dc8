extends: _good.yaml
cameras:
  back:
    image: {width_px: 4000.5}
