"""Shared basics of the dimension modules: overlaps, tessellation tolerances, the error."""

from __future__ import annotations

from adapter.design import ResolvedDesign
from adapter.errors import ProfileError

CUTTER_OVERLAP_MM = 0.05
"""Cutters and added bodies overlap the body they modify by this much: coincident faces break
OCCT and manifold booleans (fabrication notes)."""
CHORD_TOLERANCE_MM = 0.02
"""Largest distance between a curved face and its triangles: a tenth of a 0.2 mm layer, far
below what FDM can print, and 10-50x fewer triangles than the library's micrometre default."""
ELEPHANT_FOOT_CHAMFER_MM = 0.45
"""45 deg chamfer on the bed-side edge of every fit that touches the bed as printed (the arms'
carriage channel and web slot): the first layers, squashed onto the bed, bulge 0.2-0.4 mm into
an opening and would bind the rail at the channel's mouth (fabrication notes: 0.4-0.5 mm)."""
ANGULAR_TOLERANCE_RAD = 0.25
"""Largest angle between neighbouring facets on a curve (about 25 segments per circle)."""


def fail(design: ResolvedDesign, path: str, rule: str) -> ProfileError:
    """A ProfileError about `path` of the design's profile, naming the file that set it."""
    return ProfileError.single(design.origin_of(path), path, rule)
