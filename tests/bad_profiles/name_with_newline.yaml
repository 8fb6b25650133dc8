extends: _good.yaml
phone:
  name: "x\nimage_width_1: 1"
