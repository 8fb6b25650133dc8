"""Errors a user sees. Each renders as one line without a traceback.

Exit statuses mean one thing each: 0 everything passed, 1 a design check failed (`CheckFailed`),
2 bad input or environment (`ProfileError`: a profile, a --set, a name, an output folder that
cannot be written, a full disk), 3 an unexpected error of ours (one line asking for a report;
the traceback with --debug), 128 + N killed by signal N (130 for Ctrl-C).
"""

from __future__ import annotations

from dataclasses import dataclass, field

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 3
MAX_PROBLEMS_SHOWN = 20
"""At most this many problems are printed, then one line with the count of the rest: a file of
a million unknown keys must not answer with a million lines."""


def printable(text: str) -> str:
    """`text` with every character that is not printable (control characters, line breaks,
    the surrogates a non-UTF-8 file name decodes to) written as a backslash escape, so a
    message stays on one line and can always be encoded."""
    if text.isprintable():
        return text
    return "".join(
        c if c.isprintable() else c.encode("unicode_escape", "backslashreplace").decode("ascii")
        for c in text
    )


def format_value(value: object) -> str:
    """Render a YAML value the way the user typed it, short enough for one line."""
    if isinstance(value, str):
        text = repr(value)
    elif isinstance(value, bool):
        text = "true" if value else "false"
    elif value is None:
        text = "null"
    elif isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        text = str(int(value))
    elif isinstance(value, dict):
        text = "{" + ", ".join(f"{k}: {format_value(v)}" for k, v in value.items()) + "}"
    elif isinstance(value, list):
        text = "[" + ", ".join(format_value(v) for v in value) + "]"
    else:
        text = str(value)
    return text if len(text) <= 80 else text[:77] + "..."


@dataclass
class Problem:
    """One thing wrong with a profile: where (file, YAML path), what value, which rule."""

    file: str
    path: str
    rule: str
    value: object = field(default=None)
    has_value: bool = False
    line: int | None = None

    def render(self) -> str:
        """One line: `file[:line]: path = value: rule` (value and path when known)."""
        file = printable(self.file)
        where = file if self.line is None else f"{file}:{self.line}"
        rule = printable(" ".join(self.rule.split()))  # YAML library messages can span lines
        path = printable(self.path)
        if not path:
            return f"{where}: {rule}"
        if self.has_value:
            return f"{where}: {path} = {printable(format_value(self.value))}: {rule}"
        return f"{where}: {path}: {rule}"


class ProfileError(Exception):
    """A profile (or a --set override) is invalid. Carries every problem found, in file order."""

    def __init__(self, problems: list[Problem]):
        if not problems:
            raise ValueError("ProfileError needs at least one problem")
        self.problems = problems
        super().__init__("\n".join(p.render() for p in problems))

    @classmethod
    def single(
        cls,
        file: str,
        path: str,
        rule: str,
        *,
        value: object = None,
        has_value: bool = False,
        line: int | None = None,
    ) -> ProfileError:
        return cls([Problem(file, path, rule, value, has_value, line)])

    def lines(self, limit: int = MAX_PROBLEMS_SHOWN) -> list[str]:
        """The first `limit` problems, one line each, then a count of the others."""
        out = [p.render() for p in self.problems[:limit]]
        rest = len(self.problems) - limit
        if rest > 0:
            out.append(
                f"{self.problems[limit].file}: ... and {rest} more problem"
                f"{'s' if rest > 1 else ''} (only the first {limit} are shown)"
            )
        return out


class OutputError(ProfileError):
    """An output cannot be written where asked (not a folder, read-only, a full disk): the
    environment, not the design, so exit status 2 like bad input."""

    @classmethod
    def at(cls, where: object, rule: str) -> OutputError:
        return cls([Problem(str(where), "", rule)])


class CheckFailed(Exception):
    """A design check failed. `failures` holds one line per failure: check, number, target."""

    def __init__(self, failures: list[str]):
        self.failures = failures
        super().__init__("\n".join(failures))
