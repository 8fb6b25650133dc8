extends: _good.yaml
design:
  mirror:
    colour: silver
