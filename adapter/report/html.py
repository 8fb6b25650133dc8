"""Render a report `Document` as one self-contained HTML file (pictures embedded as data URIs,
inline CSS, no network). A tiny inline script records on <body> how many pictures loaded
(`data-images-loaded="3/3"`), which the headless-browser test reads."""

from __future__ import annotations

import base64
import html

from adapter.report.document import Document, Figure, Interactive, Items, Paragraph, Step, Table

_CSS = """
body{font-family:system-ui,sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;
color:#222;line-height:1.45}
h1{margin-bottom:.2rem} h2{border-bottom:1px solid #ccc;padding-bottom:.2rem;margin-top:2rem}
.status{display:inline-block;padding:.2rem .7rem;border-radius:.3rem;font-weight:bold;
color:#fff} .PASS{background:#2a7d2a} .FAIL{background:#b22}
table{border-collapse:collapse;margin:.6rem 0} td,th{border:1px solid #ccc;padding:.2rem .5rem;
text-align:left;vertical-align:top} th{background:#f2f2f2}
td:not(:first-child){font-variant-numeric:tabular-nums}
figure{margin:1rem 0} figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9rem;color:#555} caption{text-align:left;font-size:.9rem;color:#555}
.step{border-left:4px solid #2a6fb0;padding:.1rem 0 .1rem .8rem;margin:1.2rem 0}
.step h3{margin:.2rem 0} .part{margin-top:2.5rem;color:#2a6fb0;font-size:1.1rem;
text-transform:uppercase;letter-spacing:.05em} nav ol{columns:2}
"""

_SCRIPT = """window.addEventListener('load',function(){var i=[].slice.call(document.images);
document.body.setAttribute('data-images-loaded',i.filter(function(x){return x.complete&&
x.naturalWidth>0}).length+'/'+i.length);});"""


def _figure(fig: Figure) -> str:
    if fig.svg is not None:
        data = base64.b64encode(fig.svg.encode()).decode()
        src = f"data:image/svg+xml;base64,{data}"
    else:
        src = f"data:image/png;base64,{base64.b64encode(fig.png).decode()}"
    cap = html.escape(fig.caption)
    return (
        f'<figure id="fig-{html.escape(fig.name)}"><img src="{src}" alt="{cap}">'
        f"<figcaption>{cap}</figcaption></figure>"
    )


def _table(table: Table) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in table.headers)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in table.rows
    )
    caption = f"<caption>{html.escape(table.caption)}</caption>" if table.caption else ""
    return f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


PART_TITLES = {"maker": "For the maker", "evidence": "Engineering evidence"}
"""Headings of the report's two parts, in order."""


def _slug(title: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in title.lower()).strip("-")


def _block(block) -> str:
    if isinstance(block, Paragraph):
        return f"<p>{html.escape(block.text)}</p>"
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Items):
        return "<ul>" + "".join(f"<li>{html.escape(i)}</li>" for i in block.items) + "</ul>"
    if isinstance(block, Step):
        fig = _figure(block.figure) if block.figure is not None else ""
        return (
            f'<div class="step" id="step-{block.number}"><h3>Step {block.number}: '
            f"{html.escape(block.title)}</h3><p>{html.escape(block.text)}</p>{fig}</div>"
        )
    if isinstance(block, Interactive):
        cap = html.escape(block.caption)
        return (
            f'<figure id="live-{html.escape(block.name)}">{block.html}'
            f"<figcaption>{cap}</figcaption></figure>"
        )
    return _figure(block)


def render_html(doc: Document) -> str:
    """The whole report as one HTML string."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(doc.title)}</title><style>{_CSS}</style>",
        f"<script>{_SCRIPT}</script></head><body>",
        f"<h1>{html.escape(doc.title)}</h1>",
        f'<p><span class="status {doc.status}">{doc.status}</span></p>',
        "<ul>" + "".join(f"<li>{html.escape(s)}</li>" for s in doc.summary) + "</ul>",
    ]
    toc = []
    for key, title in PART_TITLES.items():
        entries = [s for s in doc.sections if s.part == key]
        if entries:
            toc.append(f"<li>{title}<ol>")
            toc += [
                f'<li><a href="#{_slug(s.title)}">{html.escape(s.title)}</a></li>' for s in entries
            ]
            toc.append("</ol></li>")
    parts.append("<nav><ol>" + "".join(toc) + "</ol></nav>")
    for key, title in PART_TITLES.items():
        entries = [s for s in doc.sections if s.part == key]
        if entries:
            parts.append(f'<p class="part" id="part-{key}">{title}</p>')
        for section in entries:
            parts.append(f'<h2 id="{_slug(section.title)}">{html.escape(section.title)}</h2>')
            parts += [_block(b) for b in section.blocks]
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
