"""Mode labels (CONVENTIONS.md): the names of a configuration's modes and their assignment.

Depends only on the layout of a configuration: the number of blades, the blade model's
coordinate kinds and the body's coordinates (and the inflow states). Every analysis (MBC,
Floquet, the hover and forward-flight modes, the Exudyn model's) labels with these functions.

Content: each eigenvector's energy-weighted content (``diag(T^T M T) |y|^2``, normalised) is
split among the labels; a cyclic pair's content is split into its forward and backward whirl
components, ``y_c + i y_s = A e^{i w t} + B e^{-i w t}``. A whirl of signed fixed-frame
frequency w on harmonic n is progressive if ``w > n Omega_R`` and regressive otherwise (the
rotating frequency nu = |w - n Omega_R|, regressive at |n Omega_R - nu|, progressive at
n Omega_R + nu). Each label then goes to one eigenvalue pair by a maximum-content
assignment (:func:`assign`).

Labels are unique in every mode set. A coordinate whose motion is overdamped has two real
exponents, so a set can have more exponents than labels: the plain labels are assigned first,
over all exponents, and those left over are assigned to the labels' twins, ``(overdamped)``
for a real exponent, ``(2)`` for an oscillating one (:func:`assign`). Each Peters-He inflow
state has its own label (:func:`inflow_labels`):
``inflow collective`` for the uniform (0, 1) state, ``inflow longitudinal`` and ``inflow
lateral`` for the (1, 2) cosine and sine states (the fore-aft and side-to-side gradients,
lambda_1c and lambda_1s), a number for the higher radial states (``inflow collective 2``).

The rule, and where a label is not the dominant content: the assignment maximises the total
content over one-to-one pairings, so a mode's label is its dominant content except where two
modes share one dominant content (a coalescence, or a strong coupling such as the flap
regressive mode with the inflow): then one of them gets the label and the other the best
remaining one. :attr:`analytic.modes.Mode.dominant` is the largest content, and
``Mode.label_agrees`` says whether the label is it; the JSON carries both.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment

from analytic import mbc

BODY_LABELS = {"pitch": "body pitch", "roll": "body roll", "x": "hub x", "y": "hub y"}
# a body coordinate (analytic.system.BODY_COORDINATES) -> its multiblade family
BODY_FAMILIES = {"alpha_p": "pitch", "alpha_r": "roll", "x_h": "x", "y_h": "y"}
INFLOW_LABEL = "inflow"  # the family of the inflow states
OVERDAMPED = " (overdamped)"  # the second real exponent of an overdamped coordinate
SECOND = " (2)"  # a second oscillating exponent of one coordinate (Floquet, dissimilar blades)


def plain(label: str) -> str:
    """The label without its twin's suffix: ``lag collective (overdamped)`` -> ``lag
    collective`` (:func:`assign`)."""
    return label.removesuffix(OVERDAMPED).removesuffix(SECOND)


def inflow_labels(count: int) -> list[str]:
    """The labels of ``count`` Peters-He states in their order (cosine states, then sine, each
    (m, n) m-major, :func:`analytic.inflow.states`); see the module docstring."""
    from analytic.inflow import states

    power = 1
    while len(states(power, "cos")) + len(states(power, "sin")) < count:
        power += 1
    ordered = [(m, n, "cos") for m, n in states(power, "cos")]
    ordered += [(m, n, "sin") for m, n in states(power, "sin")]
    if len(ordered) != count:
        raise ValueError(f"{count} inflow states: valid is a Peters-He truncation's count")
    names = []
    for m, n, kind in ordered:
        if m == 0:
            base = "inflow collective"
        elif m == 1:
            base = "inflow longitudinal" if kind == "cos" else "inflow lateral"
        else:
            base = f"inflow cyclic{m} {kind}"
        radial = (n - m + 1) // 2  # 1 for the lowest radial state of the harmonic
        names.append(base if radial == 1 else f"{base} {radial}")
    return names


def mode_labels(n_blades: int, blade_kinds: Sequence[str], body: Sequence[str]) -> list[str]:
    """Every label of a configuration, one per multiblade coordinate (CONVENTIONS.md).

    A blade model with several coordinates of a kind (an elastic blade's bending modes) has
    families ``lag``, ``lag 2``, ...: the first coordinate of a kind keeps the paper's names.
    """
    labels = []
    for kind in mbc.family_names(blade_kinds):
        labels.append(f"{kind} collective")
        for n in mbc.cyclic_harmonics(n_blades):
            prefix = kind if n == 1 else f"{kind} cyclic{n}"
            labels += [f"{prefix} regressive", f"{prefix} progressive"]
        if n_blades % 2 == 0:
            labels.append(f"{kind} differential")
    labels += [BODY_LABELS[b] for b in body]
    return labels


def layout(
    n_blades: int,
    blade_kinds: Sequence[str],
    body_coordinates: Sequence[str],
    inflow: int = 0,
) -> tuple[list[mbc.MultibladeCoordinate], list[str]]:
    """Multiblade coordinates (then ``inflow`` Peters-He states) and the labels.

    Parameters
    ----------
    n_blades : int
    blade_kinds : sequence of str
        The blade model's ``dof_kinds`` (``"flap"``, ``"lag"``, ...).
    body_coordinates : sequence of str
        The condition's body coordinates (``analytic.system.BODY_COORDINATES``).
    inflow : int
        Number of inflow states after the structure's, one label each (:func:`inflow_labels`).
    """
    body = tuple(BODY_FAMILIES[name] for name in body_coordinates)
    coords = mbc.coordinates(n_blades, tuple(blade_kinds), body)
    labels = mode_labels(n_blades, tuple(blade_kinds), body)
    if inflow:
        names = inflow_labels(inflow)
        coords += [mbc.MultibladeCoordinate(name, INFLOW_LABEL) for name in names]
        labels += names
    return coords, labels


def content(shape, value, coords, weights, labels, rotor_speed, normalize=True) -> np.ndarray:
    """Energy-weighted content of one eigenvector, split among the labels.

    ``normalize=False`` keeps the energies (the Floquet analysis sums them over harmonics).
    """
    share = np.zeros(len(labels))
    omega = abs(value.imag)
    energy = weights * np.abs(shape) ** 2
    if value.imag < 0:
        shape = shape.conj()
    for i, c in enumerate(coords):
        if c.kind in ("collective", "differential"):
            share[labels.index(f"{c.family} {c.kind}")] += energy[i]
        elif c.kind == "body":
            share[labels.index(BODY_LABELS[c.family])] += energy[i]
        elif c.kind == INFLOW_LABEL:
            share[labels.index(c.family)] += energy[i]
        elif c.kind == "cos":
            a, b = shape[i], shape[i + 1]  # the sin partner follows its cos
            pair = energy[i] + energy[i + 1]
            forward = abs(a + 1j * b) ** 2
            backward = abs(np.conj(a) + 1j * np.conj(b)) ** 2
            total = forward + backward
            prefix = c.family if c.harmonic == 1 else f"{c.family} cyclic{c.harmonic}"
            regressive = labels.index(f"{prefix} regressive")
            progressive = labels.index(f"{prefix} progressive")
            f_share = forward / total if total > 0 else 0.0
            forward_label = progressive if omega > c.harmonic * rotor_speed else regressive
            share[forward_label] += pair * f_share
            share[regressive] += pair * (1.0 - f_share)
    total = share.sum()
    return share / total if normalize and total > 0 else share


def assign(
    content: np.ndarray, labels: list[str], real: np.ndarray, real_solutions=None
) -> list[str]:
    """One label per eigenvalue pair, maximising the total content (Hungarian algorithm),
    unique. Where there are more exponents than labels (an overdamped coordinate has two real
    ones), the exponents left over are assigned again, by content, to the labels' twins:
    ``LABEL (overdamped)`` for a real exponent (``real_solutions``), ``LABEL (2)`` otherwise.

    An undamped coalescence (flutter) gives two eigenvalues with the same frequency, opposite
    real parts and identical content, which no content measure can tell apart; a damped one
    gives two eigenvalues both dominated by the rotor label. By convention the rotor label then
    goes to the less stable one (ground resonance is reported as an instability of the lag
    regressive mode, as in the paper).
    """
    order = np.argsort(-real, kind="stable")  # ties resolve toward the least stable first
    rows, cols = linear_sum_assignment(-content[order])
    out = [""] * content.shape[0]
    for r, c in zip(rows, cols, strict=True):
        out[order[r]] = labels[c]
    left = np.array([j for j in order if not out[j]], dtype=int)
    if left.size:  # more exponents than coordinates: overdamped ones, each a label's twin
        single = np.zeros(content.shape[0], bool) if real_solutions is None else real_solutions
        rows, cols = linear_sum_assignment(-content[left])
        for r, c in zip(rows, cols, strict=True):
            j = left[r]
            out[j] = labels[c] + (OVERDAMPED if single[j] else SECOND)
    if not all(out):
        raise ValueError(f"{content.shape[0]} exponents for {len(labels)} labels and their twins")
    # Two eigenvalues dominated by the same rotor label (a coalescence: undamped, with
    # identical content, or damped, with the rotor content largest in both): the rotor label
    # goes to the less stable one, as the paper reports ground resonance.
    is_body = [label in BODY_LABELS.values() for label in out]
    margin = 1e-9 * max(1.0, float(np.abs(real).max()))  # round-off of undamped real parts
    for i in range(len(out)):
        for j in range(len(out)):
            if not (is_body[i] and not is_body[j]) or real[i] <= real[j] + margin:
                continue
            identical = np.abs(content[i] - content[j]).max() < 1e-6
            shared = labels[int(np.argmax(content[i]))] == out[j]
            if identical or shared:
                out[i], out[j] = out[j], out[i]
                is_body[i], is_body[j] = is_body[j], is_body[i]
    return out
