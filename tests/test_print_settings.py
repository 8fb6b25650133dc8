"""plate.3mf carries PrusaSlicer settings per part, and PrusaSlicer's command line honours
them: no support anywhere, a brim round the cradle only, 0.2 mm layers, four perimeters."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from adapter.cad.assembly import PRINTED_PARTS
from adapter.cad.export import read_3mf_objects
from adapter.cad.print_settings import BRIM_MM, ELEPHANT_FOOT_MM, PERIMETERS
from tests.slicer import SLICER

pytestmark = [pytest.mark.cad, pytest.mark.slicer]


@pytest.fixture(scope="module")
def out(mi_a2_outputs):
    return mi_a2_outputs.folder  # the session's build of phones/mi_a2.yaml (tests/conftest.py)


def _object_settings(path) -> dict[str, dict[str, str]]:
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("Metadata/Slic3r_PE_model.config"))
    out = {}
    for obj in root.iter("object"):
        meta = {m.get("key"): m.get("value") for m in obj.findall("metadata")}
        out[meta["name"]] = meta
    return out


def test_every_part_says_no_trapped_support_and_the_cradle_a_brim(out):
    settings = _object_settings(out / "plate.3mf")
    assert sorted(settings) == sorted(PRINTED_PARTS)
    for name, s in settings.items():
        assert s["support_material"] == "0", name
        assert s["support_material_buildplate_only"] == "1", name
        assert s["layer_height"] == "0.2", name
        assert float(s["brim_width"]) == BRIM_MM.get(name, 0.0)
    assert float(settings["cradle"]["brim_width"]) > 0
    with zipfile.ZipFile(out / "plate.3mf") as z:
        names = z.namelist()
        config = z.read("Metadata/Slic3r_PE.config").decode()
    assert "Metadata/Slic3r_PE.config" in names
    assert f"; perimeters = {PERIMETERS}\n" in config
    # the volumes' triangle ranges cover each object's mesh
    objects = read_3mf_objects(out / "plate.3mf")
    with zipfile.ZipFile(out / "plate.3mf") as z:
        root = ET.fromstring(z.read("Metadata/Slic3r_PE_model.config"))
    for obj in root.iter("object"):
        name = obj.find("metadata").get("value")
        vol = obj.find("volume")
        assert int(vol.get("lastid")) + 1 == len(objects[name].faces)


def _first_layer_brim(gcode: str) -> np.ndarray:
    """XY of the brim's extrusions on the first layer."""
    points, brim, layer = [], False, 0
    for line in gcode.splitlines():
        if line.startswith(";LAYER_CHANGE"):
            layer += 1
        elif line.startswith(";TYPE:"):
            brim = line == ";TYPE:Skirt/Brim"
        elif brim and layer == 1 and line.startswith("G1") and " E" in line:
            m = re.search(r"X([-\d.]+) Y([-\d.]+)", line)
            if m:
                points.append((float(m.group(1)), float(m.group(2))))
    return np.array(points)


@pytest.mark.skipif(SLICER is None, reason="prusa-slicer is not installed (.ci/run installs it)")
def test_prusaslicer_honours_the_plate_settings(out, mi_a2_plate_sliced):
    # the session's slice keeps the plate's positions, so the brim can be matched to its part
    done, text = mi_a2_plate_sliced.done, mi_a2_plate_sliced.gcode
    assert done.returncode == 0, done.stdout + done.stderr
    assert ";TYPE:Support material" not in text
    assert ";TYPE:Support material interface" not in text
    # layers every 0.2 mm from 0.2 (;HEIGHT also marks bridges, at the nozzle's diameter)
    z = np.array([float(v) for v in re.findall(r"^;Z:([\d.]+)", text, re.M)])
    assert len(z) > 100 and z[0] == pytest.approx(0.2)
    assert np.allclose(np.diff(z), 0.2, atol=1e-3)
    assert f"; perimeters = {PERIMETERS}\n" in text
    assert "; fill_density = 100%\n" in text
    # the first-layer compensation the fits assume (and the report lists)
    assert f"; elefant_foot_compensation = {ELEPHANT_FOOT_MM:g}\n" in text
    # the brim hugs the cradle's footprint and no other part's
    brim = _first_layer_brim(text)
    assert len(brim) > 10
    objects = read_3mf_objects(out / "plate.3mf")
    reach = BRIM_MM["cradle"] + 0.5
    lo, hi = objects["cradle"].bounds[0][:2] - reach, objects["cradle"].bounds[1][:2] + reach
    assert np.all((brim >= lo) & (brim <= hi))
    for name in ("arm_front", "arm_back"):
        a_lo, a_hi = objects[name].bounds[0][:2], objects[name].bounds[1][:2]
        assert not np.any(np.all((brim > a_lo - 1) & (brim < a_hi + 1), axis=1)), name
