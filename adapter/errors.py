"""Errors a user sees. Each renders as one line without a traceback.

`ProfileError` is bad input (exit status 2); `CheckFailed` is a design that does not meet a check
(exit status 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

EXIT_BAD_INPUT = 2
EXIT_CHECK_FAILED = 1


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
        where = self.file if self.line is None else f"{self.file}:{self.line}"
        rule = " ".join(self.rule.split())  # YAML library messages can span lines
        if not self.path:
            return f"{where}: {rule}"
        if self.has_value:
            return f"{where}: {self.path} = {format_value(self.value)}: {rule}"
        return f"{where}: {self.path}: {rule}"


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


class CheckFailed(Exception):
    """A design check failed. `failures` holds one line per failure: check, number, target."""

    def __init__(self, failures: list[str]):
        self.failures = failures
        super().__init__("\n".join(failures))
