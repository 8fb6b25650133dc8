"""Virtual cameras and their usable views.

A real camera C seen in a planar mirror (point M, unit normal N toward the reflective side) acts
as a virtual camera at C' = C - 2 ((C - M) . N) N with the rotation reflected by H = I - 2 N N^T.
H has determinant -1, so the reflected frame is left-handed; the proper virtual camera is the
reflected frame with its image x axis flipped (`flip_axis` = 0): flip every recorded image
left-right before calibrating.

The usable view is the set of rays from C' that (a) pass through the mirror rectangle, (b) come
from rays the real camera actually sees (the reflected real frustum) and (c) continue on the
mirror's reflective side. (a) and (b) are half-spaces through C' (four mirror-edge planes and
four reflected frustum planes); (c) is the mirror's own plane. A point is in the view iff it
satisfies all nine (`View.halfspaces`), plus one half-space per occluding edge given with the
rig (the phone's clamped end edge: rays that would hit the phone's face are cut off). Occlusion
by the adapter's own parts and by the other mirror is not modelled.

Units: mm, phone frame (or whatever rigid frame the rig is given in).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analysis.reflection import virtual_camera
from analysis.rig import (
    FRUSTUM_LABELS,
    MIRROR_EDGE_LABELS,
    CameraPose,
    MirrorPose,
    Occluder,
    Rig,
    pair,
)

MIRROR_PLANE_LABEL = "mirror plane (reflective side)"
HALFSPACE_LABELS = (*MIRROR_EDGE_LABELS, *FRUSTUM_LABELS, MIRROR_PLANE_LABEL)
BASE_ROWS = len(HALFSPACE_LABELS)
"""Rows of a view's half-spaces before its occluders: the mirror's 4 edges, the real camera's
4 frustum planes (reflected) and the mirror plane, in that order (9)."""
"""Row order of `View.halfspaces` (and of the batched arrays in `analysis.batch`)."""

_EPS = 1e-9


def clip_polygon(
    vertices: np.ndarray,
    labels: list[str],
    normal: np.ndarray,
    point: np.ndarray,
    label: str,
    tol: float = 1e-9,
) -> tuple[np.ndarray, list[str]]:
    """Clip a convex polygon (K, 3) by the half-space normal . (p - point) >= 0.

    labels[i] names the edge from vertex i to vertex i+1; the new edge along the clipping plane
    is labelled `label`. Returns the clipped polygon and its edge labels (possibly empty)."""
    out_v: list[np.ndarray] = []
    out_l: list[str] = []
    k = len(vertices)
    if k == 0:
        return vertices, []
    s = (vertices - point) @ normal
    for i in range(k):
        j = (i + 1) % k
        p, q, sp, sq = vertices[i], vertices[j], s[i], s[j]
        if sp >= -tol:
            out_v.append(p)
            out_l.append(labels[i])
            if sq < -tol and sp > tol:
                out_v.append(p + (q - p) * (sp / (sp - sq)))
                out_l.append(label)
            elif sq < -tol:  # p is on the plane: the polygon leaves along the clip line here
                out_l[-1] = label
        elif sq > tol:
            out_v.append(p + (q - p) * (sp / (sp - sq)))
            out_l.append(labels[i])
    if not out_v:
        return np.zeros((0, 3)), []
    # Drop zero-length edges; the surviving copy keeps the outgoing label of the last copy.
    verts_l: list[np.ndarray] = []
    labs_l: list[str] = []
    for v, lab in zip(out_v, out_l, strict=True):
        if verts_l and np.linalg.norm(v - verts_l[-1]) <= 1e-9:
            labs_l[-1] = lab
        else:
            verts_l.append(v)
            labs_l.append(lab)
    if len(verts_l) > 1 and np.linalg.norm(verts_l[0] - verts_l[-1]) <= 1e-9:
        verts_l.pop()
        labs_l.pop()
    verts, out_l = np.array(verts_l), labs_l
    return verts, out_l


def polygon_area(vertices: np.ndarray, normal: np.ndarray) -> float:
    """Area of a planar polygon (K, 3) with unit `normal` (mm^2)."""
    if len(vertices) < 3:
        return 0.0
    c = np.cross(vertices, np.roll(vertices, -1, axis=0)).sum(axis=0)
    return abs(float(c @ normal)) / 2


@dataclass(frozen=True)
class View:
    """One camera's usable view through its mirror.

    `virtual2phone` is the proper virtual camera (columns image x, image y, axis, centre) after
    flipping image axis `flip_axis`. `polygon_mm` is the usable part of the mirror (the mirror
    clipped by the real FOV), with `polygon_labels[i]` naming the edge from vertex i to i+1.
    `halfspaces` is (9 + occluders, 4): rows (n, c) with n unit, and a point p is in the view
    iff n . p + c >= 0 for every row, named by `labels` (`HALFSPACE_LABELS`, then the
    occluders). `empty_reason` is None for a usable view, else why there is none (then
    `polygon_mm` is empty).
    """

    name: str
    camera: CameraPose
    mirror: MirrorPose
    virtual2phone: np.ndarray
    flip_axis: int
    polygon_mm: np.ndarray
    polygon_labels: tuple[str, ...]
    halfspaces: np.ndarray
    empty_reason: str | None
    labels: tuple[str, ...] = HALFSPACE_LABELS

    @property
    def centre_mm(self) -> np.ndarray:
        return self.virtual2phone[:3, 3]

    @property
    def axis(self) -> np.ndarray:
        return self.virtual2phone[:3, 2]

    def contains(self, points: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        """Which of the points (..., 3) are inside the view (bool array)."""
        p = np.asarray(points, float)
        if self.empty_reason is not None:
            return np.zeros(p.shape[:-1], bool)
        vals = p @ self.halfspaces[:, :3].T + self.halfspaces[:, 3]
        return np.all(vals >= -tol, axis=-1)


def occluder_row(occ: Occluder, c_virtual: np.ndarray) -> np.ndarray:
    """The half-space row (4,) through the virtual centre and the edge, keeping the side away
    from the blocked point. An edge through the centre itself gives the trivial row."""
    n = np.cross(occ.point_mm - c_virtual, occ.direction)
    norm = np.linalg.norm(n)
    if norm <= 1e-12:
        return np.array([0.0, 0.0, 0.0, 1.0])
    n = n / norm
    if n @ (occ.blocked_mm - c_virtual) > 0:
        n = -n
    return np.array([*n, -n @ c_virtual])


def halfspace_rows(
    camera: CameraPose, mirror: MirrorPose, occluders: tuple[Occluder, ...] = ()
) -> tuple[np.ndarray, np.ndarray]:
    """(9 + len(occluders), 4) half-space rows of the view (see `View`) and the virtual centre
    (3,)."""
    m, nrm = mirror.centre_mm, mirror.normal
    c_virtual = camera.centre_mm - 2.0 * ((camera.centre_mm - m) @ nrm) * nrm
    rel = mirror.corners_mm() - c_virtual
    nxt = rel[[1, 2, 3, 0]]
    # Edge planes: cross products of consecutive corner rays, written out (np.cross is slow
    # on tiny arrays and this runs in the optimizer's one-rig path).
    edges = np.stack(
        [
            rel[:, 1] * nxt[:, 2] - rel[:, 2] * nxt[:, 1],
            rel[:, 2] * nxt[:, 0] - rel[:, 0] * nxt[:, 2],
            rel[:, 0] * nxt[:, 1] - rel[:, 1] * nxt[:, 0],
        ],
        axis=1,
    )
    edges *= np.where(edges @ (m - c_virtual) >= 0, 1.0, -1.0)[:, None]
    fr = camera.frustum_normals()
    fr = fr - 2.0 * (fr @ nrm)[:, None] * nrm
    normals = np.vstack([edges, fr])
    normals /= np.sqrt(np.einsum("ij,ij->i", normals, normals))[:, None]
    rows = np.empty((BASE_ROWS, 4))
    rows[:-1, :3], rows[:-1, 3] = normals, -(normals @ c_virtual)  # edges and frustum
    rows[-1, :3], rows[-1, 3] = nrm, -nrm @ m  # the mirror plane
    if occluders:
        rows = np.vstack([rows, [occluder_row(o, c_virtual) for o in occluders]])
    return rows, c_virtual


def rig_views(rig: Rig) -> tuple[View, View]:
    """Both views of a rig, with their occluders."""
    return pair(
        make_view(c, m, o) for c, m, o in zip(rig.cameras, rig.mirrors, rig.occluders, strict=True)
    )


def make_view(camera: CameraPose, mirror: MirrorPose, occluders: tuple[Occluder, ...] = ()) -> View:
    """The usable view of `camera` through `mirror` (never raises for a bad layout: an unusable
    view comes back with `empty_reason` set)."""
    virtual2phone, flip = virtual_camera(camera.camera2phone, mirror.centre_mm, mirror.normal)
    rows, _ = halfspace_rows(camera, mirror, occluders)
    name = camera.name
    labels_all = (*HALFSPACE_LABELS, *(o.name for o in occluders))
    if (camera.centre_mm - mirror.centre_mm) @ mirror.normal <= _EPS:
        return View(
            name,
            camera,
            mirror,
            virtual2phone,
            flip,
            np.zeros((0, 3)),
            (),
            rows,
            f"the {name} camera is behind its mirror (on the non-reflective side)",
            labels_all,
        )
    poly, labels = mirror.corners_mm(), list(MIRROR_EDGE_LABELS)
    for n, label in zip(camera.frustum_normals(), FRUSTUM_LABELS, strict=True):
        poly, labels = clip_polygon(poly, labels, n, camera.centre_mm, label)
    min_area = 1e-9 * mirror.size_u_mm * mirror.size_v_mm
    if len(poly) < 3 or polygon_area(poly, mirror.normal) <= min_area:
        return View(
            name,
            camera,
            mirror,
            virtual2phone,
            flip,
            np.zeros((0, 3)),
            (),
            rows,
            f"the {name} camera does not see its mirror (the mirror is outside its field of view)",
            labels_all,
        )
    return View(
        name, camera, mirror, virtual2phone, flip, poly, tuple(labels), rows, None, labels_all
    )


def wedge_deg(
    view: View, forward: np.ndarray, side: np.ndarray
) -> tuple[float, float, str, str] | None:
    """The view's angular extent in the plane through its virtual centre spanned by the unit
    vectors `forward` and `side` (orthogonal): (lowest, highest) angle from `forward` toward
    `side`, in degrees, and the labels of the mirror-polygon edges that set each. None if the
    view misses that plane."""
    if view.empty_reason is not None:
        return None
    c = view.centre_mm
    m = np.cross(forward, side)
    poly = view.polygon_mm
    s = (poly - c) @ m
    pts, labs = [], []
    k = len(poly)
    for i in range(k):
        j = (i + 1) % k
        if abs(s[i]) <= 1e-9:
            pts.append(poly[i])
            labs.append(view.polygon_labels[i])
        if s[i] * s[j] < 0 and abs(s[i]) > 1e-9 and abs(s[j]) > 1e-9:
            pts.append(poly[i] + (poly[j] - poly[i]) * (s[i] / (s[i] - s[j])))
            labs.append(view.polygon_labels[i])
    if not pts:
        return None
    rel = np.array(pts) - c
    ang = np.degrees(np.arctan2(rel @ side, rel @ forward))
    i_lo, i_hi = int(np.argmin(ang)), int(np.argmax(ang))
    lo, hi, lab_lo, lab_hi = float(ang[i_lo]), float(ang[i_hi]), labs[i_lo], labs[i_hi]
    # Occluders are half-spaces through the centre: in the plane, arcs of 180 deg.
    for row, label in zip(view.halfspaces[9:], view.labels[9:], strict=True):
        a, b = float(row[:3] @ forward), float(row[:3] @ side)
        if abs(a) + abs(b) <= 1e-15:
            continue
        psi = math.degrees(math.atan2(b, a))
        psi += 360 * round(((lo + hi) / 2 - psi) / 360)
        if psi - 90 > lo:
            lo, lab_lo = psi - 90, label
        if psi + 90 < hi:
            hi, lab_hi = psi + 90, label
        if lo >= hi:
            return None
    return lo, hi, lab_lo, lab_hi


def image_fill_fraction(view: View) -> float:
    """Fraction of the real image's area that sees the scene through the mirror (0..1): the
    usable mirror polygon projected by the real pinhole camera, over the image's area."""
    if view.empty_reason is not None:
        return 0.0
    cam = view.camera
    rel = view.polygon_mm - cam.centre_mm
    z = rel @ cam.axis
    xy = np.stack([rel @ cam.image_x / z, rel @ cam.image_y / z], axis=1)
    x, y = xy[:, 0], xy[:, 1]
    area = abs(float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))) / 2
    full = 4 * math.tan(math.radians(cam.hfov_deg) / 2) * math.tan(math.radians(cam.vfov_deg) / 2)
    return min(1.0, area / full)
