"""The Zarr store: opened, created aside and renamed into place, checked against the study
that resumes it."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotorbody.errors import ConvergenceError, ParameterError
from rotorbody.model.params import FIELD_SPECS
from rotorbody.studies.spec import (
    LOADS_OUTPUTS,
    MODE_OUTPUTS,
    PER_POINT_OUTPUTS,
    POINT_OUTPUTS,
    TODO,
    TRIM_OUTPUTS,
    Study,
    StudyError,
    load,
)

if TYPE_CHECKING:
    import xarray as xr


__all__ = ["open"]


def open(store: str | Path) -> xr.Dataset:  # noqa: A001 - the module's reading function, as xarray's
    """The study's Dataset from its Zarr store (read lazily).

    Parameters
    ----------
    store : str or Path
        The store.

    Returns
    -------
    xarray.Dataset
        The outputs, ``status``, ``message`` and ``run`` per point, the study in attrs.

    Raises
    ------
    StudyError
        The path holds no Zarr group.

    Examples
    --------
    >>> import tempfile
    >>> from rotorbody.studies import StudyError, open
    >>> try:
    ...     open(tempfile.mkdtemp())
    ... except StudyError as error:
    ...     print(str(error).split(" is ")[1])
    not a study store (no Zarr group there)
    """
    import xarray as xr

    path = Path(store)
    if not (path / "zarr.json").exists() and not (path / ".zgroup").exists():
        raise StudyError(f"--store {str(path)!r} is not a study store (no Zarr group there)")
    return xr.open_zarr(path, consolidated=False)


def _attrs(study: Study) -> dict[str, str]:
    from rotorbody.provenance import code_version

    try:
        from importlib.metadata import version

        package = version("rotorbody")
    except Exception:  # not installed: a source checkout
        package = "unknown"
    descriptions = {**POINT_OUTPUTS, **MODE_OUTPUTS, **TRIM_OUTPUTS, **LOADS_OUTPUTS}
    return {
        "study": study.text,
        "study_key": study.key,
        "package_version": package,
        "git_commit": _git_commit(),
        "model_version": code_version(),
        "descriptions": json.dumps({n: descriptions[n][0] for n in study.outputs}),
        "units": json.dumps({n: descriptions[n][1] for n in study.outputs}),
        "status_codes": "0 computed, 1 failed (see message), -1 not yet computed",
    }


def _git_commit() -> str:
    import subprocess

    try:
        done = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return done.stdout.strip() or "unknown"


def mode_labels(study: Study) -> tuple[str, ...]:
    """The mode labels of the store: those of the base point's modes (none for a trim or
    loads study)."""
    from rotorbody.analysis import modes

    if study.analysis != "modes" or not set(study.outputs) & set(MODE_OUTPUTS):
        return ()
    try:
        return modes(study.base, study.condition, method=study.method).labels
    except (ParameterError, ValueError, ConvergenceError) as error:
        raise StudyError(f"the base point's modes (the store's mode labels): {error}") from None


def create_store(path: Path, study: Study, chunk_shape: tuple[int, ...]) -> None:
    """A new store with every point not yet computed, made aside and renamed into place."""
    import xarray as xr

    labels = mode_labels(study)
    shape, dims = study.shape, study.dims
    data: dict[str, Any] = {}
    for name in study.outputs:
        if name in MODE_OUTPUTS:
            data[name] = ((*dims, "mode"), np.full((*shape, len(labels)), np.nan))
        else:
            data[name] = (dims, np.full(shape, np.nan))
    data["status"] = (dims, np.full(shape, TODO, dtype=np.int8))
    data["message"] = (dims, np.full(shape, "", dtype=object))
    data["run"] = (dims, np.zeros(shape, dtype=np.int16))
    coords: dict[str, Any] = {}
    if labels:
        coords["mode"] = np.array(labels, dtype=object)  # object: Zarr v3's strings
    if study.sample is None:
        coords.update({n: v for n, v in study.axes.items()})
    else:
        coords["sample"] = np.arange(shape[0])
        for name, column in zip(study.names, study.design().T, strict=True):
            coords[name] = ("sample", column)
    ds = xr.Dataset(data, coords=coords, attrs=_attrs(study))
    described = {
        **PER_POINT_OUTPUTS,
        **MODE_OUTPUTS,
        "status": ("0 computed, 1 failed (see message), -1 not yet computed", "none"),
        "message": ("why the point failed (empty where it did not)", "none"),
        "run": ("the invocation that computed the point: 1 the first, 2 the first resume", "1"),
        "mode": ("mode label (docs/conventions.md)", "none"),
        "sample": ("index of the design point", "1"),
    }
    for name in (*ds.data_vars, *ds.coords):  # CF long_name and units on every variable
        if name in described:
            long_name, units = described[name]
        else:  # a varied parameter: its meaning and normalisation from the one table
            spec = FIELD_SPECS.get(name.split(".")[-1])
            long_name = f"{name}: {spec.description}" if spec else name
            units = "the paper's normalisation (rotorbody/model/params.py)"
        ds[name].attrs.update(long_name=long_name, units=units)
    encoding = {
        name: {"chunks": (*chunk_shape, len(labels)) if "mode" in ds[name].dims else chunk_shape}
        for name in ds.data_vars
    }
    aside = path.with_name(path.name + ".creating")
    shutil.rmtree(aside, ignore_errors=True)
    ds.to_zarr(aside, mode="w", encoding=encoding, consolidated=False)
    shutil.rmtree(path, ignore_errors=True)  # --restart: the old store goes only now
    aside.rename(path)


def checked_store(path: Path, study: Study, chunk_shape: tuple[int, ...]):
    """The existing store, refused where another study made it or its layout is off."""
    try:
        ds = open(path)
    except StudyError:
        raise StudyError(
            f"--store {str(path)!r} is a folder that is not a study's store: give a new path"
        ) from None
    except (OSError, ValueError, KeyError) as error:
        raise StudyError(
            f"--store {str(path)!r} cannot be read as a study's store ({error}): give "
            "--restart to make it again"
        ) from None
    if "study_key" not in ds.attrs:
        raise StudyError(
            f"--store {str(path)!r} is a Zarr store but not a study's: give a new path"
        )
    if ds.attrs.get("study_key") != study.key:
        raise StudyError(
            f"--store {str(path)!r} holds another study (its study file differs): give the "
            "same study file, another --store, or --restart to start it again"
        )
    if tuple(ds.status.shape) != study.shape or ds.status.encoding.get("chunks") != chunk_shape:
        raise StudyError(
            f"--store {str(path)!r} has the shape {tuple(ds.status.shape)} in chunks "
            f"{ds.status.encoding.get('chunks')}, this study {study.shape} in {chunk_shape}: "
            "give the --chunk it was made with, or --restart"
        )
    return ds


def study_of_store(ds) -> Study:
    """The study that made a store (from its canonical form)."""
    key = json.loads(ds.attrs["study_key"])
    spec = {
        "study": {k: key[k] for k in ("analysis", "condition", "method", "outputs")},
        "parameters": key["parameters"],
    }
    if key["sample"]:
        rows = key["sample"]["bounds"]
        spec["sample"] = {**key["sample"], "bounds": {n: [lo, hi] for n, lo, hi in rows}}
    else:
        spec["axes"] = {name: values for name, values in key["axes"]}
    return load(spec)
