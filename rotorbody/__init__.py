"""rotorbody: aeromechanics of helicopter rotor-body systems with interconnected blades.

The package is laid out by the stages of one analysis, lowest first (docs/ARCHITECTURE.md):

* :mod:`rotorbody.model`: the parameters (the paper's Table 1, nondimensional, per
  docs/conventions.md), the blade models (:mod:`rotorbody.model.blades`), the symbolic
  derivation, its generated code and the assembled structural system;
* :mod:`rotorbody.aero`: the sectional aerodynamics (strip theory), the inflow models
  (:mod:`rotorbody.aero.inflow`) and the aeroelastic system that joins them to the structure;
* :mod:`rotorbody.trim`: the hover and propulsive trims and their result, :class:`Trim`;
* :mod:`rotorbody.stability`: modes by multiblade coordinates and by Floquet analysis, their
  labels, tracking and stability maps;
* :mod:`rotorbody.loads`: the loads of a trimmed state;
* :mod:`rotorbody.dynamics`: the nonlinear equations in time (a disturbed response, with any
  interblade element law);
* :mod:`rotorbody.analysis`: one entry point per analysis (``modes``, ``trim``, ``loads``,
  ``simulate``);
* :mod:`rotorbody.multibody`: the independent Exudyn model (the ``[multibody]`` extra);
* :mod:`rotorbody.compare`, :mod:`rotorbody.report`, :mod:`rotorbody.studies` and
  :mod:`rotorbody.cli`: the cross-model verification, the paper's report, design studies and
  the ``rotorbody`` command (``python -m rotorbody``).

The names below are the notebook's entry points. The trim and the loads are called as
``rb.analysis.trim(...)`` and ``rb.analysis.loads(...)``: ``rb.trim`` and ``rb.loads`` are the
subpackage and the module that compute them, not functions::

    >>> import rotorbody as rb
    >>> modes = rb.modes(rb.RotorBodyParameters(lock_number=0.0))
    >>> modes.labels[:2]
    ('flap collective', 'flap regressive')
    >>> history = rb.simulate(rb.RotorBodyParameters(lock_number=0.0), "ground",
    ...                       rb.Disturbance(lag=0.01), revolutions=1, samples_per_rev=8)
    >>> history.multiblade_names[4]
    'xi_1c'
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rotorbody")
except PackageNotFoundError:  # a source tree that is not installed
    __version__ = "unknown"

from rotorbody import analysis  # noqa: E402
from rotorbody.analysis import in_vacuo_modes, modes, modes_many, simulate  # noqa: E402
from rotorbody.dynamics.simulation import Disturbance  # noqa: E402
from rotorbody.errors import ConvergenceError, ParameterError  # noqa: E402
from rotorbody.model.params import RotorBodyParameters  # noqa: E402
from rotorbody.trim.state import Trim  # noqa: E402

__all__ = [
    "ConvergenceError",
    "Disturbance",
    "ParameterError",
    "RotorBodyParameters",
    "Trim",
    "__version__",
    "analysis",
    "in_vacuo_modes",
    "modes",
    "modes_many",
    "simulate",
]
