"""Sensitivity: the Saltelli design and the Sobol indices of a study's output (SALib)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.studies.spec import PER_POINT_OUTPUTS, StudyError, salib_problem
from rotorbody.studies.store import open, study_of_store  # noqa: A004

if TYPE_CHECKING:
    from numpy.typing import ArrayLike


__all__ = ["sobol_indices", "store_sobol"]


def sobol_indices(
    bounds: Mapping[str, list[float]], values: ArrayLike, seed: int | None = None
) -> dict[str, dict[str, float]]:
    """First-order and total Sobol indices (Saltelli 2010, SALib) of values on a Saltelli design.

    Parameters
    ----------
    bounds : mapping of str to [float, float]
        The design's bounds (:func:`~rotorbody.studies.spec.saltelli_design`).
    values : array_like
        The output at the design's rows, in order.
    seed : int, optional
        The bootstrap's seed.

    Returns
    -------
    dict
        ``{name: {"S1", "S1_conf", "ST", "ST_conf"}}``: the indices and their 95 % confidence
        half-widths (bootstrap).

    Examples
    --------
    For f = x + 0.1 y on the unit square the closed form is S_x = 1 / 1.01 = 0.990 (the
    variances of the two terms are 1/12 and 0.01/12), S_y = 0.0099, with no interaction:

    >>> from rotorbody.studies import saltelli_design, sobol_indices
    >>> bounds = {"x": [0.0, 1.0], "y": [0.0, 1.0]}
    >>> design = saltelli_design(bounds, 1024, seed=1)
    >>> indices = sobol_indices(bounds, design[:, 0] + 0.1 * design[:, 1], seed=1)
    >>> round(indices["x"]["S1"], 2), round(indices["y"]["ST"], 3)
    (0.99, 0.01)
    """
    from SALib.analyze import sobol as analysis

    values = np.asarray(values, dtype=float)
    if not np.isfinite(values).all():
        bad = int((~np.isfinite(values)).sum())
        raise StudyError(
            f"the Sobol indices need every point of the design: {bad} are failed or not yet "
            "computed (resume the study, or change the bounds away from failing points)"
        )
    result = analysis.analyze(salib_problem(bounds), values, calc_second_order=True, seed=seed)
    return {
        name: {key: float(result[key][i]) for key in ("S1", "S1_conf", "ST", "ST_conf")}
        for i, name in enumerate(bounds)
    }


def store_sobol(store: str | Path, output: str = "max_real") -> dict[str, dict[str, float]]:
    """:func:`sobol_indices` of a per-point output of a study with a ``saltelli`` sample.

    Parameters
    ----------
    store : str or Path
        The study's Zarr store.
    output : str, default "max_real"
        A per-point output.

    Returns
    -------
    dict
        As :func:`sobol_indices`.

    Examples
    --------
    >>> import tempfile
    >>> from distributed import Client
    >>> from rotorbody.engine import in_process_cluster
    >>> from rotorbody.studies import run, store_sobol
    >>> spec = {"study": {"analysis": "modes", "outputs": ["max_real"]},
    ...         "parameters": {"lock_number": 0.0, "lag_damping": 0.02},
    ...         "sample": {"kind": "saltelli", "n": 8, "seed": 2,
    ...                    "bounds": {"pitch_frequency": [0.5, 0.9], "roll_frequency": [0.6, 1.0]}}}
    >>> store = tempfile.mkdtemp() + "/sobol.zarr"
    >>> with in_process_cluster() as cluster, Client(cluster) as client:
    ...     _ = run(spec, store, client, progress=False)
    >>> sorted(store_sobol(store))
    ['pitch_frequency', 'roll_frequency']
    """
    ds = open(store)
    sample = study_of_store(ds).sample
    if not sample or sample.get("kind") != "saltelli":
        raise StudyError(
            'the Sobol indices need a study with [sample] kind = "saltelli" (SALib\'s design); '
            f"this store's design is {'a grid' if not sample else sample.get('kind')}"
        )
    if output not in ds.data_vars or "mode" in ds[output].dims:
        valid = [n for n in ds.data_vars if n in PER_POINT_OUTPUTS]
        raise StudyError(f"--output {output!r}: valid are {', '.join(valid)} (per point)")
    return sobol_indices(sample["bounds"], ds[output].values, sample.get("seed"))
