"""Time simulation of the analytic model: the nonlinear equations marched from a disturbance.

The first-order equations (:func:`rotorbody.dynamics.equations.simulation_equations`) are
marched by an explicit Runge-Kutta pair with error control, SciPy's ``DOP853`` (Hairer, Norsett
& Wanner, *Solving Ordinary Differential Equations I*, 1993, sec. II.10), one revolution at a
time (the progress callback's unit), its dense output sampled at a fixed number of points per
revolution.

What it marches is the analytic model's own equations: the exact ones by default
(``ordering="exact"``: the element law's force as it is, the geometry unordered), or the
paper's eps^2 ones. In vacuo (``lock_number = 0``) from the zero state, in the four
conditions; with aerodynamics from the trim, hover or forward flight, the whole system free
(the loads, the inflow states with the mass flow held at the trim's, the controls held).
The propulsive trim holds the body at its attitude while the rotor settles (its moments
balance on average only), so in forward flight the free body moves off it even undisturbed:
at mu = 0.2 by 3.0e-4 rad in roll and 1.8e-5 in pitch over 3 rev, the blades by 6.2e-5.

**Reverse flow.** In forward flight the inboard sections of the retreating blade meet the air
from their trailing edge, and where U_T changes sign their lead force jumps. Each section's
side of the boundary is held through the pair's steps and switched where its U_T crosses zero,
located on the dense output (:func:`rotorbody.numerics.switching.march_switched`): the march
keeps the pair's order, where the jumps inside its steps cost it most of its steps before
(12 switches a revolution at mu = 0.2 with 8 span points; docs/nonlinear.md).

The disturbance (:class:`Disturbance`) is added to the start: a lag and a flap angle of
one blade, the body's pitch and roll (ground and air), their rates. The history carries the
rotating coordinates and rates, their multiblade coordinates (:mod:`rotorbody.model.mbc`), and
each element's stretch, rate and force (:func:`rotorbody.loads.element_motion`).
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rotorbody.aero.gust import Gust
from rotorbody.dynamics.equations import simulation_equations
from rotorbody.errors import ConvergenceError, ParameterError
from rotorbody.loads import element_law_force, element_motion
from rotorbody.model import mbc
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import CONDITIONS, RotorBodySystem
from rotorbody.numerics.switching import march_switched
from rotorbody.trim.state import Trim

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "Disturbance",
    "TimeHistory",
    "mode_disturbance",
    "simulate",
]


@dataclass(frozen=True)
class Disturbance:
    """The initial state: the zero state plus these angles (rad) and rates (per Omega t: rad per
    rad of rotor azimuth).

    Parameters
    ----------
    blade : int
        The disturbed blade, 1-based.
    lag, flap : float
        Its lead angle and flap angle (the blade model's lag and flap angle weights).
    lag_rate, flap_rate : float
        Their rates.
    body_pitch, body_roll : float
        The body's alpha_p and alpha_r (conditions ground and air).
    coordinates, rates : tuple of float
        Any state: rotating coordinates and rates (the system's layout, n each) added to the
        above (empty: none), as :func:`mode_disturbance` makes them.
    gust_velocity, gust_start, gust_duration : float
        A "1 - cosine" gust up the shaft through the disk (:class:`rotorbody.aero.gust.Gust`,
        with aerodynamics): its peak per Omega R, upward (0: none), when it begins
        and how long it lasts, in revolutions.

    Examples
    --------
    >>> from rotorbody.dynamics.simulation import Disturbance
    >>> Disturbance(lag=0.01).to_dict()["lag"]
    0.01
    >>> Disturbance(gust_velocity=0.005, gust_duration=0.5).gust().at(0.5 * 3.141592653589793)
    0.005
    """

    blade: int = 1
    lag: float = 0.0
    flap: float = 0.0
    lag_rate: float = 0.0
    flap_rate: float = 0.0
    body_pitch: float = 0.0
    body_roll: float = 0.0
    coordinates: tuple[float, ...] = ()
    rates: tuple[float, ...] = ()
    gust_velocity: float = 0.0
    gust_start: float = 0.0
    gust_duration: float = 1.0

    def gust(self) -> Gust | None:
        """The gust of this disturbance.

        Returns
        -------
        Gust or None
            None where ``gust_velocity`` is 0.

        Raises
        ------
        ParameterError
            For a gust field out of its range.
        """
        if self.gust_velocity == 0.0:
            return None
        return Gust(self.gust_velocity, self.gust_start, self.gust_duration)

    def to_dict(self) -> dict:
        """The fields, for JSON.

        Returns
        -------
        dict
            Field name to value.
        """
        return {
            name: list(value) if isinstance(value, tuple) else value
            for name, value in ((n, getattr(self, n)) for n in self.__dataclass_fields__)
        }

    def state(self, system: RotorBodySystem) -> tuple[np.ndarray, np.ndarray]:
        """The disturbed q, q' of ``system`` (n,) each.

        Parameters
        ----------
        system : RotorBodySystem
            The structure whose coordinates they are.

        Returns
        -------
        q, qd : ndarray
            Coordinates and rates.
        """
        nb, nd = system.n_blades, system.blade_dofs
        if isinstance(self.blade, bool) or self.blade not in range(1, nb + 1):
            raise ParameterError("blade", self.blade, f"an integer 1 <= blade <= Nb = {nb}")
        for name in ("lag", "flap", "lag_rate", "flap_rate", "body_pitch", "body_roll"):
            value = getattr(self, name)
            if not math.isfinite(value) or abs(value) >= 1.0:
                raise ParameterError(name, value, "|value| < 1 rad (or rad per Omega t)")
        params = system.params.blade(self.blade)
        lag = system.model.lag_angle_weights(params)
        flap = system.model.flap_angle_weights(params)
        q, qd = np.zeros(system.n_dofs), np.zeros(system.n_dofs)
        rows = slice((self.blade - 1) * nd, self.blade * nd)
        q[rows] = self.lag * lag / (lag @ lag) + self.flap * flap / (flap @ flap)
        qd[rows] = self.lag_rate * lag / (lag @ lag) + self.flap_rate * flap / (flap @ flap)
        for name in ("coordinates", "rates"):
            given = np.asarray(getattr(self, name), dtype=float)
            if given.size and (given.shape != (system.n_dofs,) or not np.all(np.isfinite(given))):
                raise ParameterError(
                    name, f"{given.size} values", f"{system.n_dofs} finite values (or none)"
                )
            if given.size:
                (q if name == "coordinates" else qd)[:] += given
        body = {"alpha_p": self.body_pitch, "alpha_r": self.body_roll}
        for name, value in body.items():
            if name in system.body_names:
                q[nb * nd + system.body_names.index(name)] += value
            elif value != 0.0:
                raise ParameterError(
                    "body_" + ("pitch" if name == "alpha_p" else "roll"),
                    value,
                    f"0: the condition {system.condition!r} has no body angle {name}",
                )
        return q, qd


@dataclass(frozen=True)
class TimeHistory:
    """A simulated response of the analytic model (the paper's normalisation).

    Parameters
    ----------
    time : ndarray, (N,)
        Revolutions from the release (tau = Omega t = 2 pi time).
    q, qd : ndarray, (N, n)
        Rotating coordinates (blade-major, then the body: ``coordinate_names``) and their rates
        per Omega t.
    multiblade : ndarray, (N, n)
        The same coordinates in multiblade coordinates (``multiblade_names``).
    stretch, element_rate, element_force : ndarray, (N, elements)
        Each element's L - L0 (per R), L' (per Omega R) and axial force (tension > 0, per
        I_b Omega^2 / R).
    coordinate_names, multiblade_names : tuple of str
        The columns' names (``xi_1``; ``xi_1c``).
    inflow_states : ndarray, (N, S)
        The inflow model's states (none in vacuo), per Omega R.
    settings : dict
        What made it: the parameters, condition, ordering, disturbance, tolerances.

    Examples
    --------
    >>> from rotorbody.dynamics.simulation import simulate
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> p = RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.3)
    >>> history = simulate(p, revolutions=1, samples_per_rev=8)
    >>> history["xi_1"].shape, history.to_xarray()["stretch"].attrs["units"]
    ((9,), 'R')
    """

    time: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    multiblade: np.ndarray
    stretch: np.ndarray
    element_rate: np.ndarray
    element_force: np.ndarray
    coordinate_names: tuple[str, ...]
    multiblade_names: tuple[str, ...]
    inflow_states: np.ndarray
    settings: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        """A coordinate's history by name: rotating (``xi_1``) or multiblade (``xi_1c``)."""
        if name in self.coordinate_names:
            return self.q[:, self.coordinate_names.index(name)]
        if name in self.multiblade_names:
            return self.multiblade[:, self.multiblade_names.index(name)]
        raise KeyError(
            f"{name!r} is no coordinate: valid are "
            f"{', '.join(self.coordinate_names + self.multiblade_names)}"
        )

    def to_dict(self) -> dict:
        """The histories as plain lists, with the settings.

        Returns
        -------
        dict
            JSON types: the arrays as nested lists, the names and the settings.
        """
        return {
            "time": self.time.tolist(),
            "q": self.q.tolist(),
            "qd": self.qd.tolist(),
            "multiblade": self.multiblade.tolist(),
            "stretch": self.stretch.tolist(),
            "element_rate": self.element_rate.tolist(),
            "element_force": self.element_force.tolist(),
            "coordinate_names": list(self.coordinate_names),
            "multiblade_names": list(self.multiblade_names),
            "inflow_states": self.inflow_states.tolist(),
            "settings": self.settings,
        }

    def to_xarray(self) -> xr.Dataset:
        """The histories as a dataset with units (needs xarray: the ``[report]`` extra).

        Returns
        -------
        xarray.Dataset
            ``q``, ``qd``, ``multiblade``, ``stretch``, ``element_rate``, ``element_force``
            over ``time`` (rev); the settings as a JSON attribute.
        """
        import json

        import xarray as xr

        element = np.arange(1, self.stretch.shape[1] + 1)
        coords = {
            "time": ("time", self.time, {"units": "rev", "long_name": "time Omega t / (2 pi)"}),
            "coordinate": ("coordinate", list(self.coordinate_names)),
            "multiblade_coordinate": ("multiblade_coordinate", list(self.multiblade_names)),
            "element": ("element", element, {"long_name": "element k joins blades k, k + 1"}),
        }
        angle = "rad (angles); R (the hub's translations x_h, y_h)"
        rate = "rad per Omega t (angles); Omega R (the hub's translations)"
        data = {
            "q": (("time", "coordinate"), self.q, {"units": angle, "long_name": "rotating"}),
            "qd": (("time", "coordinate"), self.qd, {"units": rate}),
            "multiblade": (("time", "multiblade_coordinate"), self.multiblade, {"units": angle}),
            "stretch": (("time", "element"), self.stretch, {"units": "R", "long_name": "L - L0"}),
            "element_rate": (("time", "element"), self.element_rate, {"units": "Omega R"}),
            "element_force": (
                ("time", "element"),
                self.element_force,
                {"units": "I_b Omega^2 / R", "long_name": "axial force, tension > 0"},
            ),
        }
        if self.inflow_states.shape[1]:  # none in vacuo (NetCDF 3 has no empty dimensions)
            data["inflow_states"] = (
                ("time", "inflow_state"),
                self.inflow_states,
                {"units": "Omega R", "long_name": "the inflow model's states"},
            )
        attrs = {"settings": json.dumps(self.settings)}
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def to_netcdf(self, path: str | os.PathLike) -> None:
        """Write :meth:`to_xarray` to ``path`` (NetCDF 3 through SciPy), atomically: into a
        temporary file beside it, then renamed over it.

        Parameters
        ----------
        path : str or PathLike
            The file.
        """
        target = Path(path)
        handle, temporary = tempfile.mkstemp(dir=target.parent, suffix=".nc.tmp")
        os.close(handle)
        try:
            self.to_xarray().to_netcdf(temporary, engine="scipy")
            os.replace(temporary, target)
        finally:
            if os.path.exists(temporary):
                os.unlink(temporary)


def _checked(revolutions, samples_per_rev, rtol, atol) -> None:
    if isinstance(revolutions, bool) or not (
        isinstance(revolutions, int | float) and 0 < revolutions <= 10_000
    ):
        raise ParameterError("revolutions", revolutions, "0 < revolutions <= 10000")
    if isinstance(samples_per_rev, bool) or samples_per_rev not in range(4, 10_001):
        raise ParameterError("samples_per_rev", samples_per_rev, "an integer 4 ... 10000")
    if not (isinstance(rtol, float | int) and 1e-13 <= rtol <= 1e-3):
        raise ParameterError("rtol", rtol, "1e-13 <= rtol <= 1e-3")
    if not (isinstance(atol, float | int) and 0 < atol <= 1e-3):
        raise ParameterError("atol", atol, "0 < atol <= 1e-3")


def simulate(
    params: RotorBodyParameters,
    condition: str = "ground",
    disturbance: Disturbance | None = None,
    revolutions: float = 20.0,
    ordering: str = "exact",
    samples_per_rev: int = 64,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    progress: Callable[[float], None] | None = None,
    trim: Trim | None = None,
) -> TimeHistory:
    """March the analytic model's nonlinear equations from a disturbed zero state or trim.

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration; the element law is ``params.element_model``. With aerodynamics
        (``lock_number > 0``) the ``trim`` to start from is needed.
    condition : {"ground", "air", "clamped", "hub"}
    disturbance : Disturbance, optional
        The initial angles and rates added to the start. Default: blade 1 lagged by 0.01 rad.
    revolutions : float
        How long, in revolutions.
    ordering : {"exact", "eps2"}
        The equations marched (module docstring).
    samples_per_rev : int
        Output points per revolution (the integrator's steps are its own).
    rtol, atol : float
        DOP853's tolerances on the state (rad, rad per Omega t).
    progress : callable, optional
        Called with the fraction done after each revolution.
    trim : Trim, optional
        With aerodynamics, the trimmed state at tau = 0 to start from (a hover or a
        propulsive trim of the same parameters, condition and ordering,
        :func:`rotorbody.analysis.trim`); its controls and mass flow are held.

    Returns
    -------
    TimeHistory

    Raises
    ------
    ParameterError
        For a bad argument, with its valid range.
    ConvergenceError
        Where the integrator stops (its message, the time reached, what to change).

    Examples
    --------
    >>> from rotorbody.dynamics.simulation import Disturbance, simulate
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> p = RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.3)
    >>> history = simulate(p, "ground", Disturbance(lag=0.01), revolutions=1, samples_per_rev=8)
    >>> history.q.shape, history.multiblade_names[:3]
    ((9, 8), ('beta_0', 'beta_1c', 'beta_1s'))
    """
    if condition not in CONDITIONS:
        raise ParameterError("condition", condition, ", ".join(CONDITIONS))
    if ordering not in ("exact", "eps2"):
        raise ParameterError("ordering", ordering, "exact, eps2")
    _checked(revolutions, samples_per_rev, rtol, atol)
    disturbance = disturbance or Disturbance(lag=0.01)
    equations = simulation_equations(params, condition, ordering, trim, disturbance.gust())
    system = equations.system
    q0, qd0 = disturbance.state(system.structure)
    x0 = equations.start.copy()
    n = system.n_dofs
    x0[:n] += q0
    x0[n : 2 * n] += qd0
    times, states, switches = _march(
        equations.rhs, equations.surfaces, x0, revolutions, samples_per_rev, (rtol, atol), progress
    )
    settings = {
        "parameters": params.as_dict(),
        "condition": condition,
        "ordering": ordering,
        "disturbance": disturbance.to_dict(),
        "revolutions": float(revolutions),
        "samples_per_rev": int(samples_per_rev),
        "rtol": float(rtol),
        "atol": float(atol),
        "integrator": "DOP853",
        "reverse_flow_switches": int(switches),
        "start": "zero state" if trim is None else "trim",
    }
    if trim is not None:
        settings["trim"] = trim.settings.to_dict()
    return _history(system, times, states, settings)


def mode_disturbance(
    system: RotorBodySystem, shape: np.ndarray, eigenvalue: complex, scale: float
) -> Disturbance:
    """The disturbance that starts a mode: ``Re(scale shape e^(s tau))`` at tau = 0, from its
    multiblade eigenvector (:attr:`rotorbody.stability.modes.Mode.shape`), in rotating
    coordinates and rates (q = T(psi) y, q' = T y' + Omega_R T_psi y).

    Parameters
    ----------
    system : RotorBodySystem
        The structure whose coordinates they are.
    shape : ndarray, (n,)
        The mode's eigenvector in multiblade coordinates (complex).
    eigenvalue : complex
        Its exponent s, per Omega t.
    scale : float
        The factor on the eigenvector.

    Returns
    -------
    Disturbance
        With ``coordinates`` and ``rates``.

    Examples
    --------
    >>> import rotorbody as rb
    >>> from rotorbody.dynamics.simulation import mode_disturbance
    >>> from rotorbody.model.system import RotorBodySystem
    >>> p = rb.RotorBodyParameters(lock_number=0.0, interblade_stiffness=0.3)
    >>> mode = rb.modes(p, "ground")["lag regressive"]
    >>> len(mode_disturbance(RotorBodySystem(p), mode.shape, mode.eigenvalue, 1e-3).rates)
    8
    """
    psi = system.azimuths(np.zeros(1))
    kinds, body = system.model.dof_kinds, system.body_dofs
    t, t_psi = (mbc.transformation(psi, kinds, body, order)[0] for order in (0, 1))
    y = scale * np.asarray(shape, dtype=complex)
    q = (t @ y).real
    qd = (t @ (eigenvalue * y) + system.params.rotor_speed * (t_psi @ y)).real
    return Disturbance(coordinates=tuple(map(float, q)), rates=tuple(map(float, qd)))


def _history(system, times, states, settings) -> TimeHistory:
    """The :class:`TimeHistory` of the marched states (N, 2n [+ S])."""
    structure = system.structure
    n = structure.n_dofs
    q, qd = states[:, :n], states[:, n : 2 * n]
    tau = 2.0 * math.pi * times
    psi = structure.azimuths(tau)  # (N, Nb)
    inverse = mbc.inverse_transformation(psi, structure.model.dof_kinds, structure.body_dofs)
    stretch, element_rate = element_motion(system, tau, q, qd)
    names = tuple(
        f"{dof}_{k + 1}" for k in range(structure.n_blades) for dof in structure.model.dof_names
    ) + tuple(structure.body_names)
    fixed = mbc.coordinates(structure.n_blades, structure.model.dof_kinds, structure.body_names)
    return TimeHistory(
        times,
        q,
        qd,
        np.einsum("tij,tj->ti", inverse, q),
        stretch,
        element_rate,
        element_law_force(system, stretch, element_rate),
        names,
        tuple(c.name for c in fixed),
        states[:, 2 * n :],
        settings,
    )


def _march(rhs, surfaces, x0, revolutions, samples_per_rev, tolerances, progress):
    """DOP853 one revolution at a time, sampled on the grid ``k / samples_per_rev`` rev, each
    section's reverse-flow side held through the steps and switched where its U_T crosses
    zero (:func:`rotorbody.numerics.switching.march_switched`), each revolution begun with
    the last full step of the one before. Returns the grid, the states and the number of
    switches."""
    rtol, atol = tolerances
    total = int(math.ceil(revolutions * samples_per_rev - 1e-9))
    grid = np.arange(total + 1) / samples_per_rev
    grid[-1] = revolutions
    out = np.empty((grid.size, x0.size))
    out[0] = x0
    x, start, done, mode, switches = np.array(x0, dtype=float), 0.0, 1, None, 0
    step = None  # the pair's last full step, carried into the next revolution
    while start < revolutions:
        end = min(start + 1.0, revolutions)
        wanted = grid[(grid > start) & (grid <= end + 1e-12)]
        run = march_switched(
            rhs,
            surfaces,
            (2 * math.pi * start, 2 * math.pi * end),
            x,
            2 * math.pi * wanted,
            rtol,
            atol,
            mode,
            first_step=step,
        )
        if not run.success or not np.all(np.isfinite(run.y)):
            advice = "" if run.halted else f"; loosen rtol (now {rtol:g}) or reduce the disturbance"
            raise ConvergenceError(
                f"the time simulation stopped at {run.reached / (2 * math.pi):.4g} rev: "
                f"{run.message}{advice}"
            )
        out[done : done + wanted.size] = run.y.T
        done += wanted.size
        x, start, mode, switches = run.end, end, run.mode, switches + run.switches
        step = run.step
        if progress is not None:
            progress(min(1.0, start / revolutions))
    return grid, out, switches
