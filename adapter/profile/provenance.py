"""Where each number of a phone came from: sourced (a citable document), measured (calipers,
photos of a ruler) or estimated (a guess, with how it was made).

A group of numbers (the body, each camera) carries a `provenance` mapping whose keys are the
group's dotted field names, plus an optional `default` for the rest. Every number must be
covered: a profile never hides how trustworthy its inputs are.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field, model_validator

from adapter.profile.fields import Strict

DEFAULT_KEY = "default"


class Provenance(Strict):
    """The status of one number and its source or method."""

    status: Literal["sourced", "measured", "estimated"] = Field(
        description="sourced: from a citable document; measured: by you, with a tool; "
        "estimated: a guess."
    )
    note: str = Field(
        min_length=1,
        description="Where it came from (a document, a URL) or how it was measured or guessed.",
    )


def numeric_leaves(model: BaseModel, prefix: str = "") -> list[str]:
    """Dotted names of every number given in `model`, nested models included, `provenance`
    excluded. Fields left at None are not numbers and are not listed."""
    names: list[str] = []
    for name in type(model).model_fields:
        if name == "provenance":
            continue
        value = getattr(model, name)
        dotted = f"{prefix}{name}"
        if isinstance(value, BaseModel):
            names.extend(numeric_leaves(value, dotted + "."))
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            names.append(dotted)
    return names


class Sourced(Strict):
    """A group of numbers with a provenance entry for each (see module docstring)."""

    provenance: dict[str, Provenance] = Field(
        description="Status and source of each number in this group, keyed by its dotted field "
        "name (for example 'optical_centre.from_top_mm'); 'default' covers the rest."
    )

    @model_validator(mode="after")
    def _every_number_has_provenance(self) -> Sourced:
        leaves = numeric_leaves(self)
        groups = {leaf.rsplit(".", 1)[0] for leaf in leaves if "." in leaf}
        allowed = set(leaves) | groups | {DEFAULT_KEY}
        unknown = sorted(set(self.provenance) - allowed)
        if unknown:
            raise ValueError(
                f"provenance names {', '.join(unknown)}, which is not a number of "
                f"this group (numbers: {', '.join(leaves)})"
            )
        if DEFAULT_KEY not in self.provenance:
            missing = [leaf for leaf in leaves if self.status_entry(leaf) is None]
            if missing:
                raise ValueError(
                    f"no provenance for {', '.join(missing)}: give each one, or a "
                    f"'{DEFAULT_KEY}' entry"
                )
        return self

    def status_entry(self, leaf: str) -> Provenance | None:
        """The entry for one dotted number: its own, its group's, or the default."""
        parts = leaf.split(".")
        for i in range(len(parts), 0, -1):
            entry = self.provenance.get(".".join(parts[:i]))
            if entry is not None:
                return entry
        return self.provenance.get(DEFAULT_KEY)

    def statuses(self) -> dict[str, Provenance]:
        """Every number of the group with its provenance."""
        out = {}
        for leaf in numeric_leaves(self):
            entry = self.status_entry(leaf)
            if entry is None:  # the validator refuses such a group: never for a loaded one
                raise ValueError(f"no provenance for {leaf}")
            out[leaf] = entry
        return out
