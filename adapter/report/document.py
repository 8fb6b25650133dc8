"""A small document model for the design-review report.

`adapter.report.review.review_document` fills a `Document` from the build's facts (what the
gate found, the parts, the bill of materials) with sections of paragraphs, tables and figures;
the renderers
(`adapter.report.html`, `adapter.report.markdown`) turn it into files. Keeping the content apart
from the rendering lets the HTML, the Markdown and tests read the same facts.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Table:
    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""

    def __post_init__(self):
        for row in self.rows:
            if len(row) != len(self.headers):
                raise ValueError(
                    f"table row {row!r} has {len(row)} cells, headers have {len(self.headers)}"
                )


@dataclass(frozen=True)
class Figure:
    """A picture: `name` is its file stem; give a PNG, an SVG, or both (HTML shows the SVG)."""

    name: str
    caption: str
    png: bytes | None = None
    svg: str | None = None

    def __post_init__(self):
        if self.png is None and self.svg is None:
            raise ValueError(f"figure {self.name!r} has no picture")


@dataclass(frozen=True)
class Step:
    """One numbered assembly step: what to do, and a picture of it."""

    number: int
    title: str
    text: str
    figure: Figure | None = None


@dataclass(frozen=True)
class Interactive:
    """Live HTML (a script-driven view) for the HTML report; Markdown shows `fallback` and
    says where the live view is."""

    name: str
    html: str
    fallback: Figure
    caption: str


@dataclass(frozen=True)
class Items:
    """A bulleted list."""

    items: tuple[str, ...]


Block = Paragraph | Table | Figure | Step | Interactive | Items


@dataclass(frozen=True)
class Section:
    """A titled part of the report; `part` groups sections ("maker" first, then "evidence")."""

    title: str
    blocks: tuple[Block, ...]
    part: str = "evidence"


@dataclass(frozen=True)
class Document:
    title: str
    status: Literal["PASS", "FAIL"]
    summary: tuple[str, ...]
    sections: tuple[Section, ...] = field(default_factory=tuple)

    def figures(self) -> list[Figure]:
        """Every picture, those inside steps and live views included."""
        out: list[Figure] = []
        for s in self.sections:
            for b in s.blocks:
                if isinstance(b, Figure):
                    out.append(b)
                elif isinstance(b, Step) and b.figure is not None:
                    out.append(b.figure)
                elif isinstance(b, Interactive):
                    out.append(b.fallback)
        return out
