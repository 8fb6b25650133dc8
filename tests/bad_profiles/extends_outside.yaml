extends: ../../phones/mi_a2.yaml
