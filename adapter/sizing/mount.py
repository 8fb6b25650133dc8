"""Sizes of a mirror mount: datum pads, preload springs and the latch, in the mirror frame
(u, v, n) of `adapter.sizing.parts` (n toward the camera, origin at the reflecting plane's
centre). Pure arithmetic.

The glass slides into its pocket along -v (down the mirror's slope) through the pocket's open
+v end. Three rigid pads over its front face (two on the +u edge, one on the -u edge) are the
datum: their undersides lie in the glass's front face plane, `datum_n_mm` (the reflecting plane
itself for a first-surface mirror, so the glass's thickness tolerance does not move it). Two
cantilever springs cut in the pocket floor push the glass's rear face up onto the pads; a
cantilever latch in the floor past the glass's +v edge has a catch that stops it sliding out
(press the catch down with a fingernail to slide the glass out). The -v end wall and the +/-u
walls locate it in its plane with the pocket clearance.
"""

from __future__ import annotations

from dataclasses import dataclass

from adapter.design import CameraName, ResolvedDesign
from adapter.sizing.base import CUTTER_OVERLAP_MM, fail

PAD_LENGTH_FRACTION = 0.15
"""Each datum pad spans this fraction of the mirror's side along v: short pads make a three-point
datum (a plane), long enough to print as a solid block."""
PAD_MIN_LENGTH_MM = 3.0
"""Shortest datum pad: about seven 0.4 mm extrusions, a block that prints square."""
SPRING_WIDTH_FRACTION = 0.2
"""Width of a spring or the latch as a fraction of the mirror's side (clamped below)."""
SPRING_WIDTH_RANGE_MM = (2.0, 5.0)
"""Narrowest and widest spring: printable, and not wider than its preload needs."""
NUB_LENGTH_MM = 1.5
"""Length along v of a spring's or the latch's raised nub (its flat top and catch)."""
SPRING_MAX_LEVER_MM = 12.0
"""Longest spring before its nub: a longer one is softer (force ~ 1 / L^3) and presses a large
glass with too little of its weight; at 12 mm its strain stays under 1 %."""
MIN_LEVER_MM = 1.0
"""Least length of a spring's beam before its nub: shorter is not a spring."""
RAMP_SLOPE = 2.0
"""A nub's lead-in ramp is this many times longer than the nub is high (about 27 deg): the
glass's edge pushes the flexure down instead of butting against it."""
POCKET_OPEN_REACH_MM = 1000.0
"""The pocket is cut this far past the glass's +v edge: out through the arm (the glass's way
in); larger than any arm."""
PLA_YIELD_STRAIN = 0.02
"""Largest bending strain allowed in a printed flexure: PLA yields at about 2-3 %."""
PLA_MODULUS_MPA = 2500.0
"""PLA's Young's modulus, for the springs' preload force."""
GLASS_DENSITY_G_MM3 = 2.5e-3
"""Soda-lime glass, for the weight the preload must beat."""
PRELOAD_MIN_WEIGHTS = 5.0
"""The springs must press the glass onto its pads with this many times its weight: it stays
on its datum whichever way up the rig is held, and through a knock (the gate's
`assembly.mirror_capture` checks it on the built springs; `check_mount` refuses glass too
heavy for them at the sizing stage)."""


@dataclass(frozen=True)
class Flexure:
    """A cantilever in the pocket floor, rooted at `v_root_mm`, free toward +v, bending along
    n; a nub on top near its tip presses (spring) or catches (latch) the glass."""

    name: str
    role: str  # "spring" | "latch"
    u_mm: tuple[float, float]
    v_root_mm: float
    v_tip_mm: float
    top_n_mm: float  # the beam's top face
    thickness_mm: float
    nub_v_mm: tuple[float, float]  # (catch face, far end) along v
    nub_top_n_mm: float
    ramp_mm: float
    slot_mm: float
    relief_n_mm: float  # bottom of the room cut under the beam

    @property
    def lever_mm(self) -> float:
        """Root to the nub's near face: the shortest lever a load on the nub acts on."""
        return self.nub_v_mm[0] - self.v_root_mm

    def strain(self, deflection_mm: float) -> float:
        """Root bending strain of the cantilever pushed `deflection_mm` at its nub:
        1.5 t d / L^2 (tip-loaded cantilever, conservative for a load before the tip)."""
        return 1.5 * self.thickness_mm * deflection_mm / self.lever_mm**2

    def force_n(self, deflection_mm: float, width_mm: float | None = None) -> float:
        """Force (N) of the cantilever pushed `deflection_mm` at its nub: 3 E I d / L^3."""
        w = (self.u_mm[1] - self.u_mm[0]) if width_mm is None else width_mm
        inertia = w * self.thickness_mm**3 / 12
        return 3 * PLA_MODULUS_MPA * inertia * deflection_mm / self.lever_mm**3

    def zone(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(lo, hi) in the mirror frame of what moves with the flexure (beam and nub)."""
        ov = CUTTER_OVERLAP_MM
        return (
            (self.u_mm[0] - ov, self.v_root_mm, self.relief_n_mm),
            (self.u_mm[1] + ov, self.v_tip_mm + ov, self.nub_top_n_mm + ov),
        )

    def slot_box(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(lo, hi) of the cut round the beam and under it (the beam is added back)."""
        g = self.slot_mm
        return (
            (self.u_mm[0] - g, self.v_root_mm, self.relief_n_mm),
            (self.u_mm[1] + g, self.v_tip_mm + g, self.top_n_mm + 2 * CUTTER_OVERLAP_MM),
        )

    def nub_outline_vn(self) -> tuple[tuple[float, float], ...]:
        """The nub's outline in (v, n): a vertical catch face at its -v end, a flat top, a
        lead-in ramp down to the beam at its +v end (it overlaps into the beam)."""
        va, vb = self.nub_v_mm
        lo = self.top_n_mm - CUTTER_OVERLAP_MM
        return ((va, lo), (vb, lo), (vb - self.ramp_mm, self.nub_top_n_mm), (va, self.nub_top_n_mm))


@dataclass(frozen=True)
class MountDims:
    """A mirror mount in the mirror frame (mm)."""

    side_mm: float
    thickness_mm: float
    thickness_tolerance_mm: float
    datum_n_mm: float  # the pads' undersides: the glass's front face
    floor_n_mm: float
    pocket_u_half_mm: float
    pocket_v0_mm: float  # the -v end wall's face (the glass rests against it)
    pocket_v1_mm: float  # how far the pocket runs past the glass: out through the arm
    pads: tuple[tuple[float, float, float, float], ...]  # (u0, u1, v0, v1)
    pad_top_n_mm: float
    flexures: tuple[Flexure, ...]
    preload_mm: float

    def glass_n_mm(self, thickness_mm: float | None = None) -> tuple[float, float]:
        """(rear, front) of a glass of the given thickness pressed on the pads."""
        t = self.thickness_mm if thickness_mm is None else thickness_mm
        return self.datum_n_mm - t, self.datum_n_mm

    def preload_force_n(self) -> float:
        """Least force (N) of all springs together on the thinnest glass."""
        return sum(f.force_n(self.preload_mm) for f in self.flexures if f.role == "spring")

    def glass_weight_n(self) -> float:
        return self.side_mm**2 * self.thickness_mm * GLASS_DENSITY_G_MM3 * 9.81e-3

    def insertion_deflection_mm(self, f: Flexure) -> float:
        """How far the thickest glass pushes flexure `f` down as it slides in over its nub
        (mm): the nub's top above the glass's rear face (what the gate's
        `assembly.mirror_insertion` measures on the built arm)."""
        rear = self.glass_n_mm(self.thickness_mm + self.thickness_tolerance_mm)[0]
        return max(0.0, f.nub_top_n_mm - rear)


def mount_dims(design: ResolvedDesign, name: CameraName) -> MountDims:
    """The mount of `name`'s glass. Raises ProfileError if the mirror leaves no room for its
    springs."""
    m = design.mirrors[name]
    mount = design.mount
    s, t, c = m.side_mm, m.thickness_mm, design.fits.mirror_pocket_clearance_mm
    w, lip_mm = design.wall_thickness_mm, design.mirror_lip_mm
    tol = mount.glass_thickness_tolerance_mm
    datum = t if m.kind == "back_surface" else 0.0  # the glass's front face
    rear = datum - t
    floor = rear - tol - c
    a = s / 2 + c
    pl = max(PAD_MIN_LENGTH_MM, PAD_LENGTH_FRACTION * s)
    vp = s / 2 - pl
    reach = (s / 2 - lip_mm, a + w)
    pads = (
        (reach[0], reach[1], vp - pl / 2, vp + pl / 2),
        (reach[0], reach[1], -vp - pl / 2, -vp + pl / 2),
        (-reach[1], -reach[0], -pl / 2, pl / 2),
    )
    width = min(max(SPRING_WIDTH_FRACTION * s, SPRING_WIDTH_RANGE_MM[0]), SPRING_WIDTH_RANGE_MM[1])
    tf, g = mount.flexure_thickness_mm, mount.flexure_slot_mm
    top = floor - CUTTER_OVERLAP_MM
    spring_top = rear + tol + mount.preload_mm
    latch_top = rear + tol + mount.latch_catch_mm
    travel = (max(spring_top, latch_top) - (rear - tol)) + g  # thick glass, plus room
    relief = top - tf - travel

    def flexure(name, role, uc, v_root, nub_v0, nub_top) -> Flexure:
        tip = nub_v0 + NUB_LENGTH_MM
        ramp = min(RAMP_SLOPE * (nub_top - top), NUB_LENGTH_MM - CUTTER_OVERLAP_MM)
        return Flexure(
            name,
            role,
            (uc - width / 2, uc + width / 2),
            v_root,
            tip,
            top,
            tf,
            (nub_v0, tip - CUTTER_OVERLAP_MM),
            nub_top,
            ramp,
            g,
            relief,
        )

    # small mirrors: the end and middle gaps shrink with the mirror, down to a tenth of it
    inset, middle = min(w, s / 10), min(w / 2, s / 20)
    spring_tip = -middle - g
    spring_root = max(-s / 2 + inset, spring_tip - NUB_LENGTH_MM - SPRING_MAX_LEVER_MM)
    if spring_tip - spring_root < NUB_LENGTH_MM + MIN_LEVER_MM:
        raise fail(
            design,
            "design.mirror.side_mm",
            f"a {s:g} mm mirror leaves {spring_tip - spring_root:.2f} mm for each preload "
            f"spring (at least {NUB_LENGTH_MM + MIN_LEVER_MM:g} mm); use a larger mirror or a "
            "narrower design.mount.flexure_slot_mm",
        )
    springs = tuple(
        flexure(
            f"spring_{'+' if su > 0 else '-'}u",
            "spring",
            su * s / 4,
            spring_root,
            spring_tip - NUB_LENGTH_MM,
            spring_top,
        )
        for su in (1.0, -1.0)
    )
    latch = flexure("latch", "latch", 0.0, middle, s / 2 + c, latch_top)
    return MountDims(
        side_mm=s,
        thickness_mm=t,
        thickness_tolerance_mm=tol,
        datum_n_mm=datum,
        floor_n_mm=floor,
        pocket_u_half_mm=a,
        pocket_v0_mm=-s / 2,
        pocket_v1_mm=POCKET_OPEN_REACH_MM,
        pads=pads,
        pad_top_n_mm=datum + design.mirror_lip_thickness_mm,
        flexures=(*springs, latch),
        preload_mm=mount.preload_mm,
    )


def check_mount(design: ResolvedDesign, mount: MountDims) -> None:
    """Raises ProfileError if a flexure would bend past PLA_YIELD_STRAIN as the thickest glass
    slides in (a small mirror's short springs), or if the springs press the glass onto its pads
    with less than PRELOAD_MIN_WEIGHTS times its weight (a thick, large glass): the figures of
    the gate's `assembly.mirror_insertion` and `assembly.mirror_capture`, from the designed
    flexures. Not part of `mount_dims`: the optics read the pocket's openings from it for any
    glass."""
    thick = mount.thickness_mm + mount.thickness_tolerance_mm
    for f in mount.flexures:
        strain = f.strain(mount.insertion_deflection_mm(f))
        if strain > PLA_YIELD_STRAIN:
            raise fail(
                design,
                "design.mirror.side_mm",
                f"the {mount.side_mm:g} mm mirror leaves its {f.name} {f.lever_mm:.1f} mm long: "
                f"the {thick:g} mm glass would bend it {100 * strain:.1f} % as it slides in (at "
                f"most {100 * PLA_YIELD_STRAIN:g} % for PLA); use a larger mirror",
            )
    force, weight = mount.preload_force_n(), mount.glass_weight_n()
    if force < PRELOAD_MIN_WEIGHTS * weight:
        raise fail(
            design,
            "design.mirror.thickness_mm",
            f"the {mount.side_mm:g} mm x {mount.thickness_mm:g} mm glass weighs {weight:.2f} N "
            f"and its springs press it onto its pads with {force:.2f} N, {force / weight:.1f} x "
            f"its weight (at least {PRELOAD_MIN_WEIGHTS:g} x, so it stays on its datum in any "
            "pose); use thinner or smaller glass",
        )
