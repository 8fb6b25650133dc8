extends: _good.yaml
phone:
  body:
    provenance:
      default: {status: measured, note: calipers, by: me}
