"""Turn pydantic's validation errors into one-line problems a user can act on:
the file, the YAML path, the value and the rule."""

from __future__ import annotations

import types
import typing
from typing import Any

import annotated_types
from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo

from adapter.errors import Problem, format_value

_TYPE_RULES = {
    "float_type": "must be a number",
    "float_parsing": "must be a number",
    "int_type": "must be a whole number",
    "int_from_float": "must be a whole number",
    "int_parsing": "must be a whole number",
    "string_type": "must be a string",
    "bool_type": "must be true or false",
    "model_type": "must be a mapping of keys to values",
    "model_attributes_type": "must be a mapping of keys to values",
    "dict_type": "must be a mapping of keys to values",
    "list_type": "must be a list",
    "finite_number": "must be a finite number (not NaN or infinity)",
}


def _strip_optional(annotation: object) -> object:
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        return args[0] if len(args) == 1 else annotation
    return annotation


def field_at(root: type[BaseModel], loc: tuple) -> FieldInfo | None:
    """The FieldInfo at a pydantic error location (None inside lists, dicts or unknown keys)."""
    current: object = root
    info: FieldInfo | None = None
    for part in loc:
        current = _strip_optional(current)
        if isinstance(part, int):
            args = typing.get_args(current)
            current = args[-1] if args else None
            info = None
            continue
        if isinstance(current, type) and issubclass(current, BaseModel):
            if part not in current.model_fields:
                return None
            info = current.model_fields[part]
            current = info.annotation
            continue
        if typing.get_origin(current) is dict:
            current = typing.get_args(current)[1]
            info = None
            continue
        return None
    return info


def model_at(root: type[BaseModel], loc: tuple) -> type[BaseModel] | None:
    """The model whose keys are allowed at `loc` (through lists and dict values), or None."""
    current: object = root
    for part in loc:
        current = _strip_optional(current)
        if isinstance(part, int) or typing.get_origin(current) is dict:
            args = typing.get_args(current)
            current = args[-1] if args else None
        elif isinstance(current, type) and issubclass(current, BaseModel):
            if part not in current.model_fields:
                return None
            current = current.model_fields[part].annotation
        else:
            return None
    current = _strip_optional(current)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _number(x: Any) -> str:
    """A constraint's bound (annotated_types types it only as comparable) as text."""
    return format_value(float(x))


def range_rule(info: FieldInfo | None) -> str:
    """'must be between 30 and 75' (or the one-sided form) from a field's constraints."""
    lo: Any = None  # annotated_types types each bound only as comparable
    hi: Any = None
    lo_open = hi_open = False
    for meta in info.metadata if info else ():
        if isinstance(meta, annotated_types.Ge):
            lo = meta.ge
        elif isinstance(meta, annotated_types.Gt):
            lo, lo_open = meta.gt, True
        elif isinstance(meta, annotated_types.Le):
            hi = meta.le
        elif isinstance(meta, annotated_types.Lt):
            hi, hi_open = meta.lt, True
    if lo is not None and hi is not None:
        if not lo_open and not hi_open:
            return f"must be between {_number(lo)} and {_number(hi)}"
        lo_text = f"more than {_number(lo)}" if lo_open else f"at least {_number(lo)}"
        hi_text = f"less than {_number(hi)}" if hi_open else f"at most {_number(hi)}"
        return f"must be {lo_text} and {hi_text}"
    if lo is not None:
        return f"must be more than {_number(lo)}" if lo_open else f"must be at least {_number(lo)}"
    if hi is not None:
        return f"must be less than {_number(hi)}" if hi_open else f"must be at most {_number(hi)}"
    return "is out of range"


def dotted(loc: tuple) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def problems_from(
    error: ValidationError, root: type[BaseModel], origin_of: typing.Callable[[str], str]
) -> list[Problem]:
    """One Problem per pydantic error; `origin_of(path)` names the file that set that path."""
    problems = []
    for err in error.errors(include_url=False):
        loc = tuple(err["loc"])
        path = dotted(loc)
        kind = err["type"]
        value = err.get("input")
        info = field_at(root, loc)
        has_value = True
        if kind == "missing":
            what = f" ({info.description})" if info and info.description else ""
            rule, has_value = f"required key missing{what}", False
        elif kind == "extra_forbidden":
            model = model_at(root, loc[:-1])
            allowed = ", ".join(model.model_fields) if model is not None else ""
            rule, has_value = f"unknown key (allowed here: {allowed})", False
        elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
            rule = range_rule(info)
        elif kind == "literal_error":
            rule = f"must be one of {err['ctx']['expected']}"
        elif kind in ("string_too_short",):
            rule = "must not be empty"
        elif kind == "string_too_long":
            rule = f"must be at most {err['ctx']['max_length']} characters"
        elif kind == "value_error":
            rule, has_value = str(err["ctx"]["error"]), False
        elif kind in _TYPE_RULES:
            rule = _TYPE_RULES[kind]
            if isinstance(value, dict | list):
                kind_name = "a mapping" if isinstance(value, dict) else "a list"
                rule = f"{rule}, not {kind_name}"
                has_value = False
        else:
            rule = err["msg"]
        problems.append(Problem(origin_of(path), path, rule, value, has_value))
    return problems
