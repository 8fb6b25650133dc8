"""The sizing stage: every derived size of the printed parts, computed once from the resolved
design, before any CAD import.

Pure arithmetic (no build123d): `adapter.sizing.parts.resolve_dims` turns a `ResolvedDesign`
into `PartDims` (or raises `ProfileError` naming the profile value to change); the part
builders in `adapter.cad` only turn these sizes into solids. `optimize` calls the same rules.
"""
