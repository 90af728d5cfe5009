"""Results serialise themselves, carry their settings, and each analysis builds its system once.

The numbers are the analyses' own (the physics is tested elsewhere); here the contract of the
result types: ``to_dict()`` is what ``--json`` prints, ``to_xarray()`` holds the same numbers
with units and round-trips through NetCDF, and a trim's loads and modes reuse its system.
"""

from __future__ import annotations

import contextlib
import io
import json
from collections import Counter

import numpy as np
import pytest
import xarray as xr

from rotorbody.aero import aeroelastic_system as aes
from rotorbody.aero.aeroelastic_system import aeroelastic_system
from rotorbody.analysis import in_vacuo_modes
from rotorbody.cli import main
from rotorbody.loads import root_loads
from rotorbody.model import system as structural
from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim.propulsive import hover_trim, propulsive_trim
from rotorbody.trim.state import system_of


def _roundtrip(ds: xr.Dataset, path) -> xr.Dataset:
    ds.to_netcdf(path, engine="scipy")
    return xr.load_dataset(path, engine="scipy")


def _cli_json(argv) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main([*argv, "--json"]) == 0
    return json.loads(out.getvalue())


def test_mode_set_to_xarray_roundtrips_and_matches_to_dict(tmp_path):
    modes = in_vacuo_modes(RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.4))
    back = _roundtrip(modes.to_xarray(), tmp_path / "modes.nc")
    document = modes.to_dict()
    assert list(back.mode.values) == [m["label"] for m in document["modes"]]
    np.testing.assert_array_equal(
        back.frequency.values, [m["frequency"] for m in document["modes"]]
    )
    np.testing.assert_array_equal(back.real_part.values, [m["real"] for m in document["modes"]])
    for m in document["modes"]:
        for label, share in m["content"].items():
            assert back.content.sel(mode=m["label"], label=label).item() == share
    shapes = back.shape_real.values + 1j * back.shape_imag.values
    np.testing.assert_array_equal(shapes[0], modes.modes[0].shape)
    assert json.loads(back.attrs["parameters"]) == document["parameters"]
    assert back.frequency.attrs["units"] == "per rev"


@pytest.mark.parametrize("advance_ratio", [0.0, 0.2])
def test_trim_to_xarray_roundtrips_and_to_dict_is_the_cli_json(tmp_path, advance_ratio):
    p = RotorBodyParameters(advance_ratio=advance_ratio)
    if advance_ratio:
        trim = propulsive_trim(p, "air")
        argv = ["trim", "--condition", "air", "--set", f"advance_ratio={advance_ratio}"]
    else:
        trim = hover_trim(aeroelastic_system(p, "ground"))
        argv = ["trim"]
    assert trim.to_dict() == _cli_json(argv)
    back = _roundtrip(trim.to_xarray(), tmp_path / "trim.nc")
    np.testing.assert_array_equal(back.q.values, trim.q)
    np.testing.assert_array_equal(back.inflow_states.values, trim.inflow_states)
    assert back.controls.sel(control="collective").item() == trim.controls.collective
    settings = json.loads(back.attrs["settings"])
    assert settings["condition"] == trim.condition and settings["span_points"] == 8
    assert settings["steps_per_rev"] == (24 if advance_ratio else None)
    assert list(back.coordinate.values[:2]) == ["beta[1]", "xi[1]"]


def test_loads_to_xarray_roundtrips_and_carry_their_trim(tmp_path):
    trim = propulsive_trim(RotorBodyParameters(advance_ratio=0.2), "air")
    loads = root_loads(trim)
    assert loads.trim is trim
    assert loads.to_dict() == _cli_json(["loads", "--set", "advance_ratio=0.2"])
    back = _roundtrip(loads.to_xarray(), tmp_path / "loads.nc")
    np.testing.assert_array_equal(back.interblade_force.values, loads.interblade_force)
    np.testing.assert_array_equal(back.lag_angle.values, loads.lag_angle)
    assert back.flap_root_moment.attrs["units"] == "I_b Omega^2"
    assert json.loads(back.attrs["settings"])["method"] == "newton"


def test_a_trims_analyses_use_its_own_system():
    trim = propulsive_trim(RotorBodyParameters(advance_ratio=0.2), "air", ordering="exact")
    system = system_of(trim)
    assert system.structure.generated.ordering == "exact"
    assert system is aeroelastic_system(trim.params, "air", ordering="exact")
    assert trim.history and isinstance(trim.history, tuple)  # frozen: nothing appended later
    # the trim carries its system: no lookup finds it again (the hover trim likewise)
    assert trim.system is system
    hover = hover_trim(aeroelastic_system(RotorBodyParameters(), "ground"))
    assert hover.system is aeroelastic_system(RotorBodyParameters(), "ground")
    # not pickled: a trim sent to another process finds the system of its settings there,
    # the same trim otherwise
    import pickle

    moved = pickle.loads(pickle.dumps(trim))
    assert moved.system is None and moved.to_dict() == trim.to_dict()
    assert system_of(moved).structure.generated.ordering == "exact"


def _count_constructions(monkeypatch):
    """Count AeroelasticSystem and RotorBodySystem constructions by their settings."""
    counts: Counter = Counter()
    aero_init, structure_init = aes.AeroelasticSystem.__init__, structural.RotorBodySystem.__init__

    def aero(self, params, condition="ground", blade_model=None, ordering="eps2", *rest, **kw):
        counts[("aeroelastic", params, condition, blade_model, ordering, *rest, *kw.items())] += 1
        aero_init(self, params, condition, blade_model, ordering, *rest, **kw)

    def structure(self, params, condition="ground", *rest, **kw):
        counts[("structure", params, condition, *rest, *kw.items())] += 1
        structure_init(self, params, condition, *rest, **kw)

    monkeypatch.setattr(aes.AeroelasticSystem, "__init__", aero)
    monkeypatch.setattr(structural.RotorBodySystem, "__init__", structure)
    aes._shared_system.cache_clear()
    return counts


@pytest.mark.parametrize(
    "argv",
    [
        ["modes", "--condition", "air", "--set", "advance_ratio=0.2"],
        ["loads", "--set", "advance_ratio=0.2"],
        ["modes"],
    ],
)
def test_each_analysis_builds_its_system_once(monkeypatch, argv):
    # along the CLI: the analysis's aeroelastic system once, and (forward flight) the
    # isolated rotor's hover system that starts the periodic shooting, once
    counts = _count_constructions(monkeypatch)
    _cli_json(argv)
    aeroelastic = {k: v for k, v in counts.items() if k[0] == "aeroelastic"}
    assert aeroelastic and all(v == 1 for v in aeroelastic.values()), aeroelastic
    assert len(aeroelastic) == (2 if "advance_ratio=0.2" in argv else 1)
    repeated = {k[:3]: v for k, v in counts.items() if v > 1}
    assert not repeated, repeated


def test_a_trims_angles_follow_the_blade_model():
    # the hinged elastic blade's coordinates are beta, w_1, xi, v_1: the trim's flap and lead
    # angles are its hinge's (the blade model's weights), not the first two columns
    p = RotorBodyParameters(advance_ratio=0.2, blade_model="elastic-hinged")
    trim = propulsive_trim(p, "air")
    assert trim.blade_coordinates == ("beta", "w_1", "xi", "v_1")
    document = trim.to_dict()
    np.testing.assert_array_equal(document["flap_angle"], trim.q[:, 0])
    np.testing.assert_array_equal(document["lag_angle"], trim.q[:, 2])
