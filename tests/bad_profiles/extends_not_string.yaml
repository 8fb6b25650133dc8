extends: 42
