"""Time-domain route (c): simulate the multibody model and identify its modes from the response.

The kinematic tree (:mod:`rotorbody.multibody.tree`) is released from a small perturbation and
marched with Exudyn's implicit trapezoidal rule (``TrapezoidalIndex2``: second-order, no numerical
damping; the hub speed stays exact: docs/multibody.md); its blade angles are transformed to
multiblade coordinates at each step (:func:`rotorbody.multibody.multiblade.transformation` at the
hub azimuth of that step) and the free response is fitted by the eigensystem realization
algorithm (:func:`rotorbody.numerics.era.era`). In multiblade coordinates the isotropic
rotor's response is a sum of exponentials, which ERA fits exactly up to the integrator's
error; the trapezoidal rule
shifts frequencies by O((omega h)^2), so the steps per rev are chosen by a convergence study
(``tests/test_multibody_tree.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from exudyn.itemInterface import SensorNode

from rotorbody.model.params import RotorBodyParameters
from rotorbody.multibody.exudyn_api import exu
from rotorbody.multibody.multiblade import multiblade_names, transformation
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.multibody.tree import build_tree, quiet_settings


@dataclass(frozen=True)
class Response:
    """A simulated free response, the paper's normalisation.

    Attributes
    ----------
    time : ndarray, (N,)
        Nondimensional time Omega t from the release.
    rotating : ndarray, (N, n)
        Shared rotating coordinates (beta_1, xi_1, ..., alpha_p, alpha_r), rad.
    fixed : ndarray, (N, n)
        The same in multiblade coordinates
        (:func:`rotorbody.multibody.multiblade.multiblade_names`).
    names : tuple of str
        Names of the multiblade coordinates.
    """

    time: np.ndarray
    rotating: np.ndarray
    fixed: np.ndarray
    names: tuple[str, ...]


def simulate(
    params: RotorBodyParameters,
    condition: str = "ground",
    revolutions: float = 20.0,
    steps_per_rev: int = 200,
    displacements: np.ndarray | None = None,
    rates: np.ndarray | None = None,
    scales: Scales = DEFAULT_SCALES,
) -> Response:
    """March the tree from the perturbed rotating state (shared coordinates, rad and per rev).

    Raises ``RuntimeError`` when Exudyn's solver fails.
    """
    if not (revolutions > 0 and int(steps_per_rev) == steps_per_rev and steps_per_rev >= 8):
        raise ValueError(
            f"revolutions={revolutions!r}, steps_per_rev={steps_per_rev!r}: valid are > 0 and "
            "an integer >= 8"
        )
    model = build_tree(params, condition, scales, 0.0, rates=rates, displacements=displacements)
    (sensor,) = node_sensors(model, exu.OutputVariableType.Coordinates)
    march(model, revolutions, int(steps_per_rev))
    return response_of(model, sensor)


def response_of(model, sensor: int) -> Response:
    """The :class:`Response` of a marched tree from its sensor of the node's coordinates: the
    shared rotating coordinates and their multiblade ones at each step's hub azimuth."""
    params, scales = model.params, model.scales
    data = np.asarray(model.mbs.GetSensorStoredData(sensor))
    time = data[:, 0] * scales.rotor_speed
    tree = data[:, 1:]
    s = model.to_shared()
    shared = np.linalg.lstsq(s, tree.T, rcond=None)[0].T  # s has orthonormal signed columns
    body = model.shared_names()[2 * params.n_blades :]
    nb = params.n_blades
    hub = tree[:, model.hub]
    fixed = np.array(
        [
            np.linalg.solve(transformation(a, nb, len(body)), q)
            for a, q in zip(hub, shared, strict=True)
        ]
    )
    return Response(time, shared, fixed, multiblade_names(nb, body))


def node_sensors(model, *kinds) -> list[int]:
    """Sensors storing the tree node's coordinates (or their rates, ...) at every step."""
    return [
        model.mbs.AddSensor(
            SensorNode(
                nodeNumber=model.node,
                storeInternal=True,
                writeToFile=False,
                outputVariableType=kind,
            )
        )
        for kind in kinds
    ]


def march(model, revolutions: float, steps_per_rev: int) -> None:
    """Assemble and march a tree model over ``revolutions`` with the implicit trapezoidal rule
    (``TrapezoidalIndex2``), ``steps_per_rev`` steps per revolution, sensors at every step."""
    mbs, params, scales = model.mbs, model.params, model.scales
    mbs.Assemble()
    period = 2.0 * np.pi / (scales.rotor_speed * params.rotor_speed)  # s
    steps = int(round(revolutions * steps_per_rev))
    settings = quiet_settings()
    settings.timeIntegration.endTime = revolutions * period
    settings.timeIntegration.numberOfSteps = steps
    settings.timeIntegration.newton.absoluteTolerance = 1e-8  # an exactly steady rotor: 1e-10 fails
    settings.timeIntegration.verboseMode = 0
    settings.solution.sensors.writePeriod = settings.timeIntegration.endTime / steps
    if not mbs.SolveDynamic(settings, solverType=exu.DynamicSolverType.TrapezoidalIndex2):
        raise RuntimeError("Exudyn's dynamic solver failed on the multibody model")
