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
            caption="Print settings the fits assume (plate.3mf carries them)",
        ),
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
            "Slide each arm onto its rail from the rail's free end (the front arm on the "
            "screen side, the back arm on the back), clamp screw outward, and turn its screw "
            "until it just touches the rail.",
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
            f"Move each arm until its edge lines up with the long zero tick on its rail (the "
            f"design b_m {s['design_b_m_mm']:g} mm), then tighten its clamp screw. The other "
            f"ticks are {s['tick_pitch_mm']:g} mm apart; see the next section for what moving "
            "off the mark changes. On a tripod, screw the head's 1/4\" screw into the "
            "socket in the foot until the head's plate presses the foot's flat bottom: the "
            "phone lies screen up and level, the rig's weight over the screw.",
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
                f"+ moves the mirror away from the camera (b_m grows). The ticks are "
                f"{s['tick_pitch_mm']:g} mm apart ({s['ticks_each_way']} each way of the long "
                "zero tick). Set both arms to the same tick: the model assumes them equal. To "
                "check, look at the phone's camera preview: the mirror should fill the same "
                "part of the picture at every build; if one arm has moved, loosen, reset and "
                "tighten."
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
    blocks += [figures[k] for k in (*CAMERA_VIEW_FIGURES, "ray_diagram") if k in figures]
    return Section("What each camera will see", tuple(blocks), part="maker")
