"""Cross-model verification: the analytic model against the Exudyn multibody model.

In vacuo, about the steady rotating state: for isotropic rotors (route (a) of the multibody
model) the analytic modes (:func:`rotorbody.analysis.in_vacuo_modes`, MBC of the SymPy-derived
equations) against the multiblade modes of Exudyn's own linearisation
(:func:`rotorbody.multibody.multiblade.multiblade_modes`); for anisotropic rotors (route (b),
:func:`compare_floquet`) the analytic Floquet modes against the multibody model's Floquet
exponents (:mod:`rotorbody.multibody.floquet`).
The multibody modes are labelled by the same rule as the analytic ones (docs/conventions.md,
How a root is named), from their own eigenvectors and energy weights
(:func:`multibody_mode_set`); the comparison pairs exponents one-to-one (:func:`compare_modes`).

Two sets of tolerances (:class:`Tolerances`). :data:`GENEROUS`, the default and the
``rotorbody compare`` command's: frequency within 0.1 % of max(frequency, 1e-3 per rev) (the
floor for real modes), real part within 1e-4 per rev, loads within 3 % of their measure;
wide enough for any parameters a user gives (a stiff element, a large Lock number, a
Floquet analysis at few steps). The tests pass their own, near the agreement the models
reach on their cases (real parts to 1e-9..1e-7 in vacuo, loads to 1e-11 in hover): a
regression that stays inside the generous set is still caught there.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np

from rotorbody.analysis import in_vacuo_modes
from rotorbody.model.blades import get_blade_model
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import BODY_COORDINATES, RotorBodySystem
from rotorbody.multibody.multiblade import multiblade_modes
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.stability import labels as labelling
from rotorbody.stability.modes import labelled_modes

__all__ = ["Comparison", "Tolerances", "comparison"]


@dataclass(frozen=True)
class Tolerances:
    """How close the two models must be for a :class:`Case` to pass.

    Parameters
    ----------
    frequency : float, default 1e-3
        Relative, of max(frequency, 1e-3 per rev).
    real : float, default 1e-4
        Of the real part, per rev.
    load : float or mapping of str to float, default 0.03
        Of the load's measure (its peak-to-peak, or the magnitude of its mean where it is
        steady), one number for every load or one per load name (:data:`LOADS`).

    Examples
    --------
    >>> from rotorbody.compare import Tolerances
    >>> Tolerances(load={"flap_root_moment": 0.05}).for_load("flap_root_moment")
    0.05
    """

    frequency: float = 1e-3
    real: float = 1e-4
    load: float | Mapping[str, float] = 0.03

    def for_load(self, name: str) -> float:
        """The tolerance of one load, as a fraction of its measure.

        Parameters
        ----------
        name : str
            A load (:data:`LOADS`).

        Returns
        -------
        float
            The tolerance.
        """
        return self.load[name] if isinstance(self.load, Mapping) else self.load


GENEROUS = Tolerances()


@dataclass(frozen=True)
class Case:
    """One compared quantity: ``quantity`` ("frequency", "real", or a load measure) of the
    mode or load ``label``, each model's value, their difference and the tolerance."""

    quantity: str
    label: str
    analytic: float
    multibody: float
    difference: float
    tolerance: float
    ok: bool

    def to_dict(self) -> dict:
        return asdict(self)


def multibody_mode_set(
    params: RotorBodyParameters, condition: str, scales: Scales = DEFAULT_SCALES, linearization=None
):
    """The multibody model's modes, labelled like the analytic ones (a ModeSet); in vacuo, or
    about a trim with ``linearization``
    (:func:`rotorbody.multibody.multiblade.multiblade_modes`)."""
    kinds = get_blade_model("rigid").dof_kinds
    coords, labels = labelling.layout(params.n_blades, kinds, BODY_COORDINATES[condition])
    solution = multiblade_modes(params, condition, scales, linearization)
    expected = tuple(c.name if c.kind != "body" else _BODY_SYMBOL[c.family] for c in coords)
    if solution.coordinates != expected:
        raise RuntimeError(
            f"multiblade coordinates differ: multibody {solution.coordinates}, analytic {expected}"
        )
    content = np.array(
        [
            labelling.participation_content(
                labelling.content(
                    solution.shapes[:, j],
                    solution.eigenvalues[j],
                    coords,
                    solution.weights,
                    labels,
                    params.rotor_speed,
                ),
                solution.participation[:, j],
                coords,
                labels,
            )
            for j in range(solution.eigenvalues.size)
        ]
    )
    return labelled_modes(
        params,
        condition,
        coords,
        labels,
        solution.eigenvalues,
        solution.shapes,
        content,
        "multibody",
        solution.weights,
    )


_BODY_SYMBOL = {"pitch": "alpha_p", "roll": "alpha_r", "x": "x_h", "y": "y_h"}


def compare_modes(
    params: RotorBodyParameters,
    condition: str = "ground",
    scales: Scales = DEFAULT_SCALES,
    tolerances: Tolerances = GENEROUS,
) -> list[Case]:
    """Per mode label, frequency and real part of both models (module docstring).

    The labels are the analytic model's. Each multibody exponent is paired with an analytic
    one by the one-to-one assignment of least total distance (scipy's linear_sum_assignment),
    so a label compares the same physical mode even where the labelling rule itself is
    ambiguous (the free body in flight: coupled flap-body modes and a double zero exponent
    whose eigenvectors are arbitrary); where the models disagree, the paired values show it.
    """
    analytic = in_vacuo_modes(params, condition, method="mbc")
    multibody = multibody_mode_set(params, condition, scales)
    return _paired_cases(analytic, multibody, tolerances)


def _paired_cases(analytic, multibody, tolerances: Tolerances) -> list[Case]:
    """Frequency and real part per analytic mode against the paired multibody mode."""
    from scipy.optimize import linear_sum_assignment

    a = np.array([m.eigenvalue for m in analytic.modes])
    b = np.array([m.eigenvalue for m in multibody.modes])
    rows, cols = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    cases: list[Case] = []
    paired = dict(zip(rows.tolist(), cols.tolist(), strict=True))
    for i, mode in enumerate(analytic.modes):
        if i not in paired:  # more analytic than multibody exponents
            cases.append(
                Case(
                    "frequency", mode.label, mode.frequency, float("nan"), float("inf"), 0.0, False
                )
            )
            continue
        match = multibody.modes[paired[i]]
        tolerance = tolerances.frequency * max(mode.frequency, 1e-3)
        difference = match.frequency - mode.frequency
        cases.append(
            Case(
                "frequency",
                mode.label,
                mode.frequency,
                match.frequency,
                difference,
                tolerance,
                abs(difference) <= tolerance,
            )
        )
        difference = match.real - mode.real
        cases.append(
            Case(
                "real",
                mode.label,
                mode.real,
                match.real,
                difference,
                tolerances.real,
                abs(difference) <= tolerances.real,
            )
        )
    if len(b) != len(a):
        cases.append(Case("count", "exponents", len(a), len(b), len(b) - len(a), 0.0, False))
    return cases


def _wrapped(difference: float, rotor_speed: float) -> float:
    """A frequency difference modulo Omega_R, in (-Omega_R / 2, Omega_R / 2]."""
    return float((difference + 0.5 * rotor_speed) % rotor_speed - 0.5 * rotor_speed)


def compare_floquet(
    params: RotorBodyParameters,
    condition: str = "ground",
    steps: int = 64,
    scales: Scales = DEFAULT_SCALES,
    tolerances: Tolerances = GENEROUS,
) -> list[Case]:
    """Route (b), any rotor: per analytic Floquet mode (labelled), its real part and frequency
    against the multibody exponent with the nearest characteristic multiplier (one-to-one
    assignment). Floquet frequencies are defined modulo Omega_R (the multibody exponents are
    principal values), so the frequency difference is taken modulo Omega_R."""

    from rotorbody.multibody.floquet import characteristic_exponents
    from rotorbody.stability.floquet_modes import floquet_modes

    system = RotorBodySystem(params, condition)
    analytic = floquet_modes(system)
    exponents = characteristic_exponents(params, condition, steps, scales)
    return _floquet_cases(analytic, exponents, params.rotor_speed, tolerances)


def _floquet_cases(
    analytic, exponents: np.ndarray, rotor_speed: float, tolerances: Tolerances
) -> list[Case]:
    """Per labelled analytic Floquet mode, the multibody exponent with the nearest multiplier
    (one-to-one assignment): real part, and frequency modulo Omega_R."""
    from scipy.optimize import linear_sum_assignment

    period = 2.0 * np.pi / rotor_speed
    a = np.exp(np.array([m.eigenvalue for m in analytic.modes]) * period)
    b = np.exp(exponents * period)
    rows, cols = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    cases: list[Case] = []
    for i, j in zip(rows, cols, strict=True):
        mode, value = analytic.modes[i], exponents[j]
        difference = float(value.real - mode.real)
        cases.append(
            Case(
                "real",
                mode.label,
                mode.real,
                float(value.real),
                difference,
                tolerances.real,
                abs(difference) <= tolerances.real,
            )
        )
        tolerance = tolerances.frequency * max(mode.frequency, 1e-3)
        wrapped = _wrapped(abs(value.imag) - mode.frequency, rotor_speed)
        mirrored = _wrapped(-abs(value.imag) - mode.frequency, rotor_speed)
        difference = wrapped if abs(wrapped) <= abs(mirrored) else mirrored
        cases.append(
            Case(
                "frequency",
                mode.label,
                mode.frequency,
                mode.frequency + difference,
                difference,
                tolerance,
                abs(difference) <= tolerance,
            )
        )
    return cases


def compare_flight_floquet(
    params: RotorBodyParameters,
    steps: int = 32,
    scales: Scales = DEFAULT_SCALES,
    tolerances: Tolerances = GENEROUS,
    saltation: bool = False,
):
    """Route (b) in forward flight: Floquet modes about the propulsive trim (free body, exact
    ordering, momentum inflow held in the perturbation) in both models. The analytic
    trimmed-state Floquet modes against the multibody model's RK4 transition matrix from
    Exudyn's equations with the shared sectional aerodynamics, linearised along the analytic
    trim's revolution (:class:`rotorbody.multibody.flight.TrajectoryLinearization`), both with
    each section's side of the reverse-flow boundary held; with ``saltation`` both add each
    crossing's saltation matrix, each model its own (:mod:`rotorbody.stability.saltation`,
    :mod:`rotorbody.multibody.saltation`). Returns ``(cases, analytic ModeSet, multibody
    exponents)``."""
    from rotorbody.multibody.floquet import characteristic_exponents
    from rotorbody.multibody.saltation import reverse_flow_jumps
    from rotorbody.stability.aeroelastic_modes import trim_floquet_modes
    from rotorbody.trim.propulsive import propulsive_trim
    from rotorbody.trim.state import system_of

    trim = propulsive_trim(params, "air", ordering="exact", inflow="uniform")
    system = system_of(trim)
    analytic = trim_floquet_modes(
        system, trim, steps=2 * (trim.steps_per_rev or 0), saltation=saltation
    )
    linearization = flight_linearization(trim, scales)
    jumps = reverse_flow_jumps(linearization) if saltation else None
    exponents = characteristic_exponents(params, "air", steps, scales, linearization, jumps)
    return (
        _floquet_cases(analytic, exponents, params.rotor_speed, tolerances),
        analytic,
        exponents,
    )


def flight_linearization(trim, scales: Scales = DEFAULT_SCALES):
    """The multibody tree with the shared sectional aerodynamics about an analytic propulsive
    trim's revolution (free body, momentum inflow held: the trim's uniform inflow and
    controls), for its Floquet analysis
    (:class:`rotorbody.multibody.flight.TrajectoryLinearization`)."""
    from rotorbody.multibody.flight import FlightInputs, TrajectoryLinearization
    from rotorbody.trim.state import trim_flow

    params = trim.params
    lam = trim_flow(trim).uniform_inflow
    c = trim.controls
    inputs = FlightInputs(
        float(c.collective),
        float(c.cos_cyclic),
        float(c.sin_cyclic),
        np.array([params.advance_ratio, 0.0, 0.0]),
        lambda tau, radius, azimuths: np.full((azimuths.size, radius.size), lam),
    )

    def state(tau):
        q, qd, qdd, _ = trim.state_at(tau)
        return q[0], qd[0], qdd[0]

    return TrajectoryLinearization(params, "air", inputs, state, scales=scales)


LOADS = ("flap_root_moment", "lag_root_moment", "interblade_force")


def flight_inputs(trim, gust=None, free_body: bool = False):
    """The multibody rotor's inputs from an analytic periodic trim: the controls, the free
    stream in the shaft frame (for the held body of
    :func:`rotorbody.multibody.flight.simulate_flight`; inertial with ``free_body``, for
    :func:`rotorbody.multibody.flight.simulate_free_flight`) and the trim's inflow (its inflow
    model's), interpolated in time; less a gust's velocity up the shaft
    (:class:`rotorbody.aero.gust.Gust`) where one is given, as the analytic simulation's loads
    see it."""
    from rotorbody.multibody.flight import FlightInputs
    from rotorbody.trim.state import system_of

    p = trim.params
    model = system_of(trim).inflow
    pitch, roll = trim.attitude
    cp, sp, cr, sr = np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    body = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]]) @ np.array(
        [[cp, 0, -sp], [0, 1, 0], [sp, 0, cp]]
    )  # Rx(alpha_r) Ry(-alpha_p)
    free = np.array([p.advance_ratio, 0.0, 0.0])
    if not free_body:
        free = body.T @ free

    def inflow(tau, radius, azimuths):
        states = trim.state_at(tau)[3][0]
        lam = model.at(states, azimuths, trim.uniform_inflow, radius)
        return lam if gust is None else lam - gust.at(tau)

    c = trim.controls
    return FlightInputs(c.collective, c.cos_cyclic, c.sin_cyclic, free, inflow)


def compare_loads(
    params: RotorBodyParameters,
    steps: int = 24,
    multibody_steps: int = 192,
    ordering: str = "exact",
    tolerances: Tolerances = GENEROUS,
):
    """Loads of the trimmed rotor (propulsive trim, flight, exact ordering) in both models:
    root flap and lag moments of blade 1 and the force of element 1 over a revolution.

    The multibody rotor starts from the analytic trim's state at psi = 0 with its controls
    and inflow held (:func:`flight_inputs`) and is marched two revolutions; the second is
    compared at the trim's azimuths. A case per load: its measure in each model (the
    peak-to-peak; the magnitude of the mean where the load is steady, as in hover) and the
    largest difference over azimuth against a fraction of the analytic measure
    (``tolerances.for_load``; 3 % in :data:`GENEROUS`).
    ``ordering``: the analytic trim's (the multibody model is exact; "eps2" shows what the
    paper's ordering changes). Returns ``(cases, analytic RotorLoads, multibody
    FlightResponse)``.
    """
    from rotorbody.loads import root_loads
    from rotorbody.multibody.flight import simulate_flight
    from rotorbody.trim.propulsive import propulsive_trim

    if multibody_steps % steps:
        raise ValueError(f"multibody_steps={multibody_steps} must be a multiple of steps={steps}")
    trim = propulsive_trim(params, "air", steps=steps, ordering=ordering)
    analytic = root_loads(trim)
    nb = params.n_blades
    response = simulate_flight(
        params,
        flight_inputs(trim),
        trim.q[0, : 2 * nb],
        trim.qd[0, : 2 * nb],
        revolutions=2,
        steps_per_rev=multibody_steps,
    )
    stride = multibody_steps // steps
    label = f"mu {params.advance_ratio:g}, omega_h {params.interblade_stiffness:g}"
    cases = []
    for name in LOADS:
        a = getattr(analytic, name)
        b = getattr(response, name)[::stride]
        steady = np.ptp(a) < 0.05 * abs(np.mean(a))
        measure = (lambda x: abs(float(np.mean(x)))) if steady else (lambda x: float(np.ptp(x)))
        difference = float(np.abs(b - a).max())
        tolerance = tolerances.for_load(name) * measure(a)
        cases.append(
            Case(
                name,
                label,
                measure(a),
                measure(b),
                difference,
                float(tolerance),
                bool(difference <= tolerance),
            )
        )
    return cases, analytic, response


def _hover_trim(params: RotorBodyParameters, condition: str, ordering: str = "exact"):
    from rotorbody.aero.aeroelastic_system import aeroelastic_system
    from rotorbody.trim.propulsive import hover_trim

    system = aeroelastic_system(params, condition, ordering=ordering, inflow="uniform")
    return system, hover_trim(system)


def analytic_hover_modes(
    params: RotorBodyParameters, condition: str = "ground", ordering: str = "exact"
):
    """The analytic model's modes about its hover trim (exact ordering by default, the
    momentum inflow held in the perturbation), for :func:`compare_hover_modes`."""
    from rotorbody.stability.aeroelastic_modes import hover_modes

    system, trim = _hover_trim(params, condition, ordering)
    return hover_modes(system, trim)


def multibody_hover_modes(
    params: RotorBodyParameters, condition: str = "ground", scales: Scales = DEFAULT_SCALES
):
    """The Exudyn tree's modes about the analytic hover trim's state, with the same sectional
    aerodynamics, collective and inflow (held), labelled like the analytic ones."""
    from rotorbody.multibody.flight import FlightInputs, linearize_with_aerodynamics

    _, trim = _hover_trim(params, condition)
    lam = trim.uniform_inflow
    inputs = FlightInputs(
        float(trim.controls.collective),
        0.0,
        0.0,
        np.zeros(3),
        lambda tau, radius, azimuths: np.full((azimuths.size, radius.size), lam),
    )
    return multibody_mode_set(
        params,
        condition,
        scales,
        lambda psi: linearize_with_aerodynamics(
            params, condition, inputs, trim.q[0], psi, scales=scales
        ),
    )


def compare_hover_modes(
    params: RotorBodyParameters,
    condition: str = "ground",
    scales: Scales = DEFAULT_SCALES,
    ordering: str = "exact",
    tolerances: Tolerances = GENEROUS,
):
    """Modes about the hover trim with aerodynamics in both models (ground resonance with
    thrust): :func:`analytic_hover_modes` against :func:`multibody_hover_modes`, paired as in
    :func:`compare_modes`; ``ordering`` the analytic side's (the multibody modes are about
    the exact trim). Returns ``(cases, analytic ModeSet, multibody ModeSet)``."""
    analytic = analytic_hover_modes(params, condition, ordering)
    multibody = multibody_hover_modes(params, condition, scales)
    return _paired_cases(analytic, multibody, tolerances), analytic, multibody


@dataclass(frozen=True)
class Comparison:
    """The cases of ``rotorbody compare`` (:func:`comparison`): both models on one case.

    Parameters
    ----------
    parameters : RotorBodyParameters
        The configuration.
    condition : str
        The body's condition.
    route : {"multiblade", "floquet"}
        How the in-vacuo modes were compared: multiblade coordinates for an isotropic rotor,
        Floquet analysis otherwise.
    cases : tuple of Case
        The in-vacuo modes; then the propulsive trim's loads (``with_loads``) or the modes
        about the hover trim with aerodynamics (``with_thrust``), and in forward flight the
        Floquet modes about the propulsive trim (``with_flight_floquet``).
    with_loads, with_thrust : bool
        Which cases with aerodynamics were added.
    tolerances : Tolerances
        What the cases are held to.
    with_flight_floquet : bool
        Whether the forward-flight Floquet modes were added (:func:`compare_flight_floquet`,
        each model with its saltation at the reverse-flow crossings).

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.compare import comparison
    >>> result = comparison(RotorBodyParameters(lock_number=0.0), "clamped")
    >>> result.ok, result.to_dict()["route"]
    (True, 'multiblade')
    """

    parameters: RotorBodyParameters
    condition: str
    route: str
    cases: tuple[Case, ...]
    with_loads: bool
    with_thrust: bool
    tolerances: Tolerances = GENEROUS
    with_flight_floquet: bool = False

    @property
    def ok(self) -> bool:
        """Every case within its tolerance."""
        return all(c.ok for c in self.cases)

    def to_dict(self) -> dict:
        """The ``--json`` document.

        Returns
        -------
        dict
            The parameters, the condition, the route and each case's.
        """
        return {
            "parameters": self.parameters.as_dict(),
            "condition": self.condition,
            "route": self.route,
            "cases": [c.to_dict() for c in self.cases],
        }


def comparison(
    params: RotorBodyParameters,
    condition: str = "ground",
    ordering: str = "exact",
    tolerances: Tolerances = GENEROUS,
) -> Comparison:
    """Both models on one case (``rotorbody compare``).

    The in-vacuo modes (multiblade coordinates where the rotor is isotropic, else Floquet),
    and with aerodynamics the loads of the propulsive trim (condition ``air``) or the modes
    about the hover trim (clamped or ground contact, in hover, isotropic); in forward flight
    (``air``, advance ratio > 0, isotropic) also the Floquet modes about the propulsive trim
    with each model's saltation at the reverse-flow crossings (:func:`compare_flight_floquet`:
    exact ordering and the momentum inflow held, whatever ``ordering``).

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration.
    condition : {"clamped", "ground", "air", "hub"}
        The body's condition.
    ordering : {"exact", "eps2"}
        The analytic equations' ordering ("exact": the multibody model drops nothing).
    tolerances : Tolerances
        What the cases are held to.

    Returns
    -------
    Comparison
        The cases and whether each is within its tolerance.

    Examples
    --------
    An anisotropic rotor is compared by Floquet analysis in both models:

    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.compare import comparison
    >>> params = RotorBodyParameters(lock_number=0.0).with_overrides(["blade[1].lag_frequency=0.4"])
    >>> result = comparison(params, "ground")
    >>> result.route, result.ok
    ('floquet', True)
    """
    from dataclasses import replace

    vacuum = params.replace(lock_number=0.0)  # the mode comparison is in vacuo
    isotropic = params.is_isotropic and (params.n_blades >= 3 or condition == "clamped")
    route = "multiblade" if isotropic else "floquet"
    compare = compare_modes if isotropic else compare_floquet
    cases = list(compare(vacuum, condition, tolerances=tolerances))
    with_loads = condition == "air" and params.lock_number > 0.0
    with_thrust = (
        condition in ("clamped", "ground")
        and params.lock_number > 0.0
        and params.advance_ratio == 0.0
        and isotropic
    )
    if with_loads:  # the loads of the trimmed rotor
        cases += compare_loads(params, ordering=ordering, tolerances=tolerances)[0]
    if with_thrust:  # modes about the hover trim, with aerodynamics
        hover = compare_hover_modes(params, condition, ordering=ordering, tolerances=tolerances)
        cases += [replace(c, label=f"{c.label} (hover trim)") for c in hover[0]]
    in_flight = with_loads and params.advance_ratio > 0.0 and params.is_isotropic
    if in_flight:  # the Floquet modes about the propulsive trim, with the saltation
        flight = compare_flight_floquet(params, tolerances=tolerances, saltation=True)
        cases += [replace(c, label=f"{c.label} (flight Floquet)") for c in flight[0]]
    return Comparison(
        params, condition, route, tuple(cases), with_loads, with_thrust, tolerances, in_flight
    )
