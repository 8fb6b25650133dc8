extends: no_such_profile.yaml
