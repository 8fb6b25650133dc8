"""The independent checks of a build folder's `assembly.step` (OCCT through build123d, imported
only here): millimetres, one valid solid per part and the phone dummy, each printed part of the
report's volume and genus, the phone dummy the profile's size, no two bodies intersecting by
more than the gate's interference limit, and each mirror's reflecting plane (the datum pads'
faces on the arm) at the designed beta and b_m within the gate's tolerance. Imports nothing from
`adapter/`; run through bench/verify_exports.py. Lengths in mm, angles in degrees."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import trimesh
from verify_common import SIZE_TOL_MM, VOLUME_REL_TOL, Result, _genus, _limit, _manifold

STEP_CHORD_MM = 0.01
"""Chord tolerance of the STEP solids' tessellation for the interference check: finer than
the gate's meshes, so mesh noise stays under the limit."""
SEARCH_DEG, SEARCH_MM = 5.0, 2.0
"""Window round the designed mirror plane in which the datum faces are looked for; what is
found there is then measured against the gate's much smaller tolerance."""


def _step_meshes(solids: dict) -> dict[str, trimesh.Trimesh]:
    out = {}
    for name, s in solids.items():
        verts, tris = s.tessellate(STEP_CHORD_MM, math.radians(5.0))
        out[name] = trimesh.Trimesh(
            np.array([tuple(v) for v in verts]), np.array(tris, dtype=np.int64), process=True
        )
    return out


def designed_planes(report: dict) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per camera: (camera centre, optical axis, reflecting plane's normal toward the camera)
    in the phone frame, from the profile as docs/architecture.md defines the frames: origin at
    the clamped end's centre, +y out of it, +z the screen's normal; the camera centre on the
    lens (the bump's top where it has one); x seen from the screen for the front camera and
    from the back for the back one; a phone clamped at its bottom turned 180 deg about z."""
    prof = report["profile"]["resolved"]
    body = prof["phone"]["body"]
    w, t = body["width_mm"], body["thickness_mm"]
    beta = math.radians(prof["design"]["mirror"]["angle_deg"])
    out = {}
    for cam, s in (("front", 1.0), ("back", -1.0)):
        c = prof["cameras"][cam]
        oc = c["optical_centre"]
        x, y = (oc["from_left_mm"] - w / 2) * s, -oc["from_top_mm"]
        if prof["phone"]["clamp_end"] == "bottom":  # turned 180 deg about z
            x, y = -x, -(body["height_mm"] - oc["from_top_mm"])
        z = s * (t / 2 + (c.get("bump") or {}).get("height_mm", 0.0))
        axis = np.array([0.0, 0.0, s])
        normal = np.array([0.0, math.sin(beta), 0.0]) - math.cos(beta) * axis
        out[cam] = (np.array([x, y, z]), axis, normal)
    return out


def _datum_plane(arm, normal: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """The plane of the arm's datum faces: planar faces facing -normal (toward the glass)
    within the search window of the designed plane through `point`; the coplanar group nearest
    the design. Returns (point on it, its normal toward the camera, how many faces)."""
    from build123d import GeomType

    found = []
    for f in arm.faces():
        if f.geom_type != GeomType.PLANE:
            continue
        n = np.array(tuple(f.normal_at(f.center())))
        c = np.array(tuple(f.center()))
        if n @ -normal < math.cos(math.radians(SEARCH_DEG)):
            continue
        offset = float((c - point) @ normal)
        if abs(offset) <= SEARCH_MM:
            found.append((offset, f, -n))
    groups: dict[float, list] = {}
    for offset, f, n in found:
        key = next((k for k in groups if abs(k - offset) < 1e-4), offset)
        groups.setdefault(key, []).append((f, n))
    candidates = [(abs(k), k, g) for k, g in groups.items() if len(g) >= 3]
    if not candidates:
        raise ValueError("no three coplanar datum faces near the designed plane")
    _, _, group = min(candidates, key=lambda c: c[0])
    pts = np.vstack([[tuple(v) for v in f.vertices()] for f, _ in group])
    centre = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centre)
    n = vt[2] if vt[2] @ group[0][1] > 0 else -vt[2]
    return centre, n, len(group)


def step_results(folder: Path, report: dict) -> list[Result]:
    from build123d import import_step

    path = folder / "assembly.step"
    text = path.read_text(errors="replace")
    out = [
        Result(
            "step.unit",
            "SI_UNIT(.MILLI.,.METRE.)" in text,
            "mm" if "SI_UNIT(.MILLI.,.METRE.)" in text else "not mm",
            "mm",
        )
    ]
    root = import_step(str(path))
    solids = {s.label: s for s in root.children}
    names = sorted([*report["parts"], "phone_dummy"])
    out.append(
        Result("step.bodies", sorted(solids) == names, ", ".join(sorted(solids)), ", ".join(names))
    )
    for name, s in solids.items():
        ok = len(s.solids()) == 1 and s.is_valid
        out.append(
            Result(
                f"step.{name}.solid",
                ok,
                f"{len(s.solids())} solid(s), valid {s.is_valid}",
                "one valid solid",
            )
        )
        if name in report["parts"]:
            want = report["parts"][name]["volume_mm3"]
            err = abs(s.volume - want) / want
            out.append(
                Result(
                    f"step.{name}.volume",
                    err <= VOLUME_REL_TOL,
                    f"{s.volume:.1f} mm^3 ({err * 100:.3f} % off the report's)",
                    f"within {VOLUME_REL_TOL * 100:g} %",
                )
            )
    prof = report["profile"]["resolved"]
    body = prof["phone"]["body"]
    if "phone_dummy" in solids:
        bumps = sum(
            (prof["cameras"][c].get("bump") or {}).get("height_mm", 0.0) for c in ("front", "back")
        )
        want = np.array([body["width_mm"], body["height_mm"], body["thickness_mm"] + bumps])
        bb = solids["phone_dummy"].bounding_box()
        got = np.array([bb.size.X, bb.size.Y, bb.size.Z])
        out.append(
            Result(
                "step.phone_dummy.size",
                bool(np.all(np.abs(got - want) <= SIZE_TOL_MM)),
                " x ".join(f"{v:.2f}" for v in got) + " mm",
                " x ".join(f"{v:.2f}" for v in want) + " mm (profile: body, bumps)",
            )
        )
    (limit,) = _limit(report, "assembly.interference", r"<= ([0-9.eE+-]+) mm\^3")
    meshes = _step_meshes(solids)
    for name, part in report["parts"].items():
        if name in meshes:  # the solid as the STEP holds it, triangulated here
            m = meshes[name]
            out.append(
                Result(
                    f"step.{name}.genus",
                    bool(m.is_watertight) and _genus(m) == part["genus"],
                    f"{_genus(m)} (watertight {m.is_watertight})",
                    str(part["genus"]),
                )
            )
    for (na, a), (nb, b) in itertools.combinations(sorted(meshes.items()), 2):
        vol = float((_manifold(a) ^ _manifold(b)).volume())
        out.append(
            Result(
                f"step.interference.{na}.{nb}",
                vol <= limit,
                f"{vol:.4f} mm^3",
                f"<= {limit:g} mm^3",
            )
        )
    tol_mm, tol_deg = _limit(report, "geometry.mirror_pose", r"<= ([0-9.]+) mm, <= ([0-9.]+) deg")
    for cam, (centre, axis, normal) in designed_planes(report).items():
        arm = solids.get(f"arm_{cam}")
        if arm is None:
            continue
        d = prof["design"]["mirror"]
        point = centre + d["distance_mm"] * axis
        try:
            p, n, count = _datum_plane(arm, normal, point)
        except ValueError as exc:
            out.append(Result(f"step.mirror_plane.{cam}", False, str(exc), "the datum pads' plane"))
            continue
        beta = math.degrees(math.acos(abs(float(n @ np.array([0.0, 0.0, 1.0])))))
        b_m = float((p - centre) @ n / (axis @ n))
        db, dd = abs(beta - d["angle_deg"]), abs(b_m - d["distance_mm"])
        out.append(
            Result(
                f"step.mirror_plane.{cam}",
                db <= tol_deg and dd <= tol_mm,
                f"beta {beta:.4f} deg, b_m {b_m:.4f} mm from {count} datum faces "
                f"({db:.4f} deg, {dd:.4f} mm off)",
                f"{d['angle_deg']:g} deg, {d['distance_mm']:g} mm "
                f"within {tol_deg:g} deg, {tol_mm:g} mm",
            )
        )
    return out
