"""The comparison report (``rotorbody report``): the paper's figures and claims, regenerated.

Each figure is a module of :mod:`rotorbody.report.figures` with ``NAME`` (``fig5``), ``TITLE``,
``compute(quick) -> xarray.Dataset`` (the parameters as attributes), ``plot(dataset) ->
Figure`` and ``claims(dataset) -> list[Claim]``; :mod:`rotorbody.report.build` runs them,
caches their data as NetCDF keyed by the parameters and the model version, and writes the
HTML report, its Markdown twin, the figures, ``claims.json`` and a manifest.
"""
