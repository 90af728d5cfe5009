"""Harmonic balance and pseudo-arclength continuation (rotorbody/numerics/harmonic_balance.py)
against the closed forms of Bautin's normal form.

Reference: the normal form of the generalised (Bautin) Hopf bifurcation, r' = r (mu + r^2 -
r^4), theta' = 1 (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer 2004,
sec. 8.3). Its cycles are the circles r = R with mu = R^4 - R^2: a subcritical Hopf point at
mu = 0 and a fold at mu = -1/4, R^2 = 1/2. A cycle's non-trivial Floquet exponent is
d(r')/dr = 2 R^2 - 4 R^4 (unstable below the fold's R, stable above), its multiplier
exp(2 pi (2 R^2 - 4 R^4)), and its frequency is 1. A change of coordinates w1 = x +
kappa (e^y - 1), w2 = y keeps all of that and gives the orbit every harmonic (those of
e^(R cos theta), the modified Bessel functions I_k(R)), so the balance converges with H.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorbody.errors import ConvergenceError
from rotorbody.numerics.arclength import continue_branch, orbits_at
from rotorbody.numerics.harmonic_balance import HarmonicBalance

KAPPA = 0.3


def bautin(w, mu):
    """Bautin's normal form in the coordinates w (module docstring), for many states."""
    x = w[:, 0] - KAPPA * np.expm1(w[:, 1])
    y = w[:, 1]
    r2 = x * x + y * y
    g = mu + r2 - r2 * r2
    xd, yd = g * x - y, x + g * y
    return np.stack([xd + KAPPA * np.exp(y) * yd, yd], axis=-1)


def _branch(harmonics):
    hb = HarmonicBalance(bautin, 2, harmonics, phase_coordinate=1)
    hopf = hb.solve(hb.linear_start(0.01, 1.0), "amplitude")
    return hopf, *continue_branch(
        hb, hopf, 0.05, 60, parameter_range=(-1.0, 0.5), max_amplitude=2.0
    )


def _errors(orbits):
    """The largest errors of mu, omega and the non-trivial multiplier against the closed
    forms, R read as y's cos theta coefficient (y = R cos theta with the phase condition)."""
    mu, omega, multiplier = [], [], []
    for orbit in orbits:
        radius = abs(orbit.coefficients[1, 1])
        mu.append(abs(orbit.parameter - (radius**4 - radius**2)))
        omega.append(abs(orbit.frequency - 1.0))
        m = orbit.multipliers
        other = np.delete(m, np.argmin(np.abs(m - 1.0)))[0]
        exact = math.exp(2 * math.pi * (2 * radius**2 - 4 * radius**4))
        multiplier.append(abs(other - exact))
    return max(mu), max(omega), max(multiplier)


def test_the_hopf_point_and_the_branch_through_the_fold_are_the_closed_forms():
    # H = 8: mu within 8.6e-12 of R^4 - R^2 at every point, the frequency 1 within 1e-11, the
    # multipliers within 2.6e-10 (measured); the Hopf point at mu = 0 within 1e-14; one fold, at
    # mu = -1/4 within 7.2e-13; each cycle unstable below the fold's radius, stable above; the
    # trivial multiplier the one whose eigenvector is the orbit's tangent
    hopf, orbits, folds = _branch(8)
    assert abs(hopf[-1]) <= 1e-12 and hopf[-2] == pytest.approx(1.0, abs=1e-12)
    errors = _errors(orbits[1:])
    assert errors[0] <= 2e-11 and errors[1] <= 1e-10 and errors[2] <= 5e-9
    assert len(folds) == 1
    assert folds[0].parameter == pytest.approx(-0.25, abs=2e-12)
    for orbit in orbits[1:]:
        radius = abs(orbit.coefficients[1, 1])
        if abs(radius**2 - 0.5) > 0.02:
            assert orbit.stable == (radius**2 > 0.5)
        assert abs(orbit.multipliers[orbit.trivial] - 1.0) <= 1e-9
    assert orbits[-1].parameter > 0.5 or orbits[-1].amplitude > 2.0  # it left the range


def test_the_orbits_at_one_value_are_both_closed_form_cycles_between_fold_and_hopf_point():
    # at mu = -0.09, between the fold (-1/4) and the Hopf point (0), the branch crosses twice:
    # R^2 = (1 -+ sqrt(1 + 4 mu)) / 2 = 0.1 and 0.9, the unstable and the stable cycle; each
    # crossing found along its segment (Newton's method from the interpolated point, or
    # Brent's on p(a)), within 5e-12 (measured 1.2e-12: Newton's residual tolerance, 1e-11);
    # at mu = 0.3 (past the Hopf point) the one stable cycle, R^2 = 1.2416
    hopf, orbits, _ = _branch(8)
    hb = HarmonicBalance(bautin, 2, 8, phase_coordinate=1)
    points = [hopf] + [hb.unknowns(orbit) for orbit in orbits[1:]]
    root = math.sqrt(1.0 + 4 * 0.3)
    for value, squares in ((-0.09, (0.1, 0.9)), (0.3, ((1.0 + root) / 2,))):
        found = [hb.orbit(u) for u in orbits_at(hb, points, value)]
        assert [o.parameter for o in found] == [value] * len(squares)
        radii = [abs(o.coefficients[1, 1]) ** 2 for o in found]
        assert np.abs(np.array(radii) - squares).max() <= 5e-12, np.array(radii) - squares
        assert [o.stable for o in found] == [r > 0.5 for r in squares]
    assert orbits_at(hb, points, -0.3) == []  # past the fold: no cycle


def test_the_orbits_beside_a_fold_and_at_the_hopf_point():
    # a value between the fold's p and the nearest point's (both sides of the fold lie in one
    # pair of neighbours): with the located fold inserted among the points, both circles,
    # R^2 = (1 -+ sqrt(1 + 4 mu)) / 2 within 5e-12; so on a coarse branch (step 0.3) at
    # mu = -0.2. At the Hopf point's own p the zero orbit is no cycle: only the large one
    for step, where in ((0.05, "beside"), (0.3, -0.2)):
        hb = HarmonicBalance(bautin, 2, 8, phase_coordinate=1)
        hopf = hb.solve(hb.linear_start(0.01, 1.0), "amplitude")
        orbits, folds = continue_branch(
            hb, hopf, step, 60, parameter_range=(-1.0, 0.5), max_amplitude=2.0
        )
        points = [hopf] + [hb.unknowns(orbit) for orbit in orbits[1:]]
        (fold,) = folds
        nearest = min(u[-1] for u in points)
        value = 0.5 * (fold.parameter + nearest) if where == "beside" else where
        assert fold.parameter < value <= nearest or where != "beside"
        found = [hb.orbit(u) for u in orbits_at(hb, points, value, folds)]
        root = math.sqrt(1.0 + 4.0 * value)
        radii = np.array([abs(o.coefficients[1, 1]) ** 2 for o in found])
        assert radii.size == 2, (step, value, radii)
        assert np.abs(radii - [(1.0 - root) / 2, (1.0 + root) / 2]).max() <= 5e-12
    at_hopf = [hb.orbit(u) for u in orbits_at(hb, points, float(hopf[-1]), folds)]
    assert len(at_hopf) == 1 and at_hopf[0].amplitude > 1.0


def test_hill_s_multipliers_are_the_monodromy_s():
    # Hill's matrix (the most centred eigenvectors) against the variational equations'
    # monodromy, on the cycles either side of the fold: within 1e-9 relative of the closed
    # form (and 1e-11 absolute: 4.3e-12 for the multiplier 0.0018 at R = 0.9) and of each
    # other (measured 3.1e-10 of the multiplier 4.81 at R = 0.5)
    hb = HarmonicBalance(bautin, 2, 8, phase_coordinate=1)
    hopf = hb.solve(hb.linear_start(0.01, 1.0), "amplitude")
    for radius in (0.5, 0.9):
        u = hopf.copy()
        u[-3] = radius * math.sqrt(2.0 + KAPPA**2)  # a first guess; the balance corrects it
        u[-1] = radius**4 - radius**2
        u = hb.solve(u, "parameter")
        exact = math.exp(2 * math.pi * (2 * radius**2 - 4 * radius**4))
        for multipliers in (hb.multipliers(u), hb.hill_multipliers(u)):
            assert np.sort(np.abs(multipliers)) == pytest.approx(
                sorted([exact, 1.0]), rel=1e-9, abs=1e-11
            )
        difference = np.sort_complex(hb.multipliers(u)) - np.sort_complex(hb.hill_multipliers(u))
        assert np.abs(difference).max() <= 1e-9 * max(exact, 1.0)


def test_the_balance_converges_with_the_harmonics():
    # mu's error 8.9e-2, 3.0e-2, 3.0e-6, 8.6e-12 at H = 1, 2, 4, 8 (measured): the orbit's
    # harmonics are I_k(R), so the error falls faster than any power of H
    errors = [_errors(_branch(h)[1][1:])[0] for h in (1, 2, 4, 8)]
    assert errors[0] > 1e-2 and errors[1] > 1e-2
    assert errors[2] < 1e-5 and errors[3] < 2e-11


def test_the_linear_oscillator_s_orbits_are_its_mode():
    # a centre (p = 0 only): every amplitude is an orbit of frequency 1, the mode's shape
    def centre(z, p):
        return np.stack([p * z[:, 0] - 2.0 * z[:, 1], 0.5 * z[:, 0] + p * z[:, 1]], axis=-1)

    hb = HarmonicBalance(centre, 2, 3, phase_coordinate=0)
    u = hb.solve(hb.start(np.array([2.0, -1j]), 1.2, 0.1, amplitude=0.7), "amplitude")
    orbit = hb.orbit(u)
    assert orbit.frequency == pytest.approx(1.0, abs=1e-13)
    assert abs(orbit.parameter) <= 1e-13 and orbit.amplitude == pytest.approx(0.7, abs=1e-15)
    tau = np.linspace(0.0, 2 * math.pi, 7)
    expected = 0.7 / math.sqrt(5.0) * np.stack([2 * np.cos(tau), np.sin(tau)], axis=-1)
    assert np.abs(orbit.state(tau) - expected).max() <= 1e-13
    assert np.abs(np.abs(orbit.multipliers) - 1.0).max() <= 1e-9  # a centre: both on the circle


def test_bad_settings_and_a_diverging_newton_are_one_line():
    with pytest.raises(ValueError, match="harmonics=0"):
        HarmonicBalance(bautin, 2, 0)
    with pytest.raises(ValueError, match="samples=4"):
        HarmonicBalance(bautin, 2, 3, samples=4)
    hb = HarmonicBalance(bautin, 2, 4, phase_coordinate=1)
    u = hb.start(np.array([1.0, -1j]), 5.0, 3.0, amplitude=1.5)  # far from every cycle
    with pytest.raises(ConvergenceError, match="did not converge") as caught:
        hb.solve(u, "amplitude", max_iterations=3)
    assert "\n" not in str(caught.value)
