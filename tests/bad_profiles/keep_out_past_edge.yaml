extends: _good.yaml
phone:
  keep_out:
    - {name: volume rocker, side: left, start_mm: 120, length_mm: 40, provenance: {status: measured, note: calipers}}
