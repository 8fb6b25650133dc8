extends: _good.yaml
cameras:
  back:
    optical_centre: {from_top_mm: 170}
