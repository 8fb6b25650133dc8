"""Ray-traced images of a real camera looking through its planar mirror (pure numpy).

Each pixel's ray leaves the real camera's centre; where it meets the mirror's clear aperture
(a `MirrorPose` rectangle, reflective side) it reflects and goes on into the scene; elsewhere it
goes on directly, unless `blocker` (the adapter's and the phone's meshes, given by the caller)
says it hits them first, then it shows them flat-shaded grey. The scene is a planar board (a
pattern image on a rectangle), a stick figure of capsules, and the room (a gradient by height,
so the board's white margin stands out). Images are RGB uint8 in the sensor's orientation, as
the phone saves them: what the mirror shows is mirror-reversed.

Cost: one ray per pixel, and `supersample`^2 only on edges (where a neighbour sees another
surface); `render_over` traces only a window over the empty room's image, so a series of scenes
(the calibration pairs) pays for the whole image once.

Frames: world = the rig's frame (phone, mm). Pixels: OpenCV (x right, y down, centre of the
top-left pixel at (0, 0)).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from analysis.rig import MirrorPose

ROOM_LOW = np.array([70.0, 60.0, 55.0])
ROOM_HIGH = np.array([150.0, 165.0, 185.0])
"""Room colours (RGB) looking down and up along the scene's up direction."""

FIGURE_RGB = np.array([200.0, 120.0, 80.0])
"""The stick figure's colour (flat, shaded by the facing ratio)."""

ADAPTER_GREY = 150.0
"""Mid grey of the adapter and the phone, shaded by the facing ratio."""

ROOM_ID = 0
"""Surface id of the room (`shade_scene`)."""

CHUNK_RAYS = 400_000
"""Rays traced at once (bounds the memory: about 100 bytes a ray)."""

Overlay = tuple[np.ndarray, np.ndarray]
"""(blocked (H, W) bool, facing (H, W) in [0, 1]): which pixels' direct rays hit the adapter or
the phone first, and how squarely (for flat shading); made once per camera by the caller."""

OverlayMaker = Callable[[str, np.ndarray, np.ndarray, tuple[int, int]], Overlay]
"""overlay_maker(camera name, K, camera2world, (width, height)) -> Overlay."""


@dataclass(frozen=True)
class Board:
    """A planar board: `pattern` (H, W) uint8 covering `extent_mm` (x, y) of the board plane
    from `origin_mm` (board frame), posed by `board2world` (4x4, mm)."""

    pattern: np.ndarray
    extent_mm: tuple[float, float]
    origin_mm: tuple[float, float]
    board2world: np.ndarray


@dataclass(frozen=True)
class Scene:
    """What the cameras look at. `capsules` are (a, b, radius_mm); `up` is the room's up."""

    up: np.ndarray
    boards: tuple[Board, ...] = ()
    capsules: tuple[tuple[np.ndarray, np.ndarray, float], ...] = field(default_factory=tuple)


def pixel_rays(
    k: np.ndarray,
    camera2world: np.ndarray,
    u: np.ndarray,
    v: np.ndarray,
    supersample: int,
) -> tuple[np.ndarray, np.ndarray]:
    """(origin (3,), directions (N*s*s, 3) unit): rays through a supersample x supersample grid
    inside each pixel (u, v) given (N,), pixel-major (the samples of each pixel together)."""
    offs = (np.arange(supersample) + 0.5) / supersample - 0.5
    ox, oy = np.meshgrid(offs, offs)
    uu = (u.reshape(-1, 1) + ox.reshape(1, -1)).ravel()
    vv = (v.reshape(-1, 1) + oy.reshape(1, -1)).ravel()
    x, y = (uu - k[0, 2]) / k[0, 0], (vv - k[1, 2]) / k[1, 1]
    inv = 1.0 / np.sqrt(x * x + y * y + 1.0)  # a rotation keeps the length of (x, y, 1)
    r = camera2world[:3, :3]
    d = np.empty((len(uu), 3))
    for j in range(3):
        d[:, j] = (r[j, 0] * x + r[j, 1] * y + r[j, 2]) * inv
    return camera2world[:3, 3].copy(), d


def mirror_hit(
    origin: np.ndarray, dirs: np.ndarray, mirror: MirrorPose
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(hit (N,), points (N, 3), reflected directions (N, 3)) of rays from `origin` on the
    mirror's clear aperture, from its reflective side."""
    n, m = mirror.normal, mirror.centre_mm
    dn = dirs @ n
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((m - origin) @ n) / dn
    p = origin + t[:, None] * dirs
    rel = p - m
    hit = (
        (dn < 0)
        & (t > 0)
        & (np.abs(rel @ mirror.u) <= mirror.size_u_mm / 2)
        & (np.abs(rel @ mirror.v) <= mirror.size_v_mm / 2)
    )
    refl = dirs - 2.0 * dn[:, None] * n
    return hit, p, refl


def _board_hit(origins, dirs, board: Board):
    r, c = board.board2world[:3, :3], board.board2world[:3, 3]
    n = r[:, 2]
    dn = dirs @ n
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((c - origins) @ n) / dn
    local = (origins + t[:, None] * dirs - c) @ r
    x = local[:, 0] - board.origin_mm[0]
    y = local[:, 1] - board.origin_mm[1]
    inside = (t > 0) & (x >= 0) & (y >= 0) & (x < board.extent_mm[0]) & (y < board.extent_mm[1])
    ph, pw = board.pattern.shape
    ix = np.clip((x / board.extent_mm[0] * pw).astype(int, copy=False), 0, pw - 1)
    iy = np.clip((y / board.extent_mm[1] * ph).astype(int, copy=False), 0, ph - 1)
    value = np.where(inside, board.pattern[np.where(inside, iy, 0), np.where(inside, ix, 0)], 0)
    return np.where(inside, t, np.inf), value.astype(float)


def _capsule_hit(origins, dirs, a, b, radius):
    """Distance along each ray to a capsule (inf for a miss) and the facing ratio."""
    ab = b - a
    ll = float(ab @ ab)
    w0 = origins - a
    if ll < 1e-12:  # a sphere
        bq = np.einsum("ij,ij->i", dirs, w0)
        cq = np.einsum("ij,ij->i", w0, w0) - radius**2
        disc = bq**2 - cq
        t = -bq - np.sqrt(np.maximum(disc, 0))
        ok = (disc >= 0) & (t > 0)
        return np.where(ok, t, np.inf), np.where(ok, np.sqrt(np.maximum(disc, 0)) / radius, 0)
    # Closest approach of each ray line to the segment's line, clamped to the segment.
    u = ab / np.sqrt(ll)
    du = dirs @ u
    wu = w0 @ u
    dw = np.einsum("ij,ij->i", dirs, w0)
    denom = 1 - du**2
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(denom > 1e-12, (du * wu - dw) / denom, -dw)
    s = np.clip(wu + t * du, 0, np.sqrt(ll))
    q = a + s[:, None] * u
    wq = origins - q
    bq = np.einsum("ij,ij->i", dirs, wq)
    cq = np.einsum("ij,ij->i", wq, wq) - radius**2
    disc = bq**2 - cq
    th = -bq - np.sqrt(np.maximum(disc, 0))
    ok = (disc >= 0) & (th > 0)
    return np.where(ok, th, np.inf), np.where(ok, np.sqrt(np.maximum(disc, 0)) / radius, 0)


def shade_scene(
    origins: np.ndarray, dirs: np.ndarray, scene: Scene
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """((N, 3) colours, (N,) depth, (N,) surface id) of rays entering the scene: the nearest
    board or capsule (depth finite), else the room (depth inf). The id tells surfaces apart
    for the anti-aliasing (`ROOM_ID`, then a board's dark and light squares, then each
    capsule): a pixel whose neighbours show another id is on an edge."""
    up = scene.up / np.linalg.norm(scene.up)
    mix = np.clip((dirs @ up + 1) / 2, 0, 1)[:, None]
    rgb = ROOM_LOW * (1 - mix) + ROOM_HIGH * mix
    depth = np.full(len(dirs), np.inf)
    ident = np.full(len(dirs), ROOM_ID, np.int32)
    for i, board in enumerate(scene.boards):
        t, val = _board_hit(origins, dirs, board)
        near = t < depth
        rgb[near] = val[near, None]
        ident[near] = 1 + 2 * i + (val[near] > 127)
        depth = np.minimum(depth, t)
    first = 1 + 2 * len(scene.boards)
    for i, (a, b, r) in enumerate(scene.capsules):
        t, facing = _capsule_hit(origins, dirs, np.asarray(a, float), np.asarray(b, float), r)
        near = t < depth
        rgb[near] = FIGURE_RGB * (0.55 + 0.45 * facing[near, None])
        ident[near] = first + i
        depth = np.minimum(depth, t)
    return rgb, depth, ident


def _trace(k, camera2world, u, v, mirror, scene, supersample, start_mm):
    """Per pixel (u, v): mean colour (N, 3), through-mirror fraction (N,), object hit (N,) and
    the surface id seen through the centre (N,; with the mirror's bit, for supersample 1)."""
    s2 = supersample * supersample
    origin, dirs = pixel_rays(k, camera2world, u, v, supersample)
    hit, pts, refl = mirror_hit(origin, dirs, mirror)
    starts = np.where(hit[:, None], pts, origin + start_mm * dirs)
    rgb, depth, ident = shade_scene(starts, np.where(hit[:, None], refl, dirs), scene)
    return (
        rgb.reshape(-1, s2, 3).mean(axis=1),
        hit.reshape(-1, s2).mean(axis=1),
        np.isfinite(depth).reshape(-1, s2).any(axis=1),
        (2 * ident + hit).reshape(-1, s2)[:, 0],
    )


def _trace_window(k, camera2world, window, mirror, scene, supersample, start_mm):
    """Trace the pixels of `window` (x0, y0, x1, y1; half-open) once through their centres,
    then again with `supersample` x `supersample` rays where the picture changes (a neighbour
    sees another surface, another square or the other side of the mirror's edge): (colour
    (h*w, 3), through-mirror fraction (h*w,), object hit (h, w)). Edges of features smaller
    than a pixel can be missed (a board's squares and the figure are many pixels wide)."""
    x0, y0, x1, y1 = window
    h, w = y1 - y0, x1 - x0

    def pixels(flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (x0 + flat % w).astype(float), (y0 + flat // w).astype(float)

    # float32 colours and fractions: a full-size image is 20 Mpx (uint8 in the end)
    rgb = np.empty((h * w, 3), np.float32)
    through = np.empty(h * w, np.float32)
    obj = np.empty(h * w, bool)
    ident = np.empty(h * w, np.int32)
    for a in range(0, h * w, CHUNK_RAYS):
        b = min(h * w, a + CHUNK_RAYS)
        u, v = pixels(np.arange(a, b))
        rgb[a:b], through[a:b], obj[a:b], ident[a:b] = _trace(
            k, camera2world, u, v, mirror, scene, 1, start_mm
        )
    if supersample > 1:
        idx = np.flatnonzero(_edges(ident.reshape(h, w)).ravel())
        step = max(1, CHUNK_RAYS // (supersample * supersample))
        for a in range(0, len(idx), step):
            sel = idx[a : a + step]
            u, v = pixels(sel)
            rgb[sel], through[sel], _, _ = _trace(
                k, camera2world, u, v, mirror, scene, supersample, start_mm
            )
    return rgb, through, obj.reshape(h, w)


def _shade_adapter(rgb, through, overlay, window, sel=None):
    """Grey the pixels of `window` whose rays miss the clear aperture and hit the adapter."""
    if overlay is None:
        return
    x0, y0, x1, y1 = window
    blocked = overlay[0][y0:y1, x0:x1].ravel()
    facing = overlay[1][y0:y1, x0:x1].ravel()
    grey = (through < 0.5) & blocked
    if sel is not None:
        grey &= sel
    idx = np.flatnonzero(grey)
    rgb[idx] = ADAPTER_GREY * (0.45 + 0.55 * facing[idx, None])


def render(
    k: np.ndarray,
    camera2world: np.ndarray,
    size: tuple[int, int],
    mirror: MirrorPose,
    scene: Scene,
    *,
    supersample: int = 1,
    overlay: Overlay | None = None,
    start_mm: float = 0.5,
) -> tuple[np.ndarray, np.ndarray]:
    """(image (H, W, 3) uint8, through-mirror fraction (H, W) in [0, 1]) of one real camera.

    Every pixel's centre ray is traced; pixels on an edge (of a board's square, the figure or
    the mirror's clear aperture) are traced again with `supersample` x `supersample` rays and
    averaged (anti-aliased edges, for sub-pixel corners). `overlay` greys the pixels whose
    centres miss the clear aperture and hit the adapter or the phone (the gate checks that
    nothing blocks the mirror's rays). Rays start `start_mm` in front of the lens (its own rim
    belongs to the camera)."""
    w, h = size
    window = (0, 0, w, h)
    rgb, through, _ = _trace_window(k, camera2world, window, mirror, scene, supersample, start_mm)
    _shade_adapter(rgb, through, overlay, window)
    image = np.clip(np.rint(rgb), 0, 255).astype(np.uint8).reshape(h, w, 3)
    return image, through.reshape(h, w)


def render_over(
    background: np.ndarray,
    k: np.ndarray,
    camera2world: np.ndarray,
    window: tuple[int, int, int, int],
    mirror: MirrorPose,
    scene: Scene,
    *,
    supersample: int = 1,
    overlay: Overlay | None = None,
    start_mm: float = 0.5,
) -> np.ndarray:
    """`render`'s image of `scene`, given the image of the empty room (`background`, (H, W, 3)
    uint8, from `render` with the same camera, mirror, overlay and supersample) and a window
    (x0, y0, x1, y1; half-open pixels) outside which the scene's objects are not seen: only the
    window is traced, and only the pixels within one pixel of an object are replaced. The
    result equals `render`'s wherever the window holds every object with a pixel to spare."""
    x0, y0, x1, y1 = window
    image = background.copy()
    if x1 <= x0 or y1 <= y0:
        return image
    rgb, through, obj = _trace_window(k, camera2world, window, mirror, scene, supersample, start_mm)
    sel = _near(obj).ravel()
    _shade_adapter(rgb, through, overlay, window, sel)
    patch = image[y0:y1, x0:x1].reshape(-1, 3)
    patch[sel] = np.clip(np.rint(rgb[sel]), 0, 255).astype(np.uint8)
    image[y0:y1, x0:x1] = patch.reshape(y1 - y0, x1 - x0, 3)
    return image


def _edges(ident: np.ndarray) -> np.ndarray:
    """Pixels with a neighbour (of the 8) that shows another surface id."""
    out = np.zeros(ident.shape, bool)
    for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
        a = ident[dy:, max(dx, 0) : ident.shape[1] + min(dx, 0)]
        b = ident[: ident.shape[0] - dy, max(-dx, 0) : ident.shape[1] + min(-dx, 0)]
        diff = a != b
        out[dy:, max(dx, 0) : ident.shape[1] + min(dx, 0)] |= diff
        out[: ident.shape[0] - dy, max(-dx, 0) : ident.shape[1] + min(-dx, 0)] |= diff
    return out


def _near(mask: np.ndarray) -> np.ndarray:
    """Pixels within one pixel of a True one (3 x 3 dilation)."""
    out = mask.copy()
    out[1:] |= mask[:-1]
    out[:-1] |= mask[1:]
    grown = out.copy()
    out[:, 1:] |= grown[:, :-1]
    out[:, :-1] |= grown[:, 1:]
    return out
