"""Published configurations, and the one place where dimensional inputs become nondimensional.

:func:`from_dimensional` converts a rotor given in SI units (blade mass properties about the
hinge, root lag spring and damper, translating-hub masses, springs and dampers) to
:class:`~rotorbody.model.params.RotorBodyParameters` in the normalisation of docs/conventions.md:
lengths per R, time per nominal Omega, inertias per I_b::

    e* = e / R,   M_b* = m_b R^2 / I_b,   S* = S_b R / I_b
    omega_xi0 = sqrt(K_xi / (I_b Omega^2) + e* S*)          (docs/conventions.md, Blade, inverted)
    lag_damper = C_xi / (I_b Omega)
    hub_mass = M R^2 / I_b,   hub_frequency = sqrt(K / M) / Omega,
    hub_damping = C / (2 sqrt(K M))                          (on the hub mass alone)

Hub masses are the effective hub (airframe) masses **without the blades**: the model adds the
blades' own mass, so the translating inertia is M + Nb m_b (Coleman & Feingold, NACA Report
1351, write the hub equations with the blade masses separate; we read Hammond's M_x, M_y the
same way). Where the source has no flap degree of freedom the flap hinge is articulated
(omega_beta0 = sqrt(1 + e* S*)); in vacuo flap does not couple with in-plane hub motion about the
zero state, so it only adds uncoupled flap modes.

Presets
-------
``hammond1974``
    C. E. Hammond, "An application of Floquet theory to prediction of mechanical instability",
    JAHS 19(4), 1974: Nb = 4, m_b = 94.9 kg, S_b = 289.1 kg m, I_b = 1084.7 kg m^2,
    e = 0.3048 m, lag spring 0, lag damper 4067.5 N m s/rad, hub M_x = 8026.6 kg,
    M_y = 3283.6 kg, K_x = K_y = 1 240 481.8 N/m, C_x = 51 078.7 N s/m, C_y = C_x / 2. The source
    values need no radius or rotor speed; we take R = e + 3 I_b / (2 S_b) (the uniform blade with
    these S_b and I_b, 5.93 m) and a nominal Omega of 1 rad/s, so ``rotor_speed`` is the rotor
    speed in rad/s and every frequency "per rev" is in rad/s.
"""

from __future__ import annotations

import math
from typing import Any

from rotorbody.model.params import ParameterError, RotorBodyParameters

__all__ = ["from_dimensional", "hammond1974", "preset"]


def from_dimensional(
    *,
    n_blades: int,
    radius: float,
    nominal_rotor_speed: float,
    blade_mass: float,
    blade_first_moment: float,
    blade_inertia: float,
    hinge_offset: float,
    lag_spring: float,
    lag_damper: float,
    hub_mass_x: float,
    hub_mass_y: float,
    hub_stiffness_x: float,
    hub_stiffness_y: float,
    hub_damping_x: float,
    hub_damping_y: float,
    **nondimensional: Any,
) -> RotorBodyParameters:
    """Nondimensional parameters of a rotor on a translating hub given in SI units.

    The conversion is the module's (lengths per R, time per nominal Omega, inertias per I_b).

    Parameters
    ----------
    n_blades : int
        Nb.
    radius : float
        R, m: the length unit.
    nominal_rotor_speed : float
        Omega, rad/s: the time unit (``rotor_speed`` is then a fraction of it).
    blade_mass, blade_first_moment, blade_inertia : float
        m_b (kg), S_b (kg m) and I_b (kg m^2) about the hinge.
    hinge_offset : float
        e, m.
    lag_spring, lag_damper : float
        Root lag spring K_xi (N m/rad) and damper C_xi (N m s/rad).
    hub_mass_x, hub_mass_y : float
        Effective hub masses without the blades, kg.
    hub_stiffness_x, hub_stiffness_y, hub_damping_x, hub_damping_y : float
        Hub springs (N/m) and dampers (N s/m).
    **nondimensional
        Further :class:`RotorBodyParameters` fields, already nondimensional.

    Returns
    -------
    RotorBodyParameters
        The nondimensional parameters (a ParameterError names an SI input out of range).

    Examples
    --------
    Hammond's rotor (:data:`HAMMOND_1974`) at a 6 m radius:

    >>> from rotorbody.model.presets import HAMMOND_1974, from_dimensional
    >>> params = from_dimensional(radius=6.0, nominal_rotor_speed=1.0, **HAMMOND_1974)
    >>> round(params.hinge_offset, 4)
    0.0508
    """
    _require_si(locals())
    r, omega, inertia = radius, nominal_rotor_speed, blade_inertia
    e = hinge_offset / r
    first_moment = blade_first_moment * r / inertia
    centrifugal = e * first_moment
    return RotorBodyParameters(
        n_blades=n_blades,
        hinge_offset=e,
        blade_mass=blade_mass * r**2 / inertia,
        blade_first_moment=first_moment,
        flap_frequency=nondimensional.pop("flap_frequency", math.sqrt(1.0 + centrifugal)),
        lag_frequency=math.sqrt(lag_spring / (inertia * omega**2) + centrifugal),
        lag_damping=0.0,
        lag_damper=lag_damper / (inertia * omega),
        hub_mass_x=hub_mass_x * r**2 / inertia,
        hub_mass_y=hub_mass_y * r**2 / inertia,
        hub_frequency_x=math.sqrt(hub_stiffness_x / hub_mass_x) / omega,
        hub_frequency_y=math.sqrt(hub_stiffness_y / hub_mass_y) / omega,
        hub_damping_x=hub_damping_x / (2.0 * math.sqrt(hub_stiffness_x * hub_mass_x)),
        hub_damping_y=hub_damping_y / (2.0 * math.sqrt(hub_stiffness_y * hub_mass_y)),
        **{"lock_number": 0.0, **nondimensional},
    )


_POSITIVE_SI = (
    "radius",
    "nominal_rotor_speed",
    "blade_mass",
    "blade_first_moment",
    "blade_inertia",
    "hub_mass_x",
    "hub_mass_y",
    "hub_stiffness_x",
    "hub_stiffness_y",
)
_NON_NEGATIVE_SI = ("hinge_offset", "lag_spring", "lag_damper", "hub_damping_x", "hub_damping_y")


def _require_si(values: dict[str, Any]) -> None:
    """ParameterError naming the first SI quantity that is not finite and > 0 (or >= 0)."""
    for name in _POSITIVE_SI:
        if not (math.isfinite(values[name]) and values[name] > 0):
            raise ParameterError(name, values[name], "finite and > 0 (SI units)")
    for name in _NON_NEGATIVE_SI:
        if not (math.isfinite(values[name]) and values[name] >= 0):
            raise ParameterError(name, values[name], "finite and >= 0 (SI units)")


HAMMOND_1974 = {
    "n_blades": 4,
    "blade_mass": 94.9,
    "blade_first_moment": 289.1,
    "blade_inertia": 1084.7,
    "hinge_offset": 0.3048,
    "lag_spring": 0.0,
    "lag_damper": 4067.5,
    "hub_mass_x": 8026.6,
    "hub_mass_y": 3283.6,
    "hub_stiffness_x": 1240481.8,
    "hub_stiffness_y": 1240481.8,
    "hub_damping_x": 51078.7,
    "hub_damping_y": 51078.7 / 2.0,
}
"""Hammond (1974), SI units, as quoted in the module docstring."""


def hammond1974(**nondimensional: Any) -> RotorBodyParameters:
    """Hammond's four-bladed articulated rotor on a translating hub (nominal Omega 1 rad/s).

    Hammond (1974), JAHS 19(4), in SI units (:data:`HAMMOND_1974`), converted by
    :func:`from_dimensional` with R = e + 3 I_b / (2 S_b) and a nominal Omega of 1 rad/s, so that
    ``rotor_speed`` is in rad/s.

    Parameters
    ----------
    **nondimensional
        Further :class:`~rotorbody.model.params.RotorBodyParameters` fields, nondimensional
        (``rotor_speed=1.2``).

    Returns
    -------
    RotorBodyParameters
        The nondimensional parameters, in vacuo (``lock_number`` 0).

    Examples
    --------
    >>> from rotorbody.model.presets import hammond1974
    >>> params = hammond1974(rotor_speed=1.2)
    >>> params.rotor_speed, params.lock_number
    (1.2, 0.0)
    """
    d: dict[str, Any] = dict(HAMMOND_1974)
    radius = d["hinge_offset"] + 1.5 * d["blade_inertia"] / d["blade_first_moment"]
    return from_dimensional(radius=radius, nominal_rotor_speed=1.0, **d, **nondimensional)


PRESETS = {"hammond1974": hammond1974}
"""Preset name -> function returning its parameters (keyword overrides, nondimensional)."""


def preset(name: str) -> RotorBodyParameters:
    """The parameters of a named preset.

    Parameters
    ----------
    name : str
        A key of :data:`PRESETS` (``"hammond1974"``).

    Returns
    -------
    RotorBodyParameters
        The preset's nondimensional parameters.

    Raises
    ------
    ValueError
        For an unknown name, naming the valid ones.

    Examples
    --------
    >>> from rotorbody.model.presets import preset
    >>> params = preset("hammond1974")
    >>> params.n_blades, round(params.hinge_offset, 4)
    (4, 0.0514)
    """
    try:
        return PRESETS[name]()
    except KeyError:
        raise ValueError(f"preset={name!r} is unknown: valid are {', '.join(PRESETS)}") from None
