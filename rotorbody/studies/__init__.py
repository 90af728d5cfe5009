"""Design studies over grids and sampled designs, on Dask, into resumable Zarr stores
(:mod:`.study`; the ``[studies]`` extra)."""
