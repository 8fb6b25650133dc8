"""Validation of simulate -> calibrate -> measure against the design and the paper's numbers.

For each profile (the paper's Mi A2 design and the optimized one): simulate N board pairs and
the figure at d_min through the designed rig (`--cad` reads the mirrors off the built arms and
draws the adapter), calibrate noise-free and with a stated corner noise, triangulate the
figure's true keypoints with a stated keypoint noise, and print one table side by side with the
paper's (Table I, Table II, its 1.23 px and 5.4 cm).

    python bench/bench_calibration.py --scale 1 --pairs 14 --cad --corner-noise 0.87 \
        --keypoint-noise 3      # the RESULTS.md figures: full size, 7.5 min of CPU
    python bench/bench_calibration.py --scale 0.25 --pairs 14      # a quarter size, quicker

0.87 px of corner noise per coordinate gives the paper's 1.23 px rms (OpenCV's rms is over both
coordinates: 0.87 sqrt 2); 3 px of keypoint noise is `analyze`'s default.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from adapter.calibration.boards import parse_board  # noqa: E402
from adapter.calibration.files import read_calibration  # noqa: E402
from adapter.calibration.keypoints import measure  # noqa: E402
from adapter.calibration.run import run_calibration  # noqa: E402
from adapter.design import resolve  # noqa: E402
from adapter.optics import design_rig  # noqa: E402
from adapter.profile import load_profile  # noqa: E402
from adapter.simulation import simulate  # noqa: E402
from analysis.body import BODY_25  # noqa: E402

PAPER = {"rms_px": 1.23, "baseline_mm": 54.0, "plane_mm": (3.49, 3.51, 3.79), "body_cm": 2.1}


def one(profile: str, args, corner_noise: float, work: Path, images=None) -> dict:
    from PIL import Image

    loaded = load_profile(profile, [])
    design = resolve(loaded)
    board = parse_board(args.board)
    t0 = time.perf_counter()
    if images is None:
        rig = design_rig(design)
        maker = None
        if args.cad:
            from adapter.cad.assembly import build_parts, tessellate_all
            from adapter.gate.poses import built_rig
            from adapter.simulation import mesh_overlay_maker

            built = build_parts(design)
            tessellate_all(built)
            rig, _ = built_rig(built)
            maker = mesh_overlay_maker(built.placed_meshes(0.0))
        images = simulate(design, rig, board, args.pairs, args.seed, args.scale, 3, maker)
    imgs, truth = images
    sim_s = time.perf_counter() - t0
    pairs = work / f"{loaded.name}-pairs"
    pairs.mkdir(parents=True, exist_ok=True)
    for rel, img in imgs.items():
        if rel.startswith("pairs/"):
            Image.fromarray(img).save(pairs / Path(rel).name)
    target = work / f"{loaded.name}-{corner_noise}.calibration"
    t0 = time.perf_counter()
    cal = run_calibration(
        loaded, lambda extra: load_profile(profile, extra), pairs, board, target,
        corner_noise_px=corner_noise, seed=args.seed,
    )  # fmt: skip
    cal_s = time.perf_counter() - t0
    stored = read_calibration(target / "stereo_calibration.yml", loaded.name, loaded.digest())
    fig = truth["figure"]
    rng = np.random.default_rng(args.seed)
    body: dict = {}
    for label, noise in (("true", 0.0), ("noisy", args.keypoint_noise)):
        kp = {}
        for n in ("front", "back"):
            px = np.array(fig[f"keypoints_{n}_px"]) + rng.normal(0, noise, (25, 2))
            kp[n] = np.hstack([px, np.ones((25, 1))])
        m = measure(stored, kp["front"], kp["back"], BODY_25, 0.1, args.keypoint_noise, 500, 1)
        segs = m["segments_cm"]
        body[label] = {s: abs(v["length_cm"] - fig["segments_cm"][s]) for s, v in segs.items()}
        body[f"{label}_std"] = float(np.mean([v["uncertainty_cm"] for v in segs.values()]))
    return {
        "sim": truth["simulated_pair"],
        "truth": (imgs, truth),
        "cal": cal,
        "body_err_cm": body,
        "d_min_m": fig["distance_m"],
        "seconds": (sim_s, cal_s),
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scale", type=float, default=0.25)
    p.add_argument("--pairs", type=int, default=14)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--board", default="chessboard:9x6:40")
    p.add_argument("--corner-noise", type=float, default=0.5, help="px, at the images' size")
    p.add_argument("--keypoint-noise", type=float, default=1.0, help="px, at the images' size")
    p.add_argument("--cad", action="store_true", help="mirrors read off the built arms")
    args = p.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for profile in ("phones/mi_a2.yaml", "phones/mi_a2_optimized.yaml"):
            clean = one(str(ROOT / profile), args, 0.0, Path(tmp))
            print(f"{profile}: simulate / calibrate {clean['seconds']}", file=sys.stderr)
            noisy = one(str(ROOT / profile), args, args.corner_noise, Path(tmp), clean["truth"])
            print(f"{profile}: noisy calibrate {noisy['seconds'][1]:.0f} s", file=sys.stderr)
            clean["truth"] = noisy["truth"] = None  # the images: 1.3 GB a profile at full size
            rows.append((profile, clean, noisy))
    print(
        f"scale {args.scale} ({args.pairs} pairs, seed {args.seed}, board {args.board}); "
        f"corner noise {args.corner_noise} px, keypoint noise {args.keypoint_noise} px"
    )
    head = ["quantity", "paper (measured)"]
    for profile, _, _ in rows:
        name = Path(profile).stem
        head += [f"{name} noise-free", f"{name} {args.corner_noise} px"]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))

    def line(label, paper, fn):
        cells = [label, paper]
        for _, c, n in rows:
            cells += [fn(c), fn(n)]
        print("| " + " | ".join(cells) + " |")

    vs = lambda r: r["cal"]["vs_design"]  # noqa: E731
    line("rms reprojection error (px)", "1.23", lambda r: f"{r['cal']['rms_px']:.3f}")
    line(
        "baseline (mm): measured / design",
        "54 / 50 (assumed)",
        lambda r: f"{vs(r)['baseline_mm']['measured']:.2f} / {vs(r)['baseline_mm']['design']:.2f}",
    )
    line(
        "virtual axes angle (deg): measured / design",
        '"slight"',
        lambda r: (
            f"{vs(r)['virtual_axes_angle_deg']['measured']:.3f} / "
            f"{vs(r)['virtual_axes_angle_deg']['design']:.3f}"
        ),
    )
    line(
        "baseline / axes angle of the simulated rig (mirrors as built)",
        "-",
        lambda r: (
            f"{r['sim']['baseline_mm']:.2f} mm / {r['sim']['virtual_axes_angle_deg']:.3f} deg"
        ),
    )
    line(
        "mirror dihedral (deg): measured / design",
        "-",
        lambda r: (
            f"{vs(r)['mirror_dihedral_deg']['measured']:.3f} / "
            f"{vs(r)['mirror_dihedral_deg']['design']:.3f}"
        ),
    )
    line(
        "equal-mirror beta / b_m estimate",
        "-",
        lambda r: (
            f"{vs(r)['equal_mirrors_estimate']['angle_deg']:.2f} deg / "
            f"{vs(r)['equal_mirrors_estimate']['distance_mm']:.2f} mm"
        ),
    )
    line(
        "plane distance X / Y / Z mean (mm, Table I)",
        "3.49 / 3.51 / 3.79",
        lambda r: " / ".join(f"{r['cal']['plane_distance_mean_mm'][k]:.2f}" for k in "XYZ"),
    )
    line(
        "distance from the calibrated plane, mean (mm)",
        "-",
        lambda r: f"{r['cal']['plane_distance_mean_mm']['plane']:.2f}",
    )
    line("figure distance (m)", "about 3.7-4.5", lambda r: f"{r['d_min_m']:.2f}")
    body = lambda r, k: np.mean(list(r["body_err_cm"][k].values()))  # noqa: E731
    line(
        "body lengths, true keypoints: mean abs error (cm)", "-", lambda r: f"{body(r, 'true'):.2f}"
    )
    line(
        f"body lengths, {args.keypoint_noise} px keypoint noise: mean abs error (cm)",
        "2.1 (Table II)",
        lambda r: f"{body(r, 'noisy'):.2f}",
    )
    line(
        "  worst segment (cm)",
        "5.1 (lower leg)",
        lambda r: "{} {:.2f}".format(*max(r["body_err_cm"]["noisy"].items(), key=lambda kv: kv[1])),
    )
    line(
        "  predicted std per segment, mean (cm)",
        "-",
        lambda r: f"{r['body_err_cm']['noisy_std']:.2f}",
    )
    line("simulate / calibrate (s)", "-", lambda r: "{:.0f} / {:.0f}".format(*r["seconds"]))


if __name__ == "__main__":
    main()
