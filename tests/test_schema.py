"""The schema's own rules: units in every numeric name, a reason for every default, a
description for every field, and a JSON Schema that describes the real loader."""

from __future__ import annotations

import types
import typing

import pytest
from pydantic import BaseModel

from adapter.profile.fields import UNIT_SUFFIXES
from adapter.profile.schema import Profile, profile_json_schema


def _models(model: type[BaseModel], seen=None):
    seen = seen if seen is not None else set()
    if model in seen:
        return seen
    seen.add(model)
    for field in model.model_fields.values():
        for arg in _flatten(field.annotation):
            if isinstance(arg, type) and issubclass(arg, BaseModel):
                _models(arg, seen)
    return seen


def _flatten(annotation):
    args = typing.get_args(annotation)
    if typing.get_origin(annotation) in (typing.Union, types.UnionType, list, dict):
        return [a for arg in args for a in _flatten(arg)]
    return [annotation]


def _is_number(annotation) -> bool:
    return any(a in (int, float) for a in _flatten(annotation))


def test_every_number_has_a_unit_in_its_name():
    offenders = [
        f"{m.__name__}.{name}"
        for m in _models(Profile)
        for name, f in m.model_fields.items()
        if _is_number(f.annotation) and not name.endswith(UNIT_SUFFIXES)
    ]
    assert not offenders


def test_every_field_is_described_and_every_default_has_a_reason():
    undocumented, unreasoned = [], []
    for model in _models(Profile):
        for name, field in model.model_fields.items():
            if not field.description:
                undocumented.append(f"{model.__name__}.{name}")
            if not field.is_required():
                extra = field.json_schema_extra or {}
                if not extra.get("default_reason"):
                    unreasoned.append(f"{model.__name__}.{name}")
    assert not undocumented
    assert not unreasoned


def test_every_number_has_a_range():
    unbounded = []
    for model in _models(Profile):
        for name, field in model.model_fields.items():
            if _is_number(field.annotation):
                kinds = {type(m).__name__ for m in field.metadata}
                if not ({"Ge", "Gt"} & kinds and {"Le", "Lt"} & kinds):
                    unbounded.append(f"{model.__name__}.{name}")
    assert not unbounded


def test_json_schema_forbids_unknown_keys_and_has_extends():
    schema = profile_json_schema()
    assert schema["additionalProperties"] is False
    assert "extends" in schema["properties"]
    mirror = schema["$defs"]["Mirror"]
    assert mirror["additionalProperties"] is False
    assert mirror["properties"]["angle_deg"]["minimum"] == 30
    assert mirror["properties"]["angle_deg"]["maximum"] == 75


def test_ranges_are_read_from_the_schema_not_copied():
    from adapter.design_search import ANGLE_RANGE_DEG, DISTANCE_RANGE_MM, SIDE_LIMITS_MM
    from adapter.profile.ranges import schema_range
    from adapter.profile.schema_design import Mirror

    side = Mirror.model_json_schema()["properties"]["side_mm"]
    assert schema_range("design.mirror.side_mm") == (side["minimum"], side["maximum"])
    assert schema_range("design.mirror.side_mm") == SIDE_LIMITS_MM
    assert ANGLE_RANGE_DEG == schema_range("design.mirror.angle_deg") == (30, 75)
    assert schema_range("design.mirror.distance_mm") == DISTANCE_RANGE_MM
    with pytest.raises(KeyError):
        schema_range("design.mirror.colour")
    with pytest.raises(ValueError):
        schema_range("design.mirror.kind")  # a choice, not a number with a range
