"""`coupon`: a small test-fit print cut from the real parts (the cradle's end with the phone's
seat and a window, one mirror pocket, one rail and its slider), written to
DIR/<profile name>.coupon/ (beside the build's folder, which a build replaces whole)."""

from __future__ import annotations

import argparse

from adapter.commands.common import add_profile_args, output_dir, sentence

HELP = "export a small test-fit coupon (cradle end and phone seat, mirror pocket, rail, slider)"
EXAMPLES = """examples:
  python -m adapter coupon phones/mi_a2.yaml
  python -m adapter coupon phones/mi_a2.yaml --out /tmp/out
"""


def register(sub) -> None:
    p = sub.add_parser(
        "coupon",
        help=HELP,
        description=sentence(HELP) + " The pieces are "
        "the full parts intersected with boxes: the same fits, sizes and "
        "builders, so they check the fits before the full print.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p, folder="<profile name>.coupon")
    p.set_defaults(run=run)


def run(args) -> int:
    from adapter.design import resolve
    from adapter.profile import load_profile

    loaded = load_profile(args.profile, args.overrides)
    design = resolve(loaded)
    # beside out/<name>/, not in it: a build swaps that whole folder in
    target = output_dir(args.out, f"{loaded.name}.coupon")

    from adapter.cad.coupon import run_coupon  # imports build123d
    from adapter.commands.common import located
    from adapter.errors import ProfileError

    try:
        report = run_coupon(design, target)
    except ProfileError as exc:  # a coupon this profile makes too heavy or too large
        raise located(exc, loaded) from exc
    for name, piece in report["pieces"].items():
        size = " x ".join(f"{x:g}" for x in piece["print_size_mm"])
        print(
            f"coupon_{name:11s} {piece['volume_mm3'] / 1000:6.2f} cm^3  {piece['mass_g']:5.1f} g"
            f"  {size} mm"
        )
    print(
        f"total {report['volume_mm3'] / 1000:.2f} cm^3, {report['mass_g']:.1f} g of PLA "
        f"(solid, {report['filament_density_g_cm3']:g} g/cm^3)"
    )
    print(
        f"written: {target}/ ({', '.join(f'coupon_{n}.stl' for n in report['pieces'])}, "
        "coupon.3mf, coupon.json)"
    )
    return 0
