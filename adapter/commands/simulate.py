"""`simulate`: what the two real cameras will record through the built adapter (calibration
pairs and a standing figure at d_min), with the ground truth."""

from __future__ import annotations

import argparse

from adapter.commands.common import add_profile_args, output_dir, sentence

HELP = "ray-trace the images the two cameras will record through the built adapter"
EXAMPLES = """examples:
  python -m adapter simulate phones/mi_a2.yaml --pairs 14 --scale 0.25
  python -m adapter simulate phones/mi_a2.yaml --pairs 4 --scale 0.1 --seed 2 --no-cad
"""

DEFAULT_SCALE = 0.25
"""Default image scale: 1000 x 750 px for the Mi A2's back camera, a few seconds a pair."""


def register(sub) -> None:
    from adapter.calibration.boards import DEFAULT_BOARD

    p = sub.add_parser(
        "simulate",
        help=HELP,
        description=sentence(HELP) + " Writes DIR/<profile name>.simulated/: "
        "pairs/NAME_{front,back}.png (as the phone saves them: mirror-reversed, sensor "
        "orientation), figure/figure_{front,back}.png with OpenPose BODY_25 keypoint files, "
        "and truth.json (board poses, keypoints in 3D and in pixels).",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_profile_args(p)
    p.add_argument("--pairs", type=int, default=14, help="board pairs (default 14, the paper's)")
    p.add_argument("--board", default=DEFAULT_BOARD, help=f"board spec (default {DEFAULT_BOARD})")
    p.add_argument("--seed", type=int, default=0, help="seed of the board poses (default 0)")
    p.add_argument(
        "--scale",
        type=float,
        default=DEFAULT_SCALE,
        help="image size as a fraction of the profile's (width and height rounded; default "
        f"{DEFAULT_SCALE}; 1 = full size)",
    )
    p.add_argument(
        "--supersample",
        type=int,
        default=3,
        help="rays per pixel along each axis at edges (default 3: sub-pixel corners)",
    )
    p.add_argument(
        "--no-cad",
        action="store_true",
        help="the designed rig without the adapter's meshes (no build123d; mirrors as designed)",
    )
    p.set_defaults(run=run)


def run(args) -> int:
    import json

    from PIL import Image

    from adapter.calibration.boards import parse_board
    from adapter.design import CAMERA_NAMES, resolve
    from adapter.errors import ProfileError
    from adapter.outputs import staged_dir
    from adapter.profile import load_profile
    from adapter.simulation import mesh_overlay_maker, openpose_json, simulate

    loaded = load_profile(args.profile, args.overrides)
    design = resolve(loaded)
    board = parse_board(args.board)
    if not 1 <= args.pairs <= 200:
        raise ProfileError.single("--pairs", "", f"{args.pairs}: must be 1 to 200")
    if not 0.01 <= args.scale <= 1:
        raise ProfileError.single("--scale", "", f"{args.scale}: must be in [0.01, 1]")
    if not 1 <= args.supersample <= 8:
        raise ProfileError.single("--supersample", "", f"{args.supersample}: must be 1 to 8")
    target = output_dir(args.out, f"{loaded.name}.simulated")
    maker = None
    if args.no_cad:
        from adapter.optics import design_rig

        rig = design_rig(design)
    else:
        from adapter.cad.assembly import build_parts, tessellate_all  # imports build123d
        from adapter.gate.poses import built_rig

        built = build_parts(design)
        tessellate_all(built)
        rig, _ = built_rig(built)
        maker = mesh_overlay_maker(built.placed_meshes(0.0))
    try:
        images, truth = simulate(
            design, rig, board, args.pairs, args.seed, args.scale, args.supersample, maker
        )
    except ValueError as exc:
        raise ProfileError.single("--board", "", f"{board.text}: {exc}") from None
    truth["profile_sha256"] = loaded.digest()
    truth["mirrors"] = "read off the built arms" if not args.no_cad else "as designed (--no-cad)"
    with staged_dir(target) as stage:
        for rel, img in images.items():
            (stage / rel).parent.mkdir(parents=True, exist_ok=True)
            Image.fromarray(img).save(stage / rel)
        if "figure" in truth:
            fig = truth["figure"]
            for n in CAMERA_NAMES:
                data = openpose_json(fig[f"keypoints_{n}_px"], fig[f"keypoints_{n}_visible"])
                (stage / "figure" / f"figure_{n}_keypoints.json").write_text(json.dumps(data))
        (stage / "truth.json").write_text(json.dumps(truth, indent=1, sort_keys=True) + "\n")
    fig = f"at {truth['figure']['distance_m']} m" if "figure" in truth else "none (no d_min)"
    print(f"{len(truth['pairs'])} pairs, {truth['image_size_px']} px; figure {fig}")
    print(f"written: {target}/ (pairs/, figure/, truth.json)")
    return 0
