extends: _good.yaml
"bad\nkey": 1
