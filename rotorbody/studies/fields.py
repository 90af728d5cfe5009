"""Reading a finished store: an output as a field over the axes and the stability boundary
refined between grid points."""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.model.params import RotorBodyParameters
from rotorbody.studies.spec import COMPUTED, MODE_OUTPUTS, PER_POINT_OUTPUTS, StudyError
from rotorbody.studies.store import open, study_of_store  # noqa: A004

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    import xarray as xr


__all__ = ["boundary", "field_of"]

WORST_IS_SMALLEST = ("damping_ratio", "threshold_lag")
"""The outputs whose worst case over an axis is their smallest value (the others': the
largest)."""


def field_of(
    ds: xr.Dataset, output: str = "max_real", mode: str | None = None, keep: Sequence[str] = ()
) -> xr.DataArray:
    """An output of a grid study as a DataArray over the axes ``keep``.

    Parameters
    ----------
    ds : xarray.Dataset
        The study (:func:`~rotorbody.studies.store.open`).
    output : str, default "max_real"
        The output.
    mode : str, optional
        The mode label of a per-mode output.
    keep : sequence of str
        The axes kept. Over the other axes the worst case of a stability output: the largest
        real part (``max_real``, ``real``), the smallest damping ratio and
        ``threshold_lag``; of any other output the largest value.

    Returns
    -------
    xarray.DataArray
        Over ``keep``; points not computed or failed are NaN.

    Examples
    --------
    See :func:`~rotorbody.studies.runner.run`.

    >>> import numpy as np, xarray as xr
    >>> from rotorbody.studies import field_of
    >>> ds = xr.Dataset({"max_real": (("x", "y"), [[0.1, -0.2], [-0.3, -0.4]]),
    ...                  "status": (("x", "y"), np.zeros((2, 2), dtype=np.int8))},
    ...                 coords={"x": [0.0, 1.0], "y": [0.0, 1.0]})
    >>> field_of(ds, keep=("x",)).values
    array([ 0.1, -0.3])
    """
    if output not in ds.data_vars or output in ("status", "message", "run"):
        valid = [n for n in ds.data_vars if n in PER_POINT_OUTPUTS or n in MODE_OUTPUTS]
        raise StudyError(f"--output {output!r}: valid are {', '.join(valid)}")
    if "sample" in ds.dims:
        raise StudyError("a map or a line needs a grid study ([axes]); this one is sampled")
    values = ds[output].where(ds.status == COMPUTED)
    if "mode" in values.dims:
        labels = [str(v) for v in ds.mode.values]
        if mode not in labels:
            raise StudyError(
                f"--mode {mode!r} for --output {output}: valid are {', '.join(labels)}"
            )
        values = values.sel(mode=mode)
    for name in keep:
        if name not in values.dims:
            raise StudyError(
                f"axis {name!r} is not in the study: valid are {', '.join(map(str, values.dims))}"
            )
    others = [d for d in values.dims if d not in keep]
    if not others:
        return values
    return values.min(dim=others) if output in WORST_IS_SMALLEST else values.max(dim=others)


def boundary(
    store: str | Path | xr.Dataset, along: str, keep: Sequence[str] = (), tol: float = 1e-6
) -> list[dict[str, float]]:
    """The stability boundary (max_real = 0) of a grid study refined by root finding.

    scipy's brentq along the axis ``along``: one point per sign change of max_real between
    neighbouring grid points (each clear of zero by 1e-9), at each grid value of the axes
    ``keep``; over any other axis the largest max_real (the worst case across it, as
    :func:`field_of` and the plot) is what vanishes there.

    Parameters
    ----------
    store : str, Path or xarray.Dataset
        The study's store (a grid study of ``max_real``), or its Dataset as :func:`open`
        returned it (already verified: not read twice).
    along : str
        The axis searched.
    keep : sequence of str
        The axes at whose grid values a point is sought.
    tol : float, default 1e-6
        The root's tolerance in the parameter.

    Returns
    -------
    list of dict
        One point per crossing: the parameters' values.

    Examples
    --------
    Ground resonance ends where the interblade elements stiffen the lag mode enough (the
    study of :func:`~rotorbody.studies.runner.run`):

    >>> import tempfile
    >>> from distributed import Client
    >>> from rotorbody.engine import in_process_cluster
    >>> from rotorbody.studies import boundary, run
    >>> spec = {"study": {"analysis": "modes", "condition": "ground", "outputs": ["max_real"]},
    ...         "parameters": {"lock_number": 0.0, "lag_damping": 0.02, "flap_damping": 0.02,
    ...                        "pitch_damping": 0.05, "roll_damping": 0.05},
    ...         "axes": {"interblade_stiffness": {"start": 0.0, "stop": 0.6, "num": 7},
    ...                  "lag_frequency": [0.3, 0.5]}}
    >>> store = tempfile.mkdtemp() + "/ground.zarr"
    >>> with in_process_cluster() as cluster, Client(cluster) as client:
    ...     _ = run(spec, store, client, progress=False)
    >>> points = boundary(store, "interblade_stiffness", keep=("lag_frequency",))
    >>> [(p["lag_frequency"], round(p["interblade_stiffness"], 3)) for p in points]
    [(0.3, 0.302)]
    """
    import xarray
    from scipy.optimize import brentq

    from rotorbody.analysis import modes

    ds = store if isinstance(store, xarray.Dataset) else open(store)
    study = study_of_store(ds)
    for name in (along, *keep):
        if name not in study.axes:
            raise StudyError(
                f"axis {name!r} is not in the study: valid are {', '.join(study.axes)}"
            )
    worst = field_of(ds, "max_real", None, (along, *keep)).transpose(along, *keep).values
    others = [n for n in study.axes if n != along and n not in keep]
    combos = list(itertools.product(*(study.axes[n] for n in others)))
    grid, base = study.axes[along], study.base
    out = []
    for index in np.ndindex(*worst.shape[1:]):
        fixed = {n: float(study.axes[n][i]) for n, i in zip(keep, index, strict=True)}
        values = worst[(slice(None), *index)]
        # a crossing between grid values clear of zero: an undamped mode's Re s is 0 to
        # round-off, whose sign means nothing
        sign = np.where(values > _ZERO, 1, np.where(values < -_ZERO, -1, 0))
        for j in np.flatnonzero(sign[:-1] * sign[1:] < 0):

            def margin(x, fixed=fixed):
                return max(
                    modes(
                        RotorBodyParameters.from_mapping(
                            {**fixed, **dict(zip(others, map(float, c), strict=True)), along: x},
                            base,
                        ),
                        study.condition,
                        method=study.method,
                    ).max_real
                    for c in combos
                )

            root = brentq(margin, float(grid[j]), float(grid[j + 1]), xtol=tol)
            out.append({**fixed, along: float(root)})
    return out


_ZERO = 1e-9  # |max_real| below which a grid value is taken as on the boundary already
