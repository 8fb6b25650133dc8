"""Memory advice for the stiffness model's large numpy arrays (pure numpy)."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator

import numpy as np


@contextlib.contextmanager
def small_pages() -> Iterator[None]:
    """numpy's transparent-huge-page advice off for the block (or the function decorated with
    `@small_pages()`), restored after. numpy advises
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
