"""Render the top of a report page to PNG without a browser (the picture in docs/report.md).

``python3 -m rotorbody.report.screenshot REPORT.html OUT.png`` lays the page out with
WeasyPrint (HTML and CSS to PDF) on one 1200 x 1700 px page and rasterises it with pdfium.
It needs the ``screenshot`` extra: ``pip install -e ".[screenshot]"``.
"""

from __future__ import annotations

import sys

PAGE_CSS = "@page { size: 1200px 1700px; margin: 12px } img { max-width: 100% }"


def screenshot(page: str, out: str) -> None:
    """Write the first 1200 x 1700 px of the report page ``page`` to the PNG ``out``."""
    try:
        import pypdfium2
        import weasyprint
    except ImportError:
        raise SystemExit(
            "rotorbody: the screenshot needs weasyprint and pypdfium2: "
            'pip install -e ".[screenshot]"'
        ) from None
    pdf = weasyprint.HTML(filename=page).write_pdf(stylesheets=[weasyprint.CSS(string=PAGE_CSS)])
    pypdfium2.PdfDocument(pdf)[0].render(scale=1.0).to_pil().save(out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit("usage: python3 -m rotorbody.report.screenshot REPORT.html OUT.png")
    screenshot(sys.argv[1], sys.argv[2])
