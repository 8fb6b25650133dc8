"""The design-review report's text: a `Document` made from the build's facts
(`adapter.report.facts`) and its pictures, rendered to report.html and report.md."""

from __future__ import annotations

from adapter.gate.occlusion import RAY_PITCH_MM
from adapter.report import maker
from adapter.report.document import Document, Figure, Interactive, Paragraph, Section, Table
from adapter.report.measurement import measurement_section


def _f(x, digits=3, unit="") -> str:
    if x is None:
        return "n/a"
    return f"{x:.{digits}f}{(' ' + unit) if unit else ''}"


def _verdict(check: dict) -> str:
    """pass, FAIL, or warn for a failed advisory check (reported, not blocking)."""
    if check["passed"]:
        return "pass"
    return "warn" if check.get("advisory") else "FAIL"


def _targets(facts: dict) -> Section:
    rows = tuple(
        (c["name"], _verdict(c), c["value"], c["target"], c["detail"]) for c in facts["checks"]
    )
    return Section(
        "Checks and targets",
        (
            Paragraph(
                "Every check of the design gate, as it ran on the geometry that was built "
                "(optics on the poses read off the arms, interference, occlusion, each part's "
                "validity and printability, and any other check the gate runs)."
            ),
            Table(("check", "result", "value", "target", "detail"), rows),
        ),
    )


def _optics(facts: dict, figures: dict[str, Figure]) -> Section:
    m, cf = facts["model_as_built"], facts["closed_form"]["closed_form"]
    views = {v["name"]: v for v in m["views"]}
    rows = []
    for label, key, cf_key, digits in (
        ("alpha_virtual (deg)", "alpha_virtual_deg", "alpha_virtual_deg", 3),
        ("inner ray (deg)", "inner_ray_deg", None, 3),
        ("outer ray (deg)", "outer_ray_deg", None, 3),
        ("extent across the figure plane (deg)", "across_deg", None, 2),
        ("real image filled by the mirror (%)", "image_fill_pct", None, 1),
    ):
        for cam in ("front", "back"):
            closed = _f(cf[cam][cf_key], digits) if cf_key else "-"
            rows.append((f"{label}, {cam}", closed, _f(views[cam][key], digits)))
    rows += [
        ("d_min (m)", _f(cf["front"]["d_min_m"], 3), _f(m["d_min_m"], 3)),
        ("d_min, subject placed freely (m)", "-", _f(m["d_min_free_m"], 3)),
        (
            "common FOV at d_min (%)",
            _f(cf["front"]["common_fov_pct"], 1),
            _f(m["common_fov_pct"], 1),
        ),
        ("baseline (mm)", _f(facts["closed_form"]["baseline_mm"], 2), _f(m["baseline_mm"], 2)),
        ("angle between the virtual axes (deg)", "-", _f(m["axis_angle_deg"], 2)),
    ]
    dz = m["dz_per_px_mm"]
    bound = (
        f"d_min is set by the {m['d_min_bound']}: {m['d_min_detail']}."
        if m["d_min_m"] is not None
        else f"The views never hold the subject: {m['d_min_reason']}."
    )
    slider = tuple(
        (
            f"{float(off):+g}",
            _f(r["d_min_m"], 3),
            _f(r["baseline_mm"], 2),
            _f(r["common_fov_pct"], 1),
        )
        for off, r in facts["model_over_slider"].items()
    )
    clear = ", ".join(
        f"{k}: {v[0]:.1f} x {v[1]:.1f} mm" for k, v in facts["clear_aperture_mm"].items()
    )
    blocks = [
        Paragraph(
            "The 3D model runs on the mirror poses read back off the built arms, with each "
            f"mirror cut to the part its datum pads and rim leave clear ({clear}). "
            "The paper's closed form assumes the whole mirror inside the real field of "
            "view, the inner rays binding and a 2D rig; it is shown for comparison, with "
            "the same baseline."
        ),
        Table(("quantity", "paper's closed form", "3D model, as built"), tuple(rows)),
        Paragraph(bound),
        Paragraph(
            f"Depth per pixel of disparity (f {m['focal_px']:.0f} px): "
            f"{_f(dz.get('1m'), 1)} mm at 1 m, {_f(dz.get('2m'), 1)} mm at 2 m, "
            f"{_f(dz.get('d_min'), 1)} mm at d_min; at d_min that is "
            f"{_f(m['segment_40cm_error_pct'], 1)} % of a 40 cm body segment."
        ),
        Table(
            ("slider offset (mm)", "d_min (m)", "baseline (mm)", "common FOV (%)"),
            slider,
            caption="Over the baseline slider's travel",
        ),
    ]
    blocks += [figures[k] for k in ("dmin_vs_beta",) if k in figures]
    return Section("Optics", tuple(blocks))


def _occlusion(facts: dict) -> Section:
    rows = []
    for off, per_cam in facts["occlusion"].items():
        for cam, r in per_cam.items():
            near = min(
                (o for o in r["obstructions"] if o["obstacle"] != f"arm_{cam}"),
                key=lambda o: o["clearance_mm"],
                default=None,
            )
            blockers = [
                o["obstacle"]
                for o in r["obstructions"]
                if o["blocked_rays"] or o["intrusion_mm3"] > 1e-3
            ]
            rows.append(
                (
                    f"{float(off):+g}",
                    cam,
                    str(r["rays"]),
                    str(r["blocked"]),
                    f"{r['common_blocked']} of {r['common_rays']}",
                    ", ".join(blockers) or "nothing",
                    f"{near['obstacle']} {near['clearance_mm']:.2f} mm" if near else "-",
                )
            )
    return Section(
        "Occlusion",
        (
            Paragraph(
                f"Rays from each camera to its mirror and on into the scene, on a "
                f"{RAY_PITCH_MM:g} mm grid over the usable mirror, are cast against the "
                "cradle, both arms, the phone dummy and the other mirror; the rays' volumes "
                "are also intersected with every part exactly. A 1 mm obstruction at the "
                "mirror cannot hide between rays at this pitch."
            ),
            Table(
                (
                    "slider (mm)",
                    "view",
                    "rays",
                    "blocked",
                    "blocked in the common view",
                    "blocked by",
                    "nearest other part",
                ),
                tuple(rows),
            ),
        ),
    )


def _parts(facts: dict, figures: dict[str, Figure]) -> Section:
    fil = facts["bom"]["filament_g"]
    rows = tuple(
        (
            n,
            f"{p['volume_mm3'] / 1000:.2f}",
            f"{fil[n]:.1f}",
            str(p["genus"]),
            " x ".join(f"{x:g}" for x in p["print_size_mm"]),
            "yes" if p["supports_needed"] else "no",
            p["supports_note"],
        )
        for n, p in facts["parts"].items()
    )
    blocks = [
        Table(
            (
                "part",
                "volume (cm^3)",
                "PLA (g)",
                "genus",
                "print size (mm)",
                "supports",
                "printing note",
            ),
            rows,
        )
    ]
    return Section("Parts", tuple(blocks))


def _bom(facts: dict) -> Section:
    b = facts["bom"]
    rows = tuple(
        (x["item"], str(x["count"]), x["size"])
        for x in (b["mirrors"], b["screws"], b["nuts_or_inserts"], b["tripod_nut"])
    )
    rows += (
        (
            f"filament (PLA, {b['filament_density_g_cm3']:g} g/cm^3, solid)",
            "",
            f"{b['filament_total_g']:.1f} g",
        ),
    )
    return Section("Bill of materials", (Table(("item", "count", "size"), rows),))


def _stereo(facts: dict) -> Section:
    s = facts["stereo_pair"]

    def mat(m):
        return "; ".join(" ".join(f"{x:.4g}" for x in row) for row in m)

    rows = (
        ("K1 (back camera)", mat(s["K1"])),
        ("K2 (front camera)", mat(s["K2"])),
        ("R (camera 1 to camera 2)", mat(s["R"])),
        ("T (mm)", " ".join(f"{x:.3f}" for x in s["T_mm"])),
        ("baseline", f"{s['baseline_mm']:.2f} mm"),
        ("relative rotation", f"{s['rotation_angle_deg']:.2f} deg"),
        ("image flip", f"mirror every image along its {s['flip_image_axis']} axis first"),
        ("distortion", s["distortion"]),
    )
    return Section(
        "Predicted stereo pair",
        (
            Paragraph(
                "What a calibration of the two virtual cameras should find (OpenCV "
                "conventions, x2 = R x1 + T). The same numbers are in stereo_pair.yml, "
                "readable with cv2.FileStorage, to compare with your own calibration."
            ),
            Table(("quantity", "value"), rows),
        ),
    )


def _profile(facts: dict) -> Section:
    p = facts["profile"]
    est = p["estimated_fields"]
    rows = (
        ("file", p["file"]),
        ("extends", " -> ".join(p["chain"])),
        ("overrides", ", ".join(p["overrides"]) or "none"),
        ("SHA-256", p["sha256"]),
        ("estimated numbers", f"{p['estimated_pct']:.0f} %"),
    )
    blocks = [Table(("", ""), rows)]
    if est:
        blocks.append(
            Paragraph(
                "Estimated (not sourced or measured): "
                + ", ".join(est)
                + ". Measure them before trusting the numbers above."
            )
        )
    design = p["resolved"]["design"]
    flat = []

    def walk(prefix, node):
        for k, v in node.items():
            if isinstance(v, dict):
                walk(f"{prefix}{k}.", v)
            else:
                flat.append((f"design.{prefix}{k}", str(v)))

    walk("", design)
    blocks.append(Table(("design value", ""), tuple(flat), caption="The resolved design"))
    return Section("Profile", tuple(blocks))


def _versions(facts: dict) -> Section:
    rows = tuple((k, v) for k, v in facts["versions"].items())
    if facts["build_date"]:
        rows += (("build date (SOURCE_DATE_EPOCH)", facts["build_date"]),)
    files = tuple((k, v[:16]) for k, v in facts["files_sha256"].items())
    return Section(
        "Tools and files",
        (Table(("tool", "version"), rows), Table(("file", "SHA-256 (first 16)"), files)),
    )


def review_document(
    facts: dict, figures: dict[str, Figure], view: Interactive | None = None
) -> Document:
    """The report for one build: the maker's sections first, then the engineering evidence.
    `view` is the live 3D view (HTML only)."""
    m = facts["model_as_built"]
    failed = [c for c in facts["checks"] if _verdict(c) == "FAIL"]
    warned = [c for c in facts["checks"] if _verdict(c) == "warn"]
    times = facts["maker"]["print_time"]
    summary = [
        f"d_min {_f(m['d_min_m'], 2)} m, baseline {_f(m['baseline_mm'], 1)} mm, common view "
        f"{_f(m['common_fov_pct'], 1)} % (3D model on the geometry as built)",
        f"{len(facts['checks']) - len(failed) - len(warned)} of {len(facts['checks'])} checks pass"
        + (": failing " + ", ".join(c["name"] for c in failed) if failed else "")
        + (
            "; not yet met (reported, not blocking): " + ", ".join(c["name"] for c in warned)
            if warned
            else ""
        ),
        f"print {', '.join(facts['parts'])} ({facts['bom']['filament_total_g']:.0f} g of PLA, "
        f"about {times['total_minutes'] / 60:.1f} h); buy two "
        f"{facts['bom']['mirrors']['size']} mirrors and {facts['bom']['screws']['count']} M3 "
        "screws with nuts or inserts",
    ]
    if failed:
        summary.append(
            "No printable file was written: fix the failing checks (or build with "
            "--force to print anyway)."
        )
        if any(c["name"].startswith("optics.") for c in failed):
            summary.append(
                "An optics target fails: `python -m adapter optimize PROFILE` searches the "
                "mirror angle, distance and size for a layout that meets it."
            )
    sections = [
        maker.what_you_get(facts),
        maker.what_to_buy(facts),
        maker.how_to_print(facts, figures),
        maker.assembly_steps(facts, figures),
        maker.live_view(view),
        maker.set_the_slider(facts),
        maker.what_cameras_see(facts, figures),
        maker.calibrate_it(facts),
        _targets(facts),
        _optics(facts, figures),
        _occlusion(facts),
        _parts(facts, figures),
        _bom(facts),
        _stereo(facts),
        measurement_section(facts),
        _profile(facts),
        _versions(facts),
    ]
    return Document(
        f"Design review: {facts['phone']}",
        facts["status"],
        tuple(summary),
        tuple(s for s in sections if s is not None),
    )
