"""The root audit: every plotted point of a mode curve is the mode its label names.

A report dataset stores, beside each tracked mode curve ``X``, the content by label of the root
it shows at every point, ``X_content`` (:func:`rotorbody.report.figures._sweep.
curve_arrays`), with the attribute ``label_dimension`` (the dimension whose coordinate holds
the curves' labels, e.g. ``mode``) or ``label`` (one label for the whole variable). The audit
reads only these: a point that is drawn (finite) whose root's share of the label's content is
below :data:`rotorbody.stability.labels.AGREEMENT` of its dominant share is a wrong root. It does
not look at how the curve was made, so a plotting or tracking change that draws another root fails
it.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from rotorbody.stability.labels import AGREEMENT, plain


def audit(ds: xr.Dataset) -> list[str]:
    """The drawn points of ``ds``'s mode curves whose root is not the labelled mode, one line
    each (an empty list: every drawn root is the mode its label names)."""
    problems = []
    for name in ds.data_vars:
        if not str(name).endswith("_content"):
            continue
        base = str(name).removesuffix("_content")
        if base not in ds.data_vars:
            continue
        problems += _audit_curve(ds[base], ds[name])
    return problems


def curves(ds: xr.Dataset) -> list[str]:
    """The audited curves of a dataset (those with a ``_content`` companion)."""
    return [
        str(n).removesuffix("_content")
        for n in ds.data_vars
        if str(n).endswith("_content") and str(n).removesuffix("_content") in ds.data_vars
    ]


def _audit_curve(curve: xr.DataArray, content: xr.DataArray) -> list[str]:
    dimension = content.attrs.get("label_dimension")
    if dimension is None:
        labels = {None: content.attrs["label"]}
    else:
        labels = {value: str(value) for value in curve[dimension].values}
    problems = []
    for key, label in labels.items():
        pick: dict = {} if key is None else {dimension: key}
        values = curve.sel(pick).values
        shares = content.sel(pick).transpose(..., "content").values
        names = [str(c) for c in content["content"].values]
        own_name = plain(label)
        own = shares[..., names.index(own_name)] if own_name in names else np.zeros(values.shape)
        largest = shares.max(axis=-1)
        wrong = np.isfinite(values) & ~(own >= AGREEMENT * largest) | (
            np.isfinite(values) & (largest <= 0.0)
        )
        for index in zip(*np.nonzero(wrong), strict=True):
            dominant = names[int(np.argmax(shares[index]))]
            where = ", ".join(
                f"{d}={_value(curve.sel(pick)[d].values[i])}"
                for d, i in zip(curve.sel(pick).dims, index, strict=True)
            )
            problems.append(
                f"{curve.name} [{label}] at {where}: {own[index]:.0%} {own_name} against "
                f"{largest[index]:.0%} {dominant}"
            )
    return problems


def _value(x) -> str:
    """A coordinate value for a message: a number to 6 figures, else as it is."""
    return f"{x:.6g}" if isinstance(x, float | np.floating | int | np.integer) else str(x)
