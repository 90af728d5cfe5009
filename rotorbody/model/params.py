"""Rotor-body parameters: the paper's Table 1 baseline, validated, nondimensional.

Every quantity is nondimensional in the normalisation of ``docs/conventions.md``:
lengths per rotor radius R, time per nominal rotor speed Omega (psi = Omega t), inertias per
the blade flap inertia about the hinge I_b, stiffnesses per I_b Omega^2, frequencies per rev.

The defaults are the baseline of the paper's Table 1 (a non-interconnected three-bladed rotor):
Nb = 3, sigma = 0.08, gamma = 7, e = 0, omega_beta0 = 1.05, omega_xi0 = 0.35, omega_p = 0.7,
omega_r = 0.8, h = 0.1, h_f = 0.25, X_cg = 0, I_xx = 6, I_yy = 25, I_xz = 5, C_T/sigma = 0.1,
a = 2 pi, C_d0 = 0.01, f = 0.0125, a 3-state inflow model, omega_h = zeta_IB = mu_IB = 0.

Examples
--------
>>> from rotorbody.model.params import RotorBodyParameters
>>> p = RotorBodyParameters().replace(interblade_stiffness=0.4, lock_number=0.0)
>>> round(p.lag_root_stiffness, 4)
0.1225
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from rotorbody.errors import ParameterError, departures
from rotorbody.model.blades import get_blade_model
from rotorbody.model.blades.base import accepted_names
from rotorbody.model.elements import get_element_model, registered_element_models

__all__ = ["RotorBodyParameters"]


@dataclass(frozen=True)
class FieldSpec:
    """What a parameter means and which values it may take."""

    symbol: str
    description: str
    valid: str
    low: float | None = None  # inclusive lower bound unless low_open
    high: float | None = None  # inclusive upper bound unless high_open
    low_open: bool = False
    high_open: bool = False
    integer: bool = False
    optional: bool = False  # None allowed (the documented default rule applies)
    text: bool = False  # a name (a string), not a number


# One table: paper symbol, meaning and normalisation, valid range. The glossary, the validation
# and the CLI help all read it, so a parameter is documented once.
FIELD_SPECS: dict[str, FieldSpec] = {
    "n_blades": FieldSpec("N_b", "number of blades", "integer >= 2", 2, integer=True),
    "hinge_offset": FieldSpec(
        "e", "flap-lag hinge offset from the shaft, per R", "0 <= e < 1", 0.0, 1.0, high_open=True
    ),
    "flap_frequency": FieldSpec(
        "omega_beta0",
        "isolated-blade rotating flap frequency at nominal speed, per rev",
        "> 0 with implied flap root spring >= 0 (omega_beta0^2 >= 1 + e S*)",
        0.0,
        low_open=True,
    ),
    "lag_frequency": FieldSpec(
        "omega_xi0",
        "isolated-blade rotating lag frequency at nominal speed, per rev",
        "> 0 with implied lag root spring >= 0 (omega_xi0^2 >= e S*)",
        0.0,
        low_open=True,
    ),
    "flap_damping": FieldSpec(
        "zeta_beta",
        "flap root damper, fraction of critical on the nonrotating flap frequency",
        ">= 0",
        0.0,
    ),
    "lag_damping": FieldSpec(
        "zeta_xi",
        "lag root damper, fraction of critical on the nonrotating lag frequency",
        ">= 0",
        0.0,
    ),
    "lag_damper": FieldSpec(
        "C_xi*",
        "lag root damper coefficient C_xi / (I_b Omega), given directly instead of as lag_damping "
        "(for an articulated lag hinge, whose zero spring has no critical damping); "
        "None: from lag_damping",
        "None or >= 0, with lag_damping = 0",
        0.0,
        optional=True,
    ),
    "flap_lag_coupling": FieldSpec(
        "R_e",
        "structural flap-lag coupling: fraction of root flexibility outboard of the pitch bearing",
        "0 <= R_e <= 1",
        0.0,
        1.0,
    ),
    "pitch_lag_coupling": FieldSpec(
        "K_pxi",
        "pitch-lag coupling: blade pitch change per lag-back angle, theta = theta_control - "
        "K_pxi zeta with zeta = -xi (Johnson, Helicopter Theory, sec. 12.2; positive: lag back, "
        "pitch down); the lag angle is the blade model's (the hinge lag xi, or a hingeless "
        "blade's tip lag deflection per length)",
        "-1 <= K_pxi <= 1",
        -1.0,
        1.0,
    ),
    "blade_mass": FieldSpec(
        "M_b*",
        "blade mass M_b R^2 / I_b; None: the uniform blade from hinge to tip, 3 / (1 - e)^2",
        "None or > 0, with S*^2 <= M_b* (the blade's inertia about the hinge is I_b)",
        0.0,
        low_open=True,
        optional=True,
    ),
    "blade_first_moment": FieldSpec(
        "S*",
        "blade first mass moment about the hinge S R / I_b; None: the uniform blade, "
        "3 / (2 (1 - e))",
        "None or > 0, with S*^2 <= M_b*",
        0.0,
        low_open=True,
        optional=True,
    ),
    "interblade_stiffness": FieldSpec(
        "omega_h", "interblade element stiffness, omega_h^2 = K_IB h^2 / (I_b Omega^2)", ">= 0", 0.0
    ),
    "interblade_damping": FieldSpec(
        "zeta_IB",
        "interblade damper, fraction of critical on the nonrotating lag frequency",
        ">= 0",
        0.0,
    ),
    "interblade_mass": FieldSpec(
        "mu_IB", "interblade element mass, mu_IB = M_IB h^2 / I_b", ">= 0", 0.0
    ),
    "interblade_attachment": FieldSpec(
        "h",
        "element attachment distance from the hinge, per R",
        "0 < h <= 1 - e",
        0.0,
        1.0,
        low_open=True,
    ),
    "damper_knee_rate": FieldSpec(
        "v_k",
        "saturating interblade damper (element_model=saturating): the element's rate L' at "
        "the knee, per Omega R (two blades' relative lag rate of about v_k / (h cos(pi/Nb)) "
        "rad per Omega t)",
        "> 0",
        0.0,
        low_open=True,
    ),
    "damper_post_knee_ratio": FieldSpec(
        "beta_k",
        "saturating interblade damper: its slope beyond the knee as a fraction of c_IB",
        "0 <= beta_k <= 1",
        0.0,
        1.0,
    ),
    "damper_smoothing": FieldSpec(
        "delta_k",
        "saturating interblade damper: the knee's rounding, as a fraction of v_k (the "
        "bilinear law is the limit delta_k -> 0)",
        "0 < delta_k <= 1",
        0.0,
        1.0,
        low_open=True,
    ),
    "lock_number": FieldSpec("gamma", "Lock number rho a c R^4 / I_b", ">= 0", 0.0),
    "solidity": FieldSpec(
        "sigma", "rotor solidity N_b c / (pi R)", "0 < sigma <= 1", 0.0, 1.0, low_open=True
    ),
    "lift_slope": FieldSpec("a", "sectional lift-curve slope, per rad", "> 0", 0.0, low_open=True),
    "drag_coefficient": FieldSpec("C_d0", "sectional profile drag coefficient", ">= 0", 0.0),
    "blade_loading": FieldSpec(
        "C_T/sigma",
        "thrust coefficient over solidity at the actual rotor speed",
        "> 0",
        0.0,
        low_open=True,
    ),
    "advance_ratio": FieldSpec(
        "mu", "advance ratio V / (Omega R)", "0 <= mu < 1", 0.0, 1.0, high_open=True
    ),
    "rotor_speed": FieldSpec(
        "Omega_R", "rotor speed as a fraction of nominal", "> 0", 0.0, low_open=True
    ),
    "pitch_frequency": FieldSpec(
        "omega_p", "body pitch frequency on the fuselage pitch inertia alone, per rev", ">= 0", 0.0
    ),
    "roll_frequency": FieldSpec(
        "omega_r", "body roll frequency on the fuselage roll inertia alone, per rev", ">= 0", 0.0
    ),
    "pitch_damping": FieldSpec(
        "zeta_p", "body pitch damper, fraction of critical on omega_p and I_yy", ">= 0", 0.0
    ),
    "roll_damping": FieldSpec(
        "zeta_r", "body roll damper, fraction of critical on omega_r and I_xx", ">= 0", 0.0
    ),
    "hub_height": FieldSpec("h_f", "hub height above the fuselage c.g., per R", "finite"),
    "cg_offset": FieldSpec(
        "X_cg",
        "c.g. distance aft of the hub, per R",
        "-1 < X_cg < 1",
        -1.0,
        1.0,
        low_open=True,
        high_open=True,
    ),
    "roll_inertia": FieldSpec(
        "I_xx", "fuselage roll inertia about its c.g., per I_b", "> 0", 0.0, low_open=True
    ),
    "pitch_inertia": FieldSpec(
        "I_yy", "fuselage pitch inertia about its c.g., per I_b", "> 0", 0.0, low_open=True
    ),
    "product_inertia": FieldSpec(
        "I_xz",
        "fuselage product of inertia sum(x z dm) in the hub frame (x aft, z up), per I_b",
        "finite, with I_xx I_zz > I_xz^2",
    ),
    "yaw_inertia": FieldSpec(
        "I_zz",
        "fuselage yaw inertia about its c.g., per I_b (not in Table 1: it enters only the exact "
        "equations, at third order; default 31, Table 1's I_xx + I_yy, fixed: it does not "
        "follow them)",
        "> 0",
        0.0,
        low_open=True,
    ),
    "fuselage_drag": FieldSpec("f", "fuselage equivalent flat-plate area, per pi R^2", ">= 0", 0.0),
    "hub_mass_x": FieldSpec(
        "M_x*",
        "translating-hub model (condition 'hub'): effective hub mass along x, M_x R^2 / I_b, "
        "without the blades (their mass enters through the equations)",
        "> 0",
        0.0,
        low_open=True,
    ),
    "hub_mass_y": FieldSpec(
        "M_y*",
        "translating-hub model: effective hub mass along y, M_y R^2 / I_b",
        "> 0",
        0.0,
        low_open=True,
    ),
    "hub_frequency_x": FieldSpec(
        "omega_x",
        "translating-hub model: hub frequency along x on the hub mass alone, sqrt(K_x / M_x), "
        "per rev",
        ">= 0",
        0.0,
    ),
    "hub_frequency_y": FieldSpec(
        "omega_y",
        "translating-hub model: hub frequency along y, sqrt(K_y / M_y), per rev",
        ">= 0",
        0.0,
    ),
    "hub_damping_x": FieldSpec(
        "zeta_x",
        "translating-hub model: hub damper along x, fraction of critical on omega_x and M_x",
        ">= 0",
        0.0,
    ),
    "hub_damping_y": FieldSpec(
        "zeta_y", "translating-hub model: hub damper along y, fraction of critical", ">= 0", 0.0
    ),
    "inflow_power": FieldSpec(
        "highest power",
        "Peters-He highest power of r: 1 -> 3 inflow states, 2 -> 6, 3 -> 10, 4 -> 15",
        "integer 1 <= n <= 12",
        1,
        12,
        integer=True,
    ),
    "blade_model": FieldSpec(
        "-",
        "the blade model of the analytic equations (docs/blade-models.md): rigid (the paper's), "
        "elastic, elastic-N, elastic-hinged, elastic-hinged-N",
        "a registered blade model name",
        text=True,
    ),
    "element_model": FieldSpec(
        "-",
        "the interblade element law (rotorbody.model.elements): linear (the paper's spring "
        "and damper), or one registered from Python",
        "a registered element law name",
        text=True,
    ),
}


BLADE_PROPERTIES: tuple[str, ...] = (
    "flap_frequency",
    "lag_frequency",
    "flap_damping",
    "lag_damping",
    "lag_damper",
    "flap_lag_coupling",
    "blade_mass",
    "blade_first_moment",
)
"""Properties one blade may override (``blade[k].NAME``)."""

ELEMENT_PROPERTIES: tuple[str, ...] = (
    "interblade_stiffness",
    "interblade_damping",
    "interblade_mass",
    "damper_knee_rate",
    "damper_post_knee_ratio",
    "damper_smoothing",
)
"""Properties one interblade element may override (``element[k].NAME``)."""

_OVERRIDE = re.compile(r"^\s*(blade|element)\[(-?\d+)\]\.(\w+)\s*$")


@dataclass(frozen=True)
class RotorBodyParameters:
    """One rotor-body configuration, nondimensional (docs/conventions.md), Table 1 defaults.

    Parameters
    ----------
    n_blades : int
        Number of blades N_b (>= 2).
    hinge_offset : float
        Coincident flap-lag hinge offset e, per R.
    flap_frequency, lag_frequency : float
        Isolated-blade rotating flap and lag frequencies omega_beta0, omega_xi0 at nominal
        speed, per rev. The root springs follow from them (see ``flap_root_stiffness``).
    flap_damping, lag_damping : float
        Root dampers zeta_beta, zeta_xi as fractions of critical on the nonrotating frequency.
    lag_damper : float or None
        Lag root damper coefficient C_xi / (I_b Omega) given directly (None: from
        ``lag_damping``). An articulated lag hinge (zero spring, Hammond 1974) needs it: the
        fraction of critical damping of a zero spring is undefined.
    flap_lag_coupling : float
        Structural flap-lag coupling R_e (Ormiston & Hodges, NASA TN D-6753, 1972): the
        fraction of the root flexibility outboard of the pitch bearing.
    pitch_lag_coupling : float
        Pitch-lag coupling K_pxi: the aerodynamics see the pitch theta_control + K_pxi x the
        blade's lead angle (:meth:`rotorbody.model.blades.base.BladeModel.lag_angle_weights`), i.e.
        theta = theta_control - K_pxi zeta with zeta the lag-back angle (Johnson 1980).
    blade_mass, blade_first_moment : float or None
        Blade mass M_b R^2 / I_b and first moment S R / I_b about the hinge (the inertia about
        the hinge is I_b, the unit); None: the uniform blade from hinge to tip.
    interblade_stiffness, interblade_damping, interblade_mass : float
        Interblade element omega_h, zeta_IB and mu_IB (the paper's definitions).
    interblade_attachment : float
        Distance h of the element pins from the hinge, per R.
    damper_knee_rate, damper_post_knee_ratio, damper_smoothing : float
        The saturating interblade damper's knee v_k (the element's rate L' per Omega R), its
        slope beyond the knee as a fraction of c_IB, and the knee's rounding as a fraction of
        v_k (``element_model="saturating"``, :mod:`rotorbody.model.elements.saturating`).
    lock_number, solidity, lift_slope, drag_coefficient, blade_loading, advance_ratio : float
        Aerodynamic parameters gamma, sigma, a, C_d0, C_T/sigma, mu.
    rotor_speed : float
        Omega_R, fraction of the nominal rotor speed.
    pitch_frequency, roll_frequency, pitch_damping, roll_damping : float
        Ground-contact body springs and dampers omega_p, omega_r, zeta_p, zeta_r.
    hub_height, cg_offset : float
        h_f (hub above the c.g.) and X_cg (c.g. aft of the hub), per R.
    roll_inertia, pitch_inertia, product_inertia, yaw_inertia : float
        Fuselage inertias I_xx, I_yy, I_xz, I_zz about its c.g., per I_b.
    fuselage_drag : float
        Fuselage flat-plate area f, per pi R^2.
    hub_mass_x, hub_mass_y, hub_frequency_x, hub_frequency_y, hub_damping_x, hub_damping_y
        The translating-hub body of Coleman & Feingold (NACA Report 1351), used by the
        condition ``"hub"``: effective hub masses M R^2 / I_b without the blades, frequencies
        sqrt(K / M) per rev and dampers as fractions of critical, on the hub mass alone. Not in
        the paper; the defaults are illustrative.
    inflow_power : int
        Peters-He highest power (1 -> 3 inflow states).
    blade_model : str
        The analytic blade model (``rigid``, the paper's; ``elastic``, ``elastic-hinged``, ...:
        docs/blade-models.md); every analysis that is not given a model explicitly uses it.
    element_model : str
        The interblade element law (``linear``, the paper's spring and damper:
        :mod:`rotorbody.model.elements`).
    blade_overrides, element_overrides : tuple of (k, name, value)
        Anisotropic rotors (docs/conventions.md): blade k's (1-based) property ``name`` is
        ``value``; element k joins blades k and k + 1. Set them with
        ``with_overrides(["blade[2].lag_damping=0"])``; :meth:`blade` and :meth:`element` give
        the parameters one blade or element sees.

    Examples
    --------
    >>> from rotorbody.model.params import RotorBodyParameters
    >>> params = RotorBodyParameters(interblade_stiffness=0.4)
    >>> params.n_blades, params.lag_frequency, params.interblade_stiffness
    (3, 0.35, 0.4)
    >>> RotorBodyParameters(lag_frequency=-1.0)
    Traceback (most recent call last):
    ...
    rotorbody.errors.ParameterError: parameter lag_frequency=-1.0 is invalid: valid range is > 0 ...
    """

    n_blades: int = 3
    hinge_offset: float = 0.0
    flap_frequency: float = 1.05
    lag_frequency: float = 0.35
    flap_damping: float = 0.0
    lag_damping: float = 0.0
    lag_damper: float | None = None
    flap_lag_coupling: float = 0.0
    pitch_lag_coupling: float = 0.0
    blade_mass: float | None = None
    blade_first_moment: float | None = None
    interblade_stiffness: float = 0.0
    interblade_damping: float = 0.0
    interblade_mass: float = 0.0
    interblade_attachment: float = 0.1
    damper_knee_rate: float = 0.002
    damper_post_knee_ratio: float = 0.0
    damper_smoothing: float = 0.02
    lock_number: float = 7.0
    solidity: float = 0.08
    lift_slope: float = 2.0 * math.pi
    drag_coefficient: float = 0.01
    blade_loading: float = 0.1
    advance_ratio: float = 0.0
    rotor_speed: float = 1.0
    pitch_frequency: float = 0.7
    roll_frequency: float = 0.8
    pitch_damping: float = 0.0
    roll_damping: float = 0.0
    hub_height: float = 0.25
    cg_offset: float = 0.0
    roll_inertia: float = 6.0
    pitch_inertia: float = 25.0
    product_inertia: float = 5.0
    yaw_inertia: float = 31.0
    fuselage_drag: float = 0.0125
    hub_mass_x: float = 100.0
    hub_mass_y: float = 100.0
    hub_frequency_x: float = 0.5
    hub_frequency_y: float = 0.5
    hub_damping_x: float = 0.0
    hub_damping_y: float = 0.0
    inflow_power: int = 1
    blade_model: str = "rigid"
    element_model: str = "linear"
    blade_overrides: tuple[tuple[int, str, float], ...] = ()
    element_overrides: tuple[tuple[int, str, float], ...] = ()

    def __post_init__(self) -> None:
        validate(self)

    # ----------------------------------------------------------------- construction
    def replace(self, **changes: Any) -> RotorBodyParameters:
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Field names to their new values.

        Returns
        -------
        RotorBodyParameters
            The copy, validated (an unknown name or a value out of range raises ParameterError).

        Examples
        --------
        >>> from rotorbody.model.params import RotorBodyParameters
        >>> RotorBodyParameters().replace(rotor_speed=0.9).rotor_speed
        0.9
        """
        _check_names(changes)
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_mapping(
        cls, values: Mapping[str, Any], base: RotorBodyParameters | None = None
    ) -> RotorBodyParameters:
        """Build from a mapping of names to values, the rest from ``base`` (Table 1 if None).

        Keys are field names or per-blade / per-element overrides ``"blade[2].lag_damping"``
        (the form :meth:`as_dict` writes, so a manifest round-trips).
        """
        plain = {k: v for k, v in values.items() if not _OVERRIDE.match(str(k))}
        _check_names(plain)
        changes = {k: _coerce(k, v) for k, v in plain.items()}
        start = cls(**changes) if base is None else dataclasses.replace(base, **changes)
        overrides = [(k, v) for k, v in values.items() if _OVERRIDE.match(str(k))]
        return start.with_overrides(f"{k}={v}" for k, v in overrides)

    @classmethod
    def from_toml(
        cls, path: str | Path, base: RotorBodyParameters | None = None
    ) -> RotorBodyParameters:
        """Read a TOML file: names at the top level or in a ``[parameters]`` table; the rest
        from ``base`` (Table 1 if None)."""
        with open(path, "rb") as handle:
            data = tomllib.load(handle)
        if "parameters" in data and isinstance(data["parameters"], dict):
            extra = set(data) - {"parameters"}
            if extra:
                name = sorted(extra)[0]
                raise ParameterError(name, data[name], ", ".join(FIELD_SPECS), unknown=True)
            data = data["parameters"]
        return cls.from_mapping(data, base)

    def with_overrides(self, assignments: Iterable[str]) -> RotorBodyParameters:
        """Apply CLI-style ``name=value`` strings (``--set``).

        Parameters
        ----------
        assignments : iterable of str
            ``name=value``, also ``blade[k].name=value`` and ``element[k].name=value`` (k 1-based,
            docs/conventions.md).

        Returns
        -------
        RotorBodyParameters
            The copy, validated.

        Examples
        --------
        >>> from rotorbody.model.params import RotorBodyParameters
        >>> changes = ["rotor_speed=1.1", "blade[2].lag_damping=0.02"]
        >>> params = RotorBodyParameters().with_overrides(changes)
        >>> params.rotor_speed, params.blade_overrides
        (1.1, ((2, 'lag_damping', 0.02),))
        """
        changes: dict[str, Any] = {}
        blades = dict(((k, n), v) for k, n, v in self.blade_overrides)
        elements = dict(((k, n), v) for k, n, v in self.element_overrides)
        for text in assignments:
            name, sep, value = text.partition("=")
            name = name.strip()
            if not sep:
                raise ValueError(
                    f"--set {text!r} has no value: give NAME=VALUE, such as n_blades=4"
                )
            if "[" in name and not _OVERRIDE.match(name):
                raise ValueError(
                    f"--set {text!r}: {name!r} is not blade[k].NAME or element[k].NAME with an "
                    "integer k (1-based, docs/conventions.md)"
                )
            match = _OVERRIDE.match(name)
            if match:
                kind, index, prop = match.group(1), int(match.group(2)), match.group(3)
                allowed = BLADE_PROPERTIES if kind == "blade" else ELEMENT_PROPERTIES
                if prop not in allowed:
                    raise ParameterError(name, value, ", ".join(allowed), unknown=True)
                target = blades if kind == "blade" else elements
                target[(index, prop)] = _coerce(prop, value.strip())
                continue
            _check_names({name: value})
            changes[name] = _coerce(name, value.strip())
        changes["blade_overrides"] = tuple((k, n, v) for (k, n), v in sorted(blades.items()))
        changes["element_overrides"] = tuple((k, n, v) for (k, n), v in sorted(elements.items()))
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        """Field names to values, in declaration order (for JSON and manifests).

        Returns
        -------
        dict of str to object
            The fields, then the overrides as ``"blade[k].name": value`` entries.
        """
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name in FIELD_SPECS}
        for k, name, value in self.blade_overrides:
            out[f"blade[{k}].{name}"] = value
        for k, name, value in self.element_overrides:
            out[f"element[{k}].{name}"] = value
        return out

    # --------------------------------------------------------------- anisotropy
    def blade(self, k: int) -> RotorBodyParameters:
        """The parameters blade k sees: the rotor's with its own overrides applied.

        Its root springs and dampers then follow from its own frequencies
        (docs/conventions.md, Per-blade and per-element overrides).

        Parameters
        ----------
        k : int
            The blade, 1-based.

        Returns
        -------
        RotorBodyParameters
            Blade k's parameters, without overrides.

        Examples
        --------
        >>> from rotorbody.model.params import RotorBodyParameters
        >>> params = RotorBodyParameters().with_overrides(["blade[2].lag_damping=0.02"])
        >>> params.blade(1).lag_damping, params.blade(2).lag_damping
        (0.0, 0.02)
        """
        _check_index("blade", k, self.n_blades)
        if not self.blade_overrides and not self.element_overrides:
            return self  # the same values: no view to build (and validate) again
        own: dict[str, Any] = {n: v for i, n, v in self.blade_overrides if i == k}
        return dataclasses.replace(self, blade_overrides=(), element_overrides=(), **own)

    def element(self, k: int) -> RotorBodyParameters:
        """The parameters interblade element k (joining blades k and k + 1) sees.

        Only the element's own properties change: its damper's scale stays the rotor-wide
        ``sqrt(K_xi*)`` (docs/conventions.md, Per-blade and per-element overrides).

        Parameters
        ----------
        k : int
            The element, 1-based.

        Returns
        -------
        RotorBodyParameters
            Element k's parameters, without overrides.
        """
        _check_index("element", k, self.n_elements)
        if not self.blade_overrides and not self.element_overrides:
            return self  # the same values: no view to build (and validate) again
        own: dict[str, Any] = {n: v for i, n, v in self.element_overrides if i == k}
        return dataclasses.replace(self, blade_overrides=(), element_overrides=(), **own)

    def far_from_table1(self) -> str:
        """The parameters more than a factor 10 from the paper's Table 1 (the defaults).

        Returns
        -------
        str
            As ``"lock_number=1e+10 (Table 1: 7)"``, comma-separated; what convergence failures name
            (:func:`rotorbody.errors.departures`).

        Examples
        --------
        >>> from rotorbody.model.params import RotorBodyParameters
        >>> RotorBodyParameters(lock_number=1e10).far_from_table1()
        'lock_number=1e+10 (Table 1: 7)'
        """
        return departures(self.as_dict(), RotorBodyParameters().as_dict())

    @property
    def thrust_target(self) -> float:
        """The trims' thrust in nominal units, T / (rho pi R^2 (Omega R)^2) = C_T Omega_R^2 with
        C_T = ``blade_loading * solidity`` at the actual rotor speed (docs/conventions.md,
        Normalisation: a rotor-speed sweep at fixed C_T changes the thrust as Omega_R^2, as
        the paper's Figs. 5-7 hold C_T = 0.008 at every speed)."""
        return self.blade_loading * self.solidity * self.rotor_speed**2

    @property
    def is_isotropic(self) -> bool:
        """True when no override changes a value (an override equal to the default is none)."""
        blades = all(getattr(self, n) == v for _, n, v in self.blade_overrides)
        elements = all(getattr(self, n) == v for _, n, v in self.element_overrides)
        return blades and elements

    # ----------------------------------------------------------- derived quantities
    @property
    def effective_blade_mass(self) -> float:
        """M_b R^2 / I_b: ``blade_mass``, or 3 / (1 - e)^2 for the uniform blade."""
        return _blade_mass(self)

    @property
    def effective_blade_first_moment(self) -> float:
        """S* = S R / I_b: ``blade_first_moment``, or 3 / (2 (1 - e)) for the uniform blade."""
        return _first_moment(self)

    @property
    def flap_root_stiffness(self) -> float:
        """K_beta / (I_b Omega^2) = omega_beta0^2 - 1 - e S*  (docs/conventions.md, Blade)."""
        return _flap_root_stiffness(self.flap_frequency, self.hinge_offset, _first_moment(self))

    @property
    def lag_root_stiffness(self) -> float:
        """K_xi / (I_b Omega^2) = omega_xi0^2 - e S*  (docs/conventions.md, Blade)."""
        return _lag_root_stiffness(self.lag_frequency, self.hinge_offset, _first_moment(self))

    @property
    def flap_root_damping(self) -> float:
        """C_beta / (I_b Omega) = 2 zeta_beta sqrt(K_beta*)."""
        return 2.0 * self.flap_damping * math.sqrt(self.flap_root_stiffness)

    @property
    def lag_root_damping(self) -> float:
        """C_xi / (I_b Omega) = 2 zeta_xi sqrt(K_xi*), or ``lag_damper`` when given."""
        if self.lag_damper is not None:
            return float(self.lag_damper)
        return 2.0 * self.lag_damping * math.sqrt(self.lag_root_stiffness)

    @property
    def interblade_damping_coefficient(self) -> float:
        """C_IB h^2 / (I_b Omega) = 2 zeta_IB sqrt(K_xi*)."""
        return 2.0 * self.interblade_damping * math.sqrt(self.lag_root_stiffness)

    @property
    def interblade_length(self) -> float:
        """Undeformed element length L0 = 2 (e + h) sin(pi / Nb), per R."""
        return (
            2.0
            * (self.hinge_offset + self.interblade_attachment)
            * math.sin(math.pi / self.n_blades)
        )

    @property
    def n_elements(self) -> int:
        """Number of interblade elements: Nb (cyclic), one for Nb = 2 (both pairs coincide)."""
        return 1 if self.n_blades == 2 else self.n_blades


def _blade_mass(p: RotorBodyParameters) -> float:
    if p.blade_mass is not None:
        return float(p.blade_mass)
    return 3.0 / (1.0 - p.hinge_offset) ** 2


def _first_moment(p: RotorBodyParameters) -> float:
    if p.blade_first_moment is not None:
        return float(p.blade_first_moment)
    return 1.5 / (1.0 - p.hinge_offset)


def _flap_root_stiffness(flap_frequency: float, hinge_offset: float, first_moment: float) -> float:
    return flap_frequency**2 - 1.0 - hinge_offset * first_moment


def _lag_root_stiffness(lag_frequency: float, hinge_offset: float, first_moment: float) -> float:
    return lag_frequency**2 - hinge_offset * first_moment


def _check_names(values: Mapping[str, Any]) -> None:
    for name in values:
        if name not in FIELD_SPECS:
            raise ParameterError(name, values[name], ", ".join(FIELD_SPECS), unknown=True)


def _coerce(name: str, value: Any) -> Any:
    """Turn a CLI/TOML value into the field's type, or raise naming the parameter."""
    spec = FIELD_SPECS[name]
    if spec.text:
        return str(value).strip()
    if spec.optional and (value is None or (isinstance(value, str) and value.lower() == "none")):
        return None
    try:
        if isinstance(value, bool):
            raise TypeError
        number = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, spec.valid) from None
    if spec.integer:
        if not math.isfinite(number) or number != int(number):
            raise ParameterError(name, value, spec.valid)
        return int(number)
    return number


# a parameter that names a registered model: its lookup and the valid names
_REGISTERED: dict[str, tuple[Any, Any]] = {
    "blade_model": (get_blade_model, accepted_names),
    "element_model": (get_element_model, registered_element_models),
}


def _validate_name(name: str, value: Any, spec: FieldSpec) -> None:
    if name in _REGISTERED:
        lookup, valid = _REGISTERED[name]
        if not isinstance(value, str):
            raise ParameterError(name, value, ", ".join(valid()))
        try:
            lookup(value)
        except ValueError:
            raise ParameterError(name, value, ", ".join(valid())) from None
    elif not isinstance(value, str):
        raise ParameterError(name, value, spec.valid)


def validate(p: RotorBodyParameters) -> None:
    """Check every field against FIELD_SPECS and the cross-field rules; raise ParameterError."""
    for f in fields(p):
        if f.name not in FIELD_SPECS:
            continue
        spec = FIELD_SPECS[f.name]
        value = getattr(p, f.name)
        if value is None and spec.optional:
            continue
        if spec.text:
            _validate_name(f.name, value, spec)
            continue
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ParameterError(f.name, value, spec.valid)
        if spec.integer and not isinstance(value, int):
            raise ParameterError(f.name, value, spec.valid)
        if not math.isfinite(value):
            raise ParameterError(f.name, value, spec.valid)
        if spec.low is not None and (value < spec.low or (spec.low_open and value == spec.low)):
            raise ParameterError(f.name, value, spec.valid)
        if spec.high is not None and (value > spec.high or (spec.high_open and value == spec.high)):
            raise ParameterError(f.name, value, spec.valid)
    mass, moment = _blade_mass(p), _first_moment(p)
    if moment**2 > mass:
        name = "blade_first_moment" if p.blade_first_moment is not None else "blade_mass"
        raise ParameterError(
            name,
            getattr(p, name),
            f"S*^2 <= M_b* (Cauchy-Schwarz with the unit inertia; here S* = {moment:.6g}, "
            f"M_b* = {mass:.6g})",
        )
    if p.lag_damper is not None and p.lag_damping != 0.0:
        raise ParameterError(
            "lag_damper",
            p.lag_damper,
            "None when lag_damping is given (two definitions of one damper): set lag_damping=0",
        )
    centrifugal = p.hinge_offset * moment  # e S*
    if _flap_root_stiffness(p.flap_frequency, p.hinge_offset, moment) < 0.0:
        raise ParameterError(
            "flap_frequency",
            p.flap_frequency,
            f"omega_beta0 >= sqrt(1 + e S*) = {math.sqrt(1 + centrifugal):.6g} "
            "(else the implied flap root spring is negative)",
        )
    if _lag_root_stiffness(p.lag_frequency, p.hinge_offset, moment) < 0.0:
        raise ParameterError(
            "lag_frequency",
            p.lag_frequency,
            f"omega_xi0 >= sqrt(e S*) = {math.sqrt(centrifugal):.6g} "
            "(else the implied lag root spring is negative)",
        )
    if p.interblade_attachment > 1.0 - p.hinge_offset:
        raise ParameterError(
            "interblade_attachment",
            p.interblade_attachment,
            f"0 < h <= 1 - e = {1 - p.hinge_offset:g}",
        )
    if p.roll_inertia * p.yaw_inertia <= p.product_inertia**2:
        raise ParameterError(
            "product_inertia",
            p.product_inertia,
            f"|I_xz| < sqrt(I_xx I_zz) = {math.sqrt(p.roll_inertia * p.yaw_inertia):.6g}",
        )
    _validate_overrides(p)


def _check_index(kind: str, k: Any, count: int) -> None:
    if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= count:
        raise ParameterError(f"{kind}[{k}]", k, f"{kind} index 1 <= k <= {count}")


def _validate_overrides(p: RotorBodyParameters) -> None:
    for kind, overrides, allowed, count in (
        ("blade", p.blade_overrides, BLADE_PROPERTIES, p.n_blades),
        ("element", p.element_overrides, ELEMENT_PROPERTIES, p.n_elements),
    ):
        if not isinstance(overrides, tuple):
            raise ParameterError(f"{kind}_overrides", overrides, "a tuple of (k, name, value)")
        for entry in overrides:
            k, name, value = entry
            _check_index(kind, k, count)
            if name not in allowed:
                raise ParameterError(f"{kind}[{k}].{name}", value, ", ".join(allowed), unknown=True)
        for k in sorted({entry[0] for entry in overrides}):
            try:
                (p.blade if kind == "blade" else p.element)(k)
            except ParameterError as error:
                raise ParameterError(
                    f"{kind}[{k}].{error.name}", error.value, error.valid
                ) from None
