"""The report renderers: HTML is one self-contained file whose pictures load offline in a
real browser; Markdown links figure files it returns."""

from __future__ import annotations

import io
import re

import pytest

from adapter.report.document import Document, Figure, Paragraph, Section, Table
from adapter.report.html import render_html
from adapter.report.markdown import render_markdown
from tests import chromium


def _png() -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=(2, 1), dpi=50)
    fig.add_subplot().plot([0, 1], [0, 1])
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


SVG = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">'
    '<rect width="40" height="20" fill="red"/></svg>'
)


@pytest.fixture(scope="module")
def doc():
    return Document(
        title="Design review: Test <phone>",
        status="FAIL",
        summary=("d_min 3.2 m (target 4.0 m): pass", "occlusion: fail"),
        sections=(
            Section(
                "Optics",
                (
                    Paragraph("Numbers & words."),
                    Table(
                        ("quantity", "value"),
                        (("d_min", "3.2 m"), ("a|b", "1")),
                        caption="the model",
                    ),
                    Figure("plot", "a plot", png=_png()),
                ),
            ),
            Section("Parts", (Figure("part", "a part", svg=SVG),)),
        ),
    )


def test_html_is_self_contained(doc):
    text = render_html(doc)
    assert "Test &lt;phone&gt;" in text
    assert not re.search(r"""(src|href)=["']?(https?:|//|file:)""", text)
    assert text.count("<img ") == 2 and text.count("data:image/") == 2
    assert 'class="status FAIL"' in text


def test_markdown_links_its_figures(doc):
    text, files = render_markdown(doc, "report_files")
    assert set(files) == {"report_files/plot.png", "report_files/part.svg"}
    assert "![a plot](report_files/plot.png)" in text
    assert "| a\\|b | 1 |" in text
    assert files["report_files/part.svg"].decode() == SVG


def test_table_rows_must_match_headers():
    with pytest.raises(ValueError):
        Table(("a", "b"), (("1",),))


@pytest.mark.browser
@pytest.mark.skipif(
    chromium.CHROMIUM is None, reason="chromium not installed (.ci/run installs it)"
)
def test_html_renders_with_its_pictures_in_chromium(doc, tmp_path):
    page = tmp_path / "report.html"
    page.write_text(render_html(doc))
    dom = chromium.dump_dom(page, tmp_path / "chromium-profile")
    assert 'data-images-loaded="2/2"' in dom
