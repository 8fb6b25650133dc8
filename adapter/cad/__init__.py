"""Printable parts of the adapter (build123d), their checks and their exports.

Data flow: `ResolvedDesign` -> `adapter.sizing.parts.resolve_dims` (every derived size,
once; ProfileError when a size cannot be met) -> builders (`cradle`, `arm`, `phone_dummy`;
each reads only its dims) ->
`assembly` (placements: `part2phone` for any slider offset, `part2print` on the bed) ->
`validity` (mesh checks, interference) -> `export` (STL, 3MF, STEP), the stages in
`stages`; `adapter.build` runs them with the design gate (`adapter.gate`) in between.
`coupon` cuts a test-fit print from the real parts. The mirror's reflecting plane is a
RigidJoint "reflecting_plane" on each arm (`arm.reflecting_plane_pose`).

Only the CAD code paths import these modules; `analyze`, `--help` and profile validation never
import build123d.
"""
