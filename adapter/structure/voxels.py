"""Fill fractions of closed triangle meshes on a rectilinear voxel grid (pure numpy).

The grid's lines along each axis include the parts' own axis-aligned faces (`face_planes`), so a
wall normal to an axis is resolved exactly in its thickness (a 2 mm plate is one or two whole
cells, never two half-filled ones, which would be four times too stiff in bending); between
those planes the cells are equal and at most `pitch` wide.

Each cell's fill is the share of its volume inside the mesh, measured along `SUB` x `SUB`
vertical sample lines per cell: a line's crossings with the triangles (signed by the
triangle's facing) give its exact inside length in each cell, so slanted and thin walls keep
their true volume (and mass).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

SUB = 3
"""Sample lines per cell along x and along y: 9 lines resolve a slanted wall's edge to a ninth
of a cell, enough for the fill to converge with the pitch (bench/bench_structure.py)."""
LINE_JITTER = 1.2345e-3
"""Fraction of a cell by which the sample lines are moved off round coordinates, so no line
passes exactly through a triangle edge or vertex (it would count twice)."""
MIN_CELL_MM = 1.0
"""Grid planes closer than this are merged (the narrower cell would only add unknowns and
ill-condition the system; a fit's 0.2-0.3 mm gap is not a wall)."""
MIN_PLANE_AREA_MM2 = 20.0
"""An axis-aligned face smaller than this does not get its own grid plane."""


@dataclass(frozen=True)
class Grid:
    """A rectilinear grid: cell (i, j, k) spans [x_i, x_i+1] x [y_j, y_j+1] x [z_k, z_k+1] of
    the node coordinates `axes_mm` (mm)."""

    axes_mm: tuple[np.ndarray, np.ndarray, np.ndarray]

    @property
    def shape(self) -> tuple[int, int, int]:
        """Cells along each axis."""
        return tuple(len(a) - 1 for a in self.axes_mm)  # type: ignore[return-value]

    @staticmethod
    def around(
        bounds_mm: np.ndarray, pitch_mm: float, planes_mm: tuple[np.ndarray, ...] = ((), (), ())
    ) -> Grid:
        """Cells at most `pitch_mm` wide covering the (2, 3) bounds with a cell to spare, with
        grid planes at `planes_mm` per axis (merged where closer than `MIN_CELL_MM`)."""
        axes = []
        for a in range(3):
            lo, hi = bounds_mm[0][a] - pitch_mm, bounds_mm[1][a] + pitch_mm
            keep = [lo]
            for p in sorted(float(x) for x in planes_mm[a] if lo < x < hi):
                if p - keep[-1] >= MIN_CELL_MM:
                    keep.append(p)
            if hi - keep[-1] < MIN_CELL_MM:
                keep.pop()
            keep.append(hi)
            nodes = [keep[0]]
            for x0, x1 in zip(keep[:-1], keep[1:], strict=True):
                n = int(np.ceil((x1 - x0) / pitch_mm - 1e-9))
                nodes += list(np.linspace(x0, x1, n + 1)[1:])
            axes.append(np.array(nodes))
        return Grid((axes[0], axes[1], axes[2]))

    def sizes_mm(self, ijk: np.ndarray) -> np.ndarray:
        """Edge lengths (n, 3) of cells of integer indices (n, 3)."""
        return np.stack([np.diff(self.axes_mm[a])[ijk[:, a]] for a in range(3)], axis=1)


def face_planes(mesh: trimesh.Trimesh, min_area_mm2: float | None = None) -> list[np.ndarray]:
    """Per axis, the coordinates of the mesh's faces normal to that axis (larger than
    `min_area_mm2` in all, default `MIN_PLANE_AREA_MM2`; rounded to 1 um)."""
    if min_area_mm2 is None:
        min_area_mm2 = MIN_PLANE_AREA_MM2
    out = []
    normals, area = mesh.face_normals, mesh.area_faces
    centre = mesh.triangles_center
    for a in range(3):
        flat = np.abs(normals[:, a]) > 1 - 1e-9
        coord = np.round(centre[flat, a], 3)
        uniq, inv = np.unique(coord, return_inverse=True)
        total = np.bincount(inv, area[flat], len(uniq))
        out.append(uniq[total >= min_area_mm2])
    return out


def _lines(axis: np.ndarray, jitter: float) -> np.ndarray:
    """SUB sample positions per cell of a node axis, in order."""
    h = np.diff(axis)
    t = (np.arange(SUB) + 0.5 + jitter) / SUB
    return (axis[:-1, None] + h[:, None] * t[None, :]).ravel()


def fill_fractions(vertices_mm: np.ndarray, faces: np.ndarray, grid: Grid) -> np.ndarray:
    """Fill fraction in [0, 1] of every cell of `grid` (shape `grid.shape`) inside the closed,
    consistently wound (outward normals) mesh."""
    nx, ny, nz = grid.shape
    zs = grid.axes_mm[2]
    lx, ly = _lines(grid.axes_mm[0], LINE_JITTER), _lines(grid.axes_mm[1], 0.618 * LINE_JITTER)
    tri = np.asarray(vertices_mm, float)[np.asarray(faces)]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    # signed double area in xy: > 0 faces up (+z), < 0 faces down; 0 is edge-on (no crossing)
    area2 = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    keep = np.abs(area2) > 1e-12
    tri, area2 = tri[keep], area2[keep]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    ia0 = np.searchsorted(lx, tri[:, :, 0].min(1), "left")
    ia1 = np.searchsorted(lx, tri[:, :, 0].max(1), "right")
    ib0 = np.searchsorted(ly, tri[:, :, 1].min(1), "left")
    ib1 = np.searchsorted(ly, tri[:, :, 1].max(1), "right")
    na, nb = np.maximum(ia1 - ia0, 0), np.maximum(ib1 - ib0, 0)
    count = na * nb
    t = np.repeat(np.arange(len(tri)), count)
    local = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    la = ia0[t] + local // nb[t]
    lb = ib0[t] + local % nb[t]
    px, py = lx[la], ly[lb]
    ta, tb, tc = a[t], b[t], c[t]
    # barycentric coordinates (times the double area) of the line's foot in the projection
    w_a = (tb[:, 0] - px) * (tc[:, 1] - py) - (tb[:, 1] - py) * (tc[:, 0] - px)
    w_b = (tc[:, 0] - px) * (ta[:, 1] - py) - (tc[:, 1] - py) * (ta[:, 0] - px)
    w_c = (ta[:, 0] - px) * (tb[:, 1] - py) - (ta[:, 1] - py) * (tb[:, 0] - px)
    ar = area2[t]
    inside = (w_a * ar >= 0) & (w_b * ar >= 0) & (w_c * ar >= 0)
    ar = ar[inside]
    z = (
        w_a[inside] * ta[inside, 2] + w_b[inside] * tb[inside, 2] + w_c[inside] * tc[inside, 2]
    ) / ar
    # leaving the solid upward through an up-facing triangle: the inside is below the crossing
    sign = np.where(ar > 0, -1.0, 1.0)
    la, lb = la[inside], lb[inside]
    # a crossing at z adds sign * (its line's length above z) to each cell of the line
    k0 = np.clip(np.searchsorted(zs, z, "right") - 1, 0, nz - 1)
    frac = np.clip((zs[k0 + 1] - z) / (zs[k0 + 1] - zs[k0]), 0.0, 1.0)
    line = la * (ny * SUB) + lb
    acc = np.zeros((nx * SUB * ny * SUB, nz + 1))
    np.add.at(acc, (line, k0), sign * frac)
    np.add.at(acc, (line, k0 + 1), sign * (1.0 - frac))
    lines = np.cumsum(acc, axis=1)[:, :nz].reshape(nx, SUB, ny, SUB, nz)
    return np.clip(lines.mean(axis=(1, 3)), 0.0, 1.0)
