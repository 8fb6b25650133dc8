"""`calibrate`: the two virtual cameras from image pairs of a board, against the design."""

from __future__ import annotations

import argparse
from pathlib import Path

from adapter.commands.common import add_profile_args, output_dir, sentence

HELP = "calibrate the stereo pair from board images taken through the printed adapter"
EXAMPLES = """examples:
  python -m adapter calibrate phones/mi_a2.yaml out/mi_a2.simulated/pairs
  python -m adapter calibrate phones/mi_a2.yaml photos/ --board charuco:8x6:40:30:DICT_5X5_100
"""


def register(sub) -> None:
    from adapter.calibration.boards import DEFAULT_BOARD

    p = sub.add_parser(
        "calibrate",
        help=HELP,
        description=sentence(HELP) + " IMAGES_DIR holds pairs NAME_front.EXT and "
        "NAME_back.EXT (PNG or JPEG, EXIF orientation applied). Writes stereo_calibration.yml, "
        "calibration.json and reprojection_errors.png to DIR/<profile name>.calibration/.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p)
    p.add_argument("images", metavar="IMAGES_DIR", help="folder of NAME_front/NAME_back pairs")
    p.add_argument(
        "--board",
        default=DEFAULT_BOARD,
        help="chessboard:COLSxROWS:SQUARE_MM (inner corners) or "
        f"charuco:COLSxROWS:SQUARE_MM:MARKER_MM:DICT (default {DEFAULT_BOARD})",
    )
    p.add_argument(
        "--free-principal-point",
        action="store_true",
        help="estimate the principal point and aspect ratio too (default: image centre, "
        "square pixels; boards seen through a mirror cover only part of each image)",
    )
    p.set_defaults(run=run)


def run(args) -> int:
    from adapter.calibration.boards import parse_board
    from adapter.calibration.run import run_calibration
    from adapter.profile import load_profile

    loaded = load_profile(args.profile, args.overrides)
    board = parse_board(args.board)
    target = output_dir(args.out, f"{loaded.name}.calibration")
    result = run_calibration(
        loaded,
        lambda extra: load_profile(args.profile, [*args.overrides, *extra]),
        Path(args.images),
        board,
        target,
        free_principal_point=args.free_principal_point,
    )
    vs = result["vs_design"]
    print(f"pairs used: {len(result['pairs_used'])}; skipped: {len(result['pairs_skipped'])}")
    for name, why in result["pairs_skipped"].items():
        print(f"  skipped {name}: {why}")
    for n, f in result["flips"].items():
        print(f"  {n} images flipped {f['axis']}: {f['why']}")
    applied = {k: v for k, v in result["exif_orientation"].items() if v != "none"}
    print(f"EXIF orientation applied: {applied or 'none'}")
    print(f"rms reprojection error {result['rms_px']:.3f} px (paper 1.23 px)")
    print(
        f"baseline {vs['baseline_mm']['measured']:.2f} mm "
        f"(design {vs['baseline_mm']['design']:.2f}),"
        f" virtual axes angle {vs['virtual_axes_angle_deg']['measured']:.3f} deg (design "
        f"{vs['virtual_axes_angle_deg']['design']:.3f}), mirror dihedral "
        f"{vs['mirror_dihedral_deg']['measured']:.3f} deg (design "
        f"{vs['mirror_dihedral_deg']['design']:.3f})"
    )
    pm = result["plane_distance_mean_mm"]
    print(f"plane distances (mean, mm): X {pm['X']:.2f}  Y {pm['Y']:.2f}  Z {pm['Z']:.2f} "
          "(paper 3.49 3.51 3.79)")  # fmt: skip
    print(f"written: {target}/ (stereo_calibration.yml, calibration.json, reprojection_errors.png)")
    return 0
