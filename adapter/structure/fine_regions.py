"""A finer strain-energy breakdown of the rails and arms, a diagnostic (`analyse(fine=True)`,
`bench/bench_structure.py --fine`): which piece of a rail or an arm takes the work, so a change
can aim at it. No build123d.

Each element named "<camera> rail" by the gate's breakdown is split, in its camera frame K, into
the head (inside the head's section) below, beside and above the carriage (at slider offset 0),
and the web (outside the head: the open stretch by the head and the web beyond the box); each
"<camera> arm" element into the carriage (inside its box), the clamp's boss (beside it, on the
screw's side) and the body (the rest: the wedge and the mirror's seat).
"""

from __future__ import annotations

import numpy as np

from adapter.design import CAMERA_NAMES
from adapter.sizing.parts import ArmDims, PartDims


def _in_k(d: ArmDims, centres_mm: np.ndarray) -> np.ndarray:
    """Phone-frame points in `d`'s camera frame K (slider offset 0)."""
    phone2k = np.linalg.inv(d.k2phone)
    return centres_mm @ phone2k[:3, :3].T + phone2k[:3, 3]


def _rail_piece(d: ArmDims, p: np.ndarray) -> np.ndarray:
    """Each K point's piece of the rail: head (below / in / above the carriage) or web."""
    (y0, y1), hx = d.rail_y_mm, d.rail_half_x_mm
    head = (np.abs(p[:, 0]) <= hx) & (p[:, 1] >= y0) & (p[:, 1] <= y1)
    z0, z1 = d.z_carriage_mm
    out = np.full(len(p), "web", dtype=object)
    out[head & (p[:, 2] < z0)] = "head below carriage"
    out[head & (p[:, 2] >= z0) & (p[:, 2] <= z1)] = "head in carriage"
    out[head & (p[:, 2] > z1)] = "head above carriage"
    return out


def _arm_piece(d: ArmDims, p: np.ndarray) -> np.ndarray:
    """Each K point's piece of the arm: carriage, boss (the clamp's, on the screw side), or the
    body's seat plate (behind the glass, to the seat plate's rear face and a voxel's slack),
    side walls (beside the hollow), lid (under the bed face) or the rest of the wedge."""
    z0, z1 = d.z_carriage_mm
    (y0, y1), hx = d.carriage_y_mm, d.carriage_half_x_mm
    in_z = (p[:, 2] >= z0) & (p[:, 2] <= z1)
    in_y = (p[:, 1] >= y0) & (p[:, 1] <= y1)
    rel = (p - d.mirror_in_k[:3, 3]) @ d.mirror_in_k[:3, :3]  # (u, v, n)
    wall = d.rim_half_mm - d.hollow_half_x_mm
    out = np.full(len(p), "wedge", dtype=object)
    out[p[:, 2] > d.z_top_mm - 1.5 * wall] = "lid"
    out[np.abs(p[:, 0]) > d.hollow_half_x_mm] = "side walls"
    out[rel[:, 2] >= d.rear_n_mm - 1.5 * wall] = "seat plate"
    out[in_z & in_y & (np.abs(p[:, 0]) <= hx)] = "carriage"
    out[in_z & in_y & (p[:, 0] * -d.web_dir_x > hx)] = "boss"
    return out


def fine_energy_regions(centres_mm: np.ndarray, coarse: np.ndarray, dims: PartDims) -> np.ndarray:
    """`coarse` (the gate's region per element, `adapter.structure.model._energy_regions`) with
    each rail and arm split into its pieces (module docstring); the other regions unchanged."""
    out = coarse.astype(object).copy()
    for cam in CAMERA_NAMES:
        d = dims.arms[cam]
        for region, piece in ((f"{cam} rail", _rail_piece), (f"{cam} arm", _arm_piece)):
            on = coarse == region
            if on.any():
                out[on] = [f"{region} {n}" for n in piece(d, _in_k(d, centres_mm[on]))]
    return out
