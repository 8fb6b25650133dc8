"""Render a report `Document` as Markdown that reads well on a code forge; pictures become
files beside it (PNG preferred: forges show it everywhere)."""

from __future__ import annotations

from adapter.report.document import Document, Figure, Interactive, Items, Paragraph, Step, Table
from adapter.report.html import PART_TITLES


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_markdown(doc: Document, figure_dir: str) -> tuple[str, dict[str, bytes]]:
    """(markdown text, {relative file path: bytes}) for the figures it links to."""
    lines = [f"# {doc.title}", "", f"**{doc.status}**", ""]
    lines += [f"- {s}" for s in doc.summary] + [""]
    files: dict[str, bytes] = {}

    def figure(block: Figure) -> list[str]:
        ext, data = ("png", block.png) if block.png is not None else ("svg", block.svg.encode())
        rel = f"{figure_dir}/{block.name}.{ext}"
        files[rel] = data
        return [f"![{block.caption}]({rel})", "", f"*{block.caption}*", ""]

    for key, title in PART_TITLES.items():
        entries = [s for s in doc.sections if s.part == key]
        if entries:
            lines += [f"# {title}", ""]
        for section in entries:
            lines += [f"## {section.title}", ""]
            for block in section.blocks:
                if isinstance(block, Paragraph):
                    lines += [block.text, ""]
                elif isinstance(block, Items):
                    lines += [f"- {i}" for i in block.items] + [""]
                elif isinstance(block, Table):
                    if block.caption:
                        lines += [f"*{block.caption}*", ""]
                    lines.append("| " + " | ".join(_cell(h) for h in block.headers) + " |")
                    lines.append("|" + "---|" * len(block.headers))
                    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in block.rows]
                    lines.append("")
                elif isinstance(block, Step):
                    lines += [f"### Step {block.number}: {block.title}", "", block.text, ""]
                    if block.figure is not None:
                        lines += figure(block.figure)
                elif isinstance(block, Interactive):
                    lines += figure(block.fallback)
                    lines += [f"{block.caption} (the live 3D view is in report.html)", ""]
                else:
                    lines += figure(block)
    return "\n".join(lines).rstrip() + "\n", files
