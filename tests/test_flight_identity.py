"""Forward-flight stability as read: each mode's name is its content, neutral roots are no
damping, the trims pass the 1/rev lag resonance, Fig. 12's curves follow one mode.

References:
- participation factors (Perez-Arriaga, Verghese & Schweppe, IEEE Trans. PAS 101(9), 1982):
  a mode's participations sum to 1 over the coordinates, and for an undamped system with a
  diagonal mass matrix they are its kinetic-energy shares;
- a free body without gravity in straight flight along x: no moment depends on the roll
  attitude (the flight velocity lies on the roll axis), so the roll attitude's root is 0;
- the cyclic lag mode's rotating frequency in vacuo, sqrt(omega_xi0^2 + 4 omega_h^2
  cos^2(pi/Nb) sin^2(pi/Nb)) (tests/test_modes.py), passes 1/rev at omega_h 0.937 (Nb 4)
  and 1.082 (Nb 3): the 1P forcing resonates there;
- pseudo-arclength continuation around a fold (Keller 1977; Allgower & Georg 1990, ch. 2).
"""

import json

import numpy as np
import pytest

from rotorbody.analysis import modes_many
from rotorbody.cli import main
from rotorbody.model.params import RotorBodyParameters
from rotorbody.stability.labels import AGREEMENT, NEUTRAL, assign, participation
from rotorbody.stability.modes import Mode
from rotorbody.stability.tracking import spikes
from rotorbody.trim.continuation import continued_trim
from rotorbody.trim.propulsive import propulsive_trim
from rotorbody.trim.state import TrimError

BASE = RotorBodyParameters()


def test_participations_reduce_to_the_energy_shares_of_an_undamped_system():
    # two masses on springs (diagonal mass): p_kj = phi_k (M phi)_k / (phi^T M phi)
    mass, stiffness = np.diag([1.0, 3.0]), np.array([[3.0, -1.0], [-1.0, 2.0]])
    state = np.block(
        [[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(mass, stiffness), np.zeros((2, 2))]]
    )
    values, right = np.linalg.eig(state)
    shares = participation(right, np.linalg.inv(right), 2)
    for j in range(4):
        phi = right[:2, j]
        energy = np.diag(mass) * np.abs(phi) ** 2
        np.testing.assert_allclose(np.abs(shares[:, j]), energy / energy.sum(), atol=1e-12)
        assert abs(shares[:, j].sum() - 1.0) < 1e-12  # participations sum to 1


def test_a_label_the_content_does_not_bear_out_is_replaced():
    # the labeller's rule 4/3: the name must agree with the content (a third of the dominant)
    content = np.array([[0.9, 0.1, 0.0], [0.05, 0.15, 0.8], [0.5, 0.3, 0.2]])
    labels = ["lag regressive", "body pitch", "inflow collective"]
    names = assign(content, labels, np.array([-0.1 + 0.5j, -0.2 + 0.1j, -0.3 + 0.4j]))
    for row, name in zip(content, names, strict=True):
        base = name.rsplit(" (", 1)[0] if name.endswith(")") else name
        assert row[labels.index(base)] >= AGREEMENT * row.max(), (name, row)
    # and a mode carrying a swapped name is caught
    swapped = Mode(
        "lag regressive",
        0.7,
        -0.01,
        0.01,
        {"flap collective": 0.9, "lag regressive": 0.1},
        -0.01 + 0.7j,
        np.zeros(1),
    )
    assert not swapped.label_agrees


FLIGHT_GRID = [(nb, mu) for nb in (3, 4, 5) for mu in (0.1, 0.25, 0.4)]
STIFFNESS = (0.2, 0.6, 1.2, 1.6)  # omega_h 0.2-1.6 away from each Nb's 1/rev resonance


@pytest.mark.parametrize("n_blades, advance_ratio", FLIGHT_GRID)
def test_flight_modes_are_named_by_their_content(n_blades, advance_ratio):
    base = BASE.replace(n_blades=n_blades, advance_ratio=advance_ratio)
    sets = modes_many([base.replace(interblade_stiffness=w) for w in STIFFNESS], "air")
    for w, result in zip(STIFFNESS, sets, strict=True):
        assert not isinstance(result, Exception), (w, result)
        document = result.to_dict()
        for mode in document["modes"]:
            assert mode["label_agrees"], (w, mode["label"], mode["content"])
        neutral = [m for m in result.modes if abs(m.eigenvalue) < 1e-8]
        # one neutral root, the roll attitude (no moment depends on it), named as such
        assert [m.label for m in neutral] == ["body roll" + NEUTRAL], (w, neutral)
        assert neutral[0].content["body roll"] > 0.99
        # no other root named after the body is 0: every body curve shows a damping
        for m in result.modes:
            if m.label.startswith("body") and not m.neutral:
                assert abs(m.eigenvalue) > 1e-6, (w, m.label, m.eigenvalue)


def test_the_json_of_a_flight_point_says_its_labels_agree(capsys):
    # the point: mu 0.2, Nb 4, omega_h 0.3, where the JSON named body roll the
    # neutral root and called roots mostly of the body inflow modes
    argv = [
        "modes",
        "--condition",
        "air",
        "--json",
        "--set",
        "advance_ratio=0.2",
        "--set",
        "n_blades=4",
        "--set",
        "interblade_stiffness=0.3",
    ]
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    assert all(m["label_agrees"] for m in document["modes"])
    roll = [m for m in document["modes"] if m["label"].startswith("body roll")]
    assert {m["label"] for m in roll} >= {"body roll", "body roll (neutral)"}
    named_roll = next(m for m in roll if m["label"] == "body roll")
    assert abs(named_roll["real"]) > 0.05  # a subsidence, not the neutral attitude


def _lag_peak_to_peak(trim):
    return float(np.ptp(trim.q[:, 1]))  # blade 1's lag angle over the revolution


def test_trims_pass_the_nb4_resonance_along_the_continued_sweep():
    # mu 0.2, Nb 4: the trims at omega_h 0.918-0.931 failed (the issue); the branch from below
    # folds at 0.9147 (lag 0.29 rad peak to peak), the continued sweep goes on beyond it
    base = BASE.replace(advance_ratio=0.2, n_blades=4)
    values = [0.90, 0.9125, 0.918, 0.925, 0.931, 0.94]
    sets = modes_many([base.replace(interblade_stiffness=w) for w in values], "air")
    for w, result in zip(values, sets, strict=True):
        assert not isinstance(result, Exception), (w, result)
        assert result.trim.history[-1] < 1e-10
    amplitude = [_lag_peak_to_peak(s.trim) for s in sets]
    assert amplitude[1] < 0.35 < 0.6 < amplitude[2]  # the jump past the fold
    assert np.all(np.diff(amplitude[2:]) < 0)  # beyond it, the resonance's decreasing side


def test_the_fold_is_followed_by_pseudo_arclength():
    base = BASE.replace(advance_ratio=0.2, n_blades=4)
    below = propulsive_trim(base.replace(interblade_stiffness=0.9), "air")
    below = propulsive_trim(base.replace(interblade_stiffness=0.9125), "air", start=below)
    target = base.replace(interblade_stiffness=0.918)
    with pytest.raises(TrimError, match="folds") as caught:  # natural continuation stops
        continued_trim(target, below, around_folds=False)
    message = str(caught.value)
    assert "1/rev" in message and "please report" not in message  # the cause, what to do
    beyond = continued_trim(target, below)
    assert beyond.history[-1] < 1e-10 and _lag_peak_to_peak(beyond) > 0.6
    alone = propulsive_trim(target, "air", start=beyond)  # the same periodic trim
    np.testing.assert_allclose(alone.q, beyond.q, atol=1e-8)


@pytest.mark.parametrize("advance_ratio", [0.1, 0.4])
def test_trims_pass_the_nb3_resonance_near_1_05(advance_ratio):
    base = BASE.replace(advance_ratio=advance_ratio)
    values = [1.0, 1.03, 1.05, 1.0625, 1.07, 1.1]
    sets = modes_many([base.replace(interblade_stiffness=w) for w in values], "air")
    for w, result in zip(values, sets, strict=True):
        assert not isinstance(result, Exception), (w, result)
        assert result.trim.history[-1] < 1e-10


def test_fig12_nb4_lag_differential_has_no_jump():
    # the issue: the curve labelled lag differential sat at -0.37 per rev (a flap root) over
    # omega_h 0-0.5, then jumped to -0.004; now it is the lag differential mode throughout,
    # without a point off its neighbours' line (rotorbody.stability.tracking.spikes)
    from rotorbody.report.figures import fig10_12
    from rotorbody.report.figures._sweep import _BRANCHES, runs, together

    case = BASE.replace(n_blades=4, advance_ratio=0.2)
    sweep = fig10_12._tracked(case, np.linspace(0.0, 1.0, 11), fig10_12.DAMPED)
    together([sweep])
    real = sweep.real("lag differential")
    drawn = np.isfinite(real)
    assert drawn.mean() > 0.9, sweep.values[~drawn]
    segments = sweep.segments("lag differential")
    assert len(set(segments[drawn] % _BRANCHES)) == 1  # one tracked branch of eigenvalues
    # (a run for each branch of trims: the jump past the resonance's fold breaks the curve)
    for run in runs(real, segments):
        assert spikes(sweep.values[run], real[run]).size == 0
    assert np.all(np.abs(real[drawn]) < 0.02)  # a lag mode's damping, not a flap mode's
    for content in sweep.contents("lag differential"):
        assert max(content, key=content.get) == "lag differential"
