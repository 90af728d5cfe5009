"""The hingeless elastic blade in Exudyn's own beam elements: ANCF cables on a rotating clamp.

The analytic hingeless blade (:mod:`rotorbody.model.blades.elastic_hingeless`) discretised by
Exudyn's 3-D ANCF cable (``ObjectANCFCable``: cubic Hermite position and slope nodes,
``NodePointSlope1``, geometrically exact axial and bending strains), independently of the
analytic assumed modes and of the segment chain of :mod:`rotorbody.multibody.flexible_blade`. The
root node is clamped to the hub at the hinge offset e and turned at Omega_R: its position and slope
follow the rotating root by coordinate constraints with prescribed offsets (generalized-alpha,
index 3, so the prescribed angle is exact at every step; the velocity-level index-2 form lets
the angle drift as (Omega h)^2 / 8 per radian). Centrifugal stiffening comes out of the
cable's nonlinear strain under the centrifugal load: nothing is added for it.

The rotating state is not an equilibrium of the cable's absolute coordinates, so its modes
are not a linearisation: the frequencies are identified from a free response. The cable
starts in its steady centrifugal stretch, is given a small rotating-frame velocity kick of the
first bending shape, and the tip's lag (in-plane, normal to the blade) and flap (out of plane)
deflections in the rotating frame are fitted by ERA (:func:`rotorbody.multibody.simulate.era`); the
exponent with the largest fitted amplitude is the first mode's. ``ObjectANCFCable`` has one
bending stiffness for both directions, so flap and lag are two runs, each with its own EI (in
vacuo at zero pitch the two families do not couple).

Axial motion: EA = 10^6 m Omega^2 R^2 (strain ~1e-6, an inextensible blade) with axial
damping of about 30 % of critical in the first axial mode, which the time steps do not resolve
and which would otherwise feed the lag motion through Coriolis forces. Measured against the
analytic blade (docs/blade-models.md): 8 elements 2e-4, 16 elements 1e-5 (cubic elements,
error ~ h^4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from exudyn.itemInterface import (
    CoordinateConstraint,
    MarkerNodeCoordinate,
    NodePointGround,
    NodePointSlope1,
    ObjectANCFCable,
    SensorNode,
)

from rotorbody.model.params import RotorBodyParameters
from rotorbody.multibody.exudyn_api import exu
from rotorbody.multibody.scales import DEFAULT_SCALES, Scales
from rotorbody.multibody.tree import quiet_settings
from rotorbody.numerics.era import era

_AXIAL_STIFFNESS = 1e6  # EA per m Omega^2 R^2
_AXIAL_DAMPING_RATIO = 0.3
_SPECTRAL_RADIUS = 0.8  # generalized-alpha numerical damping of the unresolved modes
_KICK = 1e-3  # tip velocity of the kick per Omega L


@dataclass(frozen=True)
class CableFrequencies:
    """First rotating flap and lag frequencies of the ANCF blade (per rev) and their
    identified exponents (per rev; Re s ~ 0 in vacuo: a check of the identification)."""

    flap: float
    lag: float
    flap_exponent: complex
    lag_exponent: complex


def _dominant_exponent(signal: np.ndarray, dt: float, order: int = 8) -> complex:
    """ERA exponents of a free response, then the one whose fitted amplitude is largest."""
    exponents = era(signal[:, None], dt, order)
    times = np.arange(signal.size) * dt
    pairs = np.concatenate([exponents, exponents.conj()])
    amplitudes, *_ = np.linalg.lstsq(
        np.exp(np.outer(times, pairs)), signal.astype(complex), rcond=None
    )
    size = exponents.size
    share = np.abs(amplitudes[:size]) + np.abs(amplitudes[size:])
    return complex(exponents[np.argmax(share)])


def _clamp_rotating_root(mbs, root_node: int, e: float, omega: float) -> None:
    """Clamp the cable's root node to the hub turning at omega (rad/s), at radius e (m)."""
    ground = mbs.AddMarker(
        MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0)
    )
    # root displacement (e (cos psi - 1), e sin psi, 0) and slope (cos psi - 1, sin psi, 0)
    prescribed = {
        0: lambda m, t, i, o: e * (math.cos(omega * t) - 1.0),
        1: lambda m, t, i, o: e * math.sin(omega * t),
        3: lambda m, t, i, o: math.cos(omega * t) - 1.0,
        4: lambda m, t, i, o: math.sin(omega * t),
    }
    rates = {
        0: lambda m, t, i, o: -e * omega * math.sin(omega * t),
        1: lambda m, t, i, o: e * omega * math.cos(omega * t),
        3: lambda m, t, i, o: -omega * math.sin(omega * t),
        4: lambda m, t, i, o: omega * math.cos(omega * t),
    }
    for coordinate in range(6):
        root = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=root_node, coordinate=coordinate))
        extra = {}
        if coordinate in prescribed:  # q_root - q_ground = offset(t)
            extra = dict(
                offsetUserFunction=prescribed[coordinate],
                offsetUserFunction_t=rates[coordinate],
            )
        mbs.AddObject(CoordinateConstraint(markerNumbers=[ground, root], **extra))


def _tip_response(
    params: RotorBodyParameters,
    bending_stiffness: float,
    elements: int,
    revolutions: float,
    steps_per_rev: int,
    scales: Scales,
):
    """Simulate the kicked cable; returns the sample step (s), the tip's rotating-frame lag
    and flap deflections (m) and Omega (rad/s)."""
    radius, omega = scales.radius, scales.rotor_speed * params.rotor_speed
    e = params.hinge_offset * radius
    length = radius - e
    mass = scales.flap_inertia / (length**3 / 3.0)  # uniform, I_b = m L^3 / 3
    axial = _AXIAL_STIFFNESS * mass * (scales.rotor_speed * radius) ** 2
    first_axial = math.pi / (2.0 * length) * math.sqrt(axial / mass)
    bending = bending_stiffness * scales.moment * radius
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    d = length / elements
    stretch = mass * omega**2 / axial  # EA u'' = -m Omega^2 (e + s), u(0) = 0, u'(L) = 0
    nodes = []
    for j in range(elements + 1):
        s = j * d
        u = stretch * ((e * length + length**2 / 2.0) * s - e * s**2 / 2.0 - s**3 / 6.0)
        du = 0.0 if j == 0 else stretch * (e * length + length**2 / 2.0 - e * s - s**2 / 2.0)
        kick = _KICK * omega * length
        shape, slope = (s / length) ** 2, 2.0 * s / length**2
        nodes.append(
            mbs.AddNode(
                NodePointSlope1(
                    referenceCoordinates=[e + s, 0.0, 0.0, 1.0, 0.0, 0.0],
                    initialCoordinates=[u, 0.0, 0.0, du, 0.0, 0.0],
                    initialVelocities=[
                        0.0,
                        omega * (e + s + u) + kick * shape,
                        kick * shape,
                        0.0,
                        omega * (1.0 + du) + kick * slope,
                        kick * slope,
                    ],
                )
            )
        )
    for j in range(elements):
        mbs.AddObject(
            ObjectANCFCable(
                nodeNumbers=[nodes[j], nodes[j + 1]],
                length=d,
                massPerLength=mass,
                bendingStiffness=bending,
                axialStiffness=axial,
                axialDamping=2.0 * _AXIAL_DAMPING_RATIO * axial / first_axial,
            )
        )
    _clamp_rotating_root(mbs, nodes[0], e, omega)
    tip = mbs.AddSensor(
        SensorNode(
            nodeNumber=nodes[-1],
            outputVariableType=exu.OutputVariableType.Position,
            storeInternal=True,
        )
    )
    mbs.Assemble()
    period = 2.0 * math.pi / omega
    settings = quiet_settings()
    settings.timeIntegration.endTime = revolutions * period
    settings.timeIntegration.numberOfSteps = int(round(revolutions * steps_per_rev))
    settings.timeIntegration.newton.absoluteTolerance = 1e-8
    settings.timeIntegration.verboseMode = 0
    settings.timeIntegration.generalizedAlpha.spectralRadius = _SPECTRAL_RADIUS
    settings.solution.sensors.writePeriod = period / steps_per_rev
    if not mbs.SolveDynamic(settings, solverType=exu.DynamicSolverType.GeneralizedAlpha):
        raise RuntimeError("Exudyn's dynamic solver failed on the ANCF blade")
    data = mbs.GetSensorStoredData(tip)
    psi = omega * data[:, 0]
    x, y, z = data[:, 1], data[:, 2], data[:, 3]
    lag = -x * np.sin(psi) + y * np.cos(psi)
    return data[1, 0] - data[0, 0], lag, z, omega


def rotating_frequencies(
    params: RotorBodyParameters,
    flap_stiffness: float,
    lag_stiffness: float,
    elements: int = 8,
    revolutions: float = 10.0,
    steps_per_rev: int = 400,
    scales: Scales = DEFAULT_SCALES,
) -> CableFrequencies:
    """First rotating flap and lag frequencies (per rev) of the clamped uniform blade of
    bending stiffnesses EI* = EI / (I_b Omega^2 R) (``flap_stiffness``, ``lag_stiffness``, as
    :func:`rotorbody.model.blades.ritz.calibration` gives them), at the hinge offset and
    rotor speed of ``params``, from ``elements`` ANCF cables over ``revolutions`` of free
    response at ``steps_per_rev`` (module docstring)."""
    for name, value in (("flap_stiffness", flap_stiffness), ("lag_stiffness", lag_stiffness)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name}={value!r}: valid range is > 0")
    if not isinstance(elements, int) or elements < 1:
        raise ValueError(f"elements={elements!r}: valid is an integer >= 1")
    if not isinstance(steps_per_rev, int) or steps_per_rev < 100:
        raise ValueError(f"steps_per_rev={steps_per_rev!r}: valid is an integer >= 100")
    if not revolutions >= 3.0:
        raise ValueError(f"revolutions={revolutions!r}: valid is >= 3 (the identification)")
    stride = max(1, steps_per_rev // 100)  # ERA on ~100 samples per rev
    dt, _, flap, omega = _tip_response(
        params, flap_stiffness, elements, revolutions, steps_per_rev, scales
    )
    flap_s = _dominant_exponent(flap[::stride], stride * dt) / omega
    dt, lag, _, omega = _tip_response(
        params, lag_stiffness, elements, revolutions, steps_per_rev, scales
    )
    lag_s = _dominant_exponent(lag[::stride], stride * dt) / omega
    return CableFrequencies(abs(flap_s.imag), abs(lag_s.imag), flap_s, lag_s)
