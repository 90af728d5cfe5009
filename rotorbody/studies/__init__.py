"""Design studies (the ``[studies]`` extra): one analysis over a grid or a sampled design of
parameter points, computed on a Dask cluster in chunks, each finished chunk written into a
resumable Zarr store (docs/studies.md).

The rooms: the study file (:mod:`.spec`), the evaluation on a worker (:mod:`.evaluation`), the
Zarr store (:mod:`.store`), running a study (:mod:`.runner`), reading a finished one
(:mod:`.fields`) and its Sobol indices (:mod:`.sensitivity`).

A study file (TOML, or the same as a dict) names the analysis, the base point and the design,
with the parameter names of ``--set`` (``blade[k].NAME`` too)::

    [study]
    analysis = "modes"              # modes, trim or loads
    condition = "ground"
    method = "auto"
    outputs = ["max_real", "real", "frequency", "damping_ratio"]
    [parameters]                    # the base point
    lag_damping = 0.01
    [axes]                          # a grid: each axis a list or {start, stop, num, log}
    interblade_stiffness = {start = 0.0, stop = 1.5, num = 61}
    rotor_speed = [0.8, 0.9, 1.0, 1.1]
    # or, instead of [axes]:
    # [sample]
    # kind = "sobol"                # sobol | lhs | random (scipy.stats.qmc), seed = ...
    # n = 4096
    # bounds = {pitch_frequency = [0.5, 0.9], roll_frequency = [0.6, 1.0]}

The store is an xarray Dataset: dims the axes (or ``sample``) and ``mode`` (the labels of the
base point's modes); the outputs (``max_real`` per point, the others per mode label, NaN where
a point has no mode of that label); per point ``status`` (0 computed, 1 failed, -1 not yet
computed), ``message`` (why a point failed) and ``run`` (the invocation that computed it: 1
the first, 2 the first resume, ...). Attributes: the study file's text, its canonical form
(what a resumed store is checked against), the package version, git commit, model version,
units and descriptions.

A chunk's outputs are written before its status, each write atomic per Zarr chunk, so a run
killed at any moment leaves every point either computed (status 0 or 1, with its outputs) or
not yet computed (-1): the same command again computes the -1 points only.
"""

from rotorbody.studies.evaluation import blocks, evaluate
from rotorbody.studies.fields import boundary, field_of
from rotorbody.studies.runner import Summary, run
from rotorbody.studies.sensitivity import sobol_indices, store_sobol
from rotorbody.studies.spec import (
    BATCHED_CHUNK,
    CHUNK,
    MAX_POINTS,
    Study,
    StudyError,
    StudyInterrupted,
    load,
    saltelli_design,
)
from rotorbody.studies.store import open, verify_store  # noqa: A004 - as xarray's open

__all__ = [
    "BATCHED_CHUNK",
    "CHUNK",
    "MAX_POINTS",
    "Study",
    "StudyError",
    "StudyInterrupted",
    "Summary",
    "blocks",
    "boundary",
    "evaluate",
    "field_of",
    "load",
    "open",
    "run",
    "saltelli_design",
    "sobol_indices",
    "store_sobol",
    "verify_store",
]
