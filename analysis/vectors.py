"""Vector helpers shared by the optics and the adapter: the one normalising function."""

from __future__ import annotations

import numpy as np


def unit(v) -> np.ndarray:
    """`v` (3,) or (..., 3) scaled to length 1 along its last axis, as floats. A zero vector
    gives NaN (callers that can meet one use `unit_and_norm`)."""
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v) if v.ndim == 1 else np.linalg.norm(v, axis=-1, keepdims=True)
    return v / n


def unit_and_norm(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(`v` (..., 3) scaled to length 1, 0 where it is zero; its lengths (...))."""
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(n > 0, v / np.where(n > 0, n, 1), 0.0), n[..., 0]
