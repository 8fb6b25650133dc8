"""Limits on what a profile and a name may hold, enforced before parsing or building
(docs/limits.md).

A profile is a few kilobytes written by hand; each limit is orders of magnitude above any real
profile and far below what would cost seconds or gigabytes, so a refusal always means a
mistake or a hostile file. Every refusal is one line naming the file and the limit (exit 2).
"""

from __future__ import annotations

MAX_PROFILE_BYTES = 256_000
"""Largest profile file read (256 kB): the library's largest is under 5 kB, and the pure-Python
YAML parser needs about 1.5 s for 256 kB on the test machine (6 s for 1 MB). Checked before
reading, so a 44 MB file or /dev/zero costs nothing."""
MAX_NESTING_DEPTH = 32
"""Deepest nesting of mappings and sequences: a profile nests 5 levels (cameras.back.bump...);
the YAML composer and the converter recurse once per level."""
MAX_ALIASES = 100
"""Most aliases (`*name`) in one document: a profile needs none (`extends` shares values)."""
MAX_NODES = 20_000
"""Most values (keys, scalars, lists, mappings) in a document once its aliases are expanded,
counted without expanding: the 581-byte alias bomb expands to 10^10; a real profile holds about
300, and the schema's validation of 20,000 stays well under a second."""
MAX_STRING_CHARS = 10_000
"""Longest string value or key (characters): `notes` is the only long text in a profile."""
MAX_NUMBER_CHARS = 100
"""Longest number (characters): Python refuses to read integers of more than 4,300 digits,
and no field's range needs more than a handful."""
MAX_EXTENDS_DEPTH = 16
"""Longest `extends` chain (files): the library uses 2 (phone -> base)."""
MAX_NAME_BYTES = 200
"""Longest profile file stem or `extends` component (UTF-8 bytes): file systems allow 255 per
name, and the tool adds its own prefix and suffix (`.<stem>.rejected.new-XXXXXXXX`)."""
MAX_PATH_BYTES = 4000
"""Longest path given (UTF-8 bytes): Linux's PATH_MAX is 4096."""
