"""Plots of the CLI's results (the report's figures plot in comparisons/report/figures)."""

from __future__ import annotations

import numpy as np


def check_figure_path(path: str) -> None:
    """Refuse a figure path before any work: its folder must exist and be writable, and its
    suffix a format matplotlib writes (ValueError naming the valid ones)."""
    import os
    from pathlib import Path

    from matplotlib.figure import Figure

    target = Path(path)
    formats = sorted(Figure().canvas.get_supported_filetypes())
    suffix = target.suffix.lower().lstrip(".")
    if suffix not in formats:
        raise ValueError(
            f"--plot {path}: the suffix {'.' + suffix if suffix else '(none)'} is not a figure "
            f"format: valid are {', '.join('.' + f for f in formats)}"
        )
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise ValueError(f"--plot {path}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"--plot {path}: the folder {folder} is not writable")


def plot_loads(loads, path: str, params=None):
    """Flap and lag root moments and the interblade force vs azimuth (one revolution)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(6.4, 7.2), sharex=True, constrained_layout=True)
    psi = np.degrees(loads.azimuth)
    for ax, values, label in (
        (axes[0], loads.flap_root_moment, "flap root moment / I_b Omega^2"),
        (axes[1], loads.lag_root_moment, "lag root moment / I_b Omega^2"),
        (axes[2], loads.interblade_force, "F_IB / rho pi R^4 Omega^2"),
    ):
        ax.plot(psi, values)
        ax.set_ylabel(label, fontsize="small")
    axes[2].set_xlabel("azimuth of blade 1, deg")
    if params is not None:
        fig.suptitle(
            f"advance ratio {params.advance_ratio:g}, omega_h {params.interblade_stiffness:g}"
        )
    fig.savefig(path, dpi=110)
    return fig
