"""One BLAS thread for the stiffness model's dense kernels (threadpoolctl; pure numpy/scipy).

Why: the Cholesky factor (`adapter.structure.frontal`) makes hundreds of small LAPACK and
BLAS calls (fronts of 100-3,000 unknowns). OpenBLAS splits each over its threads; on a machine
whose cores are busy with other processes its threads then wait on each other: a 120 x 120
dtrsm takes 5.2 ms with two threads against 0.09 ms with one, and a factor of 950 unknowns
0.30 s against 0.007 s (2 cores, load 5). `build` already asks for one thread before numpy
loads (adapter/commands/build.py), and the bench measures with one; `check`, the API and the
tests ran with OpenBLAS's default, up to 40 times slower on a loaded machine."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

from threadpoolctl import threadpool_limits

BLAS_THREADS = 1
"""BLAS threads inside the factor and its solves (the kernels are too small to share)."""


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """The BLAS libraries loaded limited to `BLAS_THREADS` threads for the block (or the
    function decorated with `@one_blas_thread()`), restored after (also when it raises)."""
    with threadpool_limits(BLAS_THREADS, user_api="blas"):
        yield
