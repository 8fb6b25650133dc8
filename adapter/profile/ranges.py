"""A field's range read from the schema: the one place a range lives (`Field(ge=..., le=...)` in
`adapter.profile.schema*`). Code that needs a range (the optimizer's search space, its
`--sizes` check) asks here instead of copying the numbers."""

from __future__ import annotations

import annotated_types

from adapter.profile.messages import field_at
from adapter.profile.schema import Profile


def schema_range(dotted: str) -> tuple[float, float]:
    """(lowest, highest) value the profile schema allows at the YAML path `dotted` (for example
    'design.mirror.side_mm'), bounds included or not as the schema says. Raises KeyError for
    a path that is not a field, ValueError for a field without both bounds."""
    info = field_at(Profile, tuple(dotted.split(".")))
    if info is None:
        raise KeyError(f"{dotted} is not a field of the profile schema")
    lo = hi = None
    for meta in info.metadata:
        if isinstance(meta, annotated_types.Ge):
            lo = float(meta.ge)  # type: ignore[arg-type]
        elif isinstance(meta, annotated_types.Gt):
            lo = float(meta.gt)  # type: ignore[arg-type]
        elif isinstance(meta, annotated_types.Le):
            hi = float(meta.le)  # type: ignore[arg-type]
        elif isinstance(meta, annotated_types.Lt):
            hi = float(meta.lt)  # type: ignore[arg-type]
    if lo is None or hi is None:
        raise ValueError(f"{dotted} has no range in the profile schema")
    return lo, hi
