"""A gust through the rotor disk: the discrete "1 - cosine" pulse.

The gust is the air's velocity w_g(tau) up the shaft, normal to the disk (per Omega R; for the
body's small attitudes an upward gust), uniform over the disk (a gust long against the rotor's
radius), of the discrete-gust shape of the airworthiness standards (Hoblit, *Gust Loads on
Aircraft: Concepts and Applications*, AIAA, 1988, ch. 4; EASA CS-25.341(a)):

    w_g = (W / 2) (1 - cos(2 pi (tau - tau_0) / T_g))   for tau_0 <= tau <= tau_0 + T_g,

zero outside, with its peak W halfway. Its value and its rate are continuous, its second
derivative jumps at the ends. It is a pulse in the inflow: the air's velocity down through
the disk becomes lambda - w_g at every section, whatever the inflow model
(:meth:`rotorbody.aero.aeroelastic_system.AeroelasticSystem.section_air`), so an upward gust
raises every section's angle of attack by about w_g / U_T. The Peters-He states answer it
through the loads it changes; the mass-flow parameters stay at the trim's, as in the time
simulation without it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotorbody.errors import ParameterError

__all__ = ["Gust"]


@dataclass(frozen=True)
class Gust:
    """A "1 - cosine" gust up the shaft, uniform over the disk (module docstring).

    Parameters
    ----------
    velocity : float
        Its peak W, per Omega R, up the shaft (between -0.1 and 0.1: a tenth of the tip
        speed).
    start : float
        When it begins, in revolutions from the start of the simulation (>= 0).
    duration : float
        How long it lasts, in revolutions (> 0).

    Examples
    --------
    >>> import numpy as np
    >>> from rotorbody.aero.gust import Gust
    >>> gust = Gust(velocity=0.01, start=1.0, duration=0.5)
    >>> np.round(gust.at(2 * np.pi * np.array([0.5, 1.125, 1.25, 2.0])), 6)
    array([0.   , 0.005, 0.01 , 0.   ])
    """

    velocity: float
    start: float = 0.0
    duration: float = 1.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.velocity) and abs(self.velocity) < 0.1):
            raise ParameterError("gust_velocity", self.velocity, "|value| < 0.1 (per Omega R)")
        if not (math.isfinite(self.start) and self.start >= 0.0):
            raise ParameterError("gust_start", self.start, ">= 0 revolutions")
        if not (math.isfinite(self.duration) and 0.0 < self.duration <= 1000.0):
            raise ParameterError("gust_duration", self.duration, "0 < value <= 1000 revolutions")

    def at(self, tau: float | np.ndarray) -> float | np.ndarray:
        """The gust's velocity w_g at the times tau (Omega t), per Omega R, up the shaft.

        Parameters
        ----------
        tau : float or ndarray
            Times, Omega t from the start of the simulation.

        Returns
        -------
        float or ndarray
            w_g, of tau's shape.
        """
        phase = (np.asarray(tau, dtype=float) / (2.0 * math.pi) - self.start) / self.duration
        inside = (phase >= 0.0) & (phase <= 1.0)
        value = np.where(inside, 0.5 * self.velocity * (1.0 - np.cos(2.0 * math.pi * phase)), 0.0)
        return float(value) if np.ndim(value) == 0 else value

    def to_dict(self) -> dict:
        """The gust's fields, for JSON.

        Returns
        -------
        dict
            ``velocity``, ``start``, ``duration``.
        """
        return {"velocity": self.velocity, "start": self.start, "duration": self.duration}
