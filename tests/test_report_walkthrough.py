"""What a new user found following the Mi A2's report from the shopping list to a calibrated
adapter: everything a step asks for is on the shopping list, the print settings the report
lists are the ones plate.3mf carries, the commands the report gives are ones the tool takes,
and the slider's steps say how to get the arm past its end stop and what to read the scale
against."""

from __future__ import annotations

import json
import re
import shlex
import zipfile

import pytest

from adapter.cli import build_parser

pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def folder(mi_a2_outputs):
    return mi_a2_outputs.folder


@pytest.fixture(scope="module")
def md(folder) -> str:
    return (folder / "report.md").read_text()


def _section(md: str, title: str) -> str:
    start = md.index(f"## {title}\n")
    nxt = re.search(r"^#{1,2} ", md[start + 3 :], flags=re.M)
    return md[start : start + 3 + nxt.start()] if nxt else md[start:]


def test_everything_the_steps_use_is_on_the_shopping_list(folder, md):
    shopping = json.loads((folder / "report.json").read_text())["maker"]["shopping"]
    items = " ".join(x["item"] for x in shopping)
    steps = _section(md, "Assemble it")
    # each thing a step tells the maker to put in, and the word the shopping list uses for it
    wanted = {"felt or TPU pad": "pad", "M3 nut": "nut", "screw": "screw", "mirror": "mirror"}
    for in_step, in_list in wanted.items():
        assert in_step in steps, in_step
        assert in_list in items, f"step uses a {in_step}; the shopping list has {items}"


def test_the_listed_print_settings_are_the_ones_plate_3mf_carries(folder, md):
    with zipfile.ZipFile(folder / "plate.3mf") as z:
        config = dict(
            re.findall(r"^; (\S+) = (.*)$", z.read("Metadata/Slic3r_PE.config").decode(), re.M)
        )
    table = dict(re.findall(r"^\| ([^|]+?) \| ([^|]+?) \|$", _section(md, "Print the parts"), re.M))
    assert table["layer height"] == f"{config['layer_height']} mm"
    assert table["perimeters (walls)"] == config["perimeters"]
    assert table["top / bottom layers"] == (
        f"{config['top_solid_layers']} / {config['bottom_solid_layers']}"
    )
    assert table["infill"].startswith(config["fill_density"].replace("%", " %"))
    assert table["elephant's foot compensation"].startswith(
        f"{config['elefant_foot_compensation']} mm"
    )
    assert "row above" in table["supports"]  # the part rows come before this table
    # what plate.3mf does not carry, the report does not say it carries
    assert not any("temperature" in k for k in config)
    assert "but the material's temperatures" in _section(md, "Print the parts")


def test_the_reports_commands_are_ones_the_tool_takes(folder, md):
    profile = json.loads((folder / "report.json").read_text())["profile"]["file"]
    section = _section(md, "Calibrate it")
    commands = re.findall(r"`(python -m adapter [^`]+)`", section)
    assert {c.split()[3] for c in commands} == {"calibrate", "measure"}
    parser = build_parser()
    for command in commands:
        args = parser.parse_args(shlex.split(command)[3:])  # exits 2 on an unknown option
        assert args.profile == profile


def test_the_slider_steps_say_how_past_the_end_stop_and_what_to_read(md):
    steps = _section(md, "Assemble it")
    on_rail = steps[steps.index("### Step 4") : steps.index("### Step 5")]
    assert "clear of the channel" in on_rail and "groove" in on_rail
    mark = steps[steps.index("### Step 6") :]
    assert "0 line" in mark and "carriage's end nearest the phone" in mark
    assert "long zero tick" not in md  # the zero line is double width, not long


def test_the_mirrors_thickness_tolerance_is_the_one_the_gate_checked(folder):
    facts = json.loads((folder / "report.json").read_text())
    mirror = facts["maker"]["shopping"][0]
    tol = facts["profile"]["resolved"]["design"]["mount"]["glass_thickness_tolerance_mm"]
    thickness = facts["profile"]["resolved"]["design"]["mirror"]["thickness_mm"]
    assert f"thickness {thickness:g} mm +/- {tol:g} mm" in mirror["tolerance"]
    # the insertion check swept the thickest glass that tolerance allows
    insertion = next(c for c in facts["checks"] if c["name"] == "assembly.mirror_insertion.front")
    assert f"glass {thickness + tol:g} mm (thickest)" in insertion["detail"]
