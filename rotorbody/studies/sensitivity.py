"""Sensitivity: the Saltelli design and the Sobol indices of a study's output (SALib)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from rotorbody.studies.spec import PER_POINT_OUTPUTS, StudyError, salib_problem
from rotorbody.studies.store import open, study_of_store  # noqa: A004

__all__ = ["sobol_indices", "store_sobol"]


def sobol_indices(
    bounds: Mapping[str, list[float]], values, seed: int | None = None
) -> dict[str, dict[str, float]]:
    """First-order and total Sobol indices (Saltelli 2010, SALib) of ``values`` on the
    Saltelli design of ``bounds`` (:func:`saltelli_design`), with their 95 % confidence
    half-widths (bootstrap): ``{name: {"S1", "S1_conf", "ST", "ST_conf"}}``."""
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
    """:func:`sobol_indices` of a per-point output of a study with a ``saltelli`` sample."""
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
