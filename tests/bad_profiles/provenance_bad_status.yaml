extends: _good.yaml
phone:
  body:
    provenance:
      default: {status: guessed, note: photos}
