"""Sizes of the phone seat (no CAD): the case grows the cavity, the tongue's strain and preload,
the datum pads' triangle holds the tongue's dome, and the link strip's estimate."""

from __future__ import annotations

import numpy as np
import pytest
from cad_profiles import PHONES, ROOT

from adapter.design import resolve
from adapter.profile import load_profile
from adapter.sizing.parts import resolve_dims
from adapter.sizing.plate_cuts import MIN_PLATE_LINK_MM2
from adapter.sizing.seat import (
    PLA_STRAIN_LIMIT,
    PRELOAD_INTERFERENCE_MM,
    THICKNESS_TOLERANCE_MM,
    tongue_strain,
)

MI_A2 = ROOT / "phones" / "mi_a2.yaml"


def test_case_thickness_grows_the_cavity_on_every_side():
    bare = resolve_dims(resolve(load_profile(MI_A2))).cradle
    cased = resolve_dims(resolve(load_profile(MI_A2, ["phone.case_thickness_mm=1.0"]))).cradle
    assert cased.inner_half_x_mm - bare.inner_half_x_mm == pytest.approx(1.0)
    assert cased.inner_half_z_mm - bare.inner_half_z_mm == pytest.approx(1.0)
    assert cased.inner_y_max_mm - bare.inner_y_max_mm == pytest.approx(1.0)
    # the pads still touch the (cased) screen face: their apex moves out with the case
    z_bare = bare.seat.pads[0].apex_mm[2]
    z_cased = cased.seat.pads[0].apex_mm[2]
    assert z_cased - z_bare == pytest.approx(1.0)


def test_cantilever_strain_formula():
    # 2 mm thick, 0.7 mm tip deflection, 13 mm long: 1.5 * 2 * 0.7 / 169
    assert tongue_strain(2.0, 0.7, 13.0) == pytest.approx(2.1 / 169)


@pytest.mark.parametrize("path", PHONES, ids=[p.stem for p in PHONES])
def test_every_phone_gets_a_kinematic_seat(path):
    d = resolve(load_profile(path))
    c = resolve_dims(d).cradle
    seat = c.seat
    assert len(seat.pads) == 3
    t = seat.tongue
    assert t is not None and t.strain < PLA_STRAIN_LIMIT
    assert t.min_preload_n > 0
    assert PRELOAD_INTERFERENCE_MM > THICKNESS_TOLERANCE_MM
    # the dome is inside the pads' triangle
    tri = np.array([p.apex_mm[:2] for p in seat.pads])
    p = np.array(t.dome.apex_mm[:2])
    edges = [(tri[(i + 1) % 3] - tri[i], p - tri[i]) for i in range(3)]
    signs = [e[0] * q[1] - e[1] * q[0] for e, q in edges]
    assert all(s > 0 for s in signs) or all(s < 0 for s in signs)
    assert min(seat.link_sections_mm2.values()) >= MIN_PLATE_LINK_MM2
