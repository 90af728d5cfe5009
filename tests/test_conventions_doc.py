"""docs/conventions.md is the one page of conventions, and every citation points to it.

Text only, no computation: the repository's Python, Markdown and TOML files cite no other
conventions file, the page carries its key phrases and every mode label the code gives, its
agreement fraction is the code's, and a citation that names a section names one the page has.
"""

import re
from pathlib import Path

from rotorbody.stability.labels import AGREEMENT, inflow_labels, mode_labels

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "conventions.md"
SKIPPED = {".venv", ".git", ".pytest_cache", ".ruff_cache", "__pycache__"}
OLD = "CONVENTIONS" + ".md"  # spelt in two parts so that this file does not cite it either


def _sources() -> list[Path]:
    """The repository's Python, Markdown and TOML files (no environment, no caches)."""
    return [
        path
        for pattern in ("*.py", "*.md", "*.toml")
        for path in ROOT.rglob(pattern)
        if not SKIPPED & set(path.relative_to(ROOT).parts)
    ]


def _page() -> str:
    return PAGE.read_text()


def test_no_file_cites_the_old_conventions_file():
    sources = _sources()
    assert PAGE in sources and Path(__file__).resolve() in sources
    citing = [str(p.relative_to(ROOT)) for p in sources if OLD in p.read_text(errors="replace")]
    assert not citing, citing


def test_the_page_has_its_key_phrases():
    text = _page()
    for phrase in (
        "per nominal rev",
        "Re s",
        "participation",
        "neutral",
        "lag regressive",
        "tension",
    ):
        assert phrase in text, phrase


def test_every_label_of_the_code_is_on_the_page():
    text = _page()
    labels = mode_labels(4, ("flap", "lag"), ("pitch", "roll")) + inflow_labels(3)
    assert "lag differential" in labels and "inflow lateral" in labels
    missing = [label for label in labels if f"`{label}`" not in text]
    assert not missing, missing


def test_the_agreement_fraction_is_the_code_s():
    assert AGREEMENT == 1 / 3
    text = " ".join(_page().split())
    assert "a third" in text
    assert "AGREEMENT = 1/3" in text


def test_a_cited_section_is_a_section_of_the_page():
    # "docs/conventions.md, Mode names" and the like: the words after the comma start with
    # the title of one of the page's sections
    titles = {line[3:].strip() for line in _page().splitlines() if line.startswith("## ")}
    cited = re.compile(r'docs/conventions\.md, "?([A-Z][A-Za-z -]*)')
    wrong = []
    for path in _sources():
        text = " ".join(path.read_text(errors="replace").split())
        for name in cited.findall(text):
            if not any(name.strip() == t or name.startswith(t + " ") for t in titles):
                wrong.append(f"{path.relative_to(ROOT)}: {name.strip()!r}")
    assert not wrong, wrong
