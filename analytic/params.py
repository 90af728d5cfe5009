"""Rotor-body parameters: the paper's Table 1 baseline, validated, nondimensional.

Every quantity is nondimensional in the normalisation of ``shared/design/CONVENTIONS.md``:
lengths per rotor radius R, time per nominal rotor speed Omega (psi = Omega t), inertias per
the blade flap inertia about the hinge I_b, stiffnesses per I_b Omega^2, frequencies per rev.

The defaults are the baseline of the paper's Table 1 (a non-interconnected three-bladed rotor):
Nb = 3, sigma = 0.08, gamma = 7, e = 0, omega_beta0 = 1.05, omega_xi0 = 0.35, omega_p = 0.7,
omega_r = 0.8, h = 0.1, h_f = 0.25, X_cg = 0, I_xx = 6, I_yy = 25, I_xz = 5, C_T/sigma = 0.1,
a = 2 pi, C_d0 = 0.01, f = 0.0125, a 3-state inflow model, omega_h = zeta_IB = mu_IB = 0.

Examples
--------
>>> from analytic.params import RotorBodyParameters
>>> p = RotorBodyParameters().replace(interblade_stiffness=0.4, lock_number=0.0)
>>> round(p.lag_root_stiffness, 4)
0.1225
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any


class ParameterError(ValueError):
    """A parameter is unknown, not finite, or outside its valid range.

    The message always names the parameter, the offending value and the valid range.
    """

    def __init__(self, name: str, value: Any, valid: str, unknown: bool = False) -> None:
        self.name = name
        self.value = value
        self.valid = valid
        if unknown:
            message = f"parameter {name!r} is unknown: valid names are {valid}"
        else:
            message = f"parameter {name}={value!r} is invalid: valid range is {valid}"
        super().__init__(message)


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
    "flap_lag_coupling": FieldSpec(
        "R_e",
        "structural flap-lag coupling: fraction of root flexibility outboard of the pitch bearing",
        "0 <= R_e <= 1",
        0.0,
        1.0,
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
    "lock_number": FieldSpec("gamma", "Lock number rho a c R^4 / I_b", ">= 0", 0.0),
    "solidity": FieldSpec(
        "sigma", "rotor solidity N_b c / (pi R)", "0 < sigma <= 1", 0.0, 1.0, low_open=True
    ),
    "lift_slope": FieldSpec("a", "sectional lift-curve slope, per rad", "> 0", 0.0, low_open=True),
    "drag_coefficient": FieldSpec("C_d0", "sectional profile drag coefficient", ">= 0", 0.0),
    "blade_loading": FieldSpec(
        "C_T/sigma", "thrust coefficient over solidity", "> 0", 0.0, low_open=True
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
        "equations, at third order; default I_xx + I_yy)",
        "> 0",
        0.0,
        low_open=True,
    ),
    "fuselage_drag": FieldSpec("f", "fuselage equivalent flat-plate area, per pi R^2", ">= 0", 0.0),
    "inflow_power": FieldSpec(
        "highest power",
        "Peters-He highest power of r: 1 -> 3 inflow states, 2 -> 6, 3 -> 10, 4 -> 15",
        "integer 1 <= n <= 12",
        1,
        12,
        integer=True,
    ),
}


@dataclass(frozen=True)
class RotorBodyParameters:
    """One rotor-body configuration, nondimensional (CONVENTIONS.md), Table 1 defaults.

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
    flap_lag_coupling : float
        Structural flap-lag coupling R_e (Ormiston & Hodges, NASA TN D-6753, 1972): the
        fraction of the root flexibility outboard of the pitch bearing.
    interblade_stiffness, interblade_damping, interblade_mass : float
        Interblade element omega_h, zeta_IB and mu_IB (the paper's definitions).
    interblade_attachment : float
        Distance h of the element pins from the hinge, per R.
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
    inflow_power : int
        Peters-He highest power (1 -> 3 inflow states).
    """

    n_blades: int = 3
    hinge_offset: float = 0.0
    flap_frequency: float = 1.05
    lag_frequency: float = 0.35
    flap_damping: float = 0.0
    lag_damping: float = 0.0
    flap_lag_coupling: float = 0.0
    interblade_stiffness: float = 0.0
    interblade_damping: float = 0.0
    interblade_mass: float = 0.0
    interblade_attachment: float = 0.1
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
    inflow_power: int = 1

    def __post_init__(self) -> None:
        validate(self)

    # ----------------------------------------------------------------- construction
    def replace(self, **changes: Any) -> RotorBodyParameters:
        """A copy with some fields changed (validated; unknown names raise ParameterError)."""
        _check_names(changes)
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> RotorBodyParameters:
        """Build from a mapping of field names to values, Table 1 for the rest."""
        _check_names(values)
        return cls(**{k: _coerce(k, v) for k, v in values.items()})

    @classmethod
    def from_toml(cls, path: str | Path) -> RotorBodyParameters:
        """Read a TOML file: field names at the top level or in a ``[parameters]`` table."""
        with open(path, "rb") as handle:
            data = tomllib.load(handle)
        if "parameters" in data and isinstance(data["parameters"], dict):
            extra = set(data) - {"parameters"}
            if extra:
                name = sorted(extra)[0]
                raise ParameterError(name, data[name], ", ".join(FIELD_SPECS), unknown=True)
            data = data["parameters"]
        return cls.from_mapping(data)

    def with_overrides(self, assignments: Iterable[str]) -> RotorBodyParameters:
        """Apply CLI-style ``name=value`` strings."""
        changes: dict[str, Any] = {}
        for text in assignments:
            name, sep, value = text.partition("=")
            name = name.strip()
            if not sep:
                raise ParameterError(text, None, "an assignment name=value")
            _check_names({name: value})
            changes[name] = _coerce(name, value.strip())
        return dataclasses.replace(self, **changes) if changes else self

    def as_dict(self) -> dict[str, Any]:
        """Field names to values, in declaration order (for JSON and manifests)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    # ----------------------------------------------------------- derived quantities
    @property
    def blade_mass(self) -> float:
        """M_b R^2 / I_b = 3 / (1 - e)^2 for the uniform blade from hinge to tip."""
        return 3.0 / (1.0 - self.hinge_offset) ** 2

    @property
    def blade_first_moment(self) -> float:
        """S* = S R / I_b = 3 / (2 (1 - e)), first mass moment about the hinge."""
        return 1.5 / (1.0 - self.hinge_offset)

    @property
    def flap_root_stiffness(self) -> float:
        """K_beta / (I_b Omega^2) = omega_beta0^2 - 1 - e S*  (CONVENTIONS.md)."""
        return _flap_root_stiffness(self.flap_frequency, self.hinge_offset)

    @property
    def lag_root_stiffness(self) -> float:
        """K_xi / (I_b Omega^2) = omega_xi0^2 - e S*  (CONVENTIONS.md)."""
        return _lag_root_stiffness(self.lag_frequency, self.hinge_offset)

    @property
    def flap_root_damping(self) -> float:
        """C_beta / (I_b Omega) = 2 zeta_beta sqrt(K_beta*)."""
        return 2.0 * self.flap_damping * math.sqrt(self.flap_root_stiffness)

    @property
    def lag_root_damping(self) -> float:
        """C_xi / (I_b Omega) = 2 zeta_xi sqrt(K_xi*)."""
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


def _flap_root_stiffness(flap_frequency: float, hinge_offset: float) -> float:
    return flap_frequency**2 - 1.0 - hinge_offset * 1.5 / (1.0 - hinge_offset)


def _lag_root_stiffness(lag_frequency: float, hinge_offset: float) -> float:
    return lag_frequency**2 - hinge_offset * 1.5 / (1.0 - hinge_offset)


def _check_names(values: Mapping[str, Any]) -> None:
    for name in values:
        if name not in FIELD_SPECS:
            raise ParameterError(name, values[name], ", ".join(FIELD_SPECS), unknown=True)


def _coerce(name: str, value: Any) -> Any:
    """Turn a CLI/TOML value into the field's type, or raise naming the parameter."""
    spec = FIELD_SPECS[name]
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


def validate(p: RotorBodyParameters) -> None:
    """Check every field against FIELD_SPECS and the cross-field rules; raise ParameterError."""
    for f in fields(p):
        spec = FIELD_SPECS[f.name]
        value = getattr(p, f.name)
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
    centrifugal = p.hinge_offset * 1.5 / (1.0 - p.hinge_offset)  # e S* of the uniform blade
    if _flap_root_stiffness(p.flap_frequency, p.hinge_offset) < 0.0:
        raise ParameterError(
            "flap_frequency",
            p.flap_frequency,
            f"omega_beta0 >= sqrt(1 + e S*) = {math.sqrt(1 + centrifugal):.6g} "
            "(else the implied flap root spring is negative)",
        )
    if _lag_root_stiffness(p.lag_frequency, p.hinge_offset) < 0.0:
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
