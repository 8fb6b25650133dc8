"""The test-fit coupon's sizes: where its pieces are cut out of the real parts and the genus each
piece is designed to have, from the `PartDims` the parts are built from. Pure arithmetic (no
build123d): `adapter.cad.coupon` turns these into solids; tests compare the meshes with them.

Frames: the phone frame (mm) for the cradle slice, the mirror frame for the pocket slab.
"""

from __future__ import annotations

from adapter.sizing.openings import Openings
from adapter.sizing.parts import CUTTER_OVERLAP_MM, MIN_CARRIAGE_LENGTH_FACTOR, ArmDims, PartDims

WINDOW_BELOW_MM_FACTOR = 0.5
"""The cradle slice ends this many wall thicknesses below its window: the window is whole and
its lower edge has plastic under it, without reaching the next feature (a rail sits at least a
wall below a window, see `resolve_dims`)."""
STRAIGHT_SIDE_MM = 3.0
"""The cradle slice reaches this far past the rounded corners: a straight stretch of both side
walls, where the phone's width is gauged."""


def short_carriage_mm(d: ArmDims) -> float:
    """Length of the coupon's carriage: the arm's least carriage length (it does not rock on
    the rail) or its clamp boss, whichever is longer."""
    rail = 2 * d.rail_half_x_mm
    return max(2 * d.clamp.boss_half_y_mm, MIN_CARRIAGE_LENGTH_FACTOR * rail)


def seat_low_y_mm(dims: PartDims) -> float:
    """y (phone frame) of the lowest feature of the phone's seat: the datum domes' bases, the
    tongue's U-slot and the phone clamp's boss."""
    c = dims.cradle
    lows = [p.apex_mm[1] - p.base_radius_mm for p in c.seat.pads]
    t = c.seat.tongue
    if t is not None:
        tip_y = t.root_mm[1] + t.length_mm * t.direction[1]
        lows.append(min(t.root_mm[1], tip_y) - t.width_mm / 2 - t.slot_mm)
    lows.append(c.clamp_y_mm - c.clamp.boss_half_y_mm)
    return min(lows)


def cradle_end_y_mm(dims: PartDims) -> float:
    """y (phone frame) where the cradle slice starts: below the window nearest the end, past
    the rounded corners by `STRAIGHT_SIDE_MM`, and a wall below the phone's whole seat (the
    three datum domes, the spring tongue and the clamp: the phone's end seats in the coupon as
    in the cradle); never below the cradle's open end."""
    c = dims.cradle
    top_window = max(c.windows.values(), key=lambda b: b.lo[1])
    return max(
        -c.length_mm - CUTTER_OVERLAP_MM,
        min(
            top_window.lo[1] - WINDOW_BELOW_MM_FACTOR * c.wall_mm,
            c.inner_y_max_mm - c.inner_radius_mm - STRAIGHT_SIDE_MM,
            seat_low_y_mm(dims) - c.wall_mm,
        ),
    )


def cradle_end_z_mm(dims: PartDims) -> tuple[float, float]:
    """z (phone frame) the cradle slice keeps: the plates' outer faces (and the phone clamp's
    boss where it stands proud of them), so the rails are cut off at the plates (the rail
    piece has the slider's fit) and the slice prints without overhangs."""
    c = dims.cradle
    ov = CUTTER_OVERLAP_MM
    boss = (c.clamp_z_mm - c.clamp.boss_half_z_mm, c.clamp_z_mm + c.clamp.boss_half_z_mm)
    return min(c.plate_z_mm[0], boss[0]) - ov, max(c.plate_z_mm[1], boss[1]) + ov


def pocket_box_mm(d: ArmDims) -> tuple[tuple, tuple, tuple[tuple, tuple] | None]:
    """(lo, hi) of the pocket slab in the mirror frame, and the (lo, hi) of the window left out
    of its seat between the two springs (None if there is no room). The slab's rear is the
    flexures' underside: they print on the bed, free on three sides, and spring once the coupon
    is off the bed."""
    ov, m, w = CUTTER_OVERLAP_MM, d.mount, d.rim_half_mm - d.pocket_half_mm
    rear = min(f.top_n_mm - f.thickness_mm for f in m.flexures)
    lo = (-d.rim_half_mm - ov, -d.rim_half_mm - ov, rear)
    hi = (d.rim_half_mm + ov, d.rim_half_mm + ov, d.lip_top_n_mm + ov)
    springs = [f for f in m.flexures if f.role == "spring"]
    u = min(abs(x) for f in springs for x in f.u_mm) - max(f.slot_mm for f in springs) - w
    v0 = max(f.v_root_mm for f in springs) + w
    v1 = min(f.v_root_mm for f in m.flexures if f.role == "latch") - w
    if u <= w or v1 - v0 <= w:
        return lo, hi, None
    return lo, hi, ((-u, v0, rear - ov), (u, v1, hi[2] + ov))


def cradle_end_genus(dims: PartDims, y0_mm: float) -> int:
    """Designed genus of the cradle above y = `y0_mm` (phone frame), from the dims the cradle
    is built from, as `resolve_dims` counts the full cradle's: the cavity's openings, merged
    where they meet, less one, plus the phone clamp's if its screw is in the slice. The slice's
    cut face is one opening (`cut`); a window, keep-out cut or view cut-back reaching below
    `y0_mm` runs into it."""
    c = dims.cradle
    openings = Openings("cut")

    steps = {f"step-{i}": v for i, v in enumerate(c.view_cuts)}
    for key, v in steps.items():
        openings.add(key)
        if v.y_start_mm <= y0_mm:
            openings.union(key, "cut")
    for n, w in c.windows.items():
        if w.hi[1] <= y0_mm:
            continue
        key = f"window-{n}"
        openings.add(key)
        if w.lo[1] <= y0_mm:
            openings.union(key, "cut")
        for s_key, v in steps.items():
            if v.y_start_mm < w.hi[1] and v.sign * w.hi[2] > 0:  # the step takes it in
                openings.union(key, s_key)
    # a link strip of plate parts a side notch from that plate's cut-back (`plate_cuts`)
    strips = {(dims.arms[st.camera].sign, st.side) for st in c.seat.strips}
    for i, cut in enumerate(c.keep_out_cuts):
        if cut.hi[1] <= y0_mm:
            continue
        key = f"keep-out-{i}"
        openings.add(key)
        if cut.lo[1] <= y0_mm:
            openings.union(key, "cut")
        side = max(abs(cut.lo[0]), abs(cut.hi[0])) > c.inner_half_x_mm  # in a side wall
        sx = 1.0 if cut.lo[0] + cut.hi[0] > 0 else -1.0
        for s_key, v in steps.items():
            if side and (v.sign, sx) in strips:
                continue
            if cut.hi[1] > v.y_start_mm:  # nothing above it there: one opening with the step
                openings.union(key, s_key)
    clamp = c.clamp.genus if c.clamp_y_mm > y0_mm else 0
    return openings.count() - 1 + clamp + _tongue_genus(c.seat.tongue, y0_mm)


def _tongue_genus(tongue, y0_mm: float) -> int:
    """The spring tongue's U-slot is a hole through the back plate when the slice holds all of
    it (above `y0_mm`); a slot the slice's cut face crosses is a notch."""
    if tongue is None:
        return 0
    tip_y = tongue.root_mm[1] + tongue.length_mm * tongue.direction[1]
    low = min(tongue.root_mm[1], tip_y) - tongue.width_mm / 2 - tongue.slot_mm
    return int(low > y0_mm)


def pocket_genus(d: ArmDims) -> int:
    """The pocket piece's designed genus, from the mount's dims: one for the window left out of
    the seat's middle, and one per flexure slot that runs through the slab's floor without
    reaching the slab's edge or the window (a slot open to an edge, as the latch's at the
    pocket's open end, is a notch, not a hole)."""
    (lo, hi, window) = pocket_box_mm(d)
    holes = 1 if window is not None else 0
    for f in d.mount.flexures:
        s_lo, s_hi = f.slot_box()
        inside = all(lo[i] < s_lo[i] and s_hi[i] < hi[i] for i in (0, 1))
        through = s_lo[2] < lo[2] < s_hi[2]
        apart = window is None or any(
            s_hi[i] <= window[0][i] or window[1][i] <= s_lo[i] for i in (0, 1)
        )
        holes += inside and through and apart
    return holes
