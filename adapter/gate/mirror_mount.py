"""Gate checks of the mirror mounts, computed from each built arm's mesh (manifold3d booleans
of the glass, as a box, against the arm, in the arm's build frame K).

- `assembly.mirror_insertion.<camera>`: the glass (at its thickest, `thickness +
  glass_thickness_tolerance`) swept along its insertion path, from its seat out along +v through
  the pocket's open end (a box swept along one of its own axes is a box), meets the arm only
  inside the flexures (springs and latch), each of them cut free of the arm, and bends none past
  `PLA_YIELD_STRAIN` (1.5 t d / L^2, d read off the swept glass's overlap with the flexure); at
  the path's end it is clear of the arm.
- `assembly.mirror_capture.<camera>`: the glass (nominal) on its seat, moved 1 mm along each of
  +/-u, +/-v, +/-n, overlaps rigid arm (the latch counts: it is loaded along its length) in
  every direction, and the springs press the thinnest glass onto its pads with at least
  `PRELOAD_MIN_WEIGHTS` times its weight (3 E I d / L^3 per spring).

Frames: the mirror frame (u, v, n) of `adapter.sizing.parts`, placed in K by `mirror_in_k`.
"""

from __future__ import annotations

from dataclasses import dataclass

import manifold3d
import numpy as np
import trimesh

from adapter.cad.assembly import BuiltAdapter
from adapter.cad.validity import to_manifold
from adapter.checks import Check
from adapter.design import CAMERA_NAMES
from adapter.sizing.mount import PLA_YIELD_STRAIN, PRELOAD_MIN_WEIGHTS, Flexure
from adapter.sizing.parts import ArmDims

CONTACT_TOLERANCE_MM = 0.01
"""The glass box is shrunk by this on every side: faces in contact (the pads, the end wall) are
touching, not colliding."""
COLLISION_LIMIT_MM3 = 1e-3
"""Overlap volumes up to this are mesh noise, not a collision."""
CAPTURE_MOVE_MM = 1.0
"""The move in each direction that must be blocked at the seat."""
PATH_MARGIN_MM = 2.0
"""The insertion path runs until the glass is this far past the arm's farthest point along v."""
FREE_LIMIT_FRACTION = 1e-3
"""A flexure counts as cut free when the arm fills at most this fraction of its slot."""


@dataclass(frozen=True)
class Insertion:
    """The swept glass against one arm."""

    rigid_mm3: float
    strains: dict[str, float]  # flexure name -> root strain on the way in
    deflections_mm: dict[str, float]
    not_free: tuple[str, ...]
    clear_at_end: bool

    @property
    def passed(self) -> bool:
        return (
            self.rigid_mm3 <= COLLISION_LIMIT_MM3
            and not self.not_free
            and self.clear_at_end
            and all(s <= PLA_YIELD_STRAIN for s in self.strains.values())
        )


def _mirror_box(d: ArmDims, lo, hi) -> manifold3d.Manifold:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    box = manifold3d.Manifold.cube(list(hi - lo)).translate(list(lo))
    return box.transform(d.mirror_in_k[:3, :4])


def _glass(d: ArmDims, thickness_mm: float, v_from: float, v_to: float, shift=(0.0, 0.0, 0.0)):
    """The glass box pressed on the datum pads, its -v edge swept from `v_from` to `v_to`
    (relative to its seat), shrunk by the contact tolerance, moved by `shift` (u, v, n)."""
    m, e = d.mount, CONTACT_TOLERANCE_MM
    h = m.side_mm / 2
    rear, front = m.glass_n_mm(thickness_mm)
    su, sv, sn = shift
    return _mirror_box(
        d,
        (-h + e + su, -h + v_from + e + sv, rear + e + sn),
        (h - e + su, h + v_to - e + sv, front - e + sn),
    )


def _n_extent(d: ArmDims, piece: manifold3d.Manifold) -> tuple[float, float]:
    """(min, max) along the mirror normal n of a manifold's vertices."""
    verts = np.asarray(piece.to_mesh().vert_properties)[:, :3]
    n = (verts - d.mirror_in_k[:3, 3]) @ d.mirror_in_k[:3, 2]
    return float(n.min()), float(n.max())


def _is_free(d: ArmDims, arm: manifold3d.Manifold, f: Flexure) -> bool:
    """Whether the arm leaves the flexure's slot and room empty (bar the beam and nub)."""
    slot = _mirror_box(d, *f.slot_box()) - _mirror_box(d, *f.zone())
    return (arm ^ slot).volume() <= FREE_LIMIT_FRACTION * slot.volume()


def insertion(d: ArmDims, arm_mesh: trimesh.Trimesh) -> Insertion:
    """The glass at its thickest swept from its seat out through the pocket's open end."""
    arm = to_manifold(arm_mesh)
    m = d.mount
    thick = m.thickness_mm + m.thickness_tolerance_mm
    verts = np.asarray(arm_mesh.vertices) - d.mirror_in_k[:3, 3]
    reach = float((verts @ d.mirror_in_k[:3, 1]).max()) + m.side_mm / 2 + PATH_MARGIN_MM
    swept = arm ^ _glass(d, thick, 0.0, reach)
    zones = {f.name: _mirror_box(d, *f.zone()) for f in m.flexures}
    not_free = tuple(f.name for f in m.flexures if not _is_free(d, arm, f))
    rigid = swept
    for f in m.flexures:
        if f.name not in not_free:
            rigid = rigid - zones[f.name]
    rear = m.glass_n_mm(thick)[0]
    strains, defl = {}, {}
    for f in m.flexures:
        part = swept ^ zones[f.name]
        deflection = 0.0 if part.volume() <= COLLISION_LIMIT_MM3 else _n_extent(d, part)[1] - rear
        defl[f.name] = deflection
        strains[f.name] = f.strain(deflection)
    end = arm ^ _glass(d, thick, reach, reach)
    return Insertion(
        float(rigid.volume()), strains, defl, not_free, end.volume() <= COLLISION_LIMIT_MM3
    )


def capture(d: ArmDims, arm_mesh: trimesh.Trimesh) -> dict[str, float]:
    """Rigid overlap (mm^3) of the nominal glass moved `CAPTURE_MOVE_MM` from its seat in each
    direction ("+u", ..., "-n"); the springs do not count (they give way along n)."""
    arm = to_manifold(arm_mesh)
    for f in d.mount.flexures:
        if f.role == "spring":
            arm = arm - _mirror_box(d, *f.zone())
    out = {}
    for i, axis in enumerate("uvn"):
        for sign in (1.0, -1.0):
            shift = [0.0, 0.0, 0.0]
            shift[i] = sign * CAPTURE_MOVE_MM
            moved = _glass(d, d.mount.thickness_mm, 0.0, 0.0, tuple(shift))
            out[f"{'+' if sign > 0 else '-'}{axis}"] = float((arm ^ moved).volume())
    return out


def insertion_check(camera: str, d: ArmDims, result: Insertion) -> Check:
    worst = max(result.strains, key=result.strains.get)
    problems = []
    if result.rigid_mm3 > COLLISION_LIMIT_MM3:
        problems.append(f"the glass meets rigid arm ({result.rigid_mm3:.3f} mm^3)")
    if result.not_free:
        problems.append(f"not cut free: {', '.join(result.not_free)}")
    if not result.clear_at_end:
        problems.append("the glass is not clear of the arm at the path's end")
    strains = ", ".join(
        f"{k} {100 * v:.2f} % ({result.deflections_mm[k]:.2f} mm)"
        for k, v in result.strains.items()
    )
    value = f"{100 * result.strains[worst]:.2f} % strain ({worst})"
    if problems:
        value = "; ".join(problems) + f"; {value}"
    return Check(
        f"assembly.mirror_insertion.{camera}",
        result.passed,
        value,
        f"slides in along the mirror's slope touching only flexures, each <= "
        f"{100 * PLA_YIELD_STRAIN:g} % strain (PLA)",
        f"glass {d.mount.thickness_mm + d.mount.thickness_tolerance_mm:g} mm (thickest); {strains}",
        100 * result.strains[worst],
        100 * PLA_YIELD_STRAIN,
    )


def capture_check(camera: str, d: ArmDims, blocked_mm3: dict[str, float]) -> Check:
    free = [k for k, v in blocked_mm3.items() if v <= COLLISION_LIMIT_MM3]
    n_blocked = len(blocked_mm3) - len(free)
    ratio = d.mount.preload_force_n() / d.mount.glass_weight_n()
    value = f"{n_blocked} of {len(blocked_mm3)} directions blocked" + (
        f" (free: {', '.join(free)})" if free else ""
    )
    if ratio < PRELOAD_MIN_WEIGHTS:
        value += f"; preload only {ratio:.1f} x the glass's weight"
    return Check(
        f"assembly.mirror_capture.{camera}",
        not free and ratio >= PRELOAD_MIN_WEIGHTS,
        value,
        f"a {CAPTURE_MOVE_MM:g} mm move of the seated glass blocked along +/-u, +/-v, +/-n; "
        f"springs press it onto its pads with >= {PRELOAD_MIN_WEIGHTS:g} x its weight",
        f"preload {d.mount.preload_force_n():.2f} N = {ratio:.1f} x the glass's weight "
        "(thinnest glass); overlap with rigid arm: "
        + ", ".join(f"{k} {v:.2f} mm^3" for k, v in blocked_mm3.items()),
        float(n_blocked),
        float(len(blocked_mm3)),
    )


def mount_checks(built: BuiltAdapter) -> list[Check]:
    """Both checks for both mirrors."""
    out = []
    for cam in CAMERA_NAMES:
        name = f"arm_{cam}"
        d, mesh = built.arms[name].dims, built.meshes[name]
        out.append(insertion_check(cam, d, insertion(d, mesh)))
        out.append(capture_check(cam, d, capture(d, mesh)))
    return out
