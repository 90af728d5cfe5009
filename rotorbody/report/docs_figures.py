"""Regenerate the figures of ``docs/figures/`` from the report's sections.

``python3 -m rotorbody.report.docs_figures [DIR]`` (default ``docs/figures``) computes each
section below at full resolution with the paper's Table 1 (:func:`compute` of the section's
module) and writes its plot as ``DIR/NAME.png``. (``loads_mu02_wh12.png`` is the CLI's own
``rotorbody loads --plot``, see ``docs/flight.md``.)
"""

from __future__ import annotations

import sys
from pathlib import Path

from rotorbody.model.params import RotorBodyParameters
from rotorbody.report.figures import registry

SECTIONS = ("hammond1974", "cross-models")


def regenerate(directory: str | Path = "docs/figures", sections=SECTIONS) -> list[Path]:
    """Compute and plot each section into ``directory``; the paths written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    modules, written = registry(), []
    for name in sections:
        module = modules[name]
        print(f"{name}: {module.TITLE} ...", file=sys.stderr, flush=True)
        fig = module.plot(module.compute(RotorBodyParameters(), quick=False))
        path = directory / f"{name}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)
    return written


if __name__ == "__main__":  # pragma: no cover
    regenerate(*sys.argv[1:2])
