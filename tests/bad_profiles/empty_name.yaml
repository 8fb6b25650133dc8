extends: _good.yaml
phone:
  name: ""
