"""Derived sizes (no CAD): the phone clamp's place on phones with buttons on both edges, and
clear errors where the cuts would cut a piece of the cradle loose."""

from __future__ import annotations

import pytest
from cad_profiles import ROOT

from adapter.design import resolve
from adapter.errors import ProfileError
from adapter.profile import load_profile
from adapter.sizing.parts import CLAMP_MAX_OFFSET_FRACTION, KEEP_OUT_MARGIN_MM, resolve_dims

PAPER = ["design.mirror.angle_deg=55", "design.mirror.distance_mm=25", "design.mirror.side_mm=30"]


@pytest.mark.parametrize("phone", ["apple_iphone_13", "apple_iphone_15"])
def test_iphone_clamp_sits_between_the_corner_and_the_buttons(phone):
    """Buttons on both edges from 24 mm down and a tall bump whose view cut-back reaches past
    the corner: the clamp goes between the corner and the first button, its screw moved off
    the mid-plane toward the plate that is not cut back, the boss inside the side wall's band."""
    d = resolve(load_profile(ROOT / "phones" / f"{phone}.yaml", PAPER))
    c = resolve_dims(d).cradle
    hb = c.clamp.boss_half_y_mm
    assert c.clamp_y_mm + hb <= -d.body_corner_radius_mm + 1e-9
    edge = "-x" if c.bed_side > 0 else "+x"
    first = min(-z.span_mm[1] for z in d.keep_out if z.edge == edge)
    assert c.clamp_y_mm - hb > -first + KEEP_OUT_MARGIN_MM - 1e-9
    assert 0 < abs(c.clamp_z_mm) <= CLAMP_MAX_OFFSET_FRACTION * d.body_thickness_mm
    cut = [v for v in c.view_cuts if v.y_start_mm < c.clamp_y_mm + hb + c.wall_mm]
    assert len(cut) == 1  # one plate cut back there; the boss keeps off its side
    s = cut[0].sign
    assert s * c.clamp_z_mm < 0
    assert s * (c.clamp_z_mm + s * c.clamp.boss_half_z_mm) <= c.inner_half_z_mm + 1e-9


def test_phones_without_the_conflict_keep_a_centred_clamp():
    c = resolve_dims(resolve(load_profile(ROOT / "phones" / "mi_a2.yaml"))).cradle
    assert c.clamp_z_mm == 0.0


def test_keep_outs_cutting_a_plate_loose_is_a_profile_error():
    """iPhone 13 with 50 mm mirrors at b_m 31.3 mm: the cradle runs past both edges' buttons
    (notches from the open end) while the back plate is cut back above them."""
    d = resolve(
        load_profile(
            ROOT / "phones" / "apple_iphone_13.yaml",
            [
                "design.mirror.angle_deg=48.5",
                "design.mirror.distance_mm=31.3",
                "design.mirror.side_mm=50",
            ],
        )
    )
    with pytest.raises(ProfileError, match="loose") as err:
        resolve_dims(d)
    assert err.value.problems[0].path == "phone.keep_out"


@pytest.mark.parametrize(
    "phone",
    [
        "mi_a2",
        "google_pixel_7",
        "google_pixel_8",
        "apple_iphone_13",
        "apple_iphone_15",
        "samsung_galaxy_s23",
    ],
)
def test_library_phones_get_a_readable_label(phone):
    """The six library phones' tripod webs take the traceability label (the digest at least)
    at the font whose strokes are two nozzle widths, inside the web's inner face."""
    from adapter.sizing.label import BOLD_STROKE_PER_EM, LABEL_DEPTH_MM

    d = resolve(load_profile(ROOT / "phones" / f"{phone}.yaml"))
    c = resolve_dims(d).cradle
    lab = c.label
    assert lab is not None
    assert lab.lines[-1].split()[-1] == d.profile_digest[:8]
    assert BOLD_STROKE_PER_EM * lab.font_mm == pytest.approx(2 * d.printer.nozzle_mm)
    assert lab.depth_mm == LABEL_DEPTH_MM >= 0.6
    t = c.tripod
    assert lab.face_x_mm in t.web_x_mm
    ys, zs = [p[0] for p in t.web_yz_mm], [p[1] for p in t.web_yz_mm]
    y0, z0, y1, z1 = lab.box_mm
    assert min(ys) < y0 < y1 < max(ys) and min(zs) < z0 < z1 < max(zs)


def test_glass_too_heavy_for_its_springs_is_refused_by_the_sizing():
    # bench_optimize found it (random_12_19): the 49.7 mm x 5.85 mm glass the optimizer chose
    # passed the sizing and failed the gate's assembly.mirror_capture (3.5 x its weight)
    from adapter.sizing.mount import PRELOAD_MIN_WEIGHTS

    mi_a2 = ROOT / "phones" / "mi_a2_optimized.yaml"  # 50 mm glass, 2 mm thick
    with pytest.raises(ProfileError) as info:
        resolve_dims(resolve(load_profile(mi_a2, ["design.mirror.thickness_mm=5.85"])))
    (line,) = info.value.lines()
    assert "design.mirror.thickness_mm" in line and "3.5 x its weight (at least 5 x" in line
    # the library's glass is held with margin: the ratio the gate reads off the same springs
    for arm in resolve_dims(resolve(load_profile(mi_a2))).arms.values():
        m = arm.mount
        assert m.preload_force_n() >= 2 * PRELOAD_MIN_WEIGHTS * m.glass_weight_n()


def test_a_mirror_too_small_for_its_springs_to_bend_safely_is_refused_by_the_sizing():
    # bench_optimize found it (random_12_03): a 13.6 mm mirror's 2.6 mm springs, bent 0.6 mm by
    # the glass sliding in, passed the sizing and failed the gate (15.4 % strain, 2 % allowed);
    # on the Mi A2 a 20 mm mirror's 4.9 mm springs reach 4.5 %, a 25 mm one's 1.97 %
    from adapter.design_candidate import with_layout

    loaded = load_profile(ROOT / "phones" / "mi_a2.yaml")
    with pytest.raises(ProfileError) as info:
        resolve_dims(resolve(with_layout(loaded, 48.6, 15.3, 20.0, 2.0)))
    (line,) = info.value.lines()
    assert "design.mirror.side_mm" in line and "bend it 4.5 % as it slides in" in line
    resolve_dims(resolve(with_layout(loaded, 48.1, 16.2, 25.0, 2.0)))
