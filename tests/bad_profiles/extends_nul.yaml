extends: "_good\0.yaml"
