"""The report's figure modules, in report order (each: NAME, TITLE, compute, plot, claims)."""

from importlib import import_module

MODULES = (
    "fig2_4",
    "fig5_7",
    "fig8_9",
    "fig10_12",
    "fig13",
    "fig14",
    "cross_models",
    "cross_elastic",
    "structural_coupling",
)


def registry() -> dict:
    """NAME -> module, in report order."""
    loaded = [import_module(f"comparisons.report.figures.{m}") for m in MODULES]
    return {module.NAME: module for module in loaded}
