"""The coupon's refusals, worded for the maker: what is wrong, in the project's one-line form
`file: yaml.path = value: rule`, and what to change (`adapter.cad.coupon` finds them; the
command fills in the values, `adapter.commands.common.located`). No CAD here."""

from __future__ import annotations

from adapter.design import ResolvedDesign
from adapter.errors import ProfileError
from adapter.sizing.base import fail

PIECE_GROWS_WITH = {
    "pocket": ("design.mirror.side_mm", "the mirror pocket, which grows with the mirror"),
    "slider": ("design.mirror.side_mm", "the slider, whose carriage grows with the arm"),
    "rail": ("design.slider.travel_mm", "the rail, as long as the slider's travel both ways"),
    "cradle_end": ("phone.body.width_mm", "the cradle end, as wide as the phone"),
}
"""Per coupon piece: the profile value its size follows most, and the piece in words."""


def mass_refusal(design: ResolvedDesign, piece_g: dict[str, float], max_g: float) -> ProfileError:
    """A coupon heavier than `max_g` grams, blamed on the value the heaviest piece grows
    with; the way out is the full print (the coupon is only a shortcut to test the fits)."""
    name, grams = max(piece_g.items(), key=lambda kv: kv[1])
    path, what = PIECE_GROWS_WITH[name.rstrip("_0123456789")]
    return fail(
        design,
        path,
        f"the coupon would weigh {sum(piece_g.values()):.1f} g of PLA, {grams:.1f} g of it "
        f"{what}: more than the {max_g:g} g of a few-minute test print; test the fits on the "
        f"full parts instead (`build` writes them)",
    )


def bed_refusal(
    design: ResolvedDesign, sizes_mm: dict[str, tuple[float, float]], gap_mm: float
) -> ProfileError:
    """Coupon pieces that do not fit on the profile's bed together."""
    p = design.printer
    pieces = ", ".join(f"{x:.0f} x {y:.0f}" for x, y in sizes_mm.values())
    return fail(
        design,
        "printer.bed_x_mm",
        f"the coupon's {len(sizes_mm)} pieces ({pieces} mm) do not fit side by side, "
        f"{gap_mm:g} mm apart, on a {p.bed_x_mm:g} x {p.bed_y_mm:g} mm bed; set "
        f"printer.bed_x_mm and printer.bed_y_mm to your printer's bed",
    )


def solid_failure(exc: Exception) -> str:
    """A coupon piece whose cut from the full part is not one valid solid (a fault of the
    tool, not of the profile): a check failure that says so."""
    return (
        f"coupon.solid: {exc} (target one valid solid per piece); this is the tool's "
        "fault, not the profile's: please report it with the profile, and test the fits on "
        "the full parts (`build` writes them)"
    )
