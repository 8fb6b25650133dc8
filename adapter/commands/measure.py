"""`measure`: 3D keypoints and body lengths from OpenPose keypoints of a front/back pair."""

from __future__ import annotations

import argparse
from pathlib import Path

from adapter.commands.common import add_profile_args, output_dir, sentence, write_json

HELP = "triangulate OpenPose keypoints (BODY_25 or COCO-17) and measure body lengths"
EXAMPLES = """examples:
  python -m adapter measure phones/mi_a2.yaml \\
      --calibration out/mi_a2.calibration/stereo_calibration.yml \\
      --front figure_front_keypoints.json --back figure_back_keypoints.json
"""


def register(sub) -> None:
    from adapter.keypoint_noise import KEYPOINT_NOISE_PX

    p = sub.add_parser(
        "measure",
        help=HELP,
        description=sentence(HELP) + " Keypoints are in the raw images' pixels; writes "
        "measure.json to DIR/<profile name>.measure/.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p)
    p.add_argument("--calibration", required=True, metavar="FILE", help="stereo_calibration.yml")
    p.add_argument("--front", required=True, metavar="F.json", help="front image's keypoints")
    p.add_argument("--back", required=True, metavar="B.json", help="back image's keypoints")
    p.add_argument(
        "--min-confidence",
        type=float,
        default=0.3,
        help="skip keypoints under this confidence in either view (default 0.3)",
    )
    p.add_argument(
        "--keypoint-noise-px",
        type=float,
        default=KEYPOINT_NOISE_PX,
        help="keypoint noise behind each length's uncertainty, in the images' own pixels "
        f"(default {KEYPOINT_NOISE_PX:g}: OpenPose's few px at full size)",
    )
    p.set_defaults(run=run)


TRIALS = 2000
SEED = 15


def run(args) -> int:
    from adapter.calibration.files import read_calibration
    from adapter.calibration.keypoints import measure, read_keypoints
    from adapter.errors import ProfileError
    from adapter.keypoint_noise import check_keypoint_noise
    from adapter.profile import load_profile

    loaded = load_profile(args.profile, args.overrides)
    if not 0 <= args.min_confidence <= 1:
        raise ProfileError.single("--min-confidence", "", "must be in [0, 1]")
    check_keypoint_noise(args.keypoint_noise_px)
    cal = read_calibration(Path(args.calibration), loaded.name, loaded.digest())
    lf, nf, front = read_keypoints(Path(args.front))
    lb, nb, back = read_keypoints(Path(args.back))
    if lf != lb:
        raise ProfileError.single(args.back, "", f"{lb} keypoints, but the front file has {lf}")
    result = measure(
        cal, front, back, nf, args.min_confidence, args.keypoint_noise_px, TRIALS, SEED
    )
    result = {
        "profile": loaded.name,
        "profile_sha256": loaded.digest(),
        "calibration": str(args.calibration),
        "layout": lf,
        "min_confidence": args.min_confidence,
        **result,
    }
    from adapter.outputs import staged_dir

    folder = output_dir(args.out, f"{loaded.name}.measure")
    with staged_dir(folder) as stage:  # all or nothing, as every command's outputs
        write_json(stage / "measure.json", result)
    target = folder / "measure.json"
    print(f"{lf}: {result['keypoints_used']} of {len(nf)} keypoints triangulated")
    for seg, s in result["segments_cm"].items():
        if s["length_cm"] is None:
            print(f"  {seg:16s}  -      ({s['why']})")
        else:
            print(f"  {seg:16s} {s['length_cm']:6.1f} cm +/- {s['uncertainty_cm']:.1f}")
    print(f"written: {target}")
    return 0
