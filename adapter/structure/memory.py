"""Memory advice for the stiffness model's large numpy arrays (pure numpy)."""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Callable, Iterator
from typing import ParamSpec, TypeVar

import numpy as np

_P = ParamSpec("_P")
_R = TypeVar("_R")


@contextlib.contextmanager
def _small_pages() -> Iterator[None]:
    """numpy's transparent-huge-page advice off for the block, restored after. numpy advises
    huge pages for every array over 4 MB; where the kernel must compact memory to give one
    (a busy machine), each first touch stalls: the model's fresh arrays (the factor, its
    update matrices, the element data) then cost 0.3-1.7 s of system time on top of 0.5 s
    (the Mi A2, docs/structure.md). The switch is numpy's private `_set_madvise_hugepage`
    (`hugepage_switch`); without it (another numpy) nothing changes."""
    switch = hugepage_switch(np)
    if switch is None:
        yield
        return
    before = switch(False)
    try:
        yield
    finally:
        switch(before)


def hugepage_switch(numpy_module: object) -> Callable[[bool], bool] | None:
    """numpy's `_set_madvise_hugepage(on) -> the setting it replaces`, in `multiarray` of
    numpy 2's `_core` or numpy 1's `core` (pyproject allows both; `core` is read only where
    `_core` is missing, as numpy 2 warns on it); None if neither has it."""
    core = getattr(numpy_module, "_core", None)
    if core is None:
        core = getattr(numpy_module, "core", None)
    return getattr(getattr(core, "multiarray", None), "_set_madvise_hugepage", None)


def small_pages(fn: Callable[_P, _R]) -> Callable[_P, _R]:
    """`fn` run inside `_small_pages`."""

    @functools.wraps(fn)
    def run(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        with _small_pages():
            return fn(*args, **kwargs)

    return run
