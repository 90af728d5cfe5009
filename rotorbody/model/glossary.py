"""Glossary: descriptive parameter names of the public API and the paper's symbols.

Inside derivations the paper's symbols are used (gamma, mu, beta, xi, psi ...); the public API
uses the names on the left. Generated from the single table
:data:`rotorbody.model.params.FIELD_SPECS`.
"""

from rotorbody.model.params import FIELD_SPECS

GLOSSARY: dict[str, str] = {name: spec.symbol for name, spec in FIELD_SPECS.items()}
"""Parameter name -> the paper's symbol."""

DESCRIPTIONS: dict[str, str] = {name: spec.description for name, spec in FIELD_SPECS.items()}
"""Parameter name -> meaning and normalisation."""


def as_markdown() -> str:
    """The glossary as a Markdown table (name, symbol, meaning, valid range)."""
    rows = ["| name | paper symbol | meaning and normalisation | valid |", "|---|---|---|---|"]
    for name, spec in FIELD_SPECS.items():
        rows.append(f"| `{name}` | {spec.symbol} | {spec.description} | {spec.valid} |")
    return "\n".join(rows)
