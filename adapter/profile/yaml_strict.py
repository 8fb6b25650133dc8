"""A strict YAML reader for profiles.

PyYAML's `safe_load` keeps the last of two duplicate keys, reads `1e-3` as a string and `no` as
False. This reader composes the node tree itself and converts it with YAML 1.2 core rules:
only `true`/`false` are booleans, `1e-3` is a float, duplicate keys and non-string keys are
errors, and any explicit tag (`!!python/object`, `!custom`) is refused, so no object is built.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from adapter.errors import ProfileError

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


def _tag_text(tag: str) -> str:
    return (
        "!!" + tag.removeprefix("tag:yaml.org,2002:")
        if tag.startswith("tag:yaml.org,2002:")
        else tag
    )


def _scalar(node: yaml.ScalarNode) -> object:
    text = node.value
    if node.tag == _STR:  # quoted, or tagged !!str: always a string
        return text
    if node.tag != _PLAIN:
        raise _Refused(node, f"tag {_tag_text(node.tag)} is not allowed in a profile")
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
    return text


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
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ProfileError.single(shown, "", "file not found") from None
    except OSError as exc:
        raise ProfileError.single(shown, "", f"cannot read the file: {exc.strerror}") from None
    if b"\x00" in raw:
        raise ProfileError.single(shown, "", "not a text file (a YAML profile is expected)")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ProfileError.single(
            shown, "", "not UTF-8 text (a YAML profile is expected)"
        ) from None
    return read_yaml_text(text, shown)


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
    if root is None:
        raise ProfileError.single(shown, "", "the file is empty (a YAML mapping is expected)")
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
    `true` bool, `'abc'` str, `[1, 2]` list). Raises ProfileError on malformed YAML."""
    data = read_yaml_text(f"value: {text}", "--set")
    return data["value"]
