"""A strict YAML reader for profiles.

PyYAML's `safe_load` keeps the last of two duplicate keys, reads `1e-3` as a string and `no` as
False. This reader composes the node tree itself and converts it with YAML 1.2 core rules:
only `true`/`false` are booleans, `1e-3` is a float, duplicate keys and non-string keys are
errors, and any explicit tag (`!!python/object`, `!custom`) is refused, so no object is built.

The limits of `adapter.limits` are enforced on the way: the file's size and kind before
it is read, the nesting depth and alias count while the node tree is composed, the expanded
size (counted, never expanded) before anything is converted, and string and number lengths per
scalar, so an alias bomb or a deep nest is refused in milliseconds.
"""

from __future__ import annotations

import errno
import os
import re
import stat
from pathlib import Path

import yaml

from adapter.errors import ProfileError
from adapter.limits import (
    MAX_ALIASES,
    MAX_NESTING_DEPTH,
    MAX_NODES,
    MAX_NUMBER_CHARS,
    MAX_PROFILE_BYTES,
    MAX_STRING_CHARS,
)
from adapter.names import bad_text

_FLOAT = re.compile(
    r"""^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$""",
    re.X,
)
_INT = re.compile(r"^[-+]?[0-9]+$")
_BOOL = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_NULL = re.compile(r"^(?:~|null|Null|NULL|)$")

_STR = "tag:yaml.org,2002:str"
_MAP = "tag:yaml.org,2002:map"
_SEQ = "tag:yaml.org,2002:seq"


_PLAIN = "!plain"


class _ComposeOnly(yaml.SafeLoader):
    """SafeLoader whose implicit resolvers are replaced by one that tags every plain scalar
    `!plain` (resolved below by YAML 1.2 core rules), so YAML 1.1 quirks (`no`, `0o7`, `1_000`,
    sexagesimals) never apply and an explicit tag stays visible."""

    yaml_implicit_resolvers: dict = {None: [(_PLAIN, re.compile(r".*", re.S))]}

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0

    def compose_node(self, parent, index):
        # Counted here, before PyYAML recurses: a 500-deep nest never reaches the recursion
        # limit, and the aliases of a bomb are counted before anything is expanded.
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise _Limit(
                    event.start_mark, f"more than {MAX_ALIASES} aliases (*name), the limit"
                )
            return super().compose_node(parent, index)
        self._depth += 1
        if self._depth > MAX_NESTING_DEPTH:
            raise _Limit(
                event.start_mark, f"nested more than {MAX_NESTING_DEPTH} levels deep, the limit"
            )
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


class _Limit(Exception):
    def __init__(self, mark, what: str):
        self.line = mark.line + 1 if mark is not None else None
        self.what = what


def _expanded_size(root: yaml.Node) -> tuple[int, int]:
    """(values, depth) of the document once its aliases are expanded, counted without expanding
    (each shared node once, memoised). Raises _Limit for an alias inside the node it names (an
    infinite document). Recurses as deep as the composed tree, which compose_node bounds."""
    done: dict[int, tuple[int, int]] = {}
    active: set[int] = set()

    def visit(node: yaml.Node) -> tuple[int, int]:
        key = id(node)
        if key in done:
            return done[key]
        if key in active:
            raise _Limit(
                node.start_mark, "an alias refers to the node that holds it (an endless value)"
            )
        active.add(key)
        size, depth = 1, 1
        if isinstance(node, yaml.SequenceNode):
            children = node.value
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        else:
            children = []
        for child in children:
            s, d = visit(child)
            size, depth = size + s, max(depth, d + 1)
            if size > MAX_NODES:  # stop counting early: the sum can reach 10^10
                break
        active.discard(key)
        done[key] = (size, depth)
        return size, depth

    size, depth = visit(root)
    if size > MAX_NODES:
        raise _Limit(
            root.start_mark, f"more than {MAX_NODES:,} values once aliases are expanded, the limit"
        )
    if depth > MAX_NESTING_DEPTH:
        raise _Limit(
            root.start_mark,
            f"nested more than {MAX_NESTING_DEPTH} levels once aliases are expanded, the limit",
        )
    return size, depth


def _tag_text(tag: str) -> str:
    return (
        "!!" + tag.removeprefix("tag:yaml.org,2002:")
        if tag.startswith("tag:yaml.org,2002:")
        else tag
    )


def _string(node: yaml.ScalarNode, text: str) -> str:
    if len(text) > MAX_STRING_CHARS:
        raise _Refused(node, f"a string of more than {MAX_STRING_CHARS:,} characters (the limit)")
    why = bad_text(text.replace("\n", "").replace("\t", ""))  # multi-line notes are fine
    if why:
        raise _Refused(node, f"the string {why}")
    return text


def _scalar(node: yaml.ScalarNode) -> object:
    text = node.value
    if node.tag == _STR:  # quoted, or tagged !!str: always a string
        return _string(node, text)
    if node.tag != _PLAIN:
        raise _Refused(node, f"tag {_tag_text(node.tag)} is not allowed in a profile")
    if len(text) > MAX_NUMBER_CHARS and (_INT.match(text) or _FLOAT.match(text)):
        raise _Refused(node, f"a number of more than {MAX_NUMBER_CHARS} characters (the limit)")
    if _NULL.match(text):
        return None
    if _BOOL.match(text):
        return text.lower() == "true"
    if _INT.match(text):
        return int(text)
    if _FLOAT.match(text):
        low = text.lower()
        if low.endswith("nan"):
            return float("nan")
        if low.endswith("inf"):
            return float("-inf") if low.startswith("-") else float("inf")
        return float(text)
    return _string(node, text)


class _Refused(Exception):
    def __init__(self, node: yaml.Node, rule: str, path: str = ""):
        self.node, self.rule, self.path = node, rule, path


def _convert(node: yaml.Node, path: str) -> object:
    if isinstance(node, yaml.ScalarNode):
        try:
            return _scalar(node)
        except _Refused as refused:
            refused.path = path
            raise
    if isinstance(node, yaml.SequenceNode):
        if node.tag != _SEQ:
            raise _Refused(node, f"tag {_tag_text(node.tag)} is not allowed in a profile", path)
        return [_convert(item, f"{path}[{i}]") for i, item in enumerate(node.value)]
    if isinstance(node, yaml.MappingNode):
        if node.tag != _MAP:
            raise _Refused(node, f"tag {_tag_text(node.tag)} is not allowed in a profile", path)
        out: dict[str, object] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _PLAIN and key_node.value == "<<":
                raise _Refused(
                    key_node,
                    "YAML merge keys ('<<') are not supported: use 'extends: other.yaml'",
                    path,
                )
            key = _convert(key_node, path)
            if not isinstance(key, str):
                raise _Refused(key_node, f"key {key!r} must be a string", path)
            why = bad_text(key)
            if why:
                raise _Refused(key_node, f"the key {key!r} {why}", path)
            child = f"{path}.{key}" if path else key
            if key in out:
                raise _Refused(key_node, "duplicate key (YAML would silently keep the last)", child)
            out[key] = _convert(value_node, child)
        return out
    raise _Refused(node, "unsupported YAML node", path)  # pragma: no cover - aliases resolve


def read_yaml_file(path: Path, shown: str) -> dict:
    """Read one profile file into plain dicts, lists, str, int, float, bool and None.

    `shown` is the file name used in messages. Raises ProfileError for an unreadable, empty,
    binary or malformed file, a duplicate key, a refused tag or a top level that is not a mapping.
    """
    raw = _read_limited(path, shown)
    if b"\x00" in raw:
        raise ProfileError.single(shown, "", "not a text file (a YAML profile is expected)")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ProfileError.single(
            shown, "", "not UTF-8 text (a YAML profile is expected)"
        ) from None
    return read_yaml_text(text, shown)


def _read_limited(path: Path, shown: str) -> bytes:
    """The bytes of a regular file of at most MAX_PROFILE_BYTES. Opened without blocking (a
    FIFO would wait forever for a writer) and checked with fstat before reading (/dev/zero
    never ends). Raises ProfileError."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY)
    except FileNotFoundError:
        raise ProfileError.single(shown, "", "file not found") from None
    except (OSError, ValueError) as exc:
        why = exc.strerror if isinstance(exc, OSError) else "the name holds a NUL character"
        raise ProfileError.single(shown, "", f"cannot read the file: {why}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file"
            raise ProfileError.single(shown, "", f"is {kind} (a profile is a regular YAML file)")
        if info.st_size > MAX_PROFILE_BYTES:
            raise _too_big(shown)
        chunks, total = [], 0
        while total <= MAX_PROFILE_BYTES:
            try:
                chunk = os.read(fd, MAX_PROFILE_BYTES + 1 - total)
            except OSError as exc:
                if exc.errno in (errno.EAGAIN, errno.EWOULDBLOCK):
                    break
                raise ProfileError.single(
                    shown, "", f"cannot read the file: {exc.strerror}"
                ) from None
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
        if total > MAX_PROFILE_BYTES:  # it grew while being read
            raise _too_big(shown)
        return b"".join(chunks)
    finally:
        os.close(fd)


def _too_big(shown: str) -> ProfileError:
    return ProfileError.single(
        shown, "", f"larger than {MAX_PROFILE_BYTES:,} bytes (the limit for a profile)"
    )


def read_yaml_text(text: str, shown: str) -> dict:
    """Parse profile text (see `read_yaml_file`); a document must be a mapping."""
    if not text.strip() or all(
        not line.strip() or line.lstrip().startswith("#") for line in text.splitlines()
    ):
        raise ProfileError.single(shown, "", "the file is empty (a YAML mapping is expected)")
    try:
        loader = _ComposeOnly(text)
        try:
            root = loader.get_single_node()
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        problem = exc.problem or exc.context or "malformed YAML"
        if "\t" in str(exc) or "tab" in str(exc).lower():
            problem = "a tab character is not allowed for indentation in YAML: use spaces"
        raise ProfileError.single(shown, "", f"YAML syntax error: {problem}", line=line) from None
    except yaml.reader.ReaderError as exc:
        line = text.count("\n", 0, exc.position) + 1
        code = exc.character if isinstance(exc.character, int) else ord(exc.character)
        raise ProfileError.single(
            shown, "", f"control character U+{code:04X} is not allowed in YAML", line=line
        ) from None
    except yaml.YAMLError as exc:
        raise ProfileError.single(shown, "", f"YAML syntax error: {exc}") from None
    except _Limit as limit:
        raise ProfileError.single(shown, "", f"refused: {limit.what}", line=limit.line) from None
    if root is None:
        raise ProfileError.single(shown, "", "the file is empty (a YAML mapping is expected)")
    try:
        _expanded_size(root)
    except _Limit as limit:
        raise ProfileError.single(shown, "", f"refused: {limit.what}", line=limit.line) from None
    try:
        data = _convert(root, "")
    except _Refused as refused:
        raise ProfileError.single(
            shown, refused.path, refused.rule, line=refused.node.start_mark.line + 1
        ) from None
    if not isinstance(data, dict):
        raise ProfileError.single(
            shown,
            "",
            "the top level must be a mapping of keys to values",
            line=root.start_mark.line + 1,
        )
    return data


def parse_scalar(text: str) -> object:
    """Read a `--set` value with the same scalar rules as a profile (`50` int, `1e-3` float,
    `true` bool, `'abc'` str, `[1, 2]` list). Raises ProfileError on malformed YAML, a control
    character (a newline would smuggle in more keys) or more than one value."""
    why = bad_text(text)
    if why:
        raise ProfileError.single("--set", "", f"the value {why}")
    data = read_yaml_text(f"value: {text}", "--set")
    if list(data) != ["value"]:  # pragma: no cover - one line holds one key
        raise ProfileError.single("--set", "", "must be one value")
    return data["value"]
