"""Where a trim leaves the range of the quasi-steady aerodynamics
(:mod:`rotorbody.aero.strip_theory`).

The sectional model is linear in the angle of attack (no stall), quasi-steady and takes
reverse flow by a sign; it answers for any input, so a trim far outside its range looks as
converged as one inside it. :func:`range_warnings` names what left the range:

* the section angle of attack alpha = theta - atan(U_P / U_T) past ``STALL_ANGLE`` at a
  section that carries load, U_T > ``LOADED_SECTION`` (dynamic pressure above 9 % of the
  tip's: the inflow angle near the root is large but its force negligible; reverse flow
  excluded) (12 deg: the static stall of a NACA 0012 section at rotor
  Reynolds numbers is 12-16 deg, Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed.,
  2006, sec. 7.5; the lower end, since a linear lift slope is already optimistic there);
* the advance ratio past ``ADVANCE_RATIO_LIMIT`` (0.5: beyond it the reverse-flow region and
  the radial flow the strip theory ignores dominate the retreating side, Johnson, *Helicopter
  Theory*, 1980, sec. 5.4; conventional rotors are trimmed up to about 0.4-0.5).
"""

from __future__ import annotations

import math

import numpy as np

from rotorbody.aero.strip_theory import section_velocities
from rotorbody.trim.state import Trim, system_of, trim_section_air

STALL_ANGLE = math.radians(12.0)
"""Static stall of the section, rad (module docstring)."""

LOADED_SECTION = 0.3
"""The tangential velocity U_T (per Omega R) above which a section's angle is checked."""

ADVANCE_RATIO_LIMIT = 0.5
"""The advance ratio up to which the quasi-steady strip theory is used (module docstring)."""


def section_angles(trim: Trim) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Angle of attack at every sample, blade and quadrature point of ``trim``.

    Returns ``(alpha, u_t, psi)``: alpha and U_T of shape (N, Nb, P), rad and per Omega R,
    and each blade's azimuth (N, Nb), rad.
    """
    kinematics, air, theta = trim_section_air(trim)
    psi, axes, velocity = kinematics[0], kinematics[1], kinematics[2]
    u_t, u_p, _ = section_velocities(air - velocity, axes)
    alpha = theta - np.arctan2(u_p, u_t)
    return alpha, u_t, psi


def range_warnings(trim: Trim) -> tuple[str, ...]:
    """One sentence per way ``trim`` leaves the quasi-steady model's range (module
    docstring); empty inside it."""
    found = []
    mu = trim.params.advance_ratio
    if mu > ADVANCE_RATIO_LIMIT:
        found.append(
            f"advance_ratio={mu:g} is beyond {ADVANCE_RATIO_LIMIT:g}, where quasi-steady strip "
            "theory with reverse flow by a sign stops being a model of the retreating side"
        )
    alpha, u_t, psi = section_angles(trim)
    radius = system_of(trim).quadrature.radius
    loaded = u_t > LOADED_SECTION
    if np.any(loaded):
        magnitude = np.where(loaded, np.abs(alpha), 0.0)
        worst = np.unravel_index(np.argmax(magnitude), magnitude.shape)
        if magnitude[worst] > STALL_ANGLE:
            azimuth = math.degrees(psi[worst[0], worst[1]]) % 360.0
            found.append(
                f"the section angle of attack reaches {math.degrees(magnitude[worst]):.1f} deg "
                f"(blade {worst[1] + 1}, r = {radius[worst[2]]:.2f} R, psi = {azimuth:.0f} deg), "
                f"past the {math.degrees(STALL_ANGLE):.0f} deg of static stall that the "
                "linear lift ignores"
            )
    return tuple(found)
