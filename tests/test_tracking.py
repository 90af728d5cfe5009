"""Mode tracking along omega_h sweeps: one label, one continuous eigenvalue branch.

References: the baseline in-vacuo ground resonance (the paper's Table 1 rotor, lag regressive
coalescing with body pitch at omega_h = 0 and separating near omega_h = 0.19, see
tests/test_modes.py); eigenvalues of a matrix depending continuously on a parameter are
continuous (Kato, *Perturbation Theory for Linear Operators*, 1966, II.5.1), so a correctly
tracked branch has no jump larger than its neighbours' steps.
"""

import numpy as np
import pytest

from rotorbody.analysis import in_vacuo_modes, modes
from rotorbody.model.params import RotorBodyParameters
from rotorbody.stability.tracking import track

STIFFNESS = np.linspace(0.0, 0.8, 81)  # omega_h, step 0.01


def _sweep(base):
    sets = [
        in_vacuo_modes(base.replace(interblade_stiffness=float(w)), "ground") for w in STIFFNESS
    ]
    return sets, track(sets, STIFFNESS, "interblade_stiffness")


def _largest_jump(values):
    return float(np.abs(np.diff(values)).max())


def test_baseline_coalescence_labels_are_continuous():
    sets, tracked = _sweep(RotorBodyParameters(lock_number=0.0))
    lag = tracked.eigenvalues[:, tracked.labels.index("lag regressive")]
    pitch = tracked.eigenvalues[:, tracked.labels.index("body pitch")]
    # Coalesced at omega_h = 0 (same frequency, opposite real parts; the unstable one is the
    # lag regressive mode by convention) ...
    assert lag[0].real > 0.04 and pitch[0].real == pytest.approx(-lag[0].real, abs=1e-9)
    assert lag[0].imag == pytest.approx(pitch[0].imag, abs=1e-9)
    # ... separated beyond the threshold, the lag regressive branch is the lower, falling one.
    separated = STIFFNESS > 0.2
    assert np.all(lag[separated].imag < pitch[separated].imag)
    assert np.all(np.diff(lag[separated].imag) < 0)
    # The sequence of labels: the tracked lag regressive mode is the content's lag regressive
    # mode at every point of this sweep, and every branch is continuous.
    column = tracked.labels.index("lag regressive")
    assert list(tracked.content_labels[:, column]) == ["lag regressive"] * STIFFNESS.size
    for j in range(len(tracked.labels)):
        assert _largest_jump(tracked.eigenvalues[:, j]) < 0.02, tracked.labels[j]


def test_tracking_follows_branches_where_content_labels_jump():
    # A softer lag (regressive frequency 0.75 at omega_h = 0) with lag dampers: the lag
    # regressive mode sweeps down through body roll and body pitch, and the two body modes
    # exchange character, so labelling each point by content alone swaps their labels.
    base = RotorBodyParameters(lock_number=0.0, lag_frequency=0.25, lag_damping=0.02)
    sets, tracked = _sweep(base)
    # the branches a continuation with ten times finer steps follows (Kato: the eigenvalues
    # are continuous in omega_h, so a fine enough step cannot change branch): the same roots
    # at every shared point (measured: identical, 0.0), and each branch's largest step
    # shrinks with the step (measured 0.0136 -> 0.00144 for body roll, 0.0084 -> 0.00091 for
    # lag regressive): a continuous branch, not a jump between roots
    fine = np.linspace(STIFFNESS[0], STIFFNESS[-1], 10 * (STIFFNESS.size - 1) + 1)
    reference = track(
        [in_vacuo_modes(base.replace(interblade_stiffness=float(w)), "ground") for w in fine],
        fine,
        "interblade_stiffness",
    )
    for j, label in enumerate(tracked.labels):
        branch = reference.eigenvalues[:, reference.labels.index(label)]
        assert np.abs(tracked.eigenvalues[:, j] - branch[::10]).max() < 1e-12, label
        coarse_jump = _largest_jump(tracked.eigenvalues[:, j])
        assert _largest_jump(branch) <= 0.15 * coarse_jump + 1e-12, label
    for label in ("body pitch", "body roll"):
        # the eigenvalue each point's own labels call ``label`` (where one does: a point's
        # label can be absent, rotorbody.stability.labels rule 3)
        by_content = np.array([m[label].eigenvalue for m in sets if label in m.labels])
        assert _largest_jump(by_content) > 0.04  # the content labels jump between branches
        column = tracked.labels.index(label)
        # the tracked one does not: its largest step is the branch's (above), measured
        # 0.0136 (body roll) and 0.0023 (body pitch) at this step of 0.01
        assert _largest_jump(tracked.eigenvalues[:, column]) < 0.015
        assert len(set(tracked.content_labels[:, column])) > 1  # its character changes
    assert tracked.real("body pitch").shape == STIFFNESS.shape


def test_bad_sweeps():
    sets = [in_vacuo_modes(RotorBodyParameters(lock_number=0.0), "ground")]
    with pytest.raises(ValueError, match="equal length"):
        track(sets, [0.0, 1.0])
    other = in_vacuo_modes(RotorBodyParameters(lock_number=0.0, n_blades=4), "ground")
    with pytest.raises(ValueError, match="degrees of freedom"):
        track([sets[0], other], [0.0, 1.0])
    with pytest.raises(KeyError, match="tracked"):
        track(sets, [0.0]).real("hub x")


def test_refinement_halves_ambiguous_steps_and_stays_on_the_branch():
    # The equivalent non-interconnected rotor of Fig. 14 in flight: its lag regressive
    # frequency falls towards 0 near omega_h = 1.1, beside the free body's real roll roots and
    # the inflow's slow modes, where the pairing of a 0.1 step is ambiguous. The reference is
    # the same continuation in steps of 0.0025 (Kato: eigenvalues continuous in the parameter).
    from rotorbody.report.figures.fig14 import equivalent

    base = RotorBodyParameters()
    asked = []

    def at(w):
        return modes(equivalent(base.replace(interblade_stiffness=float(w))), "air")

    def between(w):
        asked.append(w)
        return at(w)

    fine = np.linspace(1.0, 1.4, 161)
    reference = track([at(w) for w in fine], fine)
    coarse = np.linspace(1.0, 1.4, 5)
    refined = track([at(w) for w in coarse], coarse, modes_at=between)
    every = [int(round((w - 1.0) / 0.0025)) for w in coarse]
    label = "lag regressive"
    want = np.stack([reference.real(label)[every], reference.frequency(label)[every]])
    got = np.stack([refined.real(label), refined.frequency(label)])
    assert np.abs(got - want).max() < 1e-9
    assert asked and all(1.0 < w < 1.4 for w in asked)  # it did halve steps, inside the range


def test_a_real_pair_reports_its_less_stable_root():
    # where a pair is real, real(label) is the larger root (the less stable, as a complex
    # pair's common real part): a made-up sweep of one pair splitting on the real axis
    from rotorbody.stability.tracking import TrackedModes

    eigen = np.array([[-0.1 + 0.2j, -0.1 - 0.2j], [-0.05 + 0j, -0.15 + 0j]])
    contents = np.array([[{"m": 1.0}] * 2] * 2, dtype=object)
    kinds = np.array([[False, False], [True, True]])
    tracked = TrackedModes(
        "x", np.array([0.0, 1.0]), ("m", "m'"), eigen, eigen.astype(object), contents, kinds
    )
    assert tracked.real("m").tolist() == [-0.1, -0.05]
    assert tracked.real("m'").tolist() == [-0.1, -0.15]
    # a pair met on the real axis: continuity no longer says which root is the mode
    assert tracked.identified("m").tolist() == [True, False]


def test_spikes_finds_a_lone_point_and_passes_extrema_and_corners():
    from rotorbody.stability.tracking import spikes

    x = np.linspace(0.0, 2.0, 41)
    assert spikes(x, np.sin(3 * x)).size == 0 and spikes(x, np.abs(x - 1.0)).size == 0
    y = np.sin(3 * x)
    y[10] += 0.3
    assert spikes(x, y).tolist() == [10]
