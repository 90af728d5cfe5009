"""Classic ground resonance on the translating hub: Coleman, Deutsch, Hammond.

References:
- Coleman & Feingold, "Theory of self-excited mechanical oscillations of helicopter rotors with
  hinged blades", NACA Report 1351, 1958. For an isotropic hub (mass M_t = M + Nb m_b with
  the blades, spring K, damper C_h) and Nb >= 3 identical blades (lag inertia I, first moment
  S, rotating lag frequency nu, damper C_xi), the cyclic lag and hub motions in complex form
  (zeta = xi_s - i xi_c, w = x + i y) have, for solutions exp(i omega t), the characteristic
  equation
      [nu^2 - (omega - Omega)^2 + i c_xi (omega - Omega)] [w_h^2 - omega^2 + i c_h omega]
          = kappa omega^4,
  with c_xi = C_xi / I, c_h = C_h / M_t, w_h^2 = K / M_t, kappa = Nb S^2 / (2 I M_t)
  (Johnson, *Helicopter Theory*, 1980, sec. 12.4, writes the same system). Undamped, the rotor
  is unstable where this real quartic has complex roots: Coleman's instability band.
- Deutsch's criterion (M. L. Deutsch, "Ground vibrations of helicopters", J. Aeronautical
  Sciences 13(5), 1946): at exact tuning, Omega - nu = w_h, and small damping, stability needs
      c_xi c_h > kappa w_h^3 / nu,   i.e.   C_xi C_h > Nb S^2 w_h^3 / (2 nu).
  (The small-damping limit of the equation above at omega = w_h + delta: the two roots are
  2 delta = i [(c_xi + c_h) +- sqrt((c_xi - c_h)^2 + 4 kappa w_h^3 / nu)] / 2.)
- Hammond, JAHS 19(4), 1974: one lag damper inoperative destabilises the rotor over a band of
  rotor speeds that a constant-coefficient (MBC) analysis, which smears the loss over all
  blades, does not show (also Gandhi & Whitt, VFS Forum 78, 2022).
"""

import math

import numpy as np
import pytest

from rotorbody.analysis import in_vacuo_modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.presets import hammond1974
from rotorbody.stability.modes import PeriodicSystemError

COUPLED = ("lag regressive", "lag progressive", "hub x", "hub y")


def _coleman(p: RotorBodyParameters):
    """Coleman's constants for an isotropic hub (x values) and identical blades."""
    m_t = p.hub_mass_x + p.n_blades * p.effective_blade_mass
    s = p.effective_blade_first_moment
    return {
        "nu2": p.lag_root_stiffness + p.hinge_offset * s * p.rotor_speed**2,
        "c_xi": p.lag_root_damping,
        "c_h": 2.0 * p.hub_damping_x * p.hub_frequency_x * p.hub_mass_x / m_t,
        "w_h2": p.hub_frequency_x**2 * p.hub_mass_x / m_t,
        "kappa": p.n_blades * s**2 / (2.0 * m_t),
        "omega": p.rotor_speed,
    }


def coleman_roots(p: RotorBodyParameters) -> np.ndarray:
    """Roots omega of Coleman's characteristic equation (module docstring)."""
    c = _coleman(p)
    om, cx = c["omega"], c["c_xi"]
    rotor = [-1.0, 2.0 * om + 1j * cx, c["nu2"] - om**2 - 1j * cx * om]
    hub = [-1.0, 1j * c["c_h"], c["w_h2"]]
    poly = np.polymul(rotor, hub)
    poly[0] -= c["kappa"]
    return np.roots(poly)


def isotropic_hub(**changes) -> RotorBodyParameters:
    base = dict(
        lock_number=0.0,
        n_blades=4,
        hinge_offset=0.08,
        flap_frequency=1.1,
        lag_frequency=0.4,
        hub_mass_x=25.0,
        hub_mass_y=25.0,
        hub_frequency_x=0.6,
        hub_frequency_y=0.6,
    )
    return RotorBodyParameters(**{**base, **changes})


@pytest.mark.parametrize("n_blades", [3, 4, 5])
@pytest.mark.parametrize("rotor_speed", [0.8, 1.0, 1.3])
def test_model_eigenvalues_are_coleman_roots(n_blades, rotor_speed):
    p = isotropic_hub(
        n_blades=n_blades, rotor_speed=rotor_speed, lag_damping=0.05, hub_damping_x=0.04
    ).replace(hub_damping_y=0.04)
    modes = in_vacuo_modes(p, "hub", method="mbc")
    ours = np.array([modes[label].eigenvalue for label in COUPLED])
    for root in coleman_roots(p):
        s = 1j * root
        distance = min(np.abs(ours - s).min(), np.abs(ours - s.conjugate()).min())
        assert distance < 1e-8, (s, ours)


def _coleman_unstable(p) -> bool:
    return bool(np.any(np.abs(coleman_roots(p).imag) > 1e-7))


def _model_unstable(p) -> bool:
    modes = in_vacuo_modes(p, "hub", method="mbc")
    return max(modes[label].real for label in COUPLED) > 1e-7


def _edge(unstable, low, high, tol=1e-7):
    """Bisect a stability change of unstable(rotor_speed) in [low, high]."""
    flag = unstable(low)
    assert unstable(high) != flag
    while high - low > tol:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if unstable(mid) == flag else (low, mid)
    return 0.5 * (low + high)


def test_undamped_instability_band_matches_coleman():
    base = isotropic_hub()
    speeds = np.linspace(0.4, 2.0, 81)
    coleman = [_coleman_unstable(base.replace(rotor_speed=float(w))) for w in speeds]
    model = [_model_unstable(base.replace(rotor_speed=float(w))) for w in speeds]
    assert coleman == model
    assert any(coleman) and not all(coleman)  # a band, not everything or nothing
    first = speeds[np.argmax(coleman)]
    last = speeds[len(coleman) - 1 - np.argmax(coleman[::-1])]
    step = speeds[1] - speeds[0]
    for low, high in ((first - step, first), (last, last + step)):
        edge_c = _edge(lambda w: _coleman_unstable(base.replace(rotor_speed=w)), low, high)
        edge_m = _edge(lambda w: _model_unstable(base.replace(rotor_speed=w)), low, high)
        assert edge_m == pytest.approx(edge_c, abs=1e-6)


@pytest.mark.parametrize("hub_mass", [200.0, 2000.0])
def test_deutsch_criterion_at_exact_tuning(hub_mass):
    # Articulated lag hinge, nu = sqrt(e S*) Omega; tune Omega (1 - sqrt(e S*)) = w_h.
    p = isotropic_hub(hub_mass_x=hub_mass, hub_mass_y=hub_mass)
    p = p.replace(lag_frequency=math.sqrt(p.hinge_offset * p.effective_blade_first_moment))
    c = _coleman(p)
    w_h = math.sqrt(c["w_h2"])
    speed = w_h / (1.0 - math.sqrt(p.hinge_offset * p.effective_blade_first_moment))
    p = p.replace(rotor_speed=speed)
    c = _coleman(p)
    nu = math.sqrt(c["nu2"])
    assert speed - nu == pytest.approx(w_h, rel=1e-12)
    deutsch = c["kappa"] * w_h**3 / nu  # critical c_xi c_h
    c_xi = 0.2 * math.sqrt(deutsch)  # the lag damper, well below the hub's share
    m_t = p.hub_mass_x + p.n_blades * p.effective_blade_mass

    def unstable(c_h):
        zeta = c_h * m_t / (2.0 * p.hub_frequency_x * p.hub_mass_x)
        q = p.replace(lag_damper=c_xi, hub_damping_x=zeta, hub_damping_y=zeta)
        return _model_unstable(q)

    high = 10 * deutsch / c_xi
    low = 0.1 * deutsch / c_xi
    critical = _edge(unstable, low, high, tol=1e-9 * high)
    ratio = c_xi * critical / deutsch
    print(f"kappa = {c['kappa']:.3g}: critical c_xi c_h / Deutsch = {ratio:.5f}")
    # The criterion is the small-damping limit (here c_xi, c_h ~ 0.1 sqrt(kappa w_h^3 / nu)):
    # measured within 3e-5 of it for both mass ratios.
    assert ratio == pytest.approx(1.0, abs=1e-3)


HAMMOND_SPEEDS = np.arange(5.0, 40.01, 2.5)  # rad/s (nominal Omega = 1 rad/s in the preset)


def _rotor_real(modes) -> float:
    return max(m.real for m in modes.modes if not m.label.startswith("flap"))


def test_hammond_all_dampers_stable_one_inoperative_unstable():
    base = hammond1974()
    healthy = [
        _rotor_real(in_vacuo_modes(base.replace(rotor_speed=w), "hub")) for w in HAMMOND_SPEEDS
    ]
    assert max(healthy) < 0.0
    broken = base.with_overrides(["blade[1].lag_damper=0"])
    failed = [
        _rotor_real(in_vacuo_modes(broken.replace(rotor_speed=w), "hub")) for w in HAMMOND_SPEEDS
    ]
    unstable = [w for w, r in zip(HAMMOND_SPEEDS, failed, strict=True) if r > 0]
    print(f"Hammond one damper inoperative: unstable at {[float(w) for w in unstable]} rad/s")
    assert unstable and HAMMOND_SPEEDS[0] < min(unstable) and max(unstable) < HAMMOND_SPEEDS[-1]
    # MBC cannot see it: the multiblade system is periodic, and the constant-coefficient
    # approximation (the inoperative damper smeared over the four) is stable there.
    worst = float(unstable[np.argmax([failed[list(HAMMOND_SPEEDS).index(w)] for w in unstable])])
    with pytest.raises(PeriodicSystemError):
        in_vacuo_modes(broken.replace(rotor_speed=worst), "hub", method="mbc")
    smeared = base.replace(rotor_speed=worst, lag_damper=0.75 * base.lag_damper)
    assert _rotor_real(in_vacuo_modes(smeared, "hub", method="mbc")) < 0.0
