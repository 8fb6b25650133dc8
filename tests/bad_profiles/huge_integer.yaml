extends: _good.yaml
cameras:
  back:
    image: {width_px: 100000000000000000000000000000}
