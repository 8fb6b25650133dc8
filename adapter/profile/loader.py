"""Load a profile: read strict YAML, resolve `extends`, apply `--set` overrides, validate with
the schema, then check the cross-field rules. Every problem names the file that set the value.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from pydantic import BaseModel, ValidationError

from adapter.errors import Problem, ProfileError, printable
from adapter.limits import MAX_EXTENDS_DEPTH
from adapter.names import bad_text, check_path_text, check_stem
from adapter.profile.messages import _strip_optional, problems_from
from adapter.profile.rules import buildability_problems
from adapter.profile.schema import Profile
from adapter.profile.yaml_strict import parse_scalar, read_yaml_file

EXTENDS_KEY = "extends"
_SET_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")


@dataclass(frozen=True)
class LoadedProfile:
    """A validated profile with where it came from.

    `chain` lists the files read, the root ancestor first; `data` is the merged input after
    `extends` and `--set`, before defaults; `name` (the file stem) names the output folder;
    `origins` maps each YAML path to the file (or `FILE (--set)`) that set it.
    """

    profile: Profile
    shown: str
    chain: tuple[str, ...]
    overrides: tuple[str, ...]
    data: dict
    origins: dict[str, str] = field(default_factory=dict, compare=False, repr=False)

    def origin_of(self, dotted_path: str) -> str:
        """The file (or `FILE (--set)`) that set `dotted_path` or its nearest parent; the
        profile's own file when nothing did (a default)."""
        return origin_in(self.origins, self.shown, dotted_path)

    @property
    def name(self) -> str:
        return Path(self.shown).stem

    def digest(self) -> str:
        """SHA-256 of the resolved profile (defaults filled in), as canonical JSON."""
        canonical = json.dumps(
            self.profile.model_dump(mode="json"), sort_keys=True, separators=(",", ":")
        )
        return hashlib.sha256(canonical.encode()).hexdigest()


def _shown(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _nodes(data: object, prefix: str = ""):
    """Every dotted path in `data`, mappings included (lists are leaves)."""
    if prefix:
        yield prefix
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _nodes(value, f"{prefix}.{key}" if prefix else key)


def _merge(base: dict, top: dict) -> dict:
    """Deep merge: mappings merge key by key, anything else in `top` replaces `base`."""
    out = dict(base)
    for key, value in top.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _record_origins(data: dict, shown: str, origins: dict[str, str]) -> None:
    """Each path a file writes is attributed to it; later (extending) files win."""
    for node in _nodes(data):
        origins[node] = shown


def _schema_walk(key: str) -> str | None:
    """None if `key` names a field of the profile schema, else the rule it breaks."""
    current: object = Profile
    for part in key.split("."):
        current = _strip_optional(current)
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            return (
                "cannot be set from the command line (it is inside a list or a mapping); "
                "edit the file"
            )
        if part not in current.model_fields:
            return f"unknown key (allowed here: {', '.join(current.model_fields)})"
        current = current.model_fields[part].annotation
    return None


def apply_overrides(
    data: dict, overrides: Sequence[str], shown: str, origins: dict[str, str]
) -> dict:
    """Apply `--set key=value` overrides to merged profile data (a new dict is returned)."""
    out = json.loads(json.dumps(data))
    where = f"{shown} (--set)"
    for item in overrides:
        key, sep, text = item.partition("=")
        why = bad_text(key)
        if why:
            raise ProfileError.single(where, "", f"--set {printable(item)!r}: the key {why}")
        key = key.strip()
        if not sep or not _SET_KEY.fullmatch(key):
            raise ProfileError.single(
                where,
                "",
                f"--set {printable(item)!r}: expected key=value, for example "
                "design.mirror.angle_deg=50",
            )
        rule = _schema_walk(key)
        if rule:
            raise ProfileError.single(where, key, rule)
        try:
            value = parse_scalar(text)
        except ProfileError as exc:
            rule = exc.problems[0].rule
            raise ProfileError.single(
                where, key, f"cannot read the value: {rule}", value=text, has_value=True
            ) from None
        node = out
        parts = key.split(".")
        for i, part in enumerate(parts[:-1]):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ProfileError.single(
                    where,
                    ".".join(parts[: i + 1]),
                    "is not a mapping in the profile, cannot set inside it",
                )
            node = child
        node[parts[-1]] = value
        for leaf in [k for k in origins if k == key or k.startswith(key + ".")]:
            del origins[leaf]
        origins[key] = where
    return out


def load_profile_data(
    path: str | Path, overrides: Sequence[str] = ()
) -> tuple[dict, tuple[str, ...], dict[str, str], str]:
    """Read a profile file with its `extends` chain and overrides, without validating.

    Returns (merged data, chain of files, origin of each leaf path, shown name of the file).
    Raises ProfileError.
    """
    shown = os.fspath(path)
    check_path_text(shown, printable(shown), "")
    path = Path(path)
    check_stem(path.stem, shown)
    origins: dict[str, str] = {}
    chain_files: list[str] = []

    def read(p: Path, name: str, stack: list[Path]) -> dict:
        data = read_yaml_file(p, name)
        if EXTENDS_KEY in data:
            if len(stack) >= MAX_EXTENDS_DEPTH:
                raise ProfileError.single(
                    name,
                    EXTENDS_KEY,
                    f"refused: an `extends` chain longer than {MAX_EXTENDS_DEPTH} files, the limit",
                )
            base = _extends_target(p, name, data.pop(EXTENDS_KEY), root_dir, stack)
            merged_base = read(base, _shown(base), [*stack, base])
            chain_files.append(name)
            _record_origins(data, name, origins)
            return _merge(merged_base, data)
        chain_files.append(name)
        _record_origins(data, name, origins)
        return data

    root_dir = path.resolve().parent
    data = read(path, shown, [path.resolve()])
    data = apply_overrides(data, overrides, shown, origins)
    return data, tuple(chain_files), origins, shown


def _extends_target(
    path: Path, shown: str, target_text: object, root_dir: Path, stack: list[Path]
) -> Path:
    if not isinstance(target_text, str) or not target_text.strip():
        raise ProfileError.single(
            shown,
            EXTENDS_KEY,
            "must be the path of another profile, relative to this file",
            value=target_text,
            has_value=True,
        )
    check_path_text(target_text, shown, EXTENDS_KEY)
    target = (path.parent / target_text).resolve()
    if Path(target_text).is_absolute() or not target.is_relative_to(root_dir):
        raise ProfileError.single(
            shown,
            EXTENDS_KEY,
            f"must stay inside {_shown(root_dir)}/ (a relative path that does not leave it)",
            value=target_text,
            has_value=True,
        )
    if target in stack:
        cycle = " -> ".join(_shown(p) for p in [*stack[stack.index(target) :], target])
        raise ProfileError.single(
            shown, EXTENDS_KEY, f"extends itself ({cycle})", value=target_text, has_value=True
        )
    try:
        found = target.is_file()
    except OSError:
        found = False
    if not found:
        raise ProfileError.single(
            shown, EXTENDS_KEY, "no such profile", value=target_text, has_value=True
        )
    return target


def origin_in(origins: dict[str, str], shown: str, dotted_path: str) -> str:
    """The file that set `dotted_path` (see `LoadedProfile.origin_of`)."""
    # A group-level problem caused by an override inside the group is the override's.
    if any(k.startswith(dotted_path + ".") for k, v in origins.items() if v.endswith("(--set)")):
        return f"{shown} (--set)"
    probe = dotted_path
    while probe:
        if probe in origins:
            return origins[probe]
        if probe.endswith("]"):
            probe = re.sub(r"\[\d+\]$", "", probe)
        else:
            probe = probe.rsplit(".", 1)[0] if "." in probe else ""
    return shown


def _one_line_problems(profile: Profile, origin_of) -> list[Problem]:
    """Names that are engraved, printed in tables or written into YAML comments must be one
    line (a newline in `phone.name` would add keys to stereo_pair.yml)."""
    named = [("phone.name", profile.phone.name)] + [
        (f"phone.keep_out[{i}].name", zone.name) for i, zone in enumerate(profile.phone.keep_out)
    ]
    return [
        Problem(origin_of(path), path, f"must be one line of text: it {why}", text, True)
        for path, text in named
        if (why := bad_text(text))
    ]


def load_profile(path: str | Path, overrides: Sequence[str] = ()) -> LoadedProfile:
    """Load and validate one profile file. Raises ProfileError listing every problem found."""
    data, chain, origins, shown = load_profile_data(path, overrides)

    def origin_of(dotted_path: str) -> str:
        return origin_in(origins, shown, dotted_path)

    try:
        profile = Profile.model_validate(data)
    except ValidationError as exc:
        raise ProfileError(problems_from(exc, Profile, origin_of)) from None
    problems = _one_line_problems(profile, origin_of) + buildability_problems(profile, origin_of)
    if problems:
        raise ProfileError(problems)
    return LoadedProfile(profile, shown, chain, tuple(overrides), data, origins)
