"""All-or-nothing output folders that heal.

Every command that writes (build, coupon, analyze, optimize) writes `DIR/<name>/` through
`staged_dir`: a fresh hidden folder `DIR/.<name>.new-XXXXXXXX` beside it, swapped in only when
every file is written. So:

- a failure, Ctrl-C, SIGTERM or a full disk leaves the previous `DIR/<name>/` as it was and no
  staging folder (a full disk is one line, exit status 2);
- the swap never leaves no folder: one atomic exchange of the two folders where the kernel has it
  (Linux renameat2 RENAME_EXCHANGE), else the old folder is renamed aside to
  `DIR/.<name>.old-XXXXXXXX` only once the new one is complete, then the new one is renamed in;
- what a killed build leaves (SIGKILL, a power cut) is healed by the next write of that name:
  staging folders are removed, and an old folder renamed aside with no `DIR/<name>/` left is
  renamed back;
- two writers of one name in one DIR serialise on `DIR/.<name>.lock` (an flock, removed again
  when released), so healing never removes a live writer's staging.

`check_output_root` checks DIR before any work (a file, read-only, a full disk: one line, in
milliseconds).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import fcntl
import os
import re
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager, suppress
from pathlib import Path

from adapter.errors import OutputError, printable
from adapter.names import check_path_text

_FOLDER_MODE = 0o755  # mkdtemp makes 0700; outputs are ordinary files for the user
_TOKEN = r"[A-Za-z0-9_]{8}"  # mkdtemp's random part
MIN_FREE_BYTES = 20_000_000
"""An output root needs this much free space before any work starts: a build writes about
3.6 MB (the Mi A2: STEP 2.4 MB, report 0.5 MB), and staging holds the old and the new build at
once; 20 MB leaves room for the largest library phone and its report pictures."""
MIN_FREE_INODES = 200
"""...and this many free inodes: a build writes about 20 files and folders."""
DISK_FULL_BYTES = 1_000_000
"""A writer that fails with less than this free (or no free inode) failed on a full disk, even
when it says something else (OCCT's STEP writer raises 'Failed to write STEP file')."""
LOCK_TIMEOUT_S = 900.0
"""A second writer of one name waits this long for the first (a slow build's writing stage
takes seconds), then fails cleanly."""
LOCK_POLL_S = 0.05
"""How often a waiting writer retries the lock."""
_DISK_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EIO)
_RENAME_EXCHANGE = 2  # linux/fs.h
_AT_FDCWD = -100


def check_output_root(root: str | os.PathLike, what: str = "--out") -> Path:
    """Refuse an output root that cannot take the outputs, before any work: a name holding a
    control character, a file (or a file among its parents), a folder that cannot be written
    (probed with a real file: permissions, a read-only mount), or a disk that is (nearly)
    full. Nothing is created. Returns the root. Raises OutputError (exit status 2)."""
    text = os.fspath(root)
    check_path_text(text, what, "")
    path = Path(text)
    existing = path
    while not existing.exists():
        if existing.is_symlink():  # a dangling symbolic link: mkdir would fail
            raise OutputError.at(existing, f"is a broken symbolic link ({what} {text})")
        existing = existing.parent
    shown = printable(str(existing))
    if not existing.is_dir():
        raise OutputError.at(shown, f"is not a folder ({what} must name a folder)")
    try:
        fd, probe = tempfile.mkstemp(prefix=".adapter-probe-", dir=existing)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise OutputError.at(shown, f"cannot write here: {exc.strerror}") from None
    free_bytes, free_inodes = _free(existing)
    if free_bytes < MIN_FREE_BYTES:
        raise OutputError.at(
            shown,
            f"only {free_bytes / 1e6:.1f} MB free; the outputs need at least "
            f"{MIN_FREE_BYTES / 1e6:.0f} MB",
        )
    if free_inodes is not None and free_inodes < MIN_FREE_INODES:
        raise OutputError.at(
            shown,
            f"only {free_inodes} free inodes; the outputs need at least {MIN_FREE_INODES}",
        )
    return path


def _free(folder: Path) -> tuple[int, int | None]:
    """(free bytes, free inodes or None where the file system does not count them)."""
    st = os.statvfs(folder)
    return st.f_bavail * st.f_frsize, (st.f_favail if st.f_files else None)


def _disk_full(folder: Path) -> bool:
    try:
        free_bytes, free_inodes = _free(folder)
    except OSError:
        return False
    return free_bytes < DISK_FULL_BYTES or free_inodes == 0


@contextmanager
def output_lock(parent: Path, name: str, timeout_s: float = LOCK_TIMEOUT_S) -> Iterator[None]:
    """Hold `parent/.<name>.lock` (flock) while writing `parent/<name>`. The file is removed on
    release; a waiter that locked a file removed meanwhile retries on the new one. Raises
    OutputError when the lock cannot be had within `timeout_s`."""
    lock = parent / f".{name}.lock"
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            fd = os.open(lock, os.O_CREAT | os.O_RDWR, 0o644)
        except OSError as exc:
            raise OutputError.at(
                printable(str(parent)), f"cannot write here: {exc.strerror}"
            ) from None
        try:
            while True:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    break
                except BlockingIOError:
                    if time.monotonic() > deadline:
                        raise OutputError.at(
                            printable(str(parent / name)),
                            f"another run is still writing it (waited {timeout_s:g} s for "
                            f"{lock.name})",
                        ) from None
                    time.sleep(LOCK_POLL_S)
            try:
                same = os.stat(lock).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
        except BaseException:
            os.close(fd)
            raise
        os.close(fd)  # the holder removed it as we waited: lock the new one
    try:
        yield
    finally:
        with suppress(OSError):
            os.unlink(lock)
        os.close(fd)


def heal(parent: Path, name: str) -> list[str]:
    """Clean up after a killed writer of `parent/<name>` (call with the lock held): remove its
    staging folders, and rename an old folder set aside back in when `<name>` is missing (a
    crash between the two renames of a swap). Returns what was done, one line each."""
    done: list[str] = []
    if not parent.is_dir():
        return done
    new = re.compile(rf"^\.{re.escape(name)}\.new-{_TOKEN}$")
    old = re.compile(rf"^\.{re.escape(name)}\.old-{_TOKEN}$")
    final = parent / name
    for entry in sorted(parent.iterdir()):
        if old.match(entry.name):
            # the previous output of a swap that did not finish
            held = entry / name  # swap_in moves the old folder to .<name>.old-XXXXXXXX/<name>
            if held.is_dir() and not final.exists() and not final.is_symlink():
                os.rename(held, final)
                done.append(f"restored {final} from {entry.name}")
            if entry.exists():
                shutil.rmtree(entry, ignore_errors=True)
                done.append(f"removed {entry.name}")
        elif new.match(entry.name):
            shutil.rmtree(entry, ignore_errors=True)
            done.append(f"removed {entry.name} (left by an interrupted run)")
    return done


def _libc_exchange() -> Callable[[str, str], bool] | None:
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return None

    def exchange(a: str, b: str) -> bool:
        rc = fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
        if rc == 0:
            return True
        err = ctypes.get_errno()
        if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
            return False  # the kernel or the file system has no exchange: two renames
        raise OSError(err, os.strerror(err), a)

    return exchange


_EXCHANGE = _libc_exchange()


def swap_in(
    tmp: Path,
    final: Path,
    *,
    atomic: bool = True,
    between_renames: Callable[[], None] | None = None,
) -> None:
    """Put the complete folder `tmp` in place of `final` and remove the old one. With `atomic`
    (and a kernel that can), one exchange; otherwise the old folder is renamed aside, the new
    one renamed in (`between_renames` runs between the two: a seam for tests of a crash there),
    then the old one removed. `heal` repairs a crash at any point."""
    if not final.exists():
        os.rename(tmp, final)
        return
    if atomic and _EXCHANGE is not None and _EXCHANGE(str(tmp), str(final)):
        shutil.rmtree(tmp, ignore_errors=True)  # it now holds the old folder
        return
    aside = Path(tempfile.mkdtemp(prefix=f".{final.name}.old-", dir=final.parent))
    os.rename(final, aside / final.name)
    if between_renames is not None:
        between_renames()
    os.rename(tmp, final)
    shutil.rmtree(aside, ignore_errors=True)


@contextmanager
def staged_dir(final: Path) -> Iterator[Path]:
    """Yield an empty staging folder beside `final`; swap it in for `final` on success.

    Holds `final`'s lock throughout and heals leftovers of killed runs first (see the module
    docstring). On any exception (KeyboardInterrupt and signals included) the staging folder is
    removed, `final` is untouched and the exception propagates; an error from a full or
    read-only disk becomes OutputError (one line, exit status 2).
    """
    final = Path(final)
    parent = final.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError.at(printable(str(parent)), f"cannot create it: {exc.strerror}") from None
    with output_lock(parent, final.name):
        heal(parent, final.name)
        try:
            tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.new-", dir=parent))
        except OSError as exc:
            raise _write_error(final, exc) from None
        try:
            os.chmod(tmp, _FOLDER_MODE)
            yield tmp
        except BaseException as exc:
            full = isinstance(exc, Exception) and _disk_full(parent)
            shutil.rmtree(tmp, ignore_errors=True)
            if isinstance(exc, OSError) and exc.errno in _DISK_ERRNOS:
                raise _write_error(final, exc) from exc
            if full:
                raise _write_error(final, OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))) from exc
            raise
        try:
            swap_in(tmp, final)
        except OSError as exc:
            shutil.rmtree(tmp, ignore_errors=True)
            raise _write_error(final, exc) from exc


def _write_error(final: Path, exc: OSError) -> OutputError:
    kept = "kept as it was" if final.exists() else "not written"
    why = exc.strerror or str(exc)
    return OutputError.at(
        printable(str(final)), f"cannot write the output: {why} ({final.name} {kept})"
    )


def remove_output(final: Path) -> None:
    """Remove the tool's folder `final` (e.g. a stale `.rejected` once a design passes), under
    its lock, healing leftovers on the way."""
    if not final.parent.is_dir():
        return
    with output_lock(final.parent, final.name):
        heal(final.parent, final.name)
        shutil.rmtree(final, ignore_errors=True)


OWN_FILE_MARKERS = ("# Written by `python -m adapter ",)
"""First-line prefixes of the single files the tool writes outside its folders (an optimize
overlay): only such a file may be replaced."""


def check_own_file_target(target: str | os.PathLike, what: str, protected: list[Path]) -> Path:
    """Refuse to write a single file at `target` (e.g. `optimize --write-overlay`) unless it is
    new or one the tool wrote, and never one of `protected` (the profile the output was
    computed from and the files it extends). Checks the name and its folder like `--out`.
    Returns the path. Raises OutputError (exit status 2) before any work."""
    text = os.fspath(target)
    check_path_text(text, what, "")
    path = Path(text)
    shown = printable(text)
    if path.is_dir():
        raise OutputError.at(shown, f"is a folder ({what} names the file to write)")
    resolved = path.resolve()
    if any(resolved == p.resolve() for p in protected):
        raise OutputError.at(
            shown,
            f"is the profile this was computed from (or one it extends); {what} never "
            "replaces it: choose another file name",
        )
    if path.exists() or path.is_symlink():
        try:
            with open(path, encoding="utf-8", errors="replace") as fh:
                head = fh.readline()
        except OSError as exc:
            raise OutputError.at(shown, f"cannot read it: {exc.strerror}") from None
        if not path.is_file() or not head.startswith(OWN_FILE_MARKERS):
            raise OutputError.at(
                shown, "exists and was not written by this tool; it is never replaced"
            )
    check_output_root(path.parent if str(path.parent) else ".", what)
    return path


def write_text_atomic(path: Path, text: str) -> None:
    """Write a single file through a temporary file beside it and a rename: a full disk or a
    kill leaves the previous file whole. Raises OutputError for a disk error."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.new-", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException as exc:
        with suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise _write_error(path, exc) from exc
        raise
