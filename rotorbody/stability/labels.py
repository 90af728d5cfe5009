"""Mode labels (docs/conventions.md): the names of a configuration's modes and their assignment.

Depends only on the layout of a configuration: the number of blades, the blade model's
coordinate kinds and the body's coordinates (and the inflow states). Every analysis (MBC,
Floquet, the hover and forward-flight modes, the Exudyn model's) labels with these functions.

**Content.** A mode's content is its participation factors (Perez-Arriaga, Verghese &
Schweppe, "Selective modal analysis with applications to electric power systems", IEEE Trans.
PAS 101(9), 1982): with right and left eigenvectors v_j and w_j of the first-order system
(``w_j v_j = 1``), coordinate k takes ``p_kj = v_kj w_jk`` summed over its displacement and
its rate (:func:`participation`; over a Floquet mode's revolution, the mean of the periodic
eigenvectors' products). The participations of a mode sum to 1 over the coordinates, and do
not depend on the coordinates' units: an inflow state's share is comparable with a blade
angle's. For an undamped system with a diagonal mass matrix p_kj is the coordinate's share
of the mode's kinetic energy, the measure the labels used before; unlike it, a mode of the
Peters-He inflow is found to be one (an inflow state's "kinetic energy" is no energy). Each
label takes the magnitude of its coordinates' summed participation; a cyclic pair's share is
split between its regressive and progressive labels by its whirl: the eigenvector's energy
in the pair, ``y_c + i y_s = A e^{i w t} + B e^{-i w t}``, is forward and backward whirl, and
a whirl of signed fixed-frame frequency w on harmonic n is progressive if ``w > n Omega_R``
and regressive otherwise (the rotating frequency nu = ``|w - n Omega_R|``, regressive at
``|n Omega_R - nu|``, progressive at n Omega_R + nu). :func:`content` is that energy split, by
label; a model without left eigenvectors uses it as the content itself.

Labels are unique in every mode set. Each Peters-He inflow state has its own label
(:func:`inflow_labels`): ``inflow collective`` for the uniform (0, 1) state, ``inflow
longitudinal`` and ``inflow lateral`` for the (1, 2) cosine and sine states (the fore-aft and
side-to-side gradients, lambda_1c and lambda_1s), a number for the higher radial states
(``inflow collective 2``).

**The rule** (:func:`assign`). A label *agrees* with a mode's content when its share is at
least :data:`AGREEMENT` of the mode's largest share (the *dominant* content; :func:`agrees`).

1. A *neutral root*, an exponent within :data:`NEUTRAL_EXPONENT` of 0 whose content is at
   least :data:`NEUTRAL_CONTENT` the body's, is the free body's attitude (nothing restores it
   without gravity: the roll attitude in hover and in forward flight). It is named ``body
   roll (neutral)`` (``body pitch (neutral)``) and is no body damping; the plain body labels
   go to the body's non-trivial roots (subsidences, body-flap coupled modes, a divergence).
2. The other exponents take the labels in the order of their shares, the largest first (a
   tie to the less stable exponent): each label goes to the exponent with its largest share
   among those not named yet, and only where it agrees with that exponent's content.
3. An exponent left without a label is named after its dominant content, a twin where
   another exponent has that name: ``(overdamped)`` for a real root (an overdamped
   coordinate's second root, or a free body's second real root), else ``(2)``, ``(3)``.
4. Where a body root is less stable than a lag root whose label agrees with the body root's
   content too (a coalescence; or their contents are identical, undamped), the lag label goes
   to the less stable one, as the paper names the ground-resonance mode; a label that no
   longer agrees is then replaced as in rule 3 (beside the ground-resonance band's edge the
   stable partner, 67 % lag regressive, is ``lag regressive (2)``).

Every label therefore agrees with its content. Several exponents can carry one content's
name (in forward flight the body pitch divergence and the pitch-flap mode are both mostly
body pitch: ``body pitch`` and ``body pitch (2)``) and a label can be absent (no root is
mostly the lateral inflow state).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment

from rotorbody.model import mbc

BODY_LABELS = {"pitch": "body pitch", "roll": "body roll", "x": "hub x", "y": "hub y"}
# a body coordinate (rotorbody.model.system.BODY_COORDINATES) -> its multiblade family
BODY_FAMILIES = {"alpha_p": "pitch", "alpha_r": "roll", "x_h": "x", "y_h": "y"}
INFLOW_LABEL = "inflow"  # the family of the inflow states
OVERDAMPED = " (overdamped)"  # the second real exponent of an overdamped coordinate
NEUTRAL = " (neutral)"  # the free body's attitude: an exponent 0 (rule 1)
AGREEMENT = 1.0 / 3.0
"""A label agrees with a mode's content when its share is at least this fraction of the largest
share. Modes that share their contents (a coalescence: at the baseline's ground resonance the
stable partner is 53 % lag regressive, 24 % body roll, 21 % body pitch) agree with either
name; a mode named after a content of less than a third of its dominant one is another mode
(the lag differential curve that followed a flap root, 0 % lag)."""
NEUTRAL_EXPONENT = 1e-8
"""``|s|`` (per rev) below which a root mostly of the body is neutral: the free body's attitude
roots are 0 to round-off (about 1e-15 in hover, 1e-12 from the Floquet multiplier 1)."""
NEUTRAL_CONTENT = 0.99
"""The body's least share of a neutral root (its eigenvector is the attitude alone)."""
GROUND_RESONANCE = ("lag regressive", "body pitch", "body roll")
"""The modes that coalesce in ground (and air) resonance: its root is the least stable of them
(:meth:`rotorbody.stability.modes.ModeSet.least_stable`), whichever carries the lag label."""
_TWIN = re.compile(r" \((overdamped|neutral|\d+)\)$")


def plain(label: str) -> str:
    """The label without its twin's suffix: ``lag collective (overdamped)`` -> ``lag
    collective``, ``body roll (2)`` and ``body roll (neutral)`` -> ``body roll``
    (:func:`assign`)."""
    return _TWIN.sub("", label)


def inflow_labels(count: int) -> list[str]:
    """The labels of ``count`` Peters-He states in their order (cosine states, then sine, each
    (m, n) m-major, :func:`rotorbody.aero.inflow.peters_he.state_labels`); see the module
    docstring. Another inflow model names its states itself (``InflowModel.state_labels``)."""
    from rotorbody.aero.inflow.peters_he import state_labels, states

    power = 1
    while len(states(power, "cos")) + len(states(power, "sin")) < count:
        power += 1
    names = state_labels(power)
    if len(names) != count:
        raise ValueError(f"{count} inflow states: valid is a Peters-He truncation's count")
    return names


def mode_labels(n_blades: int, blade_kinds: Sequence[str], body: Sequence[str]) -> list[str]:
    """Every label of a configuration, one per multiblade coordinate (docs/conventions.md,
    Mode names).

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
    inflow: int | Sequence[str] = 0,
) -> tuple[list[mbc.MultibladeCoordinate], list[str]]:
    """Multiblade coordinates (then ``inflow`` Peters-He states) and the labels.

    Parameters
    ----------
    n_blades : int
    blade_kinds : sequence of str
        The blade model's ``dof_kinds`` (``"flap"``, ``"lag"``, ...).
    body_coordinates : sequence of str
        The condition's body coordinates (``rotorbody.model.system.BODY_COORDINATES``).
    inflow : int
        The inflow states after the structure's: their labels (the inflow model's
        ``state_labels``), or their number for the Peters-He states (:func:`inflow_labels`).
    """
    body = tuple(BODY_FAMILIES[name] for name in body_coordinates)
    coords = mbc.coordinates(n_blades, tuple(blade_kinds), body)
    labels = mode_labels(n_blades, tuple(blade_kinds), body)
    if inflow:
        names = inflow_labels(inflow) if isinstance(inflow, int) else list(inflow)
        coords += [mbc.MultibladeCoordinate(name, INFLOW_LABEL) for name in names]
        labels += names
    return coords, labels


def _label_index(c: mbc.MultibladeCoordinate, labels: list[str]) -> int:
    """The label of a collective, differential, body or inflow coordinate."""
    if c.kind in ("collective", "differential"):
        return labels.index(f"{c.family} {c.kind}")
    if c.kind == "body":
        return labels.index(BODY_LABELS[c.family])
    return labels.index(c.family)  # an inflow state


def _cyclic_labels(c: mbc.MultibladeCoordinate, labels: list[str]) -> tuple[int, int]:
    """The regressive and progressive labels of a cyclic pair (its cosine coordinate)."""
    prefix = c.family if c.harmonic == 1 else f"{c.family} cyclic{c.harmonic}"
    return labels.index(f"{prefix} regressive"), labels.index(f"{prefix} progressive")


def content(shape, value, coords, weights, labels, rotor_speed, normalize=True) -> np.ndarray:
    """Energy-weighted content of one eigenvector, split among the labels.

    ``normalize=False`` keeps the energies (the Floquet analysis sums them over harmonics).
    Used to split a cyclic pair between its whirls (:func:`participation_content`), and as
    the content of a model that gives no left eigenvectors.
    """
    share = np.zeros(len(labels))
    omega = abs(value.imag)
    energy = weights * np.abs(shape) ** 2
    if value.imag < 0:
        shape = shape.conj()
    for i, c in enumerate(coords):
        if c.kind == "sin":
            continue  # with its cos partner
        if c.kind != "cos":
            share[_label_index(c, labels)] += energy[i]
            continue
        a, b = shape[i], shape[i + 1]  # the sin partner follows its cos
        pair = energy[i] + energy[i + 1]
        forward = abs(a + 1j * b) ** 2
        backward = abs(np.conj(a) + 1j * np.conj(b)) ** 2
        total = forward + backward
        regressive, progressive = _cyclic_labels(c, labels)
        f_share = forward / total if total > 0 else 0.0
        forward_label = progressive if omega > c.harmonic * rotor_speed else regressive
        share[forward_label] += pair * f_share
        share[regressive] += pair * (1.0 - f_share)
    total = share.sum()
    return share / total if normalize and total > 0 else share


def participation(right: np.ndarray, left: np.ndarray, n: int, extra: int = 0) -> np.ndarray:
    """Participation of each coordinate in each mode, complex, (..., coordinates, modes).

    ``right`` (..., 2 n + extra, modes) and ``left`` (..., modes, 2 n + extra) are the right
    and left eigenvectors (``left @ right = I``) of a first-order system whose state is n
    coordinates, their n rates and ``extra`` first-order states; a coordinate's participation
    is the sum
    over its displacement and its rate, ``p_kj = v_kj w_jk`` (Perez-Arriaga, Verghese &
    Schweppe 1982). Over the coordinates a mode's participations sum to 1.
    """
    p = right * np.swapaxes(left, -1, -2)
    out = p[..., :n, :] + p[..., n : 2 * n, :]
    return np.concatenate([out, p[..., 2 * n : 2 * n + extra, :]], axis=-2)


def participation_content(energy, participations, coords, labels) -> np.ndarray:
    """A mode's content by label from its participation factors (module docstring).

    ``participations`` (coordinates,), complex: each multiblade coordinate's participation
    (:func:`participation`); a cyclic pair's cos and sin coordinates are summed, and the
    pair's share split between its regressive and progressive labels in the proportion of
    ``energy`` (:func:`content`, by label). Normalised to sum to 1.
    """
    share = np.zeros(len(labels))
    for i, c in enumerate(coords):
        if c.kind == "sin":
            continue
        if c.kind != "cos":
            share[_label_index(c, labels)] += abs(participations[i])
            continue
        pair = abs(participations[i] + participations[i + 1])
        regressive, progressive = _cyclic_labels(c, labels)
        whirl = energy[regressive] + energy[progressive]
        backward = energy[regressive] / whirl if whirl > 0 else 0.5
        share[regressive] += pair * backward
        share[progressive] += pair * (1.0 - backward)
    total = share.sum()
    return share / total if total > 0 else share


def agrees(label: str, content: np.ndarray, labels: list[str]) -> bool:
    """Whether a label agrees with a mode's content: its plain label's share is at least
    :data:`AGREEMENT` of the largest share (module docstring)."""
    own = labels.index(plain(label)) if plain(label) in labels else None
    return own is not None and content[own] >= AGREEMENT * content.max()


def assign(content: np.ndarray, labels: list[str], values, real_solutions=None) -> list[str]:
    """One label per exponent (module docstring, "The rule").

    ``content`` (exponents, labels): each exponent's content; ``values`` the exponents
    (complex); ``real_solutions`` flags those that stand for a real solution alone (default
    the real ones).

    An undamped coalescence (flutter) gives two eigenvalues with the same frequency, opposite
    real parts and identical content, which no content measure can tell apart; a damped one
    gives two eigenvalues both dominated by the rotor label. By convention the rotor label then
    goes to the less stable one (ground resonance is reported as an instability of the lag
    regressive mode, as in the paper).
    """
    values = np.asarray(values, dtype=complex)
    real = values.real
    count = content.shape[0]
    if real_solutions is None:
        real_solutions = np.abs(values.imag) <= 1e-10 * np.maximum(1.0, np.abs(values))
    out = [""] * count
    neutral = _neutral(content, labels, values)
    for j, label in neutral.items():
        out[j] = label + NEUTRAL
    # rule 2: the largest shares first (ties: the less stable root first); only labels that
    # agree with the root's content
    rank = np.argsort(-real, kind="stable")
    pairs = sorted(
        (
            (-content[j, k], position, k)
            for position, j in enumerate(rank)
            if j not in neutral
            for k in range(len(labels))
            if content[j, k] > 0 and content[j, k] >= AGREEMENT * content[j].max()
        ),
    )
    taken: set[str] = set()
    for _, position, k in pairs:
        j = rank[position]
        if not out[j] and labels[k] not in taken:
            out[j] = labels[k]
            taken.add(labels[k])
    for j in rank:  # rule 3's twins: named after the dominant content, which another has
        if not out[j]:
            out[j] = _twin(labels[int(np.argmax(content[j]))], out, bool(real_solutions[j]))
    _coalescences(out, content, labels, real)
    for j in rank:  # a coalescence's partner whose label the content does not bear out
        if j not in neutral and not agrees(out[j], content[j], labels):
            out[j] = _twin(labels[int(np.argmax(content[j]))], out, bool(real_solutions[j]))
    return out


def _neutral(content: np.ndarray, labels: list[str], values: np.ndarray) -> dict[int, str]:
    """The neutral roots and their body labels: exponents within :data:`NEUTRAL_EXPONENT`
    of 0 whose content is at least :data:`NEUTRAL_CONTENT` the body's (the free body's
    attitudes, which nothing restores without gravity)."""
    body = [k for k, label in enumerate(labels) if label in BODY_LABELS.values()]
    if not body:
        return {}
    roots = [
        j
        for j in range(content.shape[0])
        if abs(values[j]) <= NEUTRAL_EXPONENT and content[j, body].sum() >= NEUTRAL_CONTENT
    ]
    if not roots:
        return {}
    rows, cols = linear_sum_assignment(-content[np.ix_(roots, body)])
    return {roots[r]: labels[body[c]] for r, c in zip(rows, cols, strict=True)}


def _coalescences(out: list[str], content: np.ndarray, labels: list[str], real) -> None:
    """Rule 4, in place: a body root less stable than a lag root whose label agrees with the
    body root's content too (a coalescence, as in ground resonance: near the band's edge the
    unstable root is 52 % body pitch and 29 % lag regressive, its stable partner 67 % lag
    regressive), or with identical content (undamped): the lag label goes to the less stable
    one, as the paper reports ground resonance."""
    is_body = [plain(label) in BODY_LABELS.values() for label in out]
    margin = 1e-9 * max(1.0, float(np.abs(real).max()))  # round-off of undamped real parts
    for i in range(len(out)):
        for j in range(len(out)):
            if not (is_body[i] and out[j].startswith("lag ")) or real[i] <= real[j] + margin:
                continue
            identical = np.abs(content[i] - content[j]).max() < 1e-6
            if identical or agrees(out[j], content[i], labels):
                out[i], out[j] = out[j], out[i]
                is_body[i], is_body[j] = is_body[j], is_body[i]


def _twin(label: str, taken: list[str], real_solution: bool) -> str:
    """A free name for a further exponent of ``label``'s content (rule 3): the label itself if
    free, ``label (overdamped)`` for a real root, else the first of ``label (2)``, ``(3)``,
    ... that no exponent has."""
    if label not in taken:
        return label
    if real_solution and label + OVERDAMPED not in taken:
        return label + OVERDAMPED
    k = 2
    while f"{label} ({k})" in taken:
        k += 1
    return f"{label} ({k})"
