"""Field helpers that make every schema entry carry its unit, range, description and, for a
default, the reason for it.

Units live in field names (`_mm`, `_deg`, `_m`, `_px`, `_pct`); `quantity` refuses a default
without a reason so that no default is hidden.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field
from pydantic.json_schema import JsonDict
from pydantic_core import PydanticUndefined

UNIT_SUFFIXES = ("_mm", "_deg", "_m", "_px", "_pct", "_g_cm3", "_g")


class Strict(BaseModel):
    """Base of every profile model: unknown keys rejected, no type coercion (a string is not a
    number), no NaN or infinity, immutable after validation."""

    model_config = ConfigDict(
        extra="forbid", strict=True, allow_inf_nan=False, frozen=True, validate_default=True
    )


def quantity(
    description: str,
    *,
    ge: float | None = None,
    gt: float | None = None,
    le: float | None = None,
    lt: float | None = None,
    default: Any = PydanticUndefined,
    reason: str | None = None,
) -> Any:
    """A numeric field with a range. A default needs a `reason`, shown in the JSON Schema."""
    return choice(description, default=default, reason=reason, ge=ge, gt=gt, le=le, lt=lt)


def choice(
    description: str,
    *,
    default: Any = PydanticUndefined,
    reason: str | None = None,
    **constraints: Any,
) -> Any:
    """Any field; a default needs a `reason`, kept as `default_reason` in the JSON Schema."""
    has_default = default is not PydanticUndefined
    if has_default and not reason:
        raise ValueError(f"default {default!r} for {description!r} has no reason")
    if reason and not has_default:
        raise ValueError(f"reason given without a default for {description!r}")
    extra: JsonDict | None = {"default_reason": reason} if reason else None
    text = description if not reason else f"{description} Default {default!r}: {reason}"
    constraints = {k: v for k, v in constraints.items() if v is not None}
    return Field(default, description=text, json_schema_extra=extra, **constraints)
