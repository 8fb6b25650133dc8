"""`adapter.forked`: work in a forked child gives what the same call here gives (its value,
its exception), and a child dies with its build."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from adapter.forked import STOP_SIGNALS, Forked, Primed, can_fork, signals_held
from tests.conftest import ROOT

pytestmark = pytest.mark.skipif(not can_fork(), reason="this platform does not fork")


def _spectrum(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(60, 60))
    return np.linalg.eigvalsh(a + a.T)


def _fails(text: str) -> None:
    raise ValueError(text)


class _Unpicklable(Exception):
    def __init__(self, a, b):  # pickle rebuilds it with one argument: it cannot cross
        super().__init__(f"{a}/{b}")


def _fails_oddly() -> None:
    raise _Unpicklable("x", "y")


def test_a_child_gives_the_value_the_call_gives_here():
    here = Forked(_spectrum, 7, in_child=False)
    there = Forked(_spectrum, 7, in_child=True)
    assert there.in_child and not here.in_child
    assert np.array_equal(there.result(), here.result())
    assert there.seconds > 0 and there.result() is there.result()  # asked twice: one answer


def test_a_child_raises_the_error_the_call_raises_here():
    for in_child in (False, True):
        job = Forked(_fails, "no model", in_child=in_child)
        with pytest.raises(ValueError) as caught:
            job.result()
        assert str(caught.value) == "no model"
        # from a child, the child's traceback comes along as a note (shown by --debug)
        notes = getattr(caught.value, "__notes__", [])
        assert any("_fails" in n for n in notes) == in_child


def test_an_error_that_cannot_cross_comes_back_with_its_traceback():
    job = Forked(_fails_oddly, in_child=True)
    with pytest.raises(RuntimeError, match="_Unpicklable in a child process") as caught:
        job.result()
    assert "_fails_oddly" in str(caught.value)  # the child's traceback names where it failed


def _frozen() -> int:
    import gc

    return gc.get_freeze_count()


def test_the_child_leaves_what_it_inherits_to_the_parents_collector():
    """The objects alive at the fork are frozen in the child (its collector does not walk,
    and so copy, the parent's pages); the parent's own collector still sees them."""
    import gc

    assert gc.get_freeze_count() == 0
    keep = [[i] for i in range(1000)]  # objects the child inherits
    assert Forked(_frozen).result() >= len(keep)
    assert gc.get_freeze_count() == 0


def test_a_child_dies_with_its_parent_even_by_sigkill():
    script = (
        "import os, sys, time\n"
        "from adapter.forked import Forked\n"
        "job = Forked(time.sleep, 60, in_child=True)\n"
        "print(job.pid, flush=True)\n"
        "time.sleep(60)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    parent = subprocess.Popen(
        [sys.executable, "-c", script], cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True
    )
    child = int(parent.stdout.readline())
    parent.kill()
    parent.wait(10)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and _alive(child):
        time.sleep(0.05)
    if _alive(child):
        os.kill(child, signal.SIGKILL)
        pytest.fail("the child outlived its killed parent")


def _alive(pid: int) -> bool:
    """Running (a zombie waiting for a reaper that may never come, in a container, is dead)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False
    except OSError:  # no /proc: ask the kernel
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        return True


def test_a_cancelled_child_is_stopped_at_once():
    job = Forked(time.sleep, 60, in_child=True)
    t0 = time.monotonic()
    job.cancel()
    assert time.monotonic() - t0 < 10 and not _alive(job.pid)
    with pytest.raises(RuntimeError, match="cancelled"):
        job.result()


def _ready(seed: int) -> tuple[int, np.ndarray]:
    return os.getpid(), _spectrum(seed)


def _primed_job(ready, seed: int, scale: float):
    pid, spectrum = ready
    return pid, os.getpid(), spectrum * scale


def _prepare_fails(seed: int):
    raise ValueError(f"no preparation for {seed}")


@pytest.mark.parametrize("in_child", [True, False])
def test_a_primed_job_prepares_first_and_gives_what_the_call_gives(tmp_path, in_child):
    """`Primed`: prepare(*args) runs in the child forked at once, the rest of the arguments
    come later through a file, and the value is the one the calls give here."""
    job = Primed(_primed_job, 3, prepare=_ready, in_child=in_child)
    job.give(tmp_path, 2.0)
    prepared_in, ran_in, value = job.result()
    assert np.array_equal(value, _spectrum(3) * 2.0)
    assert prepared_in == ran_in == (job.pid if in_child else os.getpid())
    assert in_child == (job.pid is not None and job.pid != os.getpid())


def test_a_primed_job_raises_what_its_preparation_raised(tmp_path):
    job = Primed(_primed_job, 5, prepare=_prepare_fails, in_child=True)
    deadline = time.monotonic() + 30
    while _alive(job.pid) and time.monotonic() < deadline:  # handed over after it ended
        time.sleep(0.02)
    job.give(tmp_path, 1.0)
    with pytest.raises(ValueError, match="no preparation for 5"):
        job.result()


def test_a_primed_job_never_given_its_arguments_is_stopped():
    job = Primed(_primed_job, 1, prepare=_ready, in_child=True)
    with pytest.raises(RuntimeError, match="never given"):
        job.result()
    assert not _alive(job.pid)


def test_a_fork_freezes_in_the_child_only_and_the_build_can_still_free_its_cycles():
    """The child's collector skips what it inherits (its freeze count covers at least the
    objects alive at the fork); the build's own freeze count is what it was, so a cycle made
    before the fork is still collected here after it (a frozen build never freed its parts,
    and nanobind reported their manifold3d handles as leaked at exit)."""
    import gc
    import weakref

    class Node:
        pass

    cycle = Node()
    cycle.me = cycle
    dead = weakref.ref(cycle)
    before = gc.get_freeze_count()
    alive_at_fork = len(gc.get_objects())
    assert Forked(_frozen).result() >= 0.9 * alive_at_fork
    assert gc.get_freeze_count() == before
    del cycle
    gc.collect()
    assert dead() is None


def test_a_stop_signal_during_a_fork_waits_for_its_end_and_is_raised_here():
    """A Ctrl-C landing while a child is forked is held back, then raised in the caller (not in
    an at-fork hook, where Python would print it and go on), also with other threads running
    (the kernel may hand the signal to any of them)."""
    raised_inside = False
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    # Python's own Ctrl-C handler, whatever an earlier test's command installed
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt), signals_held():
            try:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.05)
            except KeyboardInterrupt:
                raised_inside = True
    finally:
        signal.signal(signal.SIGINT, before)
        stop.set()
        other.join()
    assert not raised_inside


def _child_signal_state() -> tuple[bool, bool]:
    blocked = set(STOP_SIGNALS) & signal.pthread_sigmask(signal.SIG_BLOCK, [])
    return bool(blocked), signal.getsignal(signal.SIGTERM) == signal.SIG_DFL


@pytest.mark.skipif(not can_fork(), reason="the platform does not fork")
def test_a_forked_child_takes_the_stop_signals_again():
    """The child is forked under `signals_held`'s noting handler: it must not keep it (a SIGTERM
    would never end it) nor have the signals blocked."""
    assert Forked(_child_signal_state, in_child=True).result() == (False, True)
