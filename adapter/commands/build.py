"""`build`: build the adapter's printable parts from a profile, check them and export them
(STL per part in print orientation, a 3MF plate, a STEP assembly) to DIR/<profile name>/."""

from __future__ import annotations

import argparse

from adapter.commands.common import add_profile_args, output_dir

HELP = "build, check and export the adapter's printable parts (STL, 3MF, STEP)"
EXAMPLES = """examples:
  python -m adapter build phones/mi_a2.yaml
  python -m adapter build phones/mi_a2.yaml --out /tmp/out --set design.mirror.angle_deg=50
"""


def register(sub) -> None:
    p = sub.add_parser("build", help=HELP, description=HELP.capitalize() + ".",
                       epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_profile_args(p)
    p.set_defaults(run=run)


def run(args) -> int:
    from adapter.design import resolve
    from adapter.profile import load_profile

    loaded = load_profile(args.profile, args.overrides)
    design = resolve(loaded)
    target = output_dir(args.out, loaded.name)

    from adapter.cad.pipeline import Timer, run_build  # imports build123d

    timer = Timer()
    report = run_build(design, target, timer)
    for name, part in report["parts"].items():
        supports = "needs supports" if part["supports_needed"] else "no supports"
        size = " x ".join(f"{x:g}" for x in part["print_size_mm"])
        print(f"{name:10s} {part['volume_mm3'] / 1000:8.2f} cm^3  {part['triangles']:6d} "
              f"triangles  genus {part['genus']}  {size} mm  {supports}")
    print(f"written: {target}/ (cradle.stl, arm_front.stl, arm_back.stl, plate.3mf, "
          "assembly.step, build.json)")
    return 0
