"""The Gauss-Newton step of `analysis.pinhole.triangulate`, written out per component, against
the same step from the Jacobian as matrices and a batched LAPACK solve (its first form)."""

from __future__ import annotations

import numpy as np
import pytest

from analysis.pinhole import _gauss_newton_step, linear_triangulation


def _matrix_step(x, projections, pixels):
    jtj = np.zeros((*x.shape[:-1], 3, 3))
    jtr = np.zeros(x.shape)
    for p, uv in zip(projections, pixels, strict=True):
        h = x @ p[:, :3].T + p[:, 3]
        r = uv - h[..., :2] / h[..., 2:3]
        jac = (p[None, :2, :3] - (h[..., :2, None] / h[..., 2:3, None]) * p[2, :3]) / (
            h[..., 2:3, None]
        )
        jtj += np.swapaxes(jac, -1, -2) @ jac
        jtr += (np.swapaxes(jac, -1, -2) @ r[..., None])[..., 0]
    ok = np.all(np.isfinite(jtj), axis=(-2, -1))
    ok &= np.abs(np.linalg.det(np.where(ok[..., None, None], jtj, np.eye(3)))) > 0
    safe = np.where(ok[..., None, None], jtj, np.eye(3))
    step = np.linalg.solve(safe, np.where(ok[..., None], jtr, 0.0)[..., None])[..., 0]
    return np.where(ok[..., None], step, 0.0)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the matrix form divides by 0 for NaN
def test_the_written_out_step_is_the_matrix_step():
    rng = np.random.default_rng(11)
    k = np.array([[900.0, 0, 320], [0, 900.0, 240], [0, 0, 1]])
    p1 = k @ np.hstack([np.eye(3), np.zeros((3, 1))])
    p2 = k @ np.hstack([np.eye(3), [[-60.0], [0.0], [0.0]]])
    truth = rng.uniform([-800, -600, 1000], [800, 600, 6000], (300, 4, 3))
    pixels = []
    for p in (p1, p2):
        h = truth @ p[:, :3].T + p[:, 3]
        pixels.append(h[..., :2] / h[..., 2:3] + rng.normal(0, 3.0, (300, 4, 2)))
    pixels[0][0, 0] = np.nan  # a keypoint one camera does not see
    x = linear_triangulation(p1, p2, *pixels)
    x[1, 1] = (0.0, 0.0, 0.0)  # on both cameras' centre plane: a singular system
    ours = _gauss_newton_step(x, (p1, p2), pixels)
    theirs = _matrix_step(x, (p1, p2), pixels)
    assert np.array_equal(np.isnan(ours), np.isnan(theirs))
    # to rounding: a few far points with little parallax make ill-conditioned systems
    assert np.allclose(ours, theirs, rtol=1e-6, atol=1e-9, equal_nan=True)
    assert np.abs(ours).max() > 1.0  # the linear estimate is not yet the refined one
