"""Shaded pictures of meshes (the printed parts, the assembly, an exploded view) drawn with
Pillow, headless: no display, no OpenGL.

A painter's algorithm that is correct for the closed meshes the CAD gives: back faces are
culled, long CAD slivers are split (so one sort key per triangle orders neighbours right) and
the triangles of every mesh are sorted together, far to near. Each face is lit by a key and a
fill light fixed to the viewer (Lambert plus a little specular), and its crease and silhouette
edges are drawn right after it, so nearer faces hide them as they hide the face. Drawn at
`SUPERSAMPLE` times the size and reduced, for smooth edges. The same meshes give the same bytes.
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np
import trimesh

SUPERSAMPLE = 2
"""Drawn at this many times the picture's size, then reduced: anti-aliased edges."""
CREASE_DEG = 30.0
"""Edges between faces meeting at more than this angle are drawn as lines (CAD edges; the
facets of a tessellated cylinder meet at less)."""
MAX_EDGE_FRACTION = 1 / 15
"""Triangles longer than this fraction of their mesh's size are split before sorting: one long
sliver beside small triangles is what a per-triangle sort gets wrong."""
KEY_LIGHT = np.array([-0.45, 0.55, 0.70])
FILL_LIGHT = np.array([0.6, -0.2, 0.4])
"""Light directions in view space (x right, y up, z toward the viewer): key from the upper
left, a weaker fill from the right."""
BACKGROUND = (255, 255, 255)
EDGE_COLOUR = (35, 35, 40)
COLOURS = {
    "cradle": (0.30, 0.55, 0.85),
    "arm_front": (0.92, 0.58, 0.22),
    "arm_back": (0.85, 0.36, 0.30),
    "phone_dummy": (0.62, 0.62, 0.64),
    "mirror": (0.70, 0.90, 0.98),
    "screw": (0.25, 0.25, 0.28),
    "nut": (0.85, 0.7, 0.2),  # steel, drawn brass-yellow to stand out from the screws
}
"""One colour per part family, so the assembly reads at a glance."""


LEGEND = {"mirror": "mirrors", "screw": "M3 screws", "nut": "M3 nuts", "phone_dummy": "phone"}
"""Legend text of a part family where it differs from the family's name."""


def _family(name: str) -> str:
    return next((key for key in COLOURS if name.startswith(key)), name)


def colour(name: str) -> tuple[float, float, float]:
    """The colour of a part by its name's family (`mirror_front` -> mirror)."""
    for key, c in COLOURS.items():
        if name.startswith(key):
            return c
    return (0.6, 0.6, 0.6)


@dataclass(frozen=True)
class View:
    """An orthographic view: `toward` the direction from the scene to the viewer and `up` the
    direction shown upward (scene frame; they need not be unit or exactly perpendicular)."""

    toward: tuple[float, float, float] = (0.55, -0.85, 0.45)
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def world2view(self) -> np.ndarray:
        """3x3 rotation: rows are the view's x (right), y (up), z (toward the viewer)."""
        toward = np.asarray(self.toward, float) / np.linalg.norm(self.toward)
        right = np.cross(np.asarray(self.up, float), toward)
        right /= np.linalg.norm(right)
        return np.vstack([right, np.cross(toward, right), toward])


def _split_long(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertices, faces, index of the original face of each), split to `MAX_EDGE_FRACTION` of
    the mesh's own size; kept in the mesh's metadata, as one part is drawn in several
    pictures."""
    # keyed by the vertices too: a copy moved after it was drawn carries the old metadata
    key = ("render_split", MAX_EDGE_FRACTION, hash(mesh.vertices.tobytes()), len(mesh.faces))
    if key in mesh.metadata:
        return mesh.metadata[key]
    max_edge = float(np.linalg.norm(mesh.extents)) * MAX_EDGE_FRACTION
    v, f, index = mesh.vertices, mesh.faces, np.arange(len(mesh.faces))
    if len(f) and float(mesh.edges_unique_length.max()) > max_edge:
        v, f, index = trimesh.remesh.subdivide_to_size(
            v, f, max_edge=max_edge, max_iter=8, return_index=True
        )
    out = (np.asarray(v, float), np.asarray(f, np.int64), np.asarray(index))
    mesh.metadata[key] = out
    return out


def _stable_normals(mesh: trimesh.Trimesh) -> np.ndarray:
    """Face normals, each taken from its whole planar facet: a CAD tessellation's near-zero
    area slivers have normals that flip with rounding, and a flipped one is culled (a crack)."""
    normals = np.array(mesh.face_normals, float)
    for facet, n in zip(mesh.facets, mesh.facets_normal, strict=True):
        normals[facet] = n
    return normals


def _scene(meshes: dict[str, trimesh.Trimesh], rot: np.ndarray):
    """Front-facing triangles of every mesh in view space (T, 3, 3) with the global index of
    the face each comes from, the colour of every face (F, 3) and the edges to draw: view-space
    ends (E, 2, 3) with the two faces each edge lies between (E, 2)."""
    key, fill = KEY_LIGHT / np.linalg.norm(KEY_LIGHT), FILL_LIGHT / np.linalg.norm(FILL_LIGHT)
    half = (key + [0, 0, 1]) / np.linalg.norm(key + [0, 0, 1])
    tris, owner, colours, edges, edge_faces = [], [], [], [], []
    offset = 0
    for name in sorted(meshes):
        src = meshes[name]
        normals = _stable_normals(src) @ rot.T
        front = normals[:, 2] > 1e-9
        shade = 0.30 + 0.62 * np.clip(normals @ key, 0, 1) + 0.22 * np.clip(normals @ fill, 0, 1)
        spec = np.clip(normals @ half, 0, 1) ** 24
        colours.append(np.clip(shade[:, None] * colour(name) + 0.25 * spec[:, None], 0, 1))
        v, f, origin = _split_long(src)
        keep = front[origin]
        tris.append((v @ rot.T)[f[keep]])
        owner.append(origin[keep] + offset)
        # Creases, and silhouettes (between a front and a back face).
        adj = src.face_adjacency
        crease = np.degrees(src.face_adjacency_angles) > CREASE_DEG
        sil = front[adj[:, 0]] != front[adj[:, 1]]
        pick = (crease | sil) & front[adj].any(axis=1)
        edges.append(src.vertices[src.face_adjacency_edges[pick]] @ rot.T)
        edge_faces.append(adj[pick] + offset)
        offset += len(src.faces)
    return (
        np.concatenate(tris),
        np.concatenate(owner),
        np.concatenate(colours),
        np.concatenate(edges),
        np.concatenate(edge_faces),
    )


def render_png(
    meshes: dict[str, trimesh.Trimesh],
    title: str,
    size_px: tuple[int, int] = (760, 560),
    view: View | None = None,
    legend: bool = False,
) -> bytes:
    """A shaded orthographic picture of named meshes (mm), with a scale bar; PNG bytes.

    The triangles are drawn far to near into a picture of face numbers; the colours are looked
    up from it, and each edge is drawn where one of its two faces is what the picture shows on
    either side of it (a visibility test that needs no depth buffer)."""
    from PIL import Image, ImageDraw, ImageFont

    view = view or View()
    rot = view.world2view()
    lo = np.min([m.bounds[0] for m in meshes.values()], axis=0)
    hi = np.max([m.bounds[1] for m in meshes.values()], axis=0)
    tris, owner, face_rgb, edges, edge_faces = _scene(meshes, rot)
    s = SUPERSAMPLE
    w, h = size_px[0] * s, size_px[1] * s
    top = 34 * s  # room for the title
    box = np.array(np.meshgrid(*zip(lo, hi, strict=True), indexing="ij")).reshape(3, -1).T
    bv = box @ rot.T
    vlo, vhi = bv[:, :2].min(axis=0), bv[:, :2].max(axis=0)
    margin = 0.06
    span = np.maximum(vhi - vlo, 1e-9)
    scale = min(w * (1 - 2 * margin) / span[0], (h - top) * (1 - 2 * margin) / span[1])
    cx, cy = (vlo + vhi) / 2

    def px(p: np.ndarray) -> np.ndarray:
        return np.stack(
            [w / 2 + (p[..., 0] - cx) * scale, top + (h - top) / 2 - (p[..., 1] - cy) * scale], -1
        )

    # Face numbers + 1 (0 = background) into a 32-bit picture, far to near.
    ids = Image.new("I", (w, h), 0)
    draw = ImageDraw.Draw(ids)
    order = np.argsort(tris[:, :, 2].mean(axis=1), kind="stable")
    corners = px(tris)[order].reshape(-1, 6).tolist()
    codes = (owner[order] + 1).tolist()
    for xy, c in zip(corners, codes, strict=True):
        draw.polygon(xy, fill=c, outline=c)
    shown = np.asarray(ids, dtype=np.int32)
    lut = np.vstack([np.array(BACKGROUND, float) / 255, face_rgb])
    img = Image.fromarray((lut * 255).round().astype(np.uint8)[shown], "RGB")
    draw = ImageDraw.Draw(img)
    _draw_edges(draw, px(edges), edge_faces + 1, shown, s)
    font = _font(ImageFont, 15 * s)
    small = _font(ImageFont, 12 * s)
    draw.text((12 * s, 8 * s), title, fill=(20, 20, 20), font=font)
    _scale_bar(draw, scale, w, h, s, small)
    if legend:
        y = top + 4 * s
        for name in sorted({_family(n) for n in meshes}):
            c = tuple(int(255 * x) for x in colour(name))
            draw.rectangle([12 * s, y, 24 * s, y + 12 * s], fill=c, outline=EDGE_COLOUR)
            draw.text((30 * s, y - s), LEGEND.get(name, name), fill=(20, 20, 20), font=small)
            y += 17 * s
    img = img.reduce(s)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


EDGE_STEP_PX = 3
"""Edges are tested for visibility in pieces this long (supersampled pixels)."""


def _draw_edges(draw, ends_px: np.ndarray, codes: np.ndarray, shown: np.ndarray, s: int) -> None:
    """Draw the visible pieces of edges (E, 2, 2 pixel ends; `codes` the face numbers + 1 of
    the two faces of each)."""
    if not len(ends_px):
        return
    h, w = shown.shape
    d = ends_px[:, 1] - ends_px[:, 0]
    length = np.linalg.norm(d, axis=1)
    pieces = np.maximum(1, np.ceil(length / EDGE_STEP_PX).astype(int))
    which = np.repeat(np.arange(len(ends_px)), pieces)
    k = np.concatenate([np.arange(n) for n in pieces])
    t0, t1 = k / pieces[which], (k + 1) / pieces[which]
    p0 = ends_px[which, 0] + t0[:, None] * d[which]
    p1 = ends_px[which, 0] + t1[:, None] * d[which]
    mid = (p0 + p1) / 2
    normal = np.stack([-d[which, 1], d[which, 0]], -1) / np.maximum(length[which], 1e-9)[:, None]
    visible = np.zeros(len(mid), bool)
    for side in (-1.5 * s, 1.5 * s):
        q = np.round(mid + side * normal).astype(int)
        x, y = np.clip(q[:, 0], 0, w - 1), np.clip(q[:, 1], 0, h - 1)
        hit = shown[y, x]
        visible |= (hit == codes[which, 0]) | (hit == codes[which, 1])
    # Runs of visible pieces of one edge are drawn as one line.
    same = np.r_[False, which[1:] == which[:-1]]
    starts = np.flatnonzero(visible & ~(same & np.r_[False, visible[:-1]]))
    last = np.flatnonzero(visible & ~(np.r_[same[1:], False] & np.r_[visible[1:], False]))
    width = max(1, int(round(1.1 * s)))
    for i, j in zip(starts, last, strict=True):
        draw.line([tuple(p0[i]), tuple(p1[j])], fill=EDGE_COLOUR, width=width)


def _font(image_font, size: int):
    try:
        return image_font.load_default(size)
    except TypeError:  # Pillow < 10.1 has one bitmap size only
        return image_font.load_default()


def _scale_bar(draw, scale: float, w: int, h: int, s: int, font) -> None:
    """A bar of a round length (mm) in the lower right corner."""
    target = 0.18 * w / scale
    length = max(x for x in (1, 2, 5, 10, 20, 50, 100, 200) if x <= max(target, 1))
    x1, y = w - 16 * s, h - 16 * s
    x0 = x1 - length * scale
    draw.line([(x0, y), (x1, y)], fill=(20, 20, 20), width=3 * s)
    draw.text((x0, y - 18 * s), f"{length:g} mm", fill=(20, 20, 20), font=font)
