"""The propulsive trim by the autopilot method (Peters, Kim & Chen, "Calculation of trim
settings for a helicopter rotor by an optimized automatic controller", J. Guidance 7(5), 1984):
the independent check of the periodic shooting of :mod:`rotorbody.trim.propulsive`, which it
shares the trim problem with (the same equations, targets and marcher)."""

from __future__ import annotations

import numpy as np

from rotorbody.model.params import RotorBodyParameters
from rotorbody.trim.propulsive import trim_problem
from rotorbody.trim.shooting import trim_variables
from rotorbody.trim.state import Trim, TrimError


def autopilot_trim(
    params: RotorBodyParameters,
    condition: str = "air",
    steps: int | None = None,
    span_points: int = 8,
    tol: float = 1e-9,
    max_revolutions: int = 2000,
    gain: float = 0.7,
    inflow: str = "peters-he",
    ordering: str = "eps2",
    blade_model: str | None = None,
    integrator: str = "auto",
) -> Trim:
    """The same propulsive trim by the autopilot method (Peters, Kim & Chen, "Calculation of
    trim settings for a helicopter rotor by an optimized automatic controller", J. Guidance
    7(5), 1984): the equations are marched in time while a controller moves the trim
    variables, revolution by revolution, ``u <- u - g G (mean loads - targets)``. Its gain
    matrix G is the inverse sensitivity of the one-revolution mean loads to the trim
    variables, computed once at the start from the uniform-inflow model (the "simpler model";
    the method needs only an approximate G). It stops when the loads are within ``tol`` of
    their targets and the state repeats after a revolution within ``tol``; it is slow where
    the lag mode is lightly damped (the transient decays at the lag mode's rate).
    """
    args, rest = (steps, span_points), (ordering, blade_model, True, integrator)
    problem = trim_problem(params, condition, *args, inflow, *rest)
    simple = trim_problem(params, condition, *args, "uniform", *rest)
    m = 5 if problem.free_body else 3
    u = np.zeros(m)
    u[0] = problem.collective
    # the gain matrix, once, from the uniform-inflow model's one-revolution response
    delta = 1e-6
    batch = np.vstack([u, u + delta * np.eye(m)])
    x_simple = np.broadcast_to(simple.start, (m + 1, simple.start.size))
    u_batch = trim_variables(batch, problem.free_body)
    _, _, force, body = simple.marcher.march(x_simple, u_batch, simple.marcher.steps)
    e = simple.errors(force, body)
    controller = np.linalg.inv(((e[1:] - e[0]) / delta).T)
    x = problem.start.copy()
    history: list[float] = []
    for _ in range(max_revolutions):
        revolution = problem.marcher.steps  # the controller acts once per revolution
        x_end, _, force, body = problem.marcher.march(
            x, trim_variables(u, problem.free_body), revolution
        )
        error = problem.errors(force, body)
        history.append(max(float(np.abs(error).max()), float(np.abs(x_end - x).max())))
        if history[-1] < tol:
            break
        u = u - gain * controller @ error
        x = x_end
    else:
        raise TrimError(
            f"autopilot trim at advance_ratio={params.advance_ratio} did not converge in "
            f"{max_revolutions} revolutions",
            history,
            params,
        )
    uu, states, force, _ = problem.final_march(np.concatenate([x, u]))
    return problem.package(uu, states, force, history, "autopilot")
