extends: _good.yaml
phone:
  keep_out: {name: button}
