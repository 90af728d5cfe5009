"""CF attributes for the report's datasets: every variable and coordinate gets ``long_name``
and ``units`` (CF conventions; ``1`` for a dimensionless number, ``none`` for a label).

Each figure module lists its own variables in ``DESCRIPTIONS``; the coordinates shared by
several figures are described here once. :func:`describe` refuses a dataset with a name
described nowhere, so a new variable cannot reach ``data/*.nc`` without its meaning.
"""

from __future__ import annotations

import xarray as xr

SHARED: dict[str, tuple[str, str]] = {
    "interblade_stiffness": ("interblade stiffness omega_h", "per rev"),
    "rotor_speed": ("rotor speed Omega_R as a fraction of nominal", "1"),
    "mode": ("mode label (docs/conventions.md)", "none"),
    "advance_ratio": ("advance ratio mu = V / (Omega R)", "1"),
    "n_blades": ("number of blades Nb", "1"),
    "zeta": ("interblade damping zeta_IB, fraction of critical", "1"),
    "azimuth": ("azimuth psi of blade 1", "deg"),
    "condition": ("body condition (ground contact, free in flight, ...)", "none"),
    "content": ("content label: the share of a root's participation (docs/conventions.md)", "none"),
}
COMPANIONS = {
    "_content": ("content by label (participation share) of the root shown at each point", "1"),
    "_segment": ("tracked branch shown at each point (-1: broken, not drawn)", "1"),
}


def describe(ds: xr.Dataset, own: dict[str, tuple[str, str]]) -> xr.Dataset:
    """``ds`` with ``long_name`` and ``units`` on every variable and coordinate, from ``own``
    (the figure's ``DESCRIPTIONS``) or :data:`SHARED`; ValueError naming what is missing. A
    curve's companions ``X_content`` and ``X_segment``
    (:func:`rotorbody.report.figures._sweep.curve_arrays`) are described from X's."""
    table = {**SHARED, **own}
    for name in map(str, ds.data_vars):
        for suffix, (what, units) in COMPANIONS.items():
            base = name.removesuffix(suffix)
            if name.endswith(suffix) and base in table:
                table[name] = (f"{what} of {base}: {table[base][0]}", units)
    missing = [name for name in (*ds.data_vars, *ds.coords) if name not in table]
    if missing:
        raise ValueError(f"no long_name/units for {', '.join(map(str, missing))}: describe them")
    for name in (*ds.data_vars, *ds.coords):
        long_name, units = table[name]
        ds[name].attrs.update(long_name=long_name, units=units)
    return ds
