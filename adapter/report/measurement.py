"""The report's "Predicted measurement error" section: body lengths of a standing adult at
d_min and at the working distance (`adapter.measurement_prediction`), against the paper's
measured 2.1 cm. Self-contained: `measurement_section(facts)` reads
`facts["predicted_measurement_error"]` only."""

from __future__ import annotations

from adapter.report.document import Paragraph, Section, Table


def measurement_section(facts: dict) -> Section:
    """The section (a paragraph and one table: segment x distance, rms and bias in cm)."""
    pred = facts["predicted_measurement_error"]
    at = pred["at"]
    if not at:
        return Section(
            "Predicted measurement error",
            (Paragraph(f"No prediction: {pred.get('reason', 'no common view')}."),),
        )
    labels = list(at)
    headers = ("segment", *(f"{k.replace('_', ' ')} {at[k]['distance_m']:.2f} m" for k in labels))
    segs = next(iter(at.values()))["segments"]
    rows = [
        (
            seg.replace("_", " "),
            *(_cell(at[k]["segments"][seg]) for k in labels),
        )
        for seg in segs
    ]
    rows.append(("mean absolute error", *(_num(at[k]["mean_abs_cm"]) for k in labels)))
    return Section(
        "Predicted measurement error",
        (
            Paragraph(
                f"Body lengths of a standing {pred['subject_height_m']:g} m adult (the paper's "
                f"person's proportions) measured by triangulating keypoints with "
                f"{pred['keypoint_noise_px']:g} px of noise in each full-size image "
                f"({pred['trials']} seeded Monte Carlo trials through the projection and "
                "triangulation `measure` uses). The working distance is targets.max_d_min_m. "
                f"The paper measured a {pred['paper_mean_difference_cm']:g} cm mean error on "
                "its rig (Table II). Errors grow with the square of the distance over the "
                "baseline; depth noise lengthens every segment on average (the bias)."
            ),
            Table(headers, tuple(rows)),
        ),
    )


def _num(x: float | None) -> str:
    return "out of view" if x is None else f"{x:.1f} cm"


def _cell(seg: dict) -> str:
    if seg["rms_cm"] is None:
        return "out of view"
    return f"rms {seg['rms_cm']:.1f} cm (bias {seg['bias_cm']:+.1f})"
