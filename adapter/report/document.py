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


Block = Paragraph | Table | Figure


@dataclass(frozen=True)
class Section:
    title: str
    blocks: tuple[Block, ...]


@dataclass(frozen=True)
class Document:
    title: str
    status: Literal["PASS", "FAIL"]
    summary: tuple[str, ...]
    sections: tuple[Section, ...] = field(default_factory=tuple)

    def figures(self) -> list[Figure]:
        return [b for s in self.sections for b in s.blocks if isinstance(b, Figure)]
