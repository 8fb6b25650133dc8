"""Shared helpers for the optics tests: random rigid motions and explicit ray tracing."""

from __future__ import annotations

import math

import numpy as np


def random_motion(rng: np.random.Generator) -> np.ndarray:
    """A random proper rigid motion (4x4): QR of a Gaussian matrix, sign-fixed, plus a shift."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = q, rng.normal(scale=200.0, size=3)
    return m


def in_real_fov(cam, directions: np.ndarray) -> np.ndarray:
    """Explicit pinhole test: the direction projects inside the image."""
    z = directions @ cam.axis
    with np.errstate(divide="ignore", invalid="ignore"):
        x = directions @ cam.image_x / z
        y = directions @ cam.image_y / z
    return (
        (z > 0)
        & (np.abs(x) <= math.tan(math.radians(cam.hfov_deg) / 2))
        & (np.abs(y) <= math.tan(math.radians(cam.vfov_deg) / 2))
    )


def mirror_coords(mirror, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rel = points - mirror.centre_mm
    return rel @ mirror.u, rel @ mirror.v


def on_mirror(mirror, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
    cu, cv = mirror_coords(mirror, points)
    return (np.abs(cu) <= mirror.size_u_mm / 2 - margin) & (
        np.abs(cv) <= mirror.size_v_mm / 2 - margin
    )


def explicit_visible(cam, mirror, points: np.ndarray) -> np.ndarray:
    """Is each scene point seen by `cam` via `mirror`? Traced without the model: the point must be
    on the reflective side; reflect it to P*, the real ray C -> P* must cross the mirror plane
    inside the rectangle, before P*, and lie in the real FOV."""
    n, m = mirror.normal, mirror.centre_mm
    c = cam.centre_mm
    side = (points - m) @ n
    p_star = points - 2 * side[:, None] * n
    d = p_star - c
    denom = d @ n
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((m - c) @ n) / denom
    hit = c + t[:, None] * d
    return (side > 0) & (t > 0) & (t < 1) & on_mirror(mirror, hit) & in_real_fov(cam, d)


def segment_hits_box(p0: np.ndarray, p1: np.ndarray, lo, hi) -> np.ndarray:
    """Does each segment p0[i] -> p1[i] pass through the open box (lo, hi)? Slab method."""
    d = p1 - p0
    t0 = np.zeros(len(p0))
    t1 = np.ones(len(p0))
    for ax in range(3):
        with np.errstate(divide="ignore", invalid="ignore"):
            a = (lo[ax] - p0[:, ax]) / d[:, ax]
            b = (hi[ax] - p0[:, ax]) / d[:, ax]
        near, far = np.minimum(a, b), np.maximum(a, b)
        parallel = np.abs(d[:, ax]) < 1e-15
        inside = (p0[:, ax] > lo[ax]) & (p0[:, ax] < hi[ax])
        near = np.where(parallel, np.where(inside, -np.inf, np.inf), near)
        far = np.where(parallel, np.where(inside, np.inf, -np.inf), far)
        t0, t1 = np.maximum(t0, near), np.minimum(t1, far)
    return t0 < t1


def mirror_hit(cam, mirror, points: np.ndarray) -> np.ndarray:
    """Where the real ray toward each point's mirror image meets the mirror plane."""
    n, m = mirror.normal, mirror.centre_mm
    p_star = points - 2 * ((points - m) @ n)[:, None] * n
    d = p_star - cam.centre_mm
    t = ((m - cam.centre_mm) @ n) / (d @ n)
    return cam.centre_mm + t[:, None] * d
