"""The dimensional scales of the multibody model, chosen in one place.

Exudyn works in SI units; the shared parameter set is nondimensional (docs/conventions.md:
lengths per R, time per 1/Omega, inertias per I_b, moments per I_b Omega^2). The multibody model is
built at one dimensional realisation of the parameters and its results are converted back
with the same scales, so any choice gives the same nondimensional answers; the defaults are a
medium helicopter (R = 8 m, Omega = 30 rad/s, I_b = 2000 kg m^2, so a uniform blade of about
100 kg).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Scales:
    """Rotor radius R (m), nominal rotor speed Omega (rad/s), blade flap inertia I_b (kg m^2)."""

    radius: float = 8.0
    rotor_speed: float = 30.0
    flap_inertia: float = 2000.0

    def __post_init__(self) -> None:
        for name in ("radius", "rotor_speed", "flap_inertia"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"Scales.{name}={value!r} is invalid: valid range is > 0")

    @property
    def moment(self) -> float:
        """I_b Omega^2 (N m): the moment and the rotational stiffness scale."""
        return self.flap_inertia * self.rotor_speed**2

    @property
    def rotational_damping(self) -> float:
        """I_b Omega (N m s): the rotational damping scale."""
        return self.flap_inertia * self.rotor_speed

    @property
    def mass(self) -> float:
        """I_b / R^2 (kg)."""
        return self.flap_inertia / self.radius**2


DEFAULT_SCALES = Scales()
