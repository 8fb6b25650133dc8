"""Work done in a forked child process while the build goes on: the report's pictures and the
stiffness model each take seconds of one core, and a single build leaves the second core idle
while it tessellates, checks and exports. `Forked(fn, *args, in_child=True)` starts `fn(*args)`
in a child (the arguments are inherited through the fork, not copied); `result()` waits for it
and returns its value or raises its exception, as a call in this process would have.

The child is tied to the build: on Linux it gets SIGKILL when the build dies, even by SIGKILL,
so a killed build leaves no process behind (nor one writing into its staging folder); it
ignores Ctrl-C (the build handles it and the child dies with it) and holds none of the
caller's standard streams. Where the platform does not fork, or `in_child` is False, `fn`
runs at once, here. What a child runs must not call OCCT (the parent may hold its locks from
its own threads when it forks, and a child forked after the parent's first parallel boolean
waits forever for the pool threads only the parent has), except in a child forked before the
parent started OCCT's thread pool (`adapter.cad.parts_aside`, `KernelImport.pool_unused`).
"""

from __future__ import annotations

import ctypes
import gc
import multiprocessing
import os
import pickle
import signal
import threading
import time
import traceback
from collections.abc import Callable
from contextlib import contextmanager, suppress
from typing import Any

PR_SET_PDEATHSIG = 1
"""prctl(2) option: the signal a Linux child gets when its parent dies."""
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""Held back while a child is forked (`signals_held`): one landing inside the fork would be
raised in an at-fork hook (logging's), where Python prints "Exception ignored" and the build
goes on as if it had not been stopped."""


@contextmanager
def signals_held():
    """For the block's duration, `STOP_SIGNALS` are only noted (a handler that records them),
    then each noted one is raised again here when the block ends, to the handler that was in
    place (KeyboardInterrupt for SIGINT). Python runs signal handlers in the main thread
    whichever thread the kernel gave the signal to, so this holds in a process with threads
    (OCCT's pool, BLAS), where a blocked signal mask would not. Outside the main thread (no
    handlers can be set there) it does nothing. Raises nothing itself."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted: list[int] = []
    before = {
        s: signal.signal(s, lambda signum, _frame: noted.append(signum)) for s in STOP_SIGNALS
    }
    try:
        yield
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)
        for s in dict.fromkeys(noted):
            signal.raise_signal(s)


def freeze_inherited() -> None:
    """In a forked child, first thing: the objects it inherits are left out of its garbage
    collection (`gc.freeze`, a splice of the collector's lists, not a walk), so its collector
    does not walk, and so copy, the pages it shares with the build. Only the child freezes:
    a freeze in the build itself would keep the objects alive at the fork (the built parts,
    their manifold3d handles) out of its collections for good (cyclic garbage never freed,
    and nanobind's leak report at exit)."""
    gc.freeze()


def can_fork() -> bool:
    """Whether this platform starts children by fork (Linux, the BSDs, macOS)."""
    return "fork" in multiprocessing.get_all_start_methods()


def die_with_parent(parent_pid: int) -> None:
    """In a forked child: get SIGKILL when the parent dies (Linux prctl; a daemon child only
    ends at the parent's normal exit), ignore SIGINT (the terminal sends it to the whole group;
    the parent handles it) and send the standard streams to /dev/null so the child holds no
    caller's pipe open. Exits at once if the parent died before prctl took hold."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):  # not Linux: no prctl
        pass
    if os.getppid() != parent_pid:
        os._exit(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # forked under `signals_held`'s handler
    devnull = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1, 2):
        os.dup2(devnull, fd)
    os.close(devnull)


def _sendable(exc: BaseException, text: str) -> BaseException:
    """`exc` if it survives pickling both ways (so the parent raises the very same error),
    else a RuntimeError carrying the child's traceback."""
    try:
        back = pickle.loads(pickle.dumps(exc))
        if type(back) is type(exc) and str(back) == str(exc):
            exc.add_note(f"raised in a child process:\n{text}")  # for --debug's traceback
            return exc
    except Exception:  # an exception that cannot be pickled: its text goes instead
        pass
    return RuntimeError(f"{type(exc).__name__} in a child process:\n{text}")


def _run_in_child(send, fn: Callable, args: tuple, parent_pid: int) -> None:
    freeze_inherited()
    die_with_parent(parent_pid)
    try:
        t0 = time.perf_counter()
        value = fn(*args)
        send.send(("ok", value, time.perf_counter() - t0))
    except BaseException as exc:
        send.send(("error", _sendable(exc, traceback.format_exc()), 0.0))
    finally:
        send.close()


class Forked:
    """`fn(*args)` running in a forked child (see the module docstring); `seconds` is its
    run time (in the child, or here) once `result()` has returned."""

    def __init__(self, fn: Callable, *args: Any, in_child: bool = True):
        self._not_started(in_child)
        if self.in_child:
            ctx = multiprocessing.get_context("fork")
            self._recv, send = ctx.Pipe(duplex=False)
            self._child = ctx.Process(
                target=_run_in_child, args=(send, fn, args, os.getpid()), daemon=True
            )
            with signals_held():
                self._child.start()
            send.close()
            return
        t0 = time.perf_counter()
        try:
            self._value = fn(*args)
        except Exception as exc:  # raised by result(), where the caller asks for it
            self._error = exc
        self.seconds = time.perf_counter() - t0
        self._done = True

    def _not_started(self, in_child: bool) -> None:
        """The state before the job starts: in a child where asked and the platform forks."""
        self._child: Any = None
        self._value: Any = None
        self._error: BaseException | None = None
        self._done = False
        self.seconds = 0.0
        self.in_child = in_child and can_fork()

    def cancel(self) -> None:
        """Stop the child if it still runs (the build failed before it needed the result)."""
        if self._child is not None and not self._done:
            self._child.kill()
            self._child.join()
            self._recv.close()
            self._done = True
            self._error = RuntimeError("cancelled")

    @property
    def pid(self) -> int | None:
        """The child's process id (None when `fn` ran here)."""
        return self._child.pid if self._child is not None else None

    def result(self) -> Any:
        """The value of `fn(*args)`; raises what it raised (RuntimeError with the child's
        traceback for an exception that cannot cross, or for a child that died)."""
        if not self._done:
            try:
                kind, payload, self.seconds = self._recv.recv()
            except EOFError:
                kind, payload = "error", RuntimeError("the child process ended without a result")
            self._recv.close()
            self._child.join()
            self._done = True
            if kind == "error":
                self._error = payload
            else:
                self._value = payload
        if self._error is not None:
            raise self._error
        return self._value


def _run_primed(
    send, recv, theirs, fn: Callable, args: tuple, prepare: Callable, parent_pid: int
) -> None:
    freeze_inherited()
    die_with_parent(parent_pid)
    theirs.close()  # the parent's end: its closing is how the child learns it was dropped
    try:
        t0 = time.perf_counter()
        ready = prepare(*args)
        busy = time.perf_counter() - t0
        try:
            where = recv.recv()
        except EOFError:  # the parent dropped the job before handing over the rest
            os._exit(0)
        with open(where, "rb") as f:
            later = pickle.load(f)
        t0 = time.perf_counter()
        value = fn(ready, *args, *later)
        send.send(("ok", value, busy + time.perf_counter() - t0))
    except BaseException as exc:
        send.send(("error", _sendable(exc, traceback.format_exc()), 0.0))
    finally:
        send.close()


class Primed(Forked):
    """`fn(prepare(*args), *args, *later)` in a child forked now, before `later` exists: the
    child runs `prepare(*args)` (imports, work that needs only `args`) on a spare core while
    this process goes on, then waits for `give(folder, *later)`, which pickles `later` into a
    file in `folder` (a pipe would block this process until the child reads it) and hands the
    child its path. `result()` and `cancel()` as `Forked`; `seconds` excludes the wait. Where
    the platform does not fork or `in_child` is False, everything runs here, in `give`."""

    def __init__(self, fn: Callable, *args: Any, prepare: Callable, in_child: bool = True):
        self._not_started(in_child)
        self._job = (fn, args, prepare)
        self._give = None
        if self.in_child:
            ctx = multiprocessing.get_context("fork")
            self._recv, send = ctx.Pipe(duplex=False)
            take, self._give = ctx.Pipe(duplex=False)
            self._child = ctx.Process(
                target=_run_primed,
                args=(send, take, self._give, fn, args, prepare, os.getpid()),
                daemon=True,
            )
            with signals_held():
                self._child.start()
            send.close()
            take.close()

    def give(self, folder, *later: Any) -> None:
        """Hand the child the rest of the arguments (or run the whole job here)."""
        fn, args, prepare = self._job
        if not self.in_child:
            t0 = time.perf_counter()
            try:
                self._value = fn(prepare(*args), *args, *later)
            except Exception as exc:  # raised by result(), where the caller asks for it
                self._error = exc
            self.seconds = time.perf_counter() - t0
            self._done = True
            return
        if self._done:  # cancelled
            return
        where = os.path.join(os.fspath(folder), f"primed-{self._child.pid}.pickle")
        with open(where, "wb") as f:
            pickle.dump(later, f, protocol=pickle.HIGHEST_PROTOCOL)
        # a child that already ended (its preparation failed) takes nothing: result() says why
        with suppress(OSError):
            self._give.send(where)
        self._give.close()

    def cancel(self) -> None:
        if self._give is not None and not self._give.closed:
            self._give.close()
        super().cancel()

    def result(self) -> Any:
        """As `Forked.result`; raises RuntimeError if `give` was never called."""
        if not self._done and (self._give is None or not self._give.closed):
            self.cancel()
            self._error = RuntimeError("the rest of the job's arguments were never given")
            raise self._error
        return super().result()
