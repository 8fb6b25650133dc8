extends: _good.yaml
notes: !!python/object/apply:os.system ["echo owned"]
