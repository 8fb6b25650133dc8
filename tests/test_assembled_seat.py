"""The cradle as assembled (adapter/cad/assembled_seat.py), on a plate with a spring tongue cut
in it the way the cradle cuts it, for a tongue along each of the four directions the sizing
can choose: one valid solid, the dome's crown moved back by exactly the preload (so it touches
a phone it used to reach into), the tip away from the phone, the plate's volume kept."""

from __future__ import annotations

import pytest
from build123d import Solid

from adapter.cad.assembled_seat import tongue_turn_deg, with_tongue_deflected
from adapter.cad.geom import box, cut_all, fuse_all
from adapter.cad.phone_seat import dome_solid, tongue_cutters
from adapter.sizing.seat import Dome, Tongue

pytestmark = pytest.mark.cad

PRELOAD_MM = 0.5
PLATE_Z = (-6.0, -4.0)  # outer and inner face; the phone lies above z = -4 + 0.8 - 0.5


def _tongue(direction: tuple[float, float]) -> Tongue:
    ux, uy = direction
    length, tip_in = 17.0, 3.0
    root = (-ux * (length - tip_in), -uy * (length - tip_in))  # the dome at the origin
    apex = PLATE_Z[1] + 0.8
    return Tongue(
        root,
        direction,
        length,
        6.0,
        0.8,
        2.0,
        PLATE_Z,
        Dome((0.0, 0.0, apex), 1.0, 2.5, 0.8),
        0.01,
        5.0,
        3.0,
    )


def _plate_with(t: Tongue) -> Solid:
    plate = box((-30, -30, PLATE_Z[0]), (30, 30, PLATE_Z[1]))
    return fuse_all(cut_all(plate, tongue_cutters(t), "slot"), [dome_solid(t.dome)], "dome")


@pytest.mark.parametrize("direction", [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)])
def test_the_tongue_turns_back_by_the_preload_in_one_solid(direction):
    t = _tongue(direction)
    free = _plate_with(t)
    bent = with_tongue_deflected(free, t, PRELOAD_MM)
    assert bent.is_valid and len(bent.solids()) == 1
    # the dome's crown, the highest point, now lies the preload lower
    top_free, top_bent = free.bounding_box().max.Z, bent.bounding_box().max.Z
    assert top_free == pytest.approx(t.dome.apex_mm[2], abs=1e-6)
    assert top_bent == pytest.approx(t.dome.apex_mm[2] - PRELOAD_MM, abs=1e-4)
    # the tip went away from the phone (below the plate's outer face), nothing else moved
    low_bent = bent.bounding_box().min.Z
    assert low_bent < PLATE_Z[0] - 0.3
    assert bent.volume == pytest.approx(free.volume, rel=1e-3)


def test_no_deflection_is_no_turn():
    assert tongue_turn_deg(_tongue((1.0, 0.0)), 0.0) == pytest.approx(0.0, abs=1e-9)
    # a lever of 14 mm turned back 0.5 mm: about 0.5 / 14 rad
    assert tongue_turn_deg(_tongue((1.0, 0.0)), PRELOAD_MM) == pytest.approx(2.05, abs=0.05)
