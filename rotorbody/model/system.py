"""The Nb-bladed rotor-body system, assembled numerically from the generated components.

State layout (rotating blade coordinates): ``q = [blade 1 dofs, ..., blade Nb dofs, body]``,
blade k's dof d at ``k * nd + d`` (``nd`` = the blade model's dofs, (beta, xi) for the rigid
blade), then ``alpha_p, alpha_r`` for the ground condition, or the hub translations
``x_h, y_h`` for the ``hub`` condition (Coleman & Feingold's body); ``clamped`` has no body
dofs (the body held at zero). Blade k (1-based) is at azimuth
``psi_k = Omega_R tau + 2 pi (k - 1) / Nb``; element k joins blades k and k + 1 (cyclically).

The residual is ``F(tau, q, q', q'') = 0`` with time tau = Omega t (nominal Omega). Its
derivatives (mass ``dF/dq''``, damping ``dF/dq'``, stiffness ``dF/dq``) are taken by the
complex step ``dF/dx = Im F(x + i h) / h`` with h = 1e-30 on each component (Squire & Trapp,
SIAM Review 40(1), 1998): exact to round-off, all perturbations in one vectorised call. About
the zero state (``linearize()`` without a state) the eps^2 code's symbolic zero-state
Jacobians are used instead: the same matrices (tested to 1e-12), several times faster.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal

import numpy as np

from rotorbody.model.blades import BladeModel, get_blade_model
from rotorbody.model.codegen import GeneratedModel, load_model
from rotorbody.model.elements import get_element_model
from rotorbody.model.mbc import PROBE_AZIMUTH
from rotorbody.model.params import RotorBodyParameters
from rotorbody.model.scatter import add_by_rows, columns_scatter, padded_states
from rotorbody.numerics.periodic import TrigonometricInterpolant

Condition = Literal["clamped", "ground", "air", "hub"]
CONDITIONS: tuple[str, ...] = ("clamped", "ground", "air", "hub")
BODY_COORDINATES = {
    "clamped": (),
    "ground": ("alpha_p", "alpha_r"),
    "air": ("alpha_p", "alpha_r"),
    "hub": ("x_h", "y_h"),
}
_STEP = 1e-30


class AerodynamicsNotAvailable(ValueError):
    """An in-vacuo analysis was asked for with lock_number > 0 (aerodynamics on)."""


def require_vacuum(params: RotorBodyParameters, what: str) -> None:
    """Refuse lock_number > 0 for an analysis that has no aerodynamics."""
    if params.lock_number > 0.0:
        raise AerodynamicsNotAvailable(
            f"parameter lock_number={params.lock_number!r} asks for aerodynamics, which "
            f"{what} does not include: valid range is lock_number = 0 (in vacuo); "
            "use --set lock_number=0"
        )


@dataclass(frozen=True)
class LinearSystem:
    """``M q'' + C q' + K q = 0`` at one instant, rotating blade coordinates."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray


class RotorBodySystem:
    """Residual and linearisation of the rotor-body equations for one parameter set.

    Parameters
    ----------
    params : RotorBodyParameters
        The configuration. This is the structural and inertial model: the aerodynamic loads
        and the inflow are added by :mod:`rotorbody.stability.perturbation` (``lock_number`` is not
        read here).
    condition : {"clamped", "ground", "air", "hub"}
        ``clamped``: isolated rotor, body fixed. ``ground``: body pitching and rolling on its
        ground springs. ``air``: the same body free in flight (no springs or dampers).
        ``hub``: a hub translating in its plane on springs and dampers (Coleman & Feingold,
        NACA Report 1351; ``hub_*`` parameters).
    blade_model : str, BladeModel or None
        A registered blade model (:func:`rotorbody.model.blades.registered_models`), or an instance
        of one (its numbers configured on the instance; the class's derivation is reused);
        None: ``params.blade_model``.
    ordering : {"eps2", "exact"}
        The paper's second-order equations or the unordered ones.
    collective_pitch : float
        Blade pitch (rad) at which the root springs are taken where a call gives no ``pitch``.
        It matters only for a blade whose structure turns with the pitch: structural flap-lag
        coupling ``flap_lag_coupling`` R_e != 0 (Ormiston & Hodges, NASA TN D-6753, 1972);
        at zero pitch R_e has no effect. With aerodynamics the trim's control pitch is
        passed per call instead (:mod:`rotorbody.stability.perturbation`).
    """

    def __init__(
        self,
        params: RotorBodyParameters,
        condition: str = "ground",
        blade_model: str | BladeModel | None = None,
        ordering: str = "eps2",
        collective_pitch: float = 0.0,
    ) -> None:
        if condition not in CONDITIONS:
            raise ValueError(
                f"condition={condition!r} is unknown: valid are {', '.join(CONDITIONS)}"
            )
        if not math.isfinite(collective_pitch) or abs(collective_pitch) >= math.pi / 2:
            raise ValueError(
                f"collective_pitch={collective_pitch!r} rad: valid range is |pitch| < pi/2"
            )
        self.params = params
        self.collective_pitch = float(collective_pitch)
        self.condition = condition
        if blade_model is None:
            blade_model = params.blade_model
        self.model = get_blade_model(blade_model)  # a name, or a configured instance
        self.element_law = get_element_model(params.element_model)
        self.generated: GeneratedModel = load_model(
            self.model.name, ordering, self.element_law.name
        )
        self.n_blades = params.n_blades
        self.blade_dofs = len(self.model.dof_names)
        self.body_names = BODY_COORDINATES[condition]
        self.body_dofs = len(self.body_names)
        self._mass_plans: dict = {}  # _mass_scatter's, per component and columns
        hub = condition == "hub"
        self.components = {  # role -> generated component
            "blade": "blade_hub" if hub else "blade",
            "element": "element",
            "element_mass": "element_mass_hub" if hub else "element_mass",
            "body": "hub" if hub else "fuselage",
        }
        self.n_dofs = self.n_blades * self.blade_dofs + self.body_dofs
        nb = self.n_blades
        self.element_first = np.arange(params.n_elements)
        self.element_second = (self.element_first + 1) % nb

    # -------------------------------------------------------------------- parameters
    def symbol_values(self, p: RotorBodyParameters, model, pitch=0.0) -> dict[str, float]:
        """Every symbolic parameter's value for one blade's or element's view ``p`` (the blade
        model's at blade pitch ``pitch``, the element law's)."""
        values = dict(model.parameter_values(p, pitch))
        values.update(h_f=p.hub_height, X_cg=p.cg_offset, Omega_R=p.rotor_speed)
        values.update(h=p.interblade_attachment, L0=p.interblade_length, m_IB=p.interblade_mass)
        values.update(self.element_law.parameter_values(p))
        values.update(
            M_hx=p.hub_mass_x,
            M_hy=p.hub_mass_y,
            K_hx=p.hub_frequency_x**2 * p.hub_mass_x,
            K_hy=p.hub_frequency_y**2 * p.hub_mass_y,
            C_hx=2.0 * p.hub_damping_x * p.hub_frequency_x * p.hub_mass_x,
            C_hy=2.0 * p.hub_damping_y * p.hub_frequency_y * p.hub_mass_y,
        )
        values.update(
            I_xx=p.roll_inertia,
            I_yy=p.pitch_inertia,
            I_zz=p.yaw_inertia,
            I_xz=p.product_inertia,
            K_p=p.pitch_frequency**2 * p.pitch_inertia,
            K_r=p.roll_frequency**2 * p.roll_inertia,
            C_p=2.0 * p.pitch_damping * p.pitch_frequency * p.pitch_inertia,
            C_r=2.0 * p.roll_damping * p.roll_frequency * p.roll_inertia,
        )
        return values

    def _parameters(self, component: str) -> tuple[np.ndarray, ...]:
        """The component's parameters, one array entry per row (blade or element).

        Blade rows see their own overrides (:meth:`RotorBodyParameters.blade`), element rows
        theirs (:meth:`RotorBodyParameters.element`); the arrays broadcast against the states'
        last axis in the generated code.
        """
        p = self.params
        if component in ("blade", "blade_hub"):
            views = [p.blade(k + 1) for k in range(self.n_blades)]
        elif component in ("element", "element_mass", "element_mass_hub"):
            views = [p.element(k + 1) for k in range(p.n_elements)]
        else:
            views = [p]
        pitch = self.collective_pitch if component in ("blade", "blade_hub") else 0.0
        rows = [self.symbol_values(view, self.model, pitch) for view in views]
        if self.condition == "air":  # in flight the ground springs and dampers are absent
            for row in rows:
                row.update(K_p=0.0, K_r=0.0, C_p=0.0, C_r=0.0)
        return tuple(
            np.array([row[name] for row in rows], dtype=float)
            for name in self.generated.parameters(component)
        )

    def azimuths(self, tau: np.ndarray | float) -> np.ndarray:
        """Blade azimuths psi_k = Omega_R tau + 2 pi (k - 1) / Nb, shape (..., Nb)."""
        tau = np.asarray(tau, dtype=float)
        phase = 2.0 * math.pi * np.arange(self.n_blades) / self.n_blades
        return self.params.rotor_speed * tau[..., None] + phase

    # ---------------------------------------------------------------- index bookkeeping
    @cached_property
    def _distinct_rows(self) -> dict[str, bool]:
        """Per component: whether each row's coordinates are distinct, those held at zero
        (-1) aside (:func:`rotorbody.model.scatter.add_by_rows`)."""
        distinct = {}
        for name, (index, _) in self._layout.items():
            kept = [row[row >= 0] for row in index]
            distinct[name] = all(np.unique(k).size == k.size for k in kept)
        return distinct

    @cached_property
    def _layout(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Per component: global index of each coordinate (rows, coords; -1 = held at zero)
        and the blade index whose azimuth it takes."""
        nd, nb = self.blade_dofs, self.n_blades
        names = self.model.dof_names
        body = {c: k for group in BODY_COORDINATES.values() for k, c in enumerate(group)}
        layouts = {}
        for role, component in self.components.items():
            if role == "blade":
                first, second = np.arange(nb), np.arange(nb)
            elif role == "body":
                first = second = np.zeros(1, dtype=int)
            else:
                first, second = self.element_first, self.element_second
            columns = []
            for name in self.generated.coordinates(component):
                if name in body:
                    k = nb * nd + body[name] if name in self.body_names else -1
                    columns.append(np.full(first.size, k))
                elif name in names:
                    columns.append(first * nd + names.index(name))
                else:  # the neighbour's coordinate, name + "_n"
                    columns.append(second * nd + names.index(name.removesuffix("_n")))
            layouts[component] = (np.column_stack(columns), first)
        return layouts

    @cached_property
    def _active_components(self) -> list[tuple[str, tuple]]:
        names = self.components
        active = [(names["blade"], self._parameters(names["blade"]))]
        element = self._parameters("element")
        named = dict(zip(self.generated.parameters("element"), element, strict=True))
        if self.element_law.active(named):
            active.append(("element", element))
        mass = self._parameters(names["element_mass"])
        named = dict(zip(self.generated.parameters(names["element_mass"]), mass, strict=True))
        if np.any(named["m_IB"]):
            active.append((names["element_mass"], mass))
        if self.body_dofs:
            active.append((names["body"], self._parameters(names["body"])))
        return active

    @cached_property
    def _pitch_dependent(self) -> frozenset[str]:
        """The blade parameters whose values turn with the blade pitch (none without
        structural flap-lag coupling), found by evaluating each blade's at two pitches."""
        changed: set[str] = set()
        for k in range(1 if self.params.is_isotropic else self.n_blades):  # (all alike)
            view = self.params.blade(k + 1)
            flat = self.symbol_values(view, self.model)
            pitched = self.symbol_values(view, self.model, 0.3)
            changed |= {n for n in flat if np.any(np.asarray(flat[n]) != pitched[n])}
        return frozenset(changed)

    def _pitched(self, name: str, par: tuple, pitch) -> tuple:
        """Component ``name``'s parameter arrays at the blades' pitch ``pitch`` (..., Nb), rad:
        ``par`` itself unless it is the blade component and the blade model turns with the
        pitch (:attr:`_pitch_dependent`); then those parameters are (..., Nb) arrays."""
        if pitch is None or name != self.components["blade"]:
            return par
        pitch = np.asarray(pitch, dtype=float)
        if pitch.shape[-1:] != (self.n_blades,) or not np.all(np.isfinite(pitch)):
            raise ValueError(
                f"pitch of shape {pitch.shape}: valid is finite, one value per blade (..., "
                f"{self.n_blades}), rad"
            )
        if not self._pitch_dependent:
            return par
        if self.params.is_isotropic:  # one vectorised call for every blade and instant
            values: dict[str, Any] = self.symbol_values(self.params, self.model, pitch)
        else:
            rows = [
                self.symbol_values(self.params.blade(k + 1), self.model, pitch[..., k])
                for k in range(self.n_blades)
            ]
            values = {n: np.stack([row[n] for row in rows], axis=-1) for n in rows[0]}
        return tuple(
            np.asarray(values[n], dtype=float) * np.ones(pitch.shape)
            if n in self._pitch_dependent
            else array
            for n, array in zip(self.generated.parameters(name), par, strict=True)
        )

    # ------------------------------------------------------------------ evaluation
    def residual(self, tau, q, qd, qdd, pitch=None) -> np.ndarray:
        """F(tau, q, q', q''), shape (..., n_dofs); zero on a solution of the equations.

        ``tau`` broadcasts against the leading axes of the states. ``pitch``: the blades'
        pitch angles (..., Nb) rad broadcasting against them, at which the root springs are
        taken (structural flap-lag coupling); None: ``collective_pitch``.
        """
        q, qd, qdd = (np.asarray(v) for v in (q, qd, qdd))
        batch = np.broadcast_shapes(q.shape[:-1], qd.shape[:-1], qdd.shape[:-1], np.shape(tau))
        dtype = np.result_type(q, qd, qdd, float)
        extended = padded_states(batch, self.n_dofs, q, qd, qdd)
        psi = self.azimuths(np.broadcast_to(tau, batch))
        spacing = 2.0 * math.pi / self.n_blades
        total = np.zeros((*batch, self.n_dofs + 1), dtype=dtype)  # last slot absorbs -1
        for name, par in self._active_components:
            par = self._pitched(name, par, pitch)
            index, blade = self._layout[name]
            x: list = [v[..., index[:, j]] for v in extended for j in range(index.shape[1])]
            for argument in self.generated.arguments(name)[3 * index.shape[1] :]:
                x.append(psi[..., blade] if argument == "psi" else spacing)
            out = np.zeros((*batch, *index.shape), dtype=dtype)
            self.generated.function(name)(out, x, par)
            add_by_rows(total, (index,), out, self._distinct_rows[name])
        return total[..., : self.n_dofs]

    def residual_and_mass(self, tau, q, qd, pitch=None, columns=None):
        """F(tau, q, q', 0) and the columns ``columns`` (default all) of the mass matrix
        dF/dq'': shapes (..., n_dofs) and (..., n_dofs, len(columns)).

        F is linear in q'' (see :meth:`mass_matrix`), so a column is exactly the change of F
        with a unit acceleration. Each component is evaluated at q'' = 0 and at a unit
        acceleration of each of its own coordinates among ``columns`` (a blade's 2 for the
        rigid blade against n + 1 evaluations of the whole system), and the differences are
        scattered into the matrix; compiled, its columns kernel gives the value and the
        derivatives in one pass (:meth:`_value_and_columns`). ``pitch`` as in :meth:`residual`.
        """
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        n = self.n_dofs
        batch = np.broadcast_shapes(q.shape[:-1], qd.shape[:-1], np.shape(tau))
        columns = np.arange(n) if columns is None else np.asarray(columns, dtype=np.intp)
        extended = padded_states(batch, self.n_dofs, q, qd, np.zeros(n))
        psi = self.azimuths(np.broadcast_to(tau, batch))
        pitch = None if pitch is None else np.asarray(pitch, dtype=float)
        total = np.zeros((*batch, n + 1))
        mass = np.zeros((*batch, n + 1, columns.size + 1))
        for name, par in self._active_components:
            index, blade = self._layout[name]
            wanted, rows_index, slots = self._mass_scatter(name, columns)
            f0, differences = self._value_and_columns(
                name, par, pitch, index, blade, extended, psi, wanted
            )
            distinct = self._distinct_rows[name]
            add_by_rows(total, (index,), f0, distinct)
            add_by_rows(mass, (rows_index, slots), differences, distinct)
        return total[..., :n], mass[..., :n, : columns.size]

    def _mass_scatter(self, name: str, columns: np.ndarray) -> tuple[list[int], Any, Any]:
        """:func:`rotorbody.model.scatter.columns_scatter` of a component (once per columns)."""
        key = (name, columns.astype(np.intp).tobytes())  # one dtype: its bytes are its values
        if key not in self._mass_plans:
            self._mass_plans[key] = columns_scatter(self._layout[name][0], columns, self.n_dofs)
        return self._mass_plans[key]

    def _columns(self, name: str):
        """A component's compiled columns kernel (:func:`rotorbody.model.c_printer.c_units`);
        None on the NumPy backend."""
        return getattr(self.generated.compiled, f"{name}_columns", None)

    def _value_and_columns(self, name, par, pitch, index, blade, extended, psi, wanted):
        """A component's F at q'' = 0, (..., rows, nc), and its change with a unit
        acceleration of each ``wanted`` coordinate, (..., rows, W, nc) (as
        :meth:`_mass_scatter` scatters them): from the compiled columns kernel in one pass
        where there is one (its derivatives, exact), else F at q'' = 0 and at each unit
        acceleration, the differences (the NumPy code's)."""
        rows, nc = index.shape
        batch = extended[0].shape[:-1]
        columns = self._columns(name)
        if columns is not None:
            par = self._pitched(name, par, pitch)
            x = [v[..., index[:, j]] for v in extended[:2] for j in range(nc)]
            x += [0.0] * nc + self._inputs(name, 3 * nc, psi, blade)
            out = np.zeros((*batch, rows, (1 + nc) * nc))
            columns(out, x, par)
            out = out.reshape(*batch, rows, 1 + nc, nc)
            return out[..., 0, :], out[..., :, 1 + np.asarray(wanted, dtype=int), :]
        par = self._pitched(name, par, None if pitch is None else pitch[..., None, :])
        kick = np.zeros((len(wanted) + 1, nc))  # row 0: q'' = 0; then one unit each
        kick[np.arange(1, len(wanted) + 1), wanted] = 1.0
        x = [v[..., None, index[:, j]] for v in extended[:2] for j in range(nc)]
        x += [kick[:, j, None] for j in range(nc)]  # (K, 1) against (..., 1, rows)
        x += self._inputs(name, 3 * nc, psi, blade, axis=(None,))
        out = np.zeros((*batch, kick.shape[0], rows, nc))
        self.generated.function(name)(out, x, par)
        f0 = out[..., 0, :, :]
        differences = out[..., 1:, :, :] - f0[..., None, :, :]  # (..., W, rows, nc)
        return f0, np.swapaxes(differences, -3, -2)

    def mass_matrix(self, tau, q) -> np.ndarray:
        """The mass matrix M(q) = dF/dq'' at the displacements q, (..., n, n).

        The equations of motion are linear in q'' (the kinetic energy is quadratic in the
        rates, and the ordering keeps that), so M is exact from one real evaluation of F at
        q'' = 0 and at each unit acceleration (compiled: :meth:`residual_and_mass`'s columns);
        it does not depend on q'.
        """
        n = self.n_dofs
        q = np.asarray(q, dtype=float)
        tau = np.asarray(tau, dtype=float)
        if all(self._columns(name) is not None for name, _ in self._active_components):
            return self.residual_and_mass(tau, q, np.zeros(n))[1]  # the compiled columns
        unit = np.concatenate([np.zeros((1, n)), np.eye(n)])
        f = self.residual(tau[..., None], q[..., None, :], np.zeros(n), unit)  # (..., n + 1, n)
        return np.swapaxes(f[..., 1:, :] - f[..., :1, :], -1, -2)

    def linearize(self, tau=0.0, q=None, qd=None, qdd=None, pitch=None) -> LinearSystem:
        """Mass, damping and stiffness matrices about a state (the zero state by default).

        ``tau`` may be an array of k times: the matrices then have shape (k, n, n); ``pitch``
        as in :meth:`residual`, (k, Nb) or (Nb,) (the pitch is an input, not a state). Each
        component is differentiated by the complex step in its own 3 n_c arguments only (all
        perturbations in one vectorised call) and its Jacobian scattered into the system's.
        """
        n = self.n_dofs
        zero = np.zeros(n)
        tau = np.asarray(tau, dtype=float)
        batch = tau.shape
        steady = q is None and qd is None and qdd is None  # the zero state at every time
        q, qd, qdd = (zero if v is None else v for v in (q, qd, qdd))
        extended = padded_states(batch, self.n_dofs, q, qd, qdd)
        psi = self.azimuths(tau)
        total = np.zeros((*batch, 3, (n + 1) * (n + 1)))
        for name, par in self._active_components:
            par = self._pitched(name, par, pitch)
            if steady and self.generated.jacobian(name) is not None:
                self._add_zero_state_jacobian(total, name, par, psi)
            elif steady and "psi" not in self.generated.arguments(name):
                # No azimuth in the component (the element): one evaluation serves every time.
                single = [v[(0,) * len(batch)] for v in extended]
                once = np.zeros((3, (n + 1) * (n + 1)))
                self._add_jacobian(once, name, par, single, psi[(0,) * len(batch)])
                total += once
            else:
                self._add_jacobian(total, name, par, extended, psi)
        total = total.reshape(*batch, 3, n + 1, n + 1)[..., :n, :n]
        return LinearSystem(
            mass=total[..., 2, :, :], damping=total[..., 1, :, :], stiffness=total[..., 0, :, :]
        )

    def _inputs(self, name: str, skip: int, psi, blade, axis=()) -> list:
        """The component's non-state arguments: blade azimuths and the blade spacing."""
        spacing = 2.0 * math.pi / self.n_blades
        inputs = self.generated.arguments(name)[skip:]
        return [psi[(..., *axis, blade)] if a == "psi" else spacing for a in inputs]

    def _scatter(self, total, name, jac) -> None:
        """Add a component's (..., 3, rows, eq, col) Jacobian into ``total``."""
        n = self.n_dofs
        index = self._layout[name][0]
        slot = np.where(index < 0, n, index)
        flat = slot[:, :, None] * (n + 1) + slot[:, None, :]  # (rows, eq, col)
        add_by_rows(total, (flat,), jac, self._distinct_rows[name])

    def linearize_many(self, parameter_sets, tau: float = 0.0) -> LinearSystem:
        """M, C, K about the zero state for many parameter sets at once, (points, n, n).

        Every set must be isotropic (no overrides) with this system's ``n_blades``; they may
        differ in any other parameter. One call of each component's symbolic zero-state
        Jacobian (eps^2 derivation) with the parameters stacked along a leading axis: a
        parameter map costs a few array operations per component, not a linearisation per
        point.
        """
        if self.generated.jacobian(self.components["blade"]) is None:
            raise ValueError(
                f"linearize_many needs the symbolic zero-state Jacobians of ordering 'eps2' "
                f"(this system uses {self.generated.ordering!r}; the zero-state linearisation "
                "is the same for both)"
            )
        sets = list(parameter_sets)
        for p in sets:
            if p.n_blades != self.n_blades or p.blade_overrides or p.element_overrides:
                raise ValueError(
                    "linearize_many: every parameter set must be isotropic with "
                    f"n_blades={self.n_blades} (valid: no blade[k]/element[k] overrides)"
                )
        values = [self.symbol_values(p, self.model) for p in sets]
        if self.condition == "air":
            for row in values:
                row.update(K_p=0.0, K_r=0.0, C_p=0.0, C_r=0.0)
        speeds = np.array([p.rotor_speed for p in sets])
        phase = 2.0 * math.pi * np.arange(self.n_blades) / self.n_blades
        psi = speeds[:, None] * tau + phase  # (points, Nb)
        n = self.n_dofs
        total = np.zeros((len(sets), 3, (n + 1) * (n + 1)))
        for role, name in self.components.items():
            if role == "body" and not self.body_dofs:
                continue
            par = tuple(
                np.array([v[key] for v in values])[:, None]
                for key in self.generated.parameters(name)
            )
            self._add_zero_state_jacobian(total, name, par, psi)
        total = total.reshape(len(sets), 3, n + 1, n + 1)[..., :n, :n]
        return LinearSystem(mass=total[:, 2], damping=total[:, 1], stiffness=total[:, 0])

    def _add_zero_state_jacobian(self, total, name, par, psi) -> None:
        """The symbolic zero-state Jacobian of the eps^2 derivation (no complex step)."""
        index, blade = self._layout[name]
        rows, nc = index.shape
        out = np.zeros((*total.shape[:-2], 3, nc, nc, rows))
        self.generated.jacobian(name)(out, self._inputs(name, 3 * nc, psi, blade), par)
        self._scatter(total, name, np.moveaxis(out, -1, -3))

    def _add_jacobian(self, total, name, par, extended, psi) -> None:
        """Scatter one component's complex-step Jacobian into ``total`` (..., 3, (n+1)^2)."""
        batch = total.shape[:-2]
        index, blade = self._layout[name]
        rows, nc = index.shape
        perturbations = 3 * nc
        kick = np.eye(perturbations) * (1j * _STEP)  # (P, P)
        x = []
        for a, (v, j) in enumerate((v, j) for v in extended for j in range(nc)):
            x.append(v[..., None, index[:, j]] + kick[:, a, None])  # (..., P, rows)
        x += self._inputs(name, perturbations, psi, blade, axis=(None,))
        par = tuple(np.expand_dims(v, -2) if np.ndim(v) > 1 else v for v in par)  # (.., 1, rows)
        out = np.zeros((*batch, perturbations, rows, nc), dtype=complex)
        self.generated.function(name)(out, x, par)
        jac = out.imag.reshape(*batch, 3, nc, rows, nc) / _STEP  # (.., kind, col, row, eq)
        self._scatter(total, name, np.moveaxis(jac, -3, -1))  # (..., kind, row, eq, col)

    def state_matrix(self, tau) -> np.ndarray:
        """First-order ``A(tau)`` of ``x' = A x``, x = (q, q'), about the zero state.

        ``A = [[0, I], [-M^-1 K, -M^-1 C]]``; ``tau`` may be an array of k times, giving
        (k, 2n, 2n) from one vectorised linearisation (the form
        :func:`rotorbody.numerics.floquet.monodromy` calls once for all its Gauss points).
        """
        return first_order(self.linearize(tau))

    def periodic_linearization(self) -> PeriodicLinearization:
        """M, C, K about the zero state as trigonometric polynomials in the azimuth.

        About the zero state every coefficient is a trigonometric polynomial of low degree in
        ``theta = Omega_R tau`` (a blade's position holds the hub rotation once, so products
        in Lagrange's equations hold it at most twice). The matrices are sampled at 2H + 1
        equally spaced azimuths (H = 2 first) and the interpolant checked against a direct
        linearisation at an azimuth off the grid; H doubles until they agree to 1e-11
        relative. Evaluating the polynomial at the hundreds of Gauss points of a Floquet
        analysis then costs a few products instead of a linearisation each.
        """
        omega = self.params.rotor_speed
        probe = PROBE_AZIMUTH * 2.0 * math.pi  # an azimuth off every grid
        for harmonics in (2, 4, 8, 16):
            count = 2 * harmonics + 1
            theta = np.append(2.0 * math.pi * np.arange(count) / count, probe)
            lin = self.linearize(theta / omega)  # one call: the grid and the probe
            samples = np.stack([lin.stiffness, lin.damping, lin.mass], axis=1)  # (N+1, 3, n, n)
            interpolant = TrigonometricInterpolant.through(samples[:count], omega)
            result = PeriodicLinearization(interpolant)
            exact = samples[count]
            error = np.abs(result.coefficients_at(probe / omega) - exact).max()
            scale = max(np.abs(exact).max(), 1.0)
            if error <= 1e-11 * scale:
                return result
        raise RuntimeError(
            f"the zero-state linearisation is not a trigonometric polynomial of degree <= 16 in "
            f"the azimuth (interpolation error {error / scale:.3g}); use state_matrix directly"
        )


def first_order(lin: LinearSystem) -> np.ndarray:
    """``A = [[0, I], [-M^-1 K, -M^-1 C]]`` from (stacks of) M, C, K."""
    n = lin.mass.shape[-1]
    solve = np.linalg.solve(lin.mass, np.concatenate([lin.stiffness, lin.damping], axis=-1))
    a = np.zeros((*lin.mass.shape[:-2], 2 * n, 2 * n))
    a[..., :n, n:] = np.eye(n)
    a[..., n:, :] = -solve
    return a


@dataclass(frozen=True)
class PeriodicLinearization:
    """M, C, K about the zero state as trigonometric polynomials in theta = Omega_R tau.

    ``interpolant`` (:class:`rotorbody.numerics.periodic.TrigonometricInterpolant` over tau) gives
    the stack (stiffness, damping, mass), shape (3, n, n), at any time.
    """

    interpolant: TrigonometricInterpolant

    def coefficients_at(self, tau) -> np.ndarray:
        """(..., 3, n, n): stiffness, damping, mass at the times tau."""
        return self.interpolant(tau)

    def linear_system(self, tau) -> LinearSystem:
        values = self.coefficients_at(tau)
        return LinearSystem(
            mass=values[..., 2, :, :], damping=values[..., 1, :, :], stiffness=values[..., 0, :, :]
        )

    def state_matrix(self, tau) -> np.ndarray:
        """The first-order A(tau), as :meth:`RotorBodySystem.state_matrix`."""
        return first_order(self.linear_system(tau))
