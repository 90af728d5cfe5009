"""The hover trim: the equilibrium of a hovering rotor-body system with thrust.

Every blade at the same constant angles, the body at rest, the uniform Peters-He inflow state
and the collective that gives the thrust: Newton's method on the blades' and the body's
equations at rest, the uniform inflow equation and the thrust, the residual and its forward
differences in one batched evaluation per iteration. The starting point of the propulsive trim
(:mod:`rotorbody.trim.propulsive`) and of every analysis about the hover trim.
"""

from __future__ import annotations

import math

import numpy as np

from rotorbody.aero.aeroelastic_system import AeroelasticSystem
from rotorbody.aero.strip_theory import Controls
from rotorbody.trim.state import StartError, Trim, TrimError, TrimSettings

__all__ = ["hover_trim"]


def hover_trim(
    system: AeroelasticSystem,
    thrust_coefficient: float | None = None,
    tol: float = 1e-12,
    start: Trim | None = None,
) -> Trim:
    """The hover equilibrium of ``system`` at a thrust.

    Unknowns: the blades' constant flap and lag angles (equal on every blade), the body
    angles (ground contact), the collective and the uniform Peters-He state; the other
    states vanish in hover. Conditions: each blade's and the body's equations at rest,
    the uniform inflow equation and the thrust. Newton's method with a forward-difference
    Jacobian, the residual and its differences in one batched evaluation per iteration.

    Parameters
    ----------
    system : AeroelasticSystem
        The system (:func:`rotorbody.aero.aeroelastic_system.aeroelastic_system`).
    thrust_coefficient : float, optional
        The thrust in nominal units; default ``params.thrust_target`` (C_T = blade_loading *
        solidity at the actual rotor speed, times Omega_R^2).
    tol : float, default 1e-12
        Newton stops when the step is below ``tol`` (relative to the unknowns) and the residual
        below 1e-9.
    start : Trim, optional
        A neighbouring hover trim (the same blade model, Nb, body and inflow) whose state
        starts Newton instead of blade-element theory, which decides where it fails.

    Returns
    -------
    Trim
        The equilibrium (one sample).

    Raises
    ------
    TrimError
        Newton did not converge: the residual history and what to change.

    Examples
    --------
    >>> from rotorbody import RotorBodyParameters
    >>> from rotorbody.aero.aeroelastic_system import aeroelastic_system
    >>> from rotorbody.trim.hover import hover_trim
    >>> trim = hover_trim(aeroelastic_system(RotorBodyParameters(), "ground"))
    >>> trim.settings.method, round(float(trim.controls.collective), 4)
    ('hover', 0.204)
    """
    p = system.params
    if p.advance_ratio != 0.0:
        raise ValueError(
            f"parameter advance_ratio={p.advance_ratio!r}: the hover trim needs 0 (valid range "
            "for hover); forward flight is trimmed by propulsive_trim in the condition 'air'"
        )
    if not p.is_isotropic:
        raise ValueError(
            "the hover trim needs an isotropic rotor (no blade[k]/element[k] overrides): a "
            "dissimilar rotor is analysed in vacuo (lock_number=0, by MBC or Floquet); its "
            "trim with thrust is not implemented"
        )
    target = p.thrust_target if thrust_coefficient is None else thrust_coefficient
    problem = _HoverProblem(system, target)
    neighbour = None if start is None else problem.start(start)
    try:
        with np.errstate(all="ignore"):  # a diverging iterate is caught as _Diverged
            solution, final = _continued(problem, tol, neighbour)
    except _Diverged:
        raise TrimError(
            "hover trim diverged: its residual became infinite or NaN after "
            f"{len(problem.history)} evaluation(s)",
            problem.history,
            p,
        ) from None
    if not final <= _HOVER_TOLERANCE:  # the residual decides, not the solver's flag
        raise TrimError(
            f"hover trim did not converge: residual norm {final:.3g} after "
            f"{len(problem.history)} evaluations (needs <= {_HOVER_TOLERANCE:g})",
            problem.history,
            p,
        )
    return _hover_result(system, problem, solution, target)


def _hover_result(system: AeroelasticSystem, problem, solution, target: float) -> Trim:
    """The Trim of the hover equilibrium at the unknowns ``solution``."""
    p, s = system.params, system.structure
    q, controls, states = problem.unpack(solution)
    force, lam = problem.rotor_force(solution), problem.flow.uniform_inflow
    settings = TrimSettings(
        s.condition,
        system.blade_model,
        s.generated.ordering,
        system.span_points,
        system.inflow_model,
    )
    return Trim(
        p,
        settings,
        controls,
        (0.0, 0.0),
        np.zeros(1),
        q[None, :],
        np.zeros((1, s.n_dofs)),
        states[None, :],
        target,
        lam,
        np.asarray(force, dtype=float),
        tuple(problem.history),
        s.model.dof_names,
        s.body_names,
        *trim_angle_weights(system),
        system=system,
    )


_HOVER_TOLERANCE = 1e-9  # the residual norm below which the hover equilibrium is accepted
_HOVER_ITERATIONS = 40
_ROUND_OFF = 1e-13  # a hover residual norm at which Newton stops: no step can improve it
_NEAR = 1e-6  # a residual norm from which Newton's next iterate is expected at round-off
_RANK_TOLERANCE = 1e-9  # relative singular value below which a Newton direction is dropped


def _continued(problem: _HoverProblem, tol: float, neighbour) -> tuple[np.ndarray, float]:
    """:func:`_hover_newton` from a neighbour's unknowns where given and converging there,
    else from the blade-element start."""
    if neighbour is not None:
        try:
            solution, final = _hover_newton(problem, tol, neighbour)
            if final <= _HOVER_TOLERANCE:
                return solution, final
        except _Diverged:
            pass
        problem.history.clear()  # the neighbour did not lead there
    return _hover_newton(problem, tol, problem.start())


def _hover_newton(problem: _HoverProblem, tol: float, z) -> tuple[np.ndarray, float]:
    """Newton's method on the hover equilibrium: the residual at the iterate and at its
    forward differences (step 1e-7) in one batched evaluation, the step halved while the
    residual grows; the step is the least-squares one (a rank-deficient Jacobian leaves the
    undetermined directions alone). After a residual below 1e-6 the next iterate's residual
    is evaluated alone first (quadratic convergence puts it at round-off, where the
    differences would not be used). Returns the unknowns and the final residual norm (the
    caller decides whether it is converged); stops at a residual of round-off (1e-13),
    after a step below ``tol`` (relative), when the residual stops decreasing below the
    acceptance tolerance, or after 40 iterations; from the unknowns z."""
    delta, best, step = 1e-7, math.inf, np.zeros_like(z)
    for _ in range(_HOVER_ITERATIONS):
        if best <= _NEAR:  # a Newton step from there lands at round-off: the residual alone
            norm = float(np.linalg.norm(problem.residual(z)))
            if norm <= _ROUND_OFF:
                return z, norm
        values = problem.residual(np.vstack([z, z + delta * np.eye(z.size)]))
        g = values[0]
        norm = float(np.linalg.norm(g))
        if not math.isfinite(norm):  # finite values whose norm overflows
            raise _Diverged
        if norm >= best:  # the last step overshot (or round-off is reached)
            if best <= _HOVER_TOLERANCE:
                return z - step, best
            step = 0.5 * step
            z = z - step
            continue
        best = norm
        if norm <= _ROUND_OFF:
            return z, norm
        # the least-squares (minimum-norm) step: in free-flight hover the body's roll enters
        # no equation and its pitch equation is void, so the Jacobian is rank deficient and
        # those directions (singular values below 1e-9 of the largest) are left unchanged
        jacobian = (values[1:] - g).T / delta
        step = np.linalg.lstsq(jacobian, -g, rcond=_RANK_TOLERANCE)[0]
        z = z + step
        if np.linalg.norm(step) <= tol * max(1.0, float(np.linalg.norm(z))):
            final = float(np.linalg.norm(problem.residual(z)))
            return (z, final) if final <= norm else (z - step, norm)
    return z, best


class _Diverged(ArithmeticError):
    """The hover unknowns became non-finite (caught in :func:`hover_trim`)."""


class _HoverProblem:
    """The hover equilibrium's unknowns and conditions (:func:`hover_trim`)."""

    def __init__(self, system: AeroelasticSystem, target: float) -> None:
        self.system, self.target = system, target
        self.flow = system.mass_flow(target)
        s = system.structure
        self.nd, self.nb, self.nbody = s.blade_dofs, s.n_blades, s.body_dofs
        self.n, self.ns = s.n_dofs, system.n_inflow
        self.history: list[float] = []
        self._forces: dict[bytes, np.ndarray] = {}  # the rotor force at each iterate

    def start(self, trim: Trim | None = None) -> np.ndarray:
        """Blade angles and body at zero, the collective of blade-element-momentum theory;
        or a neighbouring hover trim's unknowns (checked to fit)."""
        if trim is not None:
            return self._unknowns_of(trim)
        p, lam = self.system.params, self.flow.uniform_inflow
        u0 = np.zeros(self.nd + self.nbody + 1 + (1 if self.ns else 0))
        u0[self.nd + self.nbody] = 6.0 * self.target / (p.solidity * p.lift_slope) + 1.5 * lam
        if self.ns:
            u0[-1] = lam / math.sqrt(3.0)
        return u0

    def _unknowns_of(self, trim: Trim) -> np.ndarray:
        if trim.periodic or trim.q.shape[-1] != self.n or trim.inflow_states.shape[-1] != self.ns:
            raise StartError(
                f"start= is a {'periodic' if trim.periodic else 'hover'} trim with "
                f"{trim.q.shape[-1]} coordinates and {trim.inflow_states.shape[-1]} inflow "
                f"states: valid is a hover trim with {self.n} and {self.ns} (the same blade "
                "model, Nb, condition and inflow)"
            )
        nd, nb, nbody = self.nd, self.nb, self.nbody
        u = np.zeros(nd + nbody + 1 + (1 if self.ns else 0))
        u[:nd] = trim.q[0, :nd]
        u[nd : nd + nbody] = trim.q[0, nb * nd :]
        u[nd + nbody] = trim.controls.collective
        if self.ns:
            u[-1] = trim.inflow_states[0, 0]
        return u

    def rotor_force(self, u) -> np.ndarray:
        """The rotor force (3,) at the unknowns u (m,): kept from the residual's evaluation
        there (Newton ends on an evaluated iterate), else evaluated."""
        u = np.asarray(u, dtype=float)
        if u.tobytes() in self._forces:
            return self._forces[u.tobytes()]
        q, controls, states = self.unpack(u)
        zero = np.zeros(self.n)
        loads = self.system.loads(0.0, q, zero, states, controls, self.flow.uniform_inflow)
        return np.asarray(loads.rotor_force, dtype=float)

    def unpack(self, u):
        """q, the controls and the inflow states of the unknowns u (..., m)."""
        nd, nb, nbody = self.nd, self.nb, self.nbody
        u = np.asarray(u, dtype=float)
        q = np.zeros((*u.shape[:-1], self.n))
        for d in range(nd):
            q[..., np.arange(nb) * nd + d] = u[..., d, None]
        q[..., nb * nd :] = u[..., nd : nd + nbody]
        controls = Controls(collective=u[..., nd + nbody])
        states = np.zeros((*u.shape[:-1], self.ns))
        if self.ns:
            states[..., 0] = u[..., nd + nbody + 1]
        return q, controls, states

    def residual(self, u):
        """The conditions at the unknowns u (..., m); the history records the first's norm
        (and the rotor force is kept for :meth:`rotor_force`)."""
        u = np.asarray(u, dtype=float)
        if not np.all(np.isfinite(u)):
            raise _Diverged
        system, s, nd, nb = self.system, self.system.structure, self.nd, self.nb
        q, controls, states = self.unpack(u)
        zero = np.zeros(self.n)
        structural = s.residual(0.0, q, zero, zero, system.structural_pitch(0.0, controls))
        a = system.loads(0.0, q, zero, states, controls, self.flow.uniform_inflow)
        eq = structural - a.generalized
        rows = [eq[..., :nd], eq[..., nb * nd :], (a.thrust - self.target)[..., None]]
        if self.ns:
            r_in = system.inflow_residual(
                np.zeros(self.ns), states, a.tau_cos, a.tau_sin, self.flow
            )
            rows.append(r_in[..., :1])
        out = np.concatenate(rows, axis=-1)
        self.history.append(float(np.linalg.norm(out.reshape(-1, out.shape[-1])[0])))
        first = u.reshape(-1, u.shape[-1])[0]
        self._forces[first.tobytes()] = np.asarray(a.rotor_force).reshape(-1, 3)[0]
        if not np.all(np.isfinite(out)):
            raise _Diverged
        return out


def trim_angle_weights(system: AeroelasticSystem) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The blade model's flap and lead angle weights (the Trim's ``blade_angles``)."""
    model, p = system.structure.model, system.params
    flap, lag = model.flap_angle_weights(p), model.lag_angle_weights(p)
    return tuple(map(float, flap)), tuple(map(float, lag))
