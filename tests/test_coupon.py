"""The test-fit coupon: pieces cut from the real parts, each a valid single solid whose written
STL is watertight and on the bed, the 3MF sliceable, the whole under its mass limit, and its fits
the full parts' (probed on the pieces against the dims the full parts are built from)."""

from __future__ import annotations

import dataclasses
import re
import shutil
import subprocess

import numpy as np
import pytest
import trimesh
from cad_profiles import BASE, PHONES

from adapter.cad import coupon
from adapter.cad.export import read_3mf_objects, tessellate, write_3mf
from adapter.cad.printables import Printable, written_failures
from adapter.cad.validity import genus, intersection_volume
from adapter.cli import main
from adapter.commands.common import located
from adapter.design import resolve
from adapter.errors import ProfileError
from adapter.gate.mirror_mount import capture, insertion
from adapter.profile import load_profile
from adapter.sizing import coupon as coupon_sizes
from tests.slicer import SLICER

PROBE_MM = 0.05
PIECES = ("cradle_end", "pocket", "rail", "slider")


def _probe(centre) -> trimesh.Trimesh:
    m = np.eye(4)
    m[:3, 3] = centre
    return trimesh.creation.box(extents=(PROBE_MM,) * 3, transform=m)


def _inside(mesh, point) -> bool:
    probe = _probe(point)
    return intersection_volume(probe, mesh) > 0.99 * probe.volume


def _outside(mesh, point) -> bool:
    return intersection_volume(_probe(point), mesh) < 1e-12


pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def design(mi_a2):
    return mi_a2.design


@pytest.fixture(scope="module")
def written(mi_a2, tmp_path_factory):
    folder = tmp_path_factory.mktemp("coupon") / "mi_a2" / "coupon"
    report = coupon.write_coupon(mi_a2.built, folder)
    return folder, report


@pytest.fixture(scope="module")
def pieces(mi_a2):
    built = mi_a2.built
    return built, {p.name: (p, tessellate(p.solid)) for p in coupon.coupon_pieces(built)}


def test_files_are_watertight_single_bodies_on_the_bed(written):
    folder, report = written
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        [*(f"coupon_{n}.stl" for n in PIECES), "coupon.3mf", "coupon.json"]
    )
    for n in PIECES:
        mesh = trimesh.load_mesh(folder / f"coupon_{n}.stl", file_type="stl")
        assert mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume, n
        assert mesh.body_count == 1, n
        assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-6), n
        assert mesh.volume == pytest.approx(report["pieces"][n]["volume_mm3"], rel=5e-3), n
    objects = read_3mf_objects(folder / "coupon.3mf")
    assert sorted(objects) == sorted(f"coupon_{n}" for n in PIECES)


def test_pieces_are_valid_solids_cut_from_the_parts(pieces):
    built, got = pieces
    full = {
        "cradle_end": built.cradle,
        "rail": built.cradle,
        "pocket": built.arms["arm_back"].part,
        "slider": built.arms["arm_back"].part,
    }
    for n, (piece, _) in got.items():
        assert piece.solid.is_valid, n
        assert len(piece.solid.solids()) == 1, n
        assert 0 < piece.solid.volume < full[n].volume, n


def test_cradle_end_holds_the_whole_phone_seat_without_its_rails(pieces):
    """The phone's end seats in the coupon as in the cradle: the three datum domes, the spring
    tongue's dome and the phone clamp's boss are in the piece; the rails are cut off at the
    plates (the rail piece has the slider's fit), so nothing overhangs as it prints."""
    built, got = pieces
    c = built.dims.cradle
    mesh = got["cradle_end"][1]
    domes = [*c.seat.pads, c.seat.tongue.dome]
    for dome in domes:  # just inside each dome's apex
        x, y, z = dome.apex_mm
        assert _inside(mesh, (x, y, z - dome.sign * 2 * PROBE_MM)), dome
    assert coupon_sizes.cradle_end_y_mm(built.dims) < coupon_sizes.seat_low_y_mm(built.dims)
    z0, z1 = coupon_sizes.cradle_end_z_mm(built.dims)
    eps = 1e-9  # the tessellation's round-off
    assert z0 - eps <= mesh.bounds[0][2] and mesh.bounds[1][2] <= z1 + eps
    assert z1 + 5 < built.cradle.bounding_box().max.Z  # the full cradle's rails stand out


def test_mass_is_under_the_coupons_limit(written, design):
    folder, report = written
    volume = sum(trimesh.load_mesh(folder / f"coupon_{n}.stl").volume for n in PIECES)
    mass = volume / 1000 * design.printer.filament_density_g_cm3
    assert mass == pytest.approx(report["mass_g"], rel=5e-3)
    assert mass < coupon.MAX_COUPON_MASS_G


def test_cradle_end_has_the_cradles_inner_size_and_wall(pieces):
    built, got = pieces
    c = built.dims.cradle
    mesh = got["cradle_end"][1]
    # on the straight stretch just past the corners (clear of the side keep-outs further down)
    y = c.inner_y_max_mm - c.inner_radius_mm - 1.0
    assert coupon_sizes.cradle_end_y_mm(built.dims) < y
    for s in (-1, 1):
        assert _outside(mesh, (s * (c.inner_half_x_mm - PROBE_MM), y, 0.0))
        assert _inside(mesh, (s * (c.inner_half_x_mm + PROBE_MM), y, 0.0))
        assert _inside(mesh, (s * (c.inner_half_x_mm + c.wall_mm - PROBE_MM), y, 0.0))
        assert _outside(mesh, (s * (c.inner_half_x_mm + c.wall_mm + PROBE_MM), y, 0.0))
    # the end wall (away from keep-outs on the end), and the window nearest the end is whole
    zones = [z.span_mm for z in built.design.keep_out if z.edge == "+y"]
    xs = [
        x
        for x in np.linspace(
            -c.inner_half_x_mm + c.inner_radius_mm, c.inner_half_x_mm - c.inner_radius_mm, 9
        )
        if all(not (a - 2 < x < b + 2) for a, b in zones)
    ]
    assert xs
    for x in xs:
        assert _inside(mesh, (x, c.inner_y_max_mm + c.wall_mm / 2, 0.0)), x
    w = max(c.windows.values(), key=lambda b: b.lo[1])
    centre = [(a + b) / 2 for a, b in zip(w.lo, w.hi, strict=True)]
    assert w.lo[1] > coupon_sizes.cradle_end_y_mm(built.dims)
    assert _outside(mesh, centre)


def test_pocket_takes_the_glass_in_and_holds_it_as_the_full_arm(pieces, design):
    """The coupon's pocket is the full mount: the glass slides in touching only the springs and
    the latch (bent as on the arm), and at its seat a 1 mm move is blocked every way."""
    built, got = pieces
    d = built.arms["arm_back"].dims
    mesh = got["pocket"][1]
    on_coupon = insertion(d, mesh)
    on_arm = insertion(d, tessellate(built.arms["arm_back"].part))
    assert on_coupon.passed, on_coupon
    for name, strain in on_arm.strains.items():
        assert on_coupon.strains[name] == pytest.approx(strain, rel=1e-3), name
    blocked = capture(d, mesh)
    assert all(v > 1e-3 for v in blocked.values()), blocked


def test_rail_and_slider_have_the_slider_fit(pieces, design):
    built, got = pieces
    d = built.arms["arm_back"].dims
    rail, slider = got["rail"][1], got["slider"][1]
    yc = sum(d.rail_y_mm) / 2
    z = d.z_carriage_mm[0] + 1.0
    # the rail's head is the full part's: its faces at +-rail_half_x (phone frame, via K)
    k = d.k2phone
    out = -d.web_dir_x  # the head's side away from the web

    def phone(x, y, zz):
        return (k @ np.array([x, y, zz, 1.0]))[:3]

    y_strip = d.rail_y_mm[1] - 0.5  # beside the stop groove, off the minor scale lines
    assert _inside(rail, phone(out * (d.rail_half_x_mm - PROBE_MM), y_strip, z))
    assert _outside(rail, phone(out * (d.rail_half_x_mm + PROBE_MM), y_strip, z))
    # the end-stop groove runs in the middle of that face, closed at both ends in the piece
    groove = d.stop
    assert _outside(rail, phone(out * (d.rail_half_x_mm - PROBE_MM), yc, z))
    for zz in (groove.z_mm[0] - 0.2, groove.z_mm[1] + 0.2):
        assert _inside(rail, phone(out * (d.rail_half_x_mm - PROBE_MM), yc, zz))
    assert _inside(rail, phone(0.0, d.rail_y_mm[1] - PROBE_MM, z))
    assert _outside(rail, phone(0.0, d.rail_y_mm[1] + PROBE_MM, z))
    # the carriage's cavity is the rail + the slider clearance (build frame K)
    assert _outside(slider, (out * (d.cavity_half_x_mm - PROBE_MM), yc, z))
    assert _inside(slider, (out * (d.cavity_half_x_mm + PROBE_MM), yc, z))
    assert d.cavity_half_x_mm - d.rail_half_x_mm == pytest.approx(design.fits.slider_clearance_mm)
    # the rail runs the short carriage over the whole travel
    rz = np.array(
        [
            phone(0.0, yc, zz)[2]
            for zz in (
                d.z_carriage_mm[0] - d.travel_mm,
                d.z_carriage_mm[0] + coupon_sizes.short_carriage_mm(d) + d.travel_mm,
            )
        ]
    )
    lo, hi = rail.bounds[:, 2]
    assert lo <= rz.min() + 1e-6 and hi >= rz.max() - 1e-6


@pytest.mark.slicer
@pytest.mark.skipif(SLICER is None, reason="prusa-slicer is not installed")
def test_coupon_slices(written, tmp_path):
    folder, _ = written
    gcode = tmp_path / "coupon.gcode"
    done = subprocess.run(
        [SLICER, "--export-gcode", str(folder / "coupon.3mf"), "--output", str(gcode)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    log = (done.stdout + done.stderr).lower()
    assert "[error]" not in log and "error:" not in log, log
    assert "G1" in gcode.read_text(errors="replace")


def test_a_coupon_too_heavy_is_refused_in_words_and_leaves_nothing(mi_a2, tmp_path):
    target = tmp_path / "mi_a2" / "coupon"
    with pytest.raises(ProfileError) as info:
        coupon.write_coupon(mi_a2.built, target, max_mass_g=0.1)
    # one line in the form of every refusal, naming the value the heaviest piece grows with
    # (filled in as the command does) and what to do instead
    (line,) = located(info.value, mi_a2.loaded).lines()
    assert re.fullmatch(
        r".*mi_a2\.yaml: (design\.mirror\.side_mm|design\.slider\.travel_mm|phone\.body\."
        r"width_mm) = [\d.]+: the coupon would weigh [\d.]+ g of PLA, [\d.]+ g of it the "
        r"[^:]+: more than the 0\.1 g of a few-minute test print; test the fits on the full "
        r"parts instead \(`build` writes them\)",
        line,
    ), line
    assert not target.exists()
    assert not (tmp_path / "mi_a2").exists() or not any((tmp_path / "mi_a2").iterdir())


def test_a_bed_too_small_for_the_coupon_names_the_bed(mi_a2, pieces, tmp_path):
    # the largest piece alone, with no room for the gaps round it
    sizes = [m.extents for _, m in pieces[1].values()]
    small = {
        "bed_x_mm": max(float(e[0]) for e in sizes) + 1.0,
        "bed_y_mm": max(float(e[1]) for e in sizes) + 1.0,
    }
    d = mi_a2.built.design
    cramped = dataclasses.replace(
        mi_a2.built, design=dataclasses.replace(d, printer=d.printer.model_copy(update=small))
    )
    target = tmp_path / "coupon"
    with pytest.raises(ProfileError) as info:
        coupon.write_coupon(cramped, target)
    (line,) = located(info.value, mi_a2.loaded).lines()
    assert "printer.bed_x_mm" in line and "do not fit side by side" in line, line
    assert "set printer.bed_x_mm and printer.bed_y_mm to your printer's bed" in line
    assert not target.exists()


def test_command_writes_the_coupon(tmp_path, capsys):
    assert main(["coupon", str(BASE), "--out", str(tmp_path)]) == 0
    assert (tmp_path / "mi_a2.coupon" / "coupon.3mf").is_file()
    assert "g of PLA" in capsys.readouterr().out


def test_designed_genus_is_the_check_not_the_mesh(written, pieces, tmp_path):
    """The written files are checked against the designed genus: one more than the mesh has
    fails, and each piece's designed genus is what its file holds."""
    folder, report = written
    built, got = pieces
    for n in report["pieces"]:
        mesh = trimesh.load_mesh(folder / f"coupon_{n}.stl", file_type="stl")
        assert genus(mesh) == coupon.piece_genus(built, n) == report["pieces"][n]["genus"], n
    p = built.design.printer
    piece, mesh = got["pocket"]
    designed = coupon.piece_genus(built, "pocket")
    wrong = [Printable("coupon_pocket", mesh, piece.solid.volume, designed + 1)]
    shutil.copy(folder / "coupon_pocket.stl", tmp_path / "coupon_pocket.stl")
    write_3mf([("coupon_pocket", mesh)], tmp_path / "one.3mf")
    failures = written_failures(wrong, tmp_path, "one.3mf", (p.bed_x_mm, p.bed_y_mm), 1e3)
    assert any(f.startswith("file-coupon_pocket-genus: ") for f in failures), failures


@pytest.mark.parametrize("path", PHONES, ids=lambda p: p.stem)
def test_the_cradle_end_genus_of_the_whole_cradle_is_the_cradles(path):
    """Sliced at its open end, the 'slice' is the whole cradle but the tripod mount (which hangs
    past the open end, under the phone): the coupon's count of openings agrees with the sizing
    stage's own count (two independent counts, sizing only)."""
    from adapter.sizing.parts import resolve_dims

    dims = resolve_dims(resolve(load_profile(path)))
    socket = dims.cradle.tripod.genus
    assert coupon_sizes.cradle_end_genus(dims, -dims.cradle.length_mm) + socket == dims.cradle.genus
    # a slice short of the far window or a keep-out cut holds fewer openings than the whole
    c = dims.cradle
    top_window = max(c.windows.values(), key=lambda b: b.lo[1])
    short = min(
        top_window.lo[1] - coupon_sizes.WINDOW_BELOW_MM_FACTOR * c.wall_mm,
        c.inner_y_max_mm - c.inner_radius_mm - coupon_sizes.STRAIGHT_SIDE_MM,
    )
    assert coupon_sizes.cradle_end_genus(dims, short) < dims.cradle.genus


@pytest.mark.parametrize("path", PHONES, ids=lambda p: p.stem)
def test_every_phone_has_a_coupon(path, builds, tmp_path):
    """Every profile in phones/ gives a coupon of single watertight bodies under the mass limit."""
    folder = tmp_path / path.stem / "coupon"
    report = coupon.write_coupon(builds.get(path).built, folder)
    assert report["mass_g"] < coupon.MAX_COUPON_MASS_G
    names = sorted(report["pieces"])
    assert "pocket" in names and "rail" in names and "slider" in names
    assert any(n.startswith("cradle_end") for n in names)
    for n in names:
        mesh = trimesh.load_mesh(folder / f"coupon_{n}.stl", file_type="stl")
        assert mesh.is_watertight and mesh.body_count == 1, n
        assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-6), n
