extends: _good.yaml
notes: &a [*a]
