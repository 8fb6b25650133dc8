"""`new-phone NAME`: the template fails validation at every field to fill in, covers every
schema field without a default, becomes a valid profile once filled in, never overwrites and
refuses a NAME that is not a simple file stem. Every file is written under tmp_path."""

from __future__ import annotations

import types
import typing
from pathlib import Path

import pytest
import yaml
from pydantic import BaseModel

from adapter.cli import COMMANDS, main
from adapter.commands.new_phone import LIBRARY_BASE, write_new_phone
from adapter.commands.new_phone_template import render
from adapter.errors import ProfileError
from adapter.profile import load_profile, load_profile_data
from adapter.profile.schema import Profile
from adapter.profile.summary import estimated_pct
from adapter.profile.yaml_strict import read_yaml_text

# The Google Pixel 7, from the project's phone research notes (the numbers a user would type in
# after reading the spec sheets), keyed by the template's YAML path.
_SRC = "makeoverarena.com/google-pixel-7-2/"
PIXEL_7 = {
    "phone.name": "Google Pixel 7 (from the template)",
    "phone.body.height_mm": 155.6,
    "phone.body.width_mm": 73.2,
    "phone.body.thickness_mm": 8.7,
    "phone.body.corner_radius_mm": 9,
    "phone.body.provenance": {
        "default": {"status": "sourced", "note": _SRC},
        "corner_radius_mm": {"status": "estimated", "note": "judged from photos"},
    },
    "phone.keep_out": [
        {
            "name": "power and volume",
            "side": "right",
            "start_mm": 35,
            "length_mm": 50,
            "provenance": {"status": "estimated", "note": "product photos"},
        }
    ],
    "cameras.back.optical_centre.from_top_mm": 15,
    "cameras.back.optical_centre.from_left_mm": 20,
    "cameras.back.bump.centre_from_top_mm": 16,
    "cameras.back.bump.centre_from_left_mm": 36.6,
    "cameras.back.bump.width_mm": 73,
    "cameras.back.bump.length_mm": 20,
    "cameras.back.bump.height_mm": 2.8,
    "cameras.back.bump.corner_radius_mm": 6,
    "cameras.back.fov.diagonal_deg": 82,
    "cameras.back.image.width_px": 4080,
    "cameras.back.image.height_px": 3072,
    "cameras.front.optical_centre.from_top_mm": 6,
    "cameras.front.optical_centre.from_left_mm": 36.6,
    "cameras.front.fov.diagonal_deg": 92.8,
    "cameras.front.image.width_px": 3840,
    "cameras.front.image.height_px": 2880,
}
for _cam in ("back", "front"):
    for _group in ("optical_centre", "bump", "fov", "image"):
        if _cam == "front" and _group == "bump":
            continue  # flush front lens: bump stays null, no provenance entry
        status = "sourced" if _group == "fov" else "estimated"
        PIXEL_7[f"cameras.{_cam}.provenance.{_group}"] = {"status": status, "note": _SRC}


def _set(data: dict, dotted: str, value: object) -> None:
    node = data
    *parents, last = dotted.split(".")
    for part in parents:
        node = node[part]
    assert last in node, f"the template has no {dotted}"
    node[last] = value


def _null_leaves(data: object, prefix: str = "") -> list[str]:
    if isinstance(data, dict):
        return [p for k, v in data.items() for p in _null_leaves(v, f"{prefix}.{k}".lstrip("."))]
    if isinstance(data, list):
        return [p for i, v in enumerate(data) for p in _null_leaves(v, f"{prefix}[{i}]")]
    return [prefix] if data is None else []


def _strip_optional(annotation: object) -> tuple[object, bool]:
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        return (args[0] if len(args) == 1 else annotation), True
    return annotation, False


def required_paths(model: type[BaseModel], prefix: str = "") -> dict[str, bool]:
    """Every schema field with no default, as a dotted path ('[]' for a list item), mapped to
    whether it may be null. Fields with a default are skipped with everything under them."""
    out: dict[str, bool] = {}
    for name, info in model.model_fields.items():
        if not info.is_required():
            continue
        path = f"{prefix}{name}"
        inner, nullable = _strip_optional(info.annotation)
        out[path] = nullable
        if typing.get_origin(inner) is list:
            item = typing.get_args(inner)[0]
            if isinstance(item, type) and issubclass(item, BaseModel):
                out.update(required_paths(item, f"{path}[]."))
        elif isinstance(inner, type) and issubclass(inner, BaseModel):
            out.update(required_paths(inner, f"{path}."))
    return out


def _present(data: object, prefix: str = "") -> dict[str, object]:
    """Every key path in the data (intermediate ones too), with its value; list items as '[]'
    (the first item stands for all)."""
    out: dict[str, object] = {}
    if isinstance(data, dict):
        for key, value in data.items():
            path = f"{prefix}{key}"
            out[path] = value
            if isinstance(value, list) and value:
                out.update(_present(value[0], f"{path}[]."))
            else:
                out.update(_present(value, f"{path}."))
    return out


@pytest.fixture
def lib(tmp_path: Path) -> Path:
    return tmp_path / "my_phones"


def test_new_phone_is_a_registered_command():
    assert "new-phone" in COMMANDS


def test_writes_the_template_and_copies_the_base(lib, capsys):
    assert main(["new-phone", "pixel_test", "--out", str(lib)]) == 0
    target = lib / "pixel_test.yaml"
    assert target.read_text() == render("pixel_test")
    assert (lib / "base" / "common.yaml").read_text() == LIBRARY_BASE.read_text()
    assert str(target) in capsys.readouterr().out


def test_the_next_commands_it_prints_name_the_folder_once_and_the_new_file(lib, capsys):
    import shlex

    from adapter.cli import build_parser
    from adapter.commands.new_phone import next_commands

    # the library's own folder: `phones` alone (it was `phones phones --verbose`)
    assert next_commands(Path("phones/x.yaml"), "phones") == [
        "python -m adapter phones --verbose",
        "python -m adapter analyze phones/x.yaml",
    ]
    assert main(["new-phone", "pixel_next", "--out", str(lib)]) == 0
    printed = [line.strip() for line in capsys.readouterr().out.splitlines()[-2:]]
    assert printed == next_commands(lib / "pixel_next.yaml", str(lib))
    for command in printed:
        args = build_parser().parse_args(shlex.split(command)[3:])
        assert args.command in ("phones", "analyze")
    assert shlex.split(printed[1])[-1] == str(lib / "pixel_next.yaml")


def test_an_existing_base_is_kept(lib):
    (lib / "base").mkdir(parents=True)
    own = "targets: {subject_height_m: 1.2}\n"
    (lib / "base" / "common.yaml").write_text(own)
    _, copied = write_new_phone("kid_phone", lib)
    assert copied is None
    assert (lib / "base" / "common.yaml").read_text() == own


def test_template_fails_naming_each_field_to_fill_in(lib):
    target, _ = write_new_phone("pixel_test", lib)
    with pytest.raises(ProfileError) as err:
        load_profile(target)
    problems = err.value.problems
    assert {p.file for p in problems} == {str(target)}
    rules = {p.path: p.rule for p in problems}
    for path in (
        "phone.body.height_mm",
        "phone.body.width_mm",
        "phone.body.thickness_mm",
        "phone.body.corner_radius_mm",
        "phone.keep_out[0].start_mm",
        "cameras.back.optical_centre.from_top_mm",
        "cameras.front.optical_centre.from_left_mm",
        "cameras.back.bump.height_mm",
    ):
        assert rules[path] == "must be a number", path
    assert rules["cameras.back.image.width_px"] == "must be a whole number"
    assert rules["phone.name"] == "must be a string"
    assert rules["phone.body.provenance.default.status"].startswith("must be one of")
    assert rules["cameras.front.fov"].startswith("give exactly one of")
    # every null of the template is reported (front bump: null is a real value, flush lens)
    nulls = set(_null_leaves(read_yaml_text(target.read_text(), "t"))) - {"cameras.front.bump"}
    assert nulls - set(rules) == {f"cameras.{c}.fov.diagonal_deg" for c in ("front", "back")}
    # an unfilled FOV is reported on the fov group, as "give exactly one of"


def test_every_schema_field_without_a_default_is_in_the_template_or_the_base(lib):
    target, _ = write_new_phone("pixel_test", lib)
    merged, _, origins, _ = load_profile_data(target)
    present = _present(merged)
    text = target.read_text()
    required = required_paths(Profile)
    assert "phone.body.height_mm" in required and "targets.min_baseline_mm" in required
    for path in required:
        # a nullable group written as null (the front camera's flush bump) covers its fields
        covered_by_null = any(
            present.get(prefix, 0) is None and required.get(prefix)
            for prefix in (path[:i] for i in range(len(path)) if path[i] == ".")
        )
        assert path in present or covered_by_null, f"{path} missing from the template"
    # values inherited from the base are at least named in the template's comments
    for leaf, origin in origins.items():
        if origin != str(target):
            assert leaf in text, f"{leaf} (from the base) is not mentioned in the template"


def fill_in_template(lib: Path) -> Path:
    """Write the template for `pixel_test` into `lib` and fill it in with the Pixel 7's
    numbers (`PIXEL_7`); returns its path."""
    target, _ = write_new_phone("pixel_test", lib)
    data = read_yaml_text(target.read_text(), str(target))
    for path, value in PIXEL_7.items():
        _set(data, path, value)
    assert _null_leaves(data) == ["cameras.front.bump"]
    target.write_text(yaml.safe_dump(data, sort_keys=False))
    return target


def test_filled_in_template_validates(lib):
    loaded = load_profile(fill_in_template(lib))
    assert loaded.profile.phone.body.width_mm == 73.2
    assert loaded.profile.targets.subject_height_m == 1.8  # from the copied base
    assert 0 < estimated_pct(loaded.profile) < 100


def test_refuses_to_overwrite(lib, capsys):
    assert main(["new-phone", "mine", "--out", str(lib)]) == 0
    target = lib / "mine.yaml"
    target.write_text("# my work\n")
    capsys.readouterr()
    assert main(["new-phone", "mine", "--out", str(lib)]) == 2
    err = capsys.readouterr().err
    assert "already exists" in err and str(target) in err
    assert target.read_text() == "# my work\n"


@pytest.mark.parametrize(
    "name",
    [
        "../escape",
        "sub/phone",
        "phone.yaml",
        "",
        ".hidden",
        "two words",
        "-dash",
        "a" * 65,
        "dots.in.name",
    ],
)
def test_rejects_a_name_that_is_not_a_simple_stem(lib, capsys, name):
    # '--' so that argparse passes '-dash' on as the NAME
    assert main(["new-phone", "--out", str(lib), "--", name]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "simple file stem" in err
    assert not lib.exists(), "nothing is written for a bad name"


def test_template_parses_as_a_mapping():
    data = yaml.safe_load(render("x"))
    assert data["extends"] == "base/common.yaml"
