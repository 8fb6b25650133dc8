"""Part builders, assembly, checks and exports (build123d). Import only from CAD code paths:
`analyze`, `--help` and profile validation never import this package's submodules that pull
in build123d (`dims` alone is pure arithmetic)."""
