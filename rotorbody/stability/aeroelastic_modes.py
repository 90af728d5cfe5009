"""Modes of the rotor-body system with aerodynamics and inflow about its hover trim (MBC).

In hover every blade sits at the same constant angles in its rotating frame, so for an
isotropic rotor (Nb >= 3) the perturbation equations in multiblade coordinates are
time-invariant (checked at a second azimuth, as in :mod:`rotorbody.stability.modes`). With the
rotating-to-fixed transformation q = T(psi) y of the blade coordinates (the Peters-He states
are fixed-frame already) the first-order system for (y, y', s) is::

    y''  = -Mt^-1 (Kt y + Ct y' + Gt s),   Mt = T^-1 M T, Ct = T^-1 (2 M T' + C T),
                                            Kt = T^-1 (M T'' + C T' + K T), Gt = T^-1 G
    s'   = -M_in^-1 (R_q T y + R_q' (T' y + T y') + R_s s)

with M, C, K the structural matrices less the aerodynamic derivatives and G the inflow's
coupling (:func:`rotorbody.stability.perturbation.linearize`). Labels as in vacuo, plus
``inflow`` for modes dominated by the inflow states.
"""

from __future__ import annotations

import math

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.model import mbc
from rotorbody.numerics.periodic import TrigonometricInterpolant
from rotorbody.stability.floquet_modes import periodic_modes
from rotorbody.stability.modes import ModeSet, PeriodicSystemError, state_matrix_modes
from rotorbody.stability.perturbation import linearize, state_matrix
from rotorbody.stability.saltation import reverse_flow_jumps
from rotorbody.trim.marching import stable_steps
from rotorbody.trim.propulsive import hover_trim
from rotorbody.trim.state import Trim


def _fixed_frame_system(system: AeroelasticSystem, trim: Trim, tau: np.ndarray):
    s = system.structure
    n, ns = s.n_dofs, system.n_inflow
    lin, coupling, inflow_rows = linearize(system, trim, tau)
    transform = mbc.SecondOrderTransform.at(
        s.azimuths(tau), s.model.dof_kinds, s.body_dofs, s.params.rotor_speed
    )
    mt, ct, kt = transform.matrices(lin.mass, lin.damping, lin.stiffness)
    gt = transform.inverse @ coupling
    size = 2 * n + ns
    a = np.zeros((tau.size, size, size))
    a[:, :n, n : 2 * n] = np.eye(n)
    a[:, n : 2 * n, :] = -np.linalg.solve(mt, np.concatenate([kt, ct, gt], axis=-1))
    if ns:
        r_q, r_qd, r_s = (
            inflow_rows[..., :n],
            inflow_rows[..., n : 2 * n],
            inflow_rows[..., 2 * n :],
        )
        t0, t1 = transform.t0, transform.t1
        rows = np.concatenate([r_q @ t0 + r_qd @ t1, r_qd @ t0, r_s], axis=-1)
        a[:, 2 * n :, :] = -np.linalg.solve(system.inflow_mass(), rows)
    return a, transform.energy_weights(lin.mass)


def hover_modes(system: AeroelasticSystem, trim: Trim | None = None) -> ModeSet:
    """Labelled modes about the hover trim (computed if not given), per rev."""
    s = system.structure
    if trim is None:
        trim = hover_trim(system)
    probe = mbc.PROBE_AZIMUTH / s.params.rotor_speed
    a, energy = _fixed_frame_system(system, trim, np.array([0.0, probe]))
    drift = np.abs(a[0] - a[1]).max()
    if drift > 1e-8 * max(np.abs(a[0]).max(), 1.0):
        raise PeriodicSystemError(
            f"the multiblade equations about the trim vary with azimuth (change {drift:.3g}): "
            "hover modes need an isotropic rotor with n_blades >= 3 (valid), else Floquet"
        )
    weights = np.diag(system.inflow_mass())
    return state_matrix_modes(s, a[0], energy[0], weights, system.inflow.state_labels())


def trim_floquet_modes(
    system: AeroelasticSystem,
    trim: Trim | None = None,
    steps: int | None = None,
    saltation: bool = True,
) -> ModeSet:
    """Floquet modes about a trim: the hover trim (computed if None) or a periodic
    forward-flight trim (:func:`rotorbody.trim.propulsive.propulsive_trim`), any inflow
    truncation.

    In forward flight each crossing of the reverse-flow boundary on the trim's revolution
    adds its saltation matrix to the transition matrix (:mod:`rotorbody.stability.saltation`);
    ``saltation=False`` leaves them out, the linearisation with each section's side held
    (the multibody model's, :func:`rotorbody.compare.compare_flight_floquet`)."""
    s = system.structure
    if trim is None:
        trim = hover_trim(system)
    smooth = not trim.periodic or s.params.advance_ratio == 0.0  # no reverse flow
    if steps is None and not smooth:
        # Reverse flow makes A(tau) only piecewise smooth in forward flight, so the sixth-order
        # step doubling would not reach 1e-10; and the trim is known at its own azimuth steps
        # only (interpolated between them). The steps that hold a crossing are split there
        # (with its saltation), so half as many Magnus steps as the trim has samples (1.5
        # evaluations of A per sample) integrate the pieces: at mu = 0.2 the exponents with
        # 12 steps are within 1.7e-6 of 192's, and the lag regressive damping within 0.04 %
        # of a 192-step trim's (the trim's own first-order error). A stiff blade model keeps
        # half its RK4-stable steps, even where its trim marched fewer by the exponential
        # step: with 12 Magnus steps the elastic-hinged exponents at mu = 0.2 move by 1e-3,
        # with 32 by 3e-5 (as the RK4 trim's, 2e-5).
        steps = max((trim.steps_per_rev or 0) // 2, stable_steps(s) // 2, 4)

    def mass(t):
        return s.mass_matrix(t, trim.state_at(t)[0])

    period = 2.0 * math.pi / s.params.rotor_speed
    a = lambda t: state_matrix(system, trim, t)  # noqa: E731
    jumps: list[tuple[float, np.ndarray]] = []
    if smooth:  # a trigonometric polynomial in the azimuth
        a = _trigonometric_sampling(a, period)
    elif saltation:
        jumps = reverse_flow_jumps(system, trim).jumps()
    return periodic_modes(
        s,
        a,
        mass,
        extra_states=system.n_inflow,
        extra_weights=np.diag(system.inflow_mass()),
        steps=steps,
        extra_labels=system.inflow.state_labels(),
        jumps=jumps,
    )


def _trigonometric_sampling(state_matrix, period: float, harmonics=(4, 8)):
    """A(tau) as a trigonometric polynomial when it is one (the hover trim: every coefficient
    a low-degree polynomial in the azimuth's sine and cosine), else A itself.

    A is sampled at 2H + 1 equally spaced times and checked at an off-grid time; on agreement
    to 1e-10 relative the interpolant replaces A at the Magnus Gauss points (a few products
    instead of a linearisation each). Reverse flow in forward flight is not smooth, fails the
    check and keeps the direct evaluation.
    """
    probe = mbc.PROBE_AZIMUTH * period
    for h in harmonics:
        count = 2 * h + 1
        times = np.append(period * np.arange(count) / count, probe)
        values = state_matrix(times)
        interpolant = TrigonometricInterpolant.through(values[:count], 2.0 * math.pi / period)
        scale = max(np.abs(values[count]).max(), 1.0)
        if np.abs(interpolant(probe) - values[count]).max() <= 1e-10 * scale:
            return lambda t, f=interpolant: f(np.atleast_1d(np.asarray(t, dtype=float)))
    return state_matrix
