"""
A small design study
====================

A grid over the interblade stiffness and the lag damping, in vacuo in ground contact with
damped flap hinges and fuselage (ground resonance needs both dampings, Coleman & Feingold's
rule): the least stable real part at every point, computed on Dask workers (a local cluster on
127.0.0.1) into a resumable Zarr store, then drawn as a stability map. The same study from
the command line is ``rotorbody study SPEC.toml --store STORE``; docs/studies.md has the rest.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from rotorbody import studies

spec = {
    "study": {"analysis": "modes", "condition": "ground", "outputs": ["max_real"]},
    "parameters": {
        "lock_number": 0.0,
        "flap_damping": 0.02,
        "pitch_damping": 0.05,
        "roll_damping": 0.05,
    },
    "axes": {
        "interblade_stiffness": {"start": 0.0, "stop": 1.0, "num": 21},
        "lag_damping": {"start": 0.0, "stop": 0.1, "num": 11},
    },
}
store = Path(tempfile.mkdtemp()) / "map.zarr"
ds = studies.run(spec, store, workers=2, progress=False)
field = studies.field_of(ds, "max_real", keep=("interblade_stiffness", "lag_damping"))
fig, ax = plt.subplots()
limit = float(abs(field).max())
mesh = ax.pcolormesh(
    field.interblade_stiffness, field.lag_damping, field.T, cmap="RdBu_r", vmin=-limit, vmax=limit
)
ax.contour(field.interblade_stiffness, field.lag_damping, field.T, levels=[0.0], colors="k")
fig.colorbar(mesh, label="least stable Re s, per rev")
ax.set_xlabel("interblade stiffness omega_h, per rev")
ax.set_ylabel("lag damping zeta")
print(f"{int((field < 0).sum())} of {field.size} points stable")
