"""Solids of a mirror mount (see `adapter.sizing.mount`): the slide-in pocket, the three datum
pads, the two preload springs and the latch, placed by the arm's mirror frame in K.

`mount_cuts` are cut from the arm body, then `mount_adds` fused onto it: each flexure's slot
and the room under it are cut, then its beam and nub are added back, free on three sides.
"""

from __future__ import annotations

import numpy as np
from build123d import Face, GeomType, Plane, Polygon, Solid, extrude

from adapter.cad.geom import box, loc
from adapter.sizing.mount import Flexure
from adapter.sizing.parts import CUTTER_OVERLAP_MM, ArmDims


def _in_mirror(d: ArmDims, lo, hi) -> Solid:
    return loc(d.mirror_in_k) * box(lo, hi)


def _nub(d: ArmDims, f: Flexure) -> Solid:
    """The nub: its (v, n) outline extruded along u, in the mirror frame."""
    plane = Plane(origin=(f.u_mm[0], 0, 0), x_dir=(0, 1, 0), z_dir=(1, 0, 0))  # x = v, y = n
    prism = extrude(plane * Polygon(*f.nub_outline_vn(), align=None), amount=f.u_mm[1] - f.u_mm[0])
    return loc(d.mirror_in_k) * prism


def mount_cuts(d: ArmDims) -> list[Solid]:
    """The pocket (open at +v, through the rim's top) and each flexure's slot and room."""
    m, ov = d.mount, CUTTER_OVERLAP_MM
    a = m.pocket_u_half_mm
    pocket = _in_mirror(
        d, (-a, m.pocket_v0_mm, m.floor_n_mm), (a, m.pocket_v1_mm, m.datum_n_mm + ov)
    )
    return [pocket, *(_in_mirror(d, *f.slot_box()) for f in m.flexures)]


def mount_adds(d: ArmDims) -> list[Solid]:
    """The datum pads (undersides on the datum plane) and each flexure's beam and nub."""
    m, ov = d.mount, CUTTER_OVERLAP_MM
    out = [
        _in_mirror(d, (u0, v0, m.datum_n_mm), (u1, v1, m.pad_top_n_mm)) for u0, u1, v0, v1 in m.pads
    ]
    for f in m.flexures:
        beam = _in_mirror(
            d,
            (f.u_mm[0], f.v_root_mm - ov, f.top_n_mm - f.thickness_mm),
            (f.u_mm[1], f.v_tip_mm, f.top_n_mm),
        )
        out += [beam, _nub(d, f)]
    return out


def find_datum_faces(part: Solid, d: ArmDims) -> list[Face]:
    """The pads' undersides (build frame): planar faces facing -n on the datum plane inside a
    pad's footprint, one per pad. Raises ValueError if there is not one per pad."""
    m = d.mirror_in_k
    u, v, n, centre = m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3]
    out = []
    for f in part.faces():
        if f.geom_type != GeomType.PLANE:
            continue
        c = np.array(tuple(f.center()))
        normal = np.array(tuple(f.normal_at(f.center())))
        if np.dot(normal, -n) < 1 - 1e-9:
            continue
        if abs(np.dot(c - centre, n) - d.mount.datum_n_mm) > 1e-6:
            continue
        cu, cv = np.dot(c - centre, u), np.dot(c - centre, v)
        if any(u0 < cu < u1 and v0 < cv < v1 for u0, u1, v0, v1 in d.mount.pads):
            out.append(f)
    if len(out) != len(d.mount.pads):
        raise ValueError(f"{d.camera} arm: {len(out)} datum faces found, not {len(d.mount.pads)}")
    return out
