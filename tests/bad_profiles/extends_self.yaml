extends: extends_self.yaml
notes: loops
