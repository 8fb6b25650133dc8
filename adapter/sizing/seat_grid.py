"""The candidate places of the phone seat and the tests they must pass, on whole arrays of
points (phone frame, mm): the seat's search asks these of thousands of grid points per design,
and the optimizer asks the sizing of hundreds of designs, so each test is one numpy expression
over all points, not a Python loop. Pure arithmetic; the rules themselves are `adapter.sizing.
seat`'s (each test here is the one rule it names, written once)."""

from __future__ import annotations

import numpy as np

from adapter.design import ResolvedDesign

SEAT_GRID_MM = 1.0
"""Spacing of the candidate places for pads and the tongue."""

Rect = tuple[float, float, float, float]  # (x0, y0, x1, y1), phone frame


def grid_xy(d: ResolvedDesign, length: float) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of the candidate places over the cradle's part of the face (the body's width,
    y from -`length` to 0), row by row from the open end: the order the seat prefers among
    equals."""
    hw = d.body_width_mm / 2
    xs = np.arange(-hw, hw + 1e-9, SEAT_GRID_MM)
    ys = np.arange(-length, 0.0 + 1e-9, SEAT_GRID_MM)
    gy, gx = np.meshgrid(ys, xs, indexing="ij")
    return gx.ravel(), gy.ravel()


def in_outline(
    d: ResolvedDesign, x: np.ndarray, y: np.ndarray, m: float, length: float
) -> np.ndarray:
    """Which points (x, y) lie at least `m` inside the flat of the body's face within the
    cradle (the body's rounded corners at the clamped end taken into account)?"""
    hw, r = d.body_width_mm / 2, d.body_corner_radius_mm
    x, y = np.asarray(x, float), np.asarray(y, float)
    ax = np.abs(x)
    ok = (ax <= hw - m) & (y <= -m) & (y >= -length + m)
    corner = (y > -r) & (ax > hw - r)
    return ok & (~corner | (np.hypot(ax - (hw - r), y + r) <= r - m))


def points_clear(x: np.ndarray, y: np.ndarray, m: float, rects: list[Rect]) -> np.ndarray:
    """Which points lie more than `m` outside every rectangle of `rects`?"""
    ok = np.ones(np.shape(x), bool)
    for a, c, b, e in rects:
        ok &= (x < a - m) | (x > b + m) | (y < c - m) | (y > e + m)
    return ok


def boxes_clear(
    x0: np.ndarray, y0: np.ndarray, x1: np.ndarray, y1: np.ndarray, m: float, rects: list[Rect]
) -> np.ndarray:
    """Which boxes [x0, x1] x [y0, y1] keep more than `m` from every rectangle of `rects`?"""
    ok = np.ones(np.shape(x0), bool)
    for a, c, b, e in rects:
        ok &= (x1 < a - m) | (x0 > b + m) | (y1 < c - m) | (y0 > e + m)
    return ok


def boxes_within(
    x0: np.ndarray, y0: np.ndarray, x1: np.ndarray, y1: np.ndarray, rect: Rect
) -> np.ndarray:
    """Which boxes lie wholly inside `rect` (edges may touch)?"""
    a, c, b, e = rect
    return (a <= x0) & (x1 <= b) & (c <= y0) & (y1 <= e)
