"""In-vacuo modes: closed-form limits, interblade modal factors, dampers, ground resonance.

Sources of the reference values:
- Isolated hinged blade with root springs: nu_beta^2 = 1 + e S* + K_beta*,
  nu_xi^2 = e S* + K_xi* (Johnson, *Helicopter Theory*, 1980, secs. 9.2-9.3; docs/conventions.md,
  Blade, defines the springs so these equal omega_beta0^2 and omega_xi0^2), and the fixed-frame
  frequencies of the multiblade modes nu, |1 - nu|, 1 + nu (Johnson sec. 8.4).
- Interblade element of stiffness K_IB pinned at h: element stretch h cos(pi/Nb)(xi_k -
  xi_k+1), so the cyclic-n lag frequency is nu_n^2 = omega_xi0^2 + 4 omega_h^2 cos^2(pi/Nb)
  sin^2(n pi/Nb) (issue 2; the rotating-frame modal factor of a cyclic chain of springs).
- Interblade vs hub damper: the damping of cyclic n scales by 4 cos^2(pi/Nb) sin^2(n pi/Nb);
  against the paper's equivalent hub damper zeta_IB cos^2(pi/Nb) the ratio is 4 sin^2(pi/Nb)
  for the regressive mode (paper, "Effectiveness of Interblade Dampers": "the same ... for
  Nb = 6").
- Ground resonance: the paper, "Ground Resonance / Rotor Speed" (unstable at omega_h = 0,
  stable for omega_h > 0.38).
"""

import math

import numpy as np
import pytest

from rotorbody.analysis import in_vacuo_modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.system import RotorBodySystem
from rotorbody.stability.modes import PeriodicSystemError

VACUUM = RotorBodyParameters(lock_number=0.0)


@pytest.mark.parametrize("ordering", ["eps2", "exact"])
@pytest.mark.parametrize("hinge_offset", [0.0, 0.05])
def test_isolated_blade_frequencies(hinge_offset, ordering):
    p = VACUUM.replace(hinge_offset=hinge_offset)
    system = RotorBodySystem(p, "clamped", ordering=ordering)
    lin = system.linearize()
    rotating = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness)).real))
    expected = np.sort([p.flap_frequency] * 3 + [p.lag_frequency] * 3)
    np.testing.assert_allclose(rotating, expected, atol=1e-8)

    modes = in_vacuo_modes(p, "clamped", ordering=ordering)
    nu = p.lag_frequency
    assert modes["lag collective"].frequency == pytest.approx(nu, abs=1e-8)
    assert modes["lag regressive"].frequency == pytest.approx(abs(1 - nu), abs=1e-8)
    assert modes["lag progressive"].frequency == pytest.approx(1 + nu, abs=1e-8)
    nu_b = p.flap_frequency
    assert modes["flap collective"].frequency == pytest.approx(nu_b, abs=1e-8)
    assert modes["flap regressive"].frequency == pytest.approx(abs(1 - nu_b), abs=1e-8)
    assert modes["flap progressive"].frequency == pytest.approx(1 + nu_b, abs=1e-8)
    for m in modes.modes:
        assert abs(m.real) < 1e-10  # undamped
        assert max(m.content.values()) > 1 - 1e-9  # pure multiblade modes


def _rotating_lag_frequency(modes, label, harmonic):
    f = modes[label].frequency
    if label.endswith("progressive"):
        return f - harmonic
    return f  # collective and differential: fixed-frame = rotating frequency


@pytest.mark.parametrize("n_blades", [3, 4, 5, 6])
@pytest.mark.parametrize("hinge_offset", [0.0, 0.05])
def test_interblade_stiffness_modal_factors(n_blades, hinge_offset):
    wh = 0.8
    p = VACUUM.replace(n_blades=n_blades, hinge_offset=hinge_offset, interblade_stiffness=wh)
    modes = in_vacuo_modes(p, "clamped")
    base = VACUUM.replace(n_blades=n_blades, hinge_offset=hinge_offset)
    plain = in_vacuo_modes(base, "clamped")
    c2 = math.cos(math.pi / n_blades) ** 2

    def expected(n):
        return math.sqrt(
            p.lag_frequency**2 + 4 * wh**2 * c2 * math.sin(n * math.pi / n_blades) ** 2
        )

    assert modes["lag collective"].frequency == pytest.approx(p.lag_frequency, abs=1e-8)
    for n in range(1, (n_blades - 1) // 2 + 1):
        prefix = "lag" if n == 1 else f"lag cyclic{n}"
        nu = _rotating_lag_frequency(modes, f"{prefix} progressive", n)
        assert nu == pytest.approx(expected(n), abs=1e-8)
        # regressive: fixed-frame |n - nu|
        assert modes[f"{prefix} regressive"].frequency == pytest.approx(
            abs(n - expected(n)), abs=1e-8
        )
    if n_blades % 2 == 0:
        nu_d = modes["lag differential"].frequency
        assert nu_d == pytest.approx(math.sqrt(p.lag_frequency**2 + 4 * wh**2 * c2), abs=1e-8)
    # flap modes unchanged at the zero state (the element is unstressed there)
    for m in plain.modes:
        if m.label.startswith("flap"):
            assert modes[m.label].frequency == pytest.approx(m.frequency, abs=1e-10)


@pytest.mark.parametrize(
    "n_blades, ratio", [(3, 3.0), (4, 2.0), (5, 4 * math.sin(math.pi / 5) ** 2), (6, 1.0)]
)
def test_interblade_damper_against_equivalent_hub_damper(n_blades, ratio):
    zeta = 0.04
    base = VACUUM.replace(n_blades=n_blades)
    interblade = in_vacuo_modes(base.replace(interblade_damping=zeta), "clamped")
    hub = in_vacuo_modes(
        base.replace(lag_damping=zeta * math.cos(math.pi / n_blades) ** 2), "clamped"
    )
    real_ib = interblade["lag regressive"].real
    real_hub = hub["lag regressive"].real
    assert real_hub < 0 and real_ib < 0
    assert real_ib / real_hub == pytest.approx(4 * math.sin(math.pi / n_blades) ** 2, rel=1e-9)
    assert real_ib / real_hub == pytest.approx(ratio, abs=1e-3)  # 3, 2, 1.382, 1 (issue 2)


def _unstable(wh: float) -> bool:
    return in_vacuo_modes(VACUUM.replace(interblade_stiffness=wh), "ground").max_real > 1e-7


def test_ground_resonance_and_interblade_stiffness():
    modes = in_vacuo_modes(VACUUM, "ground")
    lag, pitch = modes["lag regressive"], modes["body pitch"]
    # coalescence of lag regressive and body pitch (undamped flutter): same frequency,
    # real parts of opposite sign, the pitch participation above the roll participation
    assert lag.real > 1e-3
    assert lag.frequency == pytest.approx(pitch.frequency, abs=1e-9)
    assert pitch.real == pytest.approx(-lag.real, abs=1e-9)
    assert lag.content["body pitch"] > lag.content["body roll"]
    # interblade stiffness removes it: find the threshold by bisection ...
    low, high = 0.0, 0.38
    assert _unstable(low) and not _unstable(high)
    while high - low > 1e-4:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if _unstable(mid) else (low, mid)
    print(f"in-vacuo ground-resonance threshold omega_h = {high:.4f}")
    # both models' band edge 0.189103 (tests/test_multibody_tree.py, docs/multibody.md)
    assert abs(high - 0.189103) < 2e-4
    # ... and above it (in particular above the paper's 0.38) the system stays stable to 2
    for wh in np.linspace(high + 1e-3, 2.0, 40):
        assert not _unstable(wh), wh


def test_periodic_multiblade_system_is_refused():
    with pytest.raises(PeriodicSystemError, match="Floquet"):
        in_vacuo_modes(VACUUM.replace(n_blades=2), "ground", method="mbc")
    two = in_vacuo_modes(VACUUM.replace(n_blades=2), "clamped")
    assert set(two.labels) == {
        "flap collective",
        "flap differential",
        "lag collective",
        "lag differential",
    }


def test_rotor_speed_scales_centrifugal_stiffening_only():
    # docs/conventions.md, Normalisation: springs are structural;
    # nu_beta^2 = K_beta* + Omega_R^2 (1 + e S*).
    p = VACUUM.replace(hinge_offset=0.05, rotor_speed=0.8)
    lin = RotorBodySystem(p, "clamped").linearize()
    nu2 = np.sort(np.linalg.eigvals(np.linalg.solve(lin.mass, lin.stiffness)).real)
    es = p.hinge_offset * p.effective_blade_first_moment
    flap = p.flap_root_stiffness + 0.8**2 * (1 + es)
    lag = p.lag_root_stiffness + 0.8**2 * es
    np.testing.assert_allclose(nu2, np.sort([flap] * 3 + [lag] * 3), rtol=1e-10)


def test_mode_set_json_shape():
    d = in_vacuo_modes(VACUUM, "ground").to_dict()
    assert d["condition"] == "ground"
    assert d["parameters"]["n_blades"] == 3
    assert len(d["modes"]) == 8
    for m in d["modes"]:
        keys = {"label", "frequency", "real", "damping_ratio", "content", "dominant"}
        assert set(m) == keys | {"label_agrees"}
        assert m["frequency"] >= 0
        assert sum(m["content"].values()) == pytest.approx(1.0)
