extends: _good.yaml
notes: "red \e[31m text"
