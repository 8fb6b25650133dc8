"""`analyze`: the optics numbers of a profile's design, without CAD, written (through the same
staging as `build`) to DIR/<profile name>.analysis/, never into a build's folder."""

from __future__ import annotations

import argparse
import json

from adapter.commands.common import add_profile_args, output_dir, sentence, write_json

HELP = "print the optics numbers of a design (no CAD) and write them as JSON"
EXAMPLES = """examples:
  python -m adapter analyze phones/mi_a2.yaml
  python -m adapter analyze phones/mi_a2.yaml --set design.mirror.angle_deg=50 --json
  python -m adapter analyze phones/mi_a2_optimized.yaml --keypoint-noise-px 5
"""


def register(sub) -> None:
    from adapter.keypoint_noise import KEYPOINT_NOISE_PX

    p = sub.add_parser(
        "analyze",
        help=HELP,
        description=sentence(HELP),
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p)
    p.add_argument("--json", action="store_true", help="also print the JSON to stdout")
    p.add_argument(
        "--no-plots", action="store_true", help="skip ray_diagram.svg/png and dmin_vs_beta.svg/png"
    )
    p.add_argument(
        "--keypoint-noise-px",
        type=float,
        default=KEYPOINT_NOISE_PX,
        metavar="P",
        help="keypoint noise per image coordinate behind the predicted body-length error, in "
        f"full-size pixels (default {KEYPOINT_NOISE_PX:g}: OpenPose is off by a few px)",
    )
    p.set_defaults(run=run)


def run(args) -> int:
    from adapter.design import resolve
    from adapter.keypoint_noise import check_keypoint_noise
    from adapter.measurement_prediction import format_predicted, predicted_errors
    from adapter.optics_summary import closed_form_analysis, format_table, model_analysis
    from adapter.outputs import staged_dir
    from adapter.profile import load_profile

    loaded = load_profile(args.profile, args.overrides)
    noise_px = check_keypoint_noise(args.keypoint_noise_px)
    folder = output_dir(args.out, f"{loaded.name}.analysis")
    design = resolve(loaded)
    result = {
        "profile": loaded.shown,
        "profile_sha256": loaded.digest(),
        "overrides": list(loaded.overrides),
        **closed_form_analysis(design),
        "model": model_analysis(design),
        "predicted_measurement_error": predicted_errors(design, noise_px),
    }
    with staged_dir(folder) as stage:
        write_json(stage / "analysis.json", result)
        written = [stage / "analysis.json"]
        if not args.no_plots:
            from adapter.optics_pictures import write_pictures

            written += write_pictures(design, stage)
    written = [folder / p.relative_to(stage) for p in written]
    if args.json:
        print(json.dumps(result, indent=2, sort_keys=True))
    else:
        print(format_table(design.phone_name, result))
        print("\n".join(format_predicted(result["predicted_measurement_error"])))
        print()
        for path in written:
            print(f"written: {path}")
    return 0
