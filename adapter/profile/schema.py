"""The phone profile: the root of the schema. `python -m adapter schema` prints it as JSON
Schema. See `schema_phone` and `schema_design` for the groups."""

from __future__ import annotations

from pydantic import Field

from adapter.profile.fields import Strict, choice
from adapter.profile.schema_design import Design, Printer, Targets
from adapter.profile.schema_phone import Cameras, Phone
from adapter.profile.schema_search import Search


class Profile(Strict):
    """One phone with its adapter design, the user's targets and the printer.

    A profile file may also say `extends: other.yaml` (a path relative to it, inside the same
    folder tree) to start from another profile; that key is resolved before validation.
    """

    phone: Phone = Field(description="the phone's name, body and keep-out zones")
    cameras: Cameras = Field(description="the front and back cameras")
    design: Design = Field(description="the adapter's mirrors, slider, fits and fasteners")
    targets: Targets = Field(description="what the stereo pair must achieve")
    printer: Printer = choice("The printer.", default=Printer(), reason="see each field's reason.")
    search: Search = choice(
        "What `optimize` searches.", default=Search(), reason="see each field's reason."
    )
    notes: str = Field(
        "",
        description="Free text about the profile (kept in the report).",
        json_schema_extra={"default_reason": "nothing to say by default."},
    )


def profile_json_schema() -> dict:
    """The JSON Schema of a profile file (with `extends` added)."""
    schema = Profile.model_json_schema()
    schema["properties"]["extends"] = {
        "type": "string",
        "description": "Another profile to start from, relative to this file and inside the "
        "same folder tree; this file's values override it.",
    }
    return schema
