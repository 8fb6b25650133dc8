extends: _good.yaml
design:
  mirror: {kind: silver}
