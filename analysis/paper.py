"""The paper's 2D closed forms (section III), exactly as written there.

They assume both mirrors at the same angle beta, the whole mirror inside the real FOV, the
inner rays binding, and a baseline b given as an input. `docs/optics.md` lists where
these stop being true; `analysis.model` is the 3D model that does not assume them.

Every function takes and returns degrees and millimetres (metres for d_min, h_FOV and the
subject height, as in the paper) and broadcasts over numpy arrays, so the optimizer and the
benchmarks can evaluate many designs at once.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np


def alpha_l_deg(side_mm, angle_deg, distance_mm):
    """alpha_L = atan(l_m cos beta / (2 b_m + l_m sin beta)): the far (lower) half of the
    mirror seen from the camera, eq. (1) with b_m_down = b_m + h_m / 2."""
    b = np.radians(angle_deg)
    return np.degrees(np.arctan(side_mm * np.cos(b) / (2 * distance_mm + side_mm * np.sin(b))))


def alpha_r_deg(side_mm, angle_deg, distance_mm):
    """alpha_R = atan(l_m cos beta / (2 b_m - l_m sin beta)): the near (upper) half, eq. (2).
    Valid for 2 b_m > l_m sin beta; past that the mirror reaches behind the camera (NaN)."""
    b = np.radians(angle_deg)
    denom = 2 * np.asarray(distance_mm, float) - side_mm * np.sin(b)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.degrees(np.arctan(side_mm * np.cos(b) / denom))
    return np.where(denom > 0, out, np.nan)


def alpha_virtual_deg(side_mm, angle_deg, distance_mm):
    """alpha_virtual = alpha_L + alpha_R: the virtual camera's FOV in the figure plane."""
    return alpha_l_deg(side_mm, angle_deg, distance_mm) + alpha_r_deg(
        side_mm, angle_deg, distance_mm
    )


def single_fov_pct(side_mm, angle_deg, distance_mm, real_fov_deg):
    """%FOV of one camera: alpha_virtual / alpha_real, in percent."""
    return 100 * alpha_virtual_deg(side_mm, angle_deg, distance_mm) / real_fov_deg


def alpha_in_deg(side_mm, angle_deg, distance_mm):
    """alpha_in = 90 + alpha_R - 2 beta: the inner ray's angle (the paper's fig. 6)."""
    return 90 + alpha_r_deg(side_mm, angle_deg, distance_mm) - 2 * np.asarray(angle_deg, float)


def d_min_m(side_mm, angle_deg, distance_mm, baseline_mm, subject_height_m):
    """d_min = (b + h_avg) / (2 tan alpha_in), in metres. NaN where alpha_in <= 0 (the inner
    rays never cross: the formula has no answer there)."""
    a_in = np.radians(alpha_in_deg(side_mm, angle_deg, distance_mm))
    with np.errstate(divide="ignore", invalid="ignore"):
        d = (np.asarray(baseline_mm, float) / 1000 + subject_height_m) / (2 * np.tan(a_in))
    return np.where(a_in > 0, d, np.nan)


def h_fov_m(d_min, real_fov_deg):
    """h_FOV = 2 d_min tan(alpha_real / 2): the height one real camera sees at d_min (m)."""
    return 2 * np.asarray(d_min, float) * np.tan(np.radians(real_fov_deg) / 2)


def common_fov_pct(d_min, real_fov_deg, subject_height_m):
    """%FOV(common) = h_avg / h_FOV, in percent (the paper's last equation)."""
    return 100 * subject_height_m / h_fov_m(d_min, real_fov_deg)


@dataclass(frozen=True)
class PaperResult:
    """All the closed-form numbers for one design (degrees, metres, percent)."""

    alpha_l_deg: float
    alpha_r_deg: float
    alpha_virtual_deg: float
    single_fov_pct: float
    alpha_in_deg: float
    d_min_m: float
    h_fov_m: float
    common_fov_pct: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def evaluate(
    side_mm: float,
    angle_deg: float,
    distance_mm: float,
    baseline_mm: float,
    real_fov_deg: float,
    subject_height_m: float,
) -> PaperResult:
    """Every closed form for one design, in the paper's order."""
    d = float(d_min_m(side_mm, angle_deg, distance_mm, baseline_mm, subject_height_m))
    return PaperResult(
        alpha_l_deg=float(alpha_l_deg(side_mm, angle_deg, distance_mm)),
        alpha_r_deg=float(alpha_r_deg(side_mm, angle_deg, distance_mm)),
        alpha_virtual_deg=float(alpha_virtual_deg(side_mm, angle_deg, distance_mm)),
        single_fov_pct=float(single_fov_pct(side_mm, angle_deg, distance_mm, real_fov_deg)),
        alpha_in_deg=float(alpha_in_deg(side_mm, angle_deg, distance_mm)),
        d_min_m=d,
        h_fov_m=float(h_fov_m(d, real_fov_deg)),
        common_fov_pct=float(common_fov_pct(d, real_fov_deg, subject_height_m)),
    )


# The paper's inputs (section III, "Selecting parameters") and its printed numbers.
PAPER_INPUTS = dict(
    side_mm=30.0,
    angle_deg=55.0,
    distance_mm=25.0,
    baseline_mm=50.0,
    real_fov_deg=80.0,
    subject_height_m=1.8,
)
PAPER_PRINTED = dict(
    alpha_virtual_deg=47.08,
    single_fov_pct=59.0,
    alpha_r_deg=34.09,
    alpha_in_deg=14.08,
    d_min_m=3.69,
    common_fov_pct=29.4,
)
