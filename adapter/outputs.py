"""All-or-nothing output folders.

A build writes into a fresh temporary folder beside `out/<phone>/` and swaps it in only when
every file is written, so a failed or interrupted build (an exception, Ctrl-C) leaves the
previous contents intact and no partial files.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

_FOLDER_MODE = 0o755  # mkdtemp makes 0700; outputs are ordinary files for the user


@contextmanager
def staged_dir(final: Path) -> Iterator[Path]:
    """Yield an empty temporary folder beside `final`; swap it in for `final` on success.

    On any exception (KeyboardInterrupt included) the temporary folder is removed, `final` is
    untouched and the exception propagates. The swap is two renames on the same file system:
    the old folder is moved aside first and deleted only after the new one is in place.
    """
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.new-", dir=final.parent))
    try:
        os.chmod(tmp, _FOLDER_MODE)
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if final.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{final.name}.old-", dir=final.parent))
        os.rename(final, old / final.name)
    os.rename(tmp, final)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
