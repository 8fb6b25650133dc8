extends: _good.yaml
phone:
  body:
    provenance:
      depth_mm: {status: measured, note: calipers}
