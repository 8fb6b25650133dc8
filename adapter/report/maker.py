"""The maker's part of the report: what you get, what to buy, how to print, the numbered
assembly steps with a picture each, how to set the slider, and what each camera will see.

Built from the facts (`report.json`: "maker", "bom", "parts", "model_as_built") and the
pictures; `CAMERA_VIEW_FIGURES` is the hook for pictures of what each camera sees (the
`simulate` command's images when it provides them).
"""

from __future__ import annotations

from adapter.report.document import Figure, Interactive, Items, Paragraph, Section, Step, Table
from adapter.report.maker_facts import print_settings_rows

CAMERA_VIEW_FIGURES = (
    "camera_sim_front",
    "camera_sim_back",
    "camera_view_front",
    "camera_view_back",
)
"""Figure names the "What each camera will see" section shows: each camera's raw image
ray-traced through the built adapter (`adapter.report.simulated_views`, as `simulate` renders
it), then the optics model's drawing of the mirror in that picture
(`adapter.report.camera_views`)."""


ZERO_MARK = (
    "The scale is cut into each rail's top face: a line every slider tick, the 0 line twice "
    "as wide, and numbers (mm, + away from the phone) beside every 5 mm line"
)
"""How the slider's scale looks on the print (`adapter.cad.rail`: scale_cutters,
scale_labels)."""


def _f(x, digits=2, unit="") -> str:
    if x is None:
        return "n/a"
    return f"{x:.{digits}f}{(' ' + unit) if unit else ''}"


def what_you_get(facts: dict) -> Section:
    m, meas = facts["model_as_built"], facts["maker"]["measurement"]
    rows = tuple(
        (
            f"{r['distance_m']:.2f} m ({r['what']})",
            _f(r["dz_per_px_mm"], 1, "mm"),
            _f(None if r["dz_per_px_mm"] is None else r["dz_per_px_mm"] / 10, 2, "cm"),
        )
        for r in meas["depth_error"]
    )
    t = facts["profile"]["resolved"]["targets"]
    return Section(
        "What you get",
        (
            Items(
                (
                    f"Nearest distance at which the whole subject ({t['subject_height_m']:g} m "
                    f"tall) is in both views: d_min {_f(m['d_min_m'])} m "
                    f"(target at most {t['max_d_min_m']:g} m).",
                    f"Stereo baseline (distance between the two virtual cameras): "
                    f"{_f(m['baseline_mm'], 1)} mm (target at least {t['min_baseline_mm']:g} mm).",
                    f"Common view at d_min: {_f(m['common_fov_pct'], 1)} % of the views overlap "
                    f"(target at least {t['min_common_fov_pct']:g} %).",
                    f"Expected depth error: {meas['formula']}, with f = {meas['focal_px']:g} px "
                    f"and B = {_f(meas['baseline_mm'], 1)} mm (table below).",
                )
            ),
            Table(
                ("subject distance", "depth per pixel of disparity", "(cm)"),
                rows,
                caption="Depth error per pixel of disparity error (a good calibration and "
                "matcher reach a fraction of a pixel)",
            ),
        ),
        part="maker",
    )


def what_to_buy(facts: dict) -> Section:
    rows = tuple(
        (x["item"], str(x["count"]), x["size"], x["for"], x["tolerance"], "; ".join(x["search"]))
        for x in facts["maker"]["shopping"]
    )
    return Section(
        "What to buy",
        (
            Table(("item", "count", "size", "what it is for", "tolerance", "search for"), rows),
            Paragraph(
                "A first-surface (front-coated) mirror reflects at its front face; an ordinary "
                "bathroom mirror reflects at its back and gives a faint second (ghost) image. "
                "Keep the protective film on until the glass is in its pocket, and hold it by "
                "its edges: the coating scratches."
            ),
        ),
        part="maker",
    )


def _stray_pct(facts: dict) -> dict[str, float]:
    """Each camera's stray view (% of its picture that looks past the mirror) from the gate."""
    out = {}
    for c in facts["checks"]:
        if c["name"].startswith("optics.stray_view.") and c["number"] is not None:
            out[c["name"].rsplit(".", 1)[1]] = c["number"]
    return out


def matte_black(facts: dict) -> Paragraph:
    """Why the parts are best printed in matte black, and what the hood does."""
    stray = _stray_pct(facts)
    worst = max(stray.values()) if stray else None
    hood = facts["profile"]["resolved"]["design"]["hood"]["enabled"]
    text = (
        "Print the arms (the cradle too, if you can) in matte black PLA: light-coloured or "
        "glossy plastic beside the mirror scatters room light into the lens, a veil of flare "
        "over the picture, and the arm's faces show at the picture's edge."
    )
    if worst is not None and hood:
        text += (
            f" Each arm carries a hood past its mirror's far edge: at most {worst:.1f} % of a "
            "camera's picture still looks past the mirror into the room."
        )
    elif worst is not None:
        text += (
            f" Without a hood up to {worst:.0f} % of each camera's picture looks straight "
            "past the mirror at the ceiling or the floor; design.hood.enabled: true adds a "
            "hood to each arm that stops it (a heavier arm, the glass slides in through a "
            "slot in the hood)."
        )
    return Paragraph(text)


def how_to_print(facts: dict, figures: dict[str, Figure]) -> Section:
    times, fil = facts["maker"]["print_time"], facts["bom"]["filament_g"]
    rows = tuple(
        (
            n,
            " x ".join(f"{x:g}" for x in p["print_size_mm"]),
            f"{fil[n]:.1f}",
            f"{times['minutes'][n]:.0f}",
            "yes" if p["supports_needed"] else "no",
            p["supports_note"],
        )
        for n, p in facts["parts"].items()
    )
    blocks = [
        Paragraph(
            "Print the three parts from plate.3mf (already laid out on the bed) or from one STL "
            "each (already in print orientation, on z = 0). Times: "
            f"{times['source']}; all three: about {times['total_minutes'] / 60:.1f} h."
        ),
        Table(
            ("part", "size on the bed (mm)", "PLA (g)", "time (min)", "supports", "how it lies"),
            rows,
        ),
        Table(
            ("setting", "value"),
            print_settings_rows(facts["profile"]["resolved"]["printer"]["nozzle_mm"]),
            caption="Print settings the fits assume (plate.3mf carries all of them but the "
            "material's temperatures: use your filament's)",
        ),
        matte_black(facts),
    ]
    blocks += [figures[k] for k in sorted(figures) if k.startswith("part_")]
    return Section("Print the parts", tuple(blocks), part="maker")


def assembly_steps(facts: dict, figures: dict[str, Figure]) -> Section:
    b, s = facts["bom"], facts["maker"]["slider"]
    nut = "nut" in b["nuts_or_inserts"]["item"]
    holder = (
        "Drop an M3 nut into the hex slot beside each clamp hole (a dab of tape keeps it there)"
        if nut
        else "Press an M3 heat-set insert into each clamp hole with a soldering iron at about "
        "220 C; let it cool before the screw goes in"
    )
    screws = facts["maker"]["screws"]
    where = "; ".join(f"{x['count']} in the {x['part']}" for x in screws) or "none found"
    steps = [
        Step(
            1,
            "Check the prints",
            "Remove any brim; the rails must be smooth and the pockets clean. Try each arm on "
            "its rail: it must slide by hand without rocking (sand the rail, not the channel).",
            figures.get("exploded"),
        ),
        Step(
            2,
            "Fit the nuts or inserts",
            f"{holder}. There is one clamp per arm and one phone clamp in the cradle's side "
            f'wall ({where}). Slide the 1/4"-20 nut flat into the slot in the end of the foot '
            "under the cradle, flats first, until it sits over the round hole in the foot's "
            "bottom: the tripod's screw goes into it from below.",
            figures.get("step_screws"),
        ),
        Step(
            3,
            "Put the glass in",
            f"Each arm's pocket takes one {b['mirrors']['size']} mirror, reflecting side out "
            "(toward the camera, away from the pocket's floor). Slide it into the pocket from "
            "its open end, along the seat and down the mirror's slope, over the latch, until "
            "it clicks past the latch's catch against the far wall: the two floor springs "
            "press it onto the three datum pads. No glue. To take it out, press the latch "
            "down with a fingernail and slide the glass back out. Peel the film last. To "
            "tell the reflecting side: "
            "touch it with a pen tip; on the coated side the tip meets its reflection with "
            "no gap.",
            figures.get("step_glass"),
        ),
        Step(
            4,
            "Put the arms on the rails",
            "Thread each arm's clamp screw into its nut or insert a few turns, its tip still "
            "clear of the channel (the screw's tip is the slider's end stop: with it in, the "
            "arm cannot go on or come off). Slide each arm onto its rail from the rail's free "
            "end (the front arm on the screen side, the back arm on the back), clamp screw "
            "outward, then turn the screw in until its tip sits in the groove along the "
            "rail's face and just touches its floor.",
            figures.get("step_screws"),
        ),
        Step(
            5,
            "Put the phone in",
            "Stick a 1 mm felt or TPU pad on the phone clamp's screw tip first (nothing hard "
            "on the phone's edge). Slide the phone (without its case unless the profile "
            "allows for it) into the cradle until its end touches the end wall, cameras "
            "toward the mirrors: the spring tongue in the back plate presses the screen onto "
            "the three pads inside the front plate. Then turn the clamp's screw until the "
            "phone no longer moves sideways. Do not over-tighten: PLA creeps.",
            figures.get("step_phone"),
        ),
        Step(
            6,
            "Set the sliders to their mark",
            f"{ZERO_MARK}. Move each arm until its carriage's end nearest the phone lines up "
            f"with the 0 line (the design b_m {s['design_b_m_mm']:g} mm), then tighten its "
            f"clamp screw. The other lines are {s['tick_pitch_mm']:g} mm apart; see the next "
            "section for what moving off the mark changes. On a tripod, screw the head's "
            "1/4\" screw into the socket in the foot until the head's plate presses the foot's "
            "flat bottom: the phone lies screen up and level, the rig's weight over the screw.",
            figures.get("assembly"),
        ),
    ]
    tools = "a 2.5 mm hex key (M3 socket head)" + ("" if nut else " and a soldering iron")
    blocks: list = [Paragraph(f"You need {tools}."), *steps]
    return Section("Assemble it", tuple(blocks), part="maker")


def live_view(view: Interactive | None) -> Section | None:
    if view is None:
        return None
    return Section(
        "3D view",
        (
            Paragraph(
                "Drag to turn, scroll to zoom, right-drag to pan; the boxes show or hide each "
                "part, the ray bundles of both cameras and the arms at the two ends of the "
                "slider's travel."
            ),
            view,
        ),
        part="maker",
    )


def set_the_slider(facts: dict) -> Section:
    s = facts["maker"]["slider"]
    rows = tuple(
        (
            f"{r['offset_mm']:+g}",
            f"{s['design_b_m_mm'] + r['offset_mm']:g}",
            _f(r["d_min_m"], 2),
            _f(r["baseline_mm"], 1),
            _f(r["common_fov_pct"], 1),
        )
        for r in s["over_travel"]
    )
    target = facts["profile"]["resolved"]["targets"]["max_d_min_m"]
    off = [r for r in s["over_travel"] if r["d_min_m"] is None or r["d_min_m"] > target]
    warn = (
        "Off the mark the design can miss its targets: "
        + ", ".join(f"at {r['offset_mm']:+g} mm d_min is {_f(r['d_min_m'])} m" for r in off)
        + f" (target at most {target:g} m)."
        if off
        else f"Over the whole travel d_min stays within the {target:g} m target."
    )
    return Section(
        "Set and check the slider",
        (
            Paragraph(
                f"Each arm slides {s['travel_mm']:g} mm either way along its camera's axis; "
                f"+ moves the mirror away from the camera (b_m grows). The lines are "
                f"{s['tick_pitch_mm']:g} mm apart ({s['ticks_each_way']} each way of the 0 "
                "line); read each against the end of the arm's carriage nearest the phone. Set "
                "both arms to the same line: the model assumes them equal. To check, look at "
                "the phone's camera preview: the mirror should fill the same part of the "
                "picture each time you set the adapter up; if one arm has moved, loosen, reset "
                "and tighten."
            ),
            Table(
                ("slider (mm)", "b_m (mm)", "d_min (m)", "baseline (mm)", "common view (%)"),
                rows,
                caption="What moving off the mark does (3D model on the poses read off the "
                "built arms at each offset)",
            ),
            Paragraph(warn),
        ),
        part="maker",
    )


def what_cameras_see(facts: dict, figures: dict[str, Figure]) -> Section:
    m = facts["model_as_built"]
    views = {v["name"]: v for v in m["views"]}
    blocks: list = [
        Paragraph(
            "Each camera sees the scene in its mirror, turned over (flip each picture along "
            f"its {facts['stereo_pair']['flip_image_axis']} axis before matching). The mirror "
            f"fills {_f(views['front']['image_fill_pct'], 0)} % of the front camera's picture "
            f"and {_f(views['back']['image_fill_pct'], 0)} % of the back camera's; the rest "
            "shows the arm and the room beside it. A subject at d_min fills the common view "
            "from head to foot."
        )
    ]
    stray = _stray_pct(facts)
    share = f" (up to {max(stray.values()):.0f} % of each picture here)" if stray else ""
    blocks.append(
        Paragraph(
            "Before you record, lock exposure and focus on the subject seen in the mirror, in "
            "both cameras (in most camera apps: press and hold on the subject until AE/AF lock "
            "shows). Left automatic, the exposure meters the whole picture, the arm and the "
            f"part that looks past the mirror at a bright ceiling, floor or window{share} "
            "included, and darkens or washes out the subject; the focus hunts between the "
            "mirror's edge a few centimetres away and the subject metres away; and the two "
            "cameras drift apart in brightness, which stereo matching does not forgive."
        )
    )
    blocks += [figures[k] for k in (*CAMERA_VIEW_FIGURES, "ray_diagram") if k in figures]
    return Section("What each camera will see", tuple(blocks), part="maker")


def calibrate_it(facts: dict) -> Section:
    """After assembly: take calibration pairs, calibrate, measure (docs/calibration.md)."""
    profile = facts["profile"]["file"]
    stem = profile.rsplit("/", 1)[-1].removesuffix(".yaml")
    return Section(
        "Calibrate it",
        (
            Paragraph(
                "The numbers above are the design's; a calibration gives your adapter's own. "
                "docs/calibration.md has the details; in short:"
            ),
            Items(
                (
                    "Print a chessboard (9 x 6 inner corners of 40 mm squares is the default) "
                    "or a ChArUco board flat and rigid, and measure its squares.",
                    "Set the sliders to their mark and tighten them, turn the camera's "
                    "autofocus and auto-zoom off, and take 10 to 20 pairs, each one photo from "
                    "the front and one from the back camera with the phone and the board held "
                    "still between them (most phones take them one after the other), the "
                    "board filling as much of the mirror's view as it can, tilted in "
                    "different directions. Name them NAME_front.jpg and NAME_back.jpg in one "
                    "folder.",
                    f"Run `python -m adapter calibrate {profile} PHOTOS_FOLDER --board "
                    f"chessboard:9x6:SQUARE_MM`: it writes out/{stem}.calibration/ with the "
                    "calibrated pair and compares it with the predicted one below "
                    "(stereo_pair.yml; baseline "
                    f"{facts['stereo_pair']['baseline_mm']:.1f} mm).",
                    f"Then `python -m adapter measure {profile} --calibration "
                    f"out/{stem}.calibration/stereo_calibration.yml --front F.json --back "
                    "B.json` gives body lengths from OpenPose keypoints of one pair.",
                    "Recalibrate whenever a slider or a mirror has been moved, and check the "
                    "calibration after the phone has been taken out and put back.",
                )
            ),
        ),
        part="maker",
    )
