"""Names that become paths or enter files, checked once at the edge (docs/limits.md).

A profile's file stem names its output folders (`out/<stem>/`, `out/<stem>.rejected/`, ...) and
is engraved in the cradle; an `extends` target and `--out` become paths; `new-phone NAME`
becomes a file. Each is refused, one line and exit 2, if it holds a control character or a
character that is not valid UTF-8 (a non-UTF-8 file name decodes to lone surrogates), is too long
for the file system, or would escape its folder. Pure Python, no CAD.
"""

from __future__ import annotations

import os
import unicodedata

from adapter.errors import ProfileError, printable
from adapter.limits import MAX_NAME_BYTES, MAX_PATH_BYTES

TOOL_SUFFIXES = (".rejected", ".coupon", ".analysis", ".optimize")
"""Suffixes of the tool's own folders beside `out/<stem>/`. A stem may not end with one, so the
folders of two profiles never collide (`good.rejected.yaml` would build into `good`'s
rejected folder)."""


def bad_text(text: str) -> str | None:
    """Why `text` cannot be a name or a line of a file (None if it can): a control or
    format character (a newline, NUL, an escape, a bidirectional override) or a lone surrogate
    (what a file name that is not UTF-8 decodes to)."""
    for c in text:
        if 0xD800 <= ord(c) <= 0xDFFF:
            return "is not valid UTF-8"
        if unicodedata.category(c) in ("Cc", "Cf", "Zl", "Zp"):
            return f"holds the control character U+{ord(c):04X}"
    return None


def _utf8_bytes(text: str) -> int:
    return len(text.encode("utf-8", "surrogatepass"))


def check_stem(stem: str, shown: str) -> None:
    """Refuse a profile file stem that cannot name the tool's folders or the engraved label.

    `shown` is the file as given (for the message). Raises ProfileError."""
    why = bad_text(stem)
    if why is None and _utf8_bytes(stem) > MAX_NAME_BYTES:
        why = f"is longer than {MAX_NAME_BYTES} bytes (the limit for a profile name)"
    if why is None and stem.startswith("."):
        why = "starts with '.' (the tool's staging folders do)"
    if why is None and stem.lower().endswith(TOOL_SUFFIXES):
        why = (
            f"ends with one of {', '.join(TOOL_SUFFIXES)} (the tool's own folders beside "
            "out/<name>/ are named so)"
        )
    if why is not None:
        raise ProfileError.single(printable(shown), "", f"the profile's file name {why}")


def check_path_text(text: str, shown: str, what: str) -> None:
    """Refuse a path given on the command line or in a profile that holds a control character,
    is not UTF-8, or is too long (a whole path, or one of its names). Raises ProfileError
    naming `shown` and `what` (e.g. '--out')."""
    why = bad_text(text)
    if why is None and _utf8_bytes(text) > MAX_PATH_BYTES:
        why = f"is longer than {MAX_PATH_BYTES} bytes"
    if why is None:
        longest = max((_utf8_bytes(part) for part in text.split(os.sep)), default=0)
        if longest > 255:
            why = "has a name longer than 255 bytes (the file system's limit)"
    if why is None and not text.strip():
        why = "is empty"
    if why is not None:
        if not what:
            raise ProfileError.single(shown, "", f"the path {why}")
        raise ProfileError.single(shown, what, why, value=text, has_value=True)
