"""Stiffness of the adapter: a voxel finite-element model of the load path from the phone to
each mirror (`adapter.structure.voxels` meshes the parts, `adapter.structure.fem` assembles and
solves, `adapter.structure.model` loads and reads back the mirror tilts). No build123d here."""
