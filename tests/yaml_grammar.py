"""A hypothesis strategy for YAML documents built from the grammar, not by mutating values:
block and flow mappings and sequences, anchors and aliases (including aliases to an enclosing
node and chains that multiply), explicit tags, every scalar style (plain, quoted, block), keys
of every kind, comments, directives and odd whitespace. Used by tests/test_fuzz_yaml.py (short
budget) and bench/bench_fuzz.py (long)."""

from __future__ import annotations

from hypothesis import strategies as st

PLAIN_WORDS = [
    "x",
    "phone",
    "design",
    "mirror",
    "angle_deg",
    "notes",
    "extends",
    "null",
    "~",
    "true",
    "no",
    "yes",
    "on",
    "0o17",
    "0x1F",
    "1_000",
    "1e-3",
    "-.inf",
    ".nan",
    "12:30:00",
    "2024-01-01",
    "<<",
    "=",
    "9" * 120,
    "-0",
]
TAGS = [
    "!!str",
    "!!int",
    "!!float",
    "!!map",
    "!!seq",
    "!!python/object:os.system",
    "!x",
    "!!binary",
]
LINE_TEXT = st.text(
    alphabet=st.characters(categories=("L", "N", "P", "S", "Zs")), min_size=0, max_size=15
)
ODD_TEXT = st.text(
    alphabet=st.characters(codec="utf-8", exclude_characters="\r"), min_size=0, max_size=12
)


def _quoted(text: str, style: str) -> str:
    if style == "'":
        return "'" + text.replace("'", "''") + "'"
    escaped = text.encode("unicode_escape").decode("ascii").replace('"', '\\"')
    return '"' + escaped + '"'


@st.composite
def scalars(draw) -> str:
    kind = draw(st.sampled_from(["plain", "word", "single", "double", "number", "odd"]))
    if kind == "plain":
        return draw(st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True))
    if kind == "word":
        return draw(st.sampled_from(PLAIN_WORDS))
    if kind == "number":
        return str(draw(st.one_of(st.integers(-(10**30), 10**30), st.floats())))
    if kind == "odd":
        return _quoted(draw(ODD_TEXT), '"')
    return _quoted(draw(LINE_TEXT), "'" if kind == "single" else '"')


class _Doc:
    """The anchors defined so far while one document is drawn (an alias may only name one)."""

    def __init__(self) -> None:
        self.anchors: list[str] = []


def _decorate(draw, doc: _Doc, text: str) -> str:
    """Maybe give a scalar an anchor and/or a tag."""
    prefix, name = _prefix(draw, doc)
    if name:
        doc.anchors.append(name)
    return prefix + text


def _prefix(draw, doc: _Doc) -> tuple[str, str | None]:
    """Maybe a tag and an anchor for a node; the anchor's name is returned so that a container
    registers it once its children are drawn (mostly: sometimes before, for a self-alias)."""
    prefix, name = "", None
    if draw(st.integers(0, 9)) == 0:
        prefix += draw(st.sampled_from(TAGS)) + " "
    if draw(st.integers(0, 4)) == 0:
        name = f"a{len(doc.anchors)}_{draw(st.integers(0, 10**6))}"
        prefix += f"&{name} "
    return prefix, name


def _container(draw, doc: _Doc, build) -> str:
    prefix, name = _prefix(draw, doc)
    early = name is not None and draw(st.integers(0, 19)) == 0
    if early:
        doc.anchors.append(name)
    text = prefix + build()
    if name is not None and not early:
        doc.anchors.append(name)
    return text


def _flow(draw, doc: _Doc, depth: int) -> str:
    """A flow node: a scalar, an alias, [..] or {..}."""
    choice = draw(st.integers(0, 5 if depth < 6 else 1))
    if choice == 0 or (choice == 1 and not doc.anchors):
        return _decorate(draw, doc, draw(scalars()))
    if choice == 1:
        return "*" + draw(st.sampled_from(doc.anchors))
    if choice in (2, 3):

        def sequence() -> str:
            items = [_flow(draw, doc, depth + 1) for _ in range(draw(st.integers(0, 4)))]
            return "[" + ", ".join(items) + "]"

        return _container(draw, doc, sequence)

    def mapping() -> str:
        n = draw(st.integers(0, 3))
        return (
            "{"
            + ", ".join(f"{draw(scalars())}: {_flow(draw, doc, depth + 1)}" for _ in range(n))
            + "}"
        )

    return _container(draw, doc, mapping)


def _block(draw, doc: _Doc, indent: int, depth: int) -> list[str]:
    """Lines of a block mapping or sequence at `indent` spaces."""
    pad = " " * indent
    lines: list[str] = []
    sequence = draw(st.booleans()) and depth > 0
    for _ in range(draw(st.integers(1, 4))):
        lead = f"{pad}- " if sequence else f"{pad}{draw(scalars())}: "
        nested = draw(st.integers(0, 3 if depth < 4 else 0))
        if nested == 0:
            lines.append(lead + _flow(draw, doc, depth))
        elif nested == 1:
            style = draw(st.sampled_from(["|", ">", "|-", ">+"]))
            lines.append(lead + style)
            lines += [f"{pad}  {draw(LINE_TEXT)}".rstrip() for _ in range(2)]
        else:
            lines.append(lead.rstrip() if not sequence else f"{pad}-")
            lines += _block(draw, doc, indent + 2, depth + 1)
        if draw(st.integers(0, 7)) == 0:
            lines.append(f"{pad}# {draw(LINE_TEXT)}")
    return lines


@st.composite
def yaml_documents(draw) -> str:
    """One YAML text: mostly a block mapping at the top, sometimes flow, directives, several
    documents or a bomb of aliases that multiply."""
    doc = _Doc()
    head = draw(st.sampled_from(["", "%YAML 1.1\n---\n", "---\n", "%TAG !e! tag:x,2000:\n---\n"]))
    if draw(st.integers(0, 9)) == 0:  # an alias chain that multiplies (a small bomb)
        width, levels = draw(st.integers(2, 10)), draw(st.integers(2, 9))
        lines = [f"a0: &a0 [{', '.join(['x'] * width)}]"]
        lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * width)}]" for i in range(1, levels)]
        lines.append(f"phone: *a{levels - 1}")
        return head + "\n".join(lines) + "\n"
    if draw(st.integers(0, 9)) == 0:  # an alias inside the node it names
        return head + "phone: &s [1, *s]\n"
    if draw(st.integers(0, 5)) == 0:
        body = _flow(draw, doc, 0)
    else:
        body = "\n".join(_block(draw, doc, 0, 0))
    tail = draw(st.sampled_from(["", "\n", "\n---\nx: 1\n", "\n...\n", "\t\n"]))
    return head + body + tail
