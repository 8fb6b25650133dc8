extends: _good.yaml
phone:
  keep_out:
    - {name: power button, side: right, start_mm: 40, length_mm: 20, colour: red, provenance: {status: measured, note: calipers}}
