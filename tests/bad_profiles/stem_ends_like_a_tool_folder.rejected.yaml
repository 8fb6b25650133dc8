extends: _good.yaml
