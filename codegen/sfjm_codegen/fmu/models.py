"""The sfjm FMUs as :class:`~sfjm_codegen.fmu.spec.FmuSpec` objects, built from the registry.

* ``sfjm_plant`` (FMI 2.0 CS), ``sfjm_plant_fmi3`` (3.0 CS): the plant, one RK4 step per sample (any
  communication step: a remainder is an RK4 step of its length).
* ``sfjm_plant_me`` (FMI 3.0 ME), ``sfjm_plant_me_fmi2`` (2.0 ME): the continuous plant with time events
  and directional derivatives (CasADi forward mode).
* ``sfjm_controller`` (2.0 CS), ``sfjm_controller_fmi3`` (3.0 CS): the implementable controller sampled at dt.
* ``sfjm_closed_loop`` (2.0 CS), ``sfjm_closed_loop_fmi3`` (3.0 CS): plant + controller with Case 2 built in
  (the loop of :func:`sfjm_sym.embedded.sil_reference.sampled_closed_loop`) and fault inputs.
* ``sfjm_reference`` (2.0 CS), ``sfjm_reference_fmi3`` (3.0 CS): the scenario's reference sampled at t_k.

Every CasADi function emitted here is a composition of library expressions with the parameters as
symbolic inputs: plant parameters (:func:`sfjm_sym.embedded.sampled.plant_rk4_expr`,
``rhs_function``), controller gains (:func:`sfjm_sym.embedded.sampled.controller_step_expr` on a scheme
whose configuration holds symbols), switch times and amplitudes (:mod:`sfjm_codegen.fmu.switches`).
At the default values they are checked bitwise against the registry before anything is emitted.
Dependencies are read from CasADi sparsity.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, cast

import casadi as cs
import numpy as np

from sfjm_sym.control.sliding_mode import (
    DEFAULT_OMEGA,
    zero_dynamics_coefficients,
)
from sfjm_sym.core.layout import P, R, SignalVector, U, W, X, Y, Z, rate_unit
from sfjm_sym.embedded.registry import PLAUSIBLE, EmbeddedSet, embedded_set
from sfjm_sym.embedded.sampled import (
    closed_loop_initial_state,
    closed_loop_sample,
    controller_step_expr,
    plant_rk4_expr,
    plant_rk4_piece,
)
from sfjm_sym.model.params import _NON_NEGATIVE, _STRICTLY_POSITIVE  # the validity rules of Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.simulation.observer_schemes import ImplementableScheme

from .spec import FmiKind, FmuSpec, SpecError, Var, vr_macro
from .switches import AmplitudeParam, SwitchTable, amplitude_table, check_against_registry, exo_gated, switch_table

__all__ = ["GAINS", "SURFACE", "all_specs", "der_name", "in_name", "observer_gain_names", "signal_vars", "start_name"]

#: the controller gains exposed as tunable parameters (ControllerConfig fields; u_max when finite):
#: name -> (rule, description)
GAINS: dict[str, tuple[str, str]] = {
    "beta1": ("> 0", "beta_1 of (49), (51): weight of s in sigma"),
    "beta2": ("> 0", "beta_2 of (49), (51): weight of ds/dt in sigma"),
    "beta3": ("> 0", "beta_3 of (49), (51): weight of the integral of s in sigma"),
    "k_a": (">= 0", "k_a of (52): linear gain of u_n"),
    "eta": (">= 0", "eta of (52): switching gain offset of u_n"),
    "gamma": (">= 0", "gamma of (53): adaptation rate of k_xi"),
    "rho": (">= 0", "rho of (57): deadzone of the adaptation"),
    "eps": ("> 0", "boundary layer of the switching function tanh(sigma/eps) of (52) (Remark 15)"),
    "u_max": ("> 0", "actuator limit: u is clipped to [-u_max, u_max] with anti-windup"),
}

#: the sliding surface's parameters exposed as tunable parameters: the coefficients (a2, a1, a0) of the zero
#: dynamics s^3 + a2 s^2 + a1 s + a0 of s = 0 (ControllerConfig.zero_dynamics, which set the weights
#: lambda = [a2, (a0 - a2 a41)/a41, 1, (a1 - a41)/a41] of (48), E16) and the surface-offset rate c (E21):
#: name -> (rule, description); a0 > a2 c_g and a1 a2 > a0 are checked as well (Routh-Hurwitz)
SURFACE: dict[str, tuple[str, str]] = {
    "zero_dynamics_a2": ("> 0", "a2 of the zero dynamics s^3 + a2 s^2 + a1 s + a0 of s = 0; lambda_theta_m = a2"),
    "zero_dynamics_a1": ("> 0", "a1 of the zero dynamics of s = 0; lambda_w_l = (a1 - a41)/a41"),
    "zero_dynamics_a0": ("> 0", "a0 of the zero dynamics of s = 0; lambda_theta_l = (a0 - a2 a41)/a41"),
    "surface_offset_rate": (">= 0", "c of the surface offset phi(t) = s(0) exp(-c t) (E21); 0: the printed (48)"),
}

NX = len(X)  #: plant states (θ_m, θ_l, w_m, w_l); also the number of outputs y
NW = len(W)  #: exogenous signals w of the model


def start_name(fmu_name: str) -> str:
    """Name of the start-value parameter of the FMU variable ``fmu_name`` (``z_v_hat`` -> ``z_v_hat_start``).

    Parameters
    ----------
    fmu_name : str
        An FMU variable name (:meth:`sfjm_sym.core.layout.SignalVector.fmu_name`).

    Returns
    -------
    str
        ``fmu_name + "_start"``.

    Examples
    --------
    >>> start_name(Z.fmu_name("int_s"))
    'z_int_s_start'
    """
    return f"{fmu_name}_start"


def in_name(fmu_name: str) -> str:
    """Name of the closed-loop FMU's input added to the built-in signal ``fmu_name`` (``u_f`` -> ``u_f_in``).

    Parameters
    ----------
    fmu_name : str
        An exogenous signal's FMU name.

    Returns
    -------
    str
        ``fmu_name + "_in"``.

    Examples
    --------
    >>> in_name(W.fmu_name("u_f"))
    'u_f_in'
    """
    return f"{fmu_name}_in"


def der_name(fmu_name: str) -> str:
    """Name of the time derivative of the FMU state ``fmu_name`` (``theta_m`` -> ``der(theta_m)``).

    Parameters
    ----------
    fmu_name : str
        An FMU state variable name.

    Returns
    -------
    str
        ``der(<fmu_name>)``, the FMI convention.

    Examples
    --------
    >>> der_name(X.fmu_name("w_l"))
    'der(w_l)'
    """
    return f"der({fmu_name})"


def signal_vars(
    vec: SignalVector,
    causality: str,
    variability: str,
    note: str | None = None,
    starts: float | Sequence[float] | None = None,
    initial: str | None = None,
    count: int | None = None,
    names: Sequence[str] | None = None,
) -> list[Var]:
    """FMU variables of the entries of ``vec``: name, unit and description from the signal table.

    Parameters
    ----------
    vec : SignalVector
        A vector of :mod:`sfjm_sym.core.layout`.
    causality, variability : str
        FMI causality and variability of every variable.
    note : str, optional
        Appended to each description after ``"; "`` (what the variable is in this FMU).
    starts : sequence of float or float, optional
        Start values (one per entry, or one for all).
    initial : str, optional
        FMI ``initial`` attribute.
    count : int, optional
        Only the first ``count`` entries (e.g. the reference values of ``R`` without their rates).
    names : sequence of str, optional
        FMU names instead of the table's (e.g. :func:`in_name` of each).

    Returns
    -------
    list of Var
        One per entry, named :meth:`~sfjm_sym.core.layout.SignalVector.fmu_name`; the description is the
        table's (``"<description>; <note>"`` with a note).

    Examples
    --------
    >>> [(v.name, v.unit, v.description) for v in signal_vars(Z, "output", "continuous", count=1)]
    [('z_theta_m_hat', 'rad', 'observer estimate of the motor angle')]
    """
    sigs = vec.signals[: len(vec) if count is None else count]
    values: list[float | None]
    if starts is None:
        values = [None] * len(sigs)
    elif isinstance(starts, int | float):
        values = [float(starts)] * len(sigs)
    else:
        values = [float(v) for v in starts]
    fmu_names = [vec.fmu_name(s.name) for s in sigs] if names is None else list(names)
    return [
        Var(
            n,
            causality,
            variability,
            s.description if note is None else f"{s.description}; {note}",
            s.unit,
            v,
            initial=initial,
            nominal=_NOMINAL.get(s.unit) if vec is X else None,
        )
        for s, v, n in zip(sigs, values, fmu_names, strict=True)
    ]


#: nominal magnitudes of the plant states (rad; rad/s: on Case 2 |w| < 15 rad/s)
_NOMINAL = {"rad": 1.0, "rad/s": 10.0}


#: value-reference macros of the first variable of each block the model C indexes from
_VR_X, _VR_Y, _VR_W, _VR_R, _VR_Z, _VR_P = (vr_macro(v.fmu_names[0]) for v in (X, Y, W, R, Z, P))
_VR_U = vr_macro(U.fmu_names[0])
_VR_W_IN = vr_macro(in_name(W.fmu_names[0]))
_VR_Z_START = vr_macro(start_name(Z.fmu_names[0]))
_VR_DER_X = vr_macro(der_name(X.fmu_names[0]))
_U = U.fmu_names[0]


# ------------------------------------------------------------------ variable helpers
def _states(x0) -> list[Var]:
    return signal_vars(X, "output", "continuous", "plant state, start value settable", x0, initial="exact")


def _outputs_y() -> list[Var]:
    return signal_vars(Y, "output", "continuous", "y = x + D_s u_s + D_N d_s")


def _exo_inputs(what: str) -> list[Var]:
    return signal_vars(W, "input", "continuous", what, 0.0)


def _u(causality: str, note: str | None = None) -> Var:
    (v,) = signal_vars(U, causality, "continuous", note, None if causality == "output" else 0.0)
    return v


def _switch_params(table: SwitchTable, tunable: bool) -> list[Var]:
    """Switch times: tunable in a CS FMU (a change applies from the next step), fixed in an ME FMU (its time events
    are scheduled from them)."""
    note = "; a change applies from the next step" if tunable else "; fixed: the time events are scheduled from it"
    return [
        Var(p.name, "parameter", "tunable" if tunable else "fixed", p.description + note, "s", p.value, min=0.0)
        for p in table.params
    ]


def _amp_params(amps: tuple[AmplitudeParam, ...]) -> list[Var]:
    return [
        Var(a.name, "parameter", "tunable", a.description + "; a change applies from the next step", a.unit, a.value)
        for a in amps
    ]


def _plant_params(es: EmbeddedSet, note: str) -> list[Var]:
    out = signal_vars(
        P, "parameter", "tunable", f"plant parameter, preset {es.params.name}; {note}", es.params.vector()
    )
    for v in out:
        v.min, v.nominal = 0.0, abs(float(v.start)) or 1.0  # type: ignore[arg-type]
    return out


def _rule_checks(names: Sequence[str], rules: dict[str, str], what: str) -> str:
    """C statements refusing a value of ``names`` that breaks its rule ("> 0" / ">= 0")."""
    return "\n".join(
        f"    if (!(m->v[{vr_macro(n)}] {rules[n][:-2]} 0.0)) {{ "
        f'logError(m, "{what} {n} = %g must be {rules[n]}", m->v[{vr_macro(n)}]); return Error; }}'
        for n in names
        if n in rules
    )


_PLANT_RULES = {n: "> 0" for n in _STRICTLY_POSITIVE} | {n: ">= 0" for n in _NON_NEGATIVE}


def _check_plant_c() -> str:
    return (
        "static Status check_plant(ModelInstance *m) {\n"
        + _rule_checks(P.fmu_names, _PLANT_RULES, "parameter")
        + "\n    return OK;\n}\n"
    )


def _c_call(fn: str, args: Sequence[str], res: Sequence[str]) -> str:
    """C lines calling the CasADi function ``fn`` with argument / result pointers."""
    lines = [f"    m->arg[{i}] = {a};" for i, a in enumerate(args)]
    lines += [f"    m->res[{i}] = {r};" for i, r in enumerate(res)]
    lines.append(f'    if (callCasadi(m, {fn}, "{fn}") != OK) return Error;')
    return "\n".join(lines)


def _scenario_flag() -> Var:
    return Var(
        "scenario",
        "parameter",
        "fixed",
        "true: add the built-in Case 2 signals w(t) (with the switch times below) to the w inputs",
        None,
        True,
        type="Boolean",
    )


def _exact_flag(default: bool) -> Var:
    return Var(
        "exact_switches",
        "parameter",
        "fixed",
        "true: every RK4 stage of a step takes the signal segments active at the step's start, so a switch on "
        "the sample grid acts exactly at its time (as the ME plant); false: each stage selects the segment at "
        "its own time, the convention of the Python sampled loop and the embedded C SIL (sfjm_sil_sample: the "
        "last stage of the sample that ends at a switch already sees the new segment, an O(dt) error there)",
        None,
        default,
        type="Boolean",
    )


def _deps(expr: cs.SX, inputs: dict[str, cs.SX]) -> list[str]:
    """Names of the scalar inputs ``expr`` (scalar SX) structurally depends on."""
    return [n for n, s in inputs.items() if cs.depends_on(expr, s)]


def _scalars(names, sym: cs.SX) -> dict[str, cs.SX]:
    return {n: sym[i] for i, n in enumerate(names)}


def _check_switches_c(table: SwitchTable, first_vr_name: str) -> str:
    """C body validating that every signal's boundaries stay strictly increasing."""
    lines = [
        "static Status check_switches(ModelInstance *m) {",
        f"    const double *T = &m->v[{vr_macro(first_vr_name)}];",
        "    (void)T;",
    ]
    for sig, chain in table.chains.items():
        for a, b in zip(chain, chain[1:]):
            ea = f"T[{int(a[1])}]" if a[0] == "param" else repr(a[1])
            eb = f"T[{int(b[1])}]" if b[0] == "param" else repr(b[1])
            na = table.params[int(a[1])].name if a[0] == "param" else repr(a[1])
            nb = table.params[int(b[1])].name if b[0] == "param" else repr(b[1])
            lines.append(
                f'    if (!({ea} < {eb})) {{ logError(m, "switch times of {sig} must increase: '
                f'{na} = %g, {nb} = %g", {ea}, {eb}); return Error; }}'
            )
    lines += ["    return OK;", "}", ""]
    return "\n".join(lines)


@dataclass(frozen=True)
class _Scenario:
    """The symbols of a scenario FMU: switch times T, amplitudes A, the on flag, the w inputs, the plant p."""

    es: EmbeddedSet
    table: SwitchTable
    amps: tuple[AmplitudeParam, ...]
    T: cs.SX
    A: cs.SX
    on: cs.SX
    w_in: cs.SX
    p: cs.SX

    @classmethod
    def of(cls, es: EmbeddedSet, table: SwitchTable, amps: tuple[AmplitudeParam, ...]) -> _Scenario:
        return cls(
            es,
            table,
            amps,
            cs.SX.sym("T", table.n),
            cs.SX.sym("A", len(amps)),
            cs.SX.sym("on"),
            cs.SX.sym("w_in", NW),
            cs.SX.sym("p", len(P)),
        )

    def w(self, t: cs.SX, tg: cs.SX | None = None, switchable: bool = True) -> cs.SX:
        """w = (on ? scenario(t) : 0) + w_in, the scenario with the switch times T and amplitudes A."""
        built_in = exo_gated(self.es.scenario, self.table, t, t if tg is None else tg, self.T, self.A, self.amps)
        if switchable:
            built_in = cs.if_else(self.on, built_in, cs.SX.zeros(NW))
        return built_in + self.w_in

    def knowns(self, with_on: bool = True) -> dict[str, cs.SX]:
        """Parameter name -> symbol (for dependencies at initialisation)."""
        out = {**_scalars(P.fmu_names, self.p), **_scalars([q.name for q in self.table.params], self.T)}
        out.update(_scalars([a.name for a in self.amps], self.A))
        if with_on:
            out["scenario"] = self.on
        return out


def observer_gain_names(rows: int = 8, cols: int = NX) -> list[str]:
    """Names ``L_<row>_<col>`` (1-based, row-major) of the implementable observer gain's entries.

    Parameters
    ----------
    rows, cols : int
        Shape of L (8 estimates x̂, v̂, d̂_l, û_s, d̂_s by 4 measured outputs y).

    Returns
    -------
    list of str
        ``["L_1_1", "L_1_2", ...]``.

    Examples
    --------
    >>> observer_gain_names()[:2], observer_gain_names()[-1]
    (['L_1_1', 'L_1_2'], 'L_8_4')
    """
    return [f"L_{i + 1}_{j + 1}" for i in range(rows) for j in range(cols)]


@dataclass(frozen=True)
class _Tunable:
    """The registry's scheme with its tunable values as SX symbols: the :data:`GAINS` ``g`` and the design ``q``
    (the :data:`SURFACE` coefficients, then L row-major), their names and default values."""

    scheme: ImplementableScheme
    g: cs.SX
    names: list[str]
    defaults: np.ndarray
    q: cs.SX
    q_names: list[str]
    q_defaults: np.ndarray


def _symbolic_scheme(es: EmbeddedSet) -> _Tunable:
    """The registry's scheme with the :data:`GAINS` of its configuration, the :data:`SURFACE` coefficients and
    the observer gain L replaced by SX symbols.  The configuration is copied field by field (no validation runs
    on symbols); the law, the observer and the integration are the library's."""
    base = es.scheme
    cfg = copy.copy(base.config)
    names = [n for n in GAINS if getattr(cfg, n) is not None]
    defaults = np.array([float(getattr(cfg, n)) for n in names])
    g = cs.SX.sym("g", len(names))
    for i, n in enumerate(names):
        object.__setattr__(cfg, n, g[i])
    design = cfg.zero_dynamics if cfg.zero_dynamics is not None else (cfg.omega or DEFAULT_OMEGA)
    coeffs = [float(a) for a in zero_dynamics_coefficients(design)]  # the numbers surface_weights uses
    L0 = np.asarray(base.L, dtype=float)
    q_names = [*SURFACE, *observer_gain_names(*L0.shape)]
    q_defaults = np.array([*coeffs, float(cfg.surface_offset_rate), *L0.ravel()])
    q = cs.SX.sym("q", len(q_names))
    object.__setattr__(cfg, "zero_dynamics", (q[0], q[1], q[2]))
    object.__setattr__(cfg, "omega", None)
    object.__setattr__(cfg, "surface_offset_rate", q[3])
    n0 = len(SURFACE)
    L = cs.vertcat(
        *[cs.horzcat(*[q[n0 + i * L0.shape[1] + j] for j in range(L0.shape[1])]) for i in range(L0.shape[0])]
    )
    scheme = dataclasses.replace(base, config=cfg, L=cast(Any, L))  # SX entries: the tunable L
    return _Tunable(scheme, g, names, defaults, q, q_names, q_defaults)


def _gain_params(names: list[str], defaults: np.ndarray) -> list[Var]:
    out = []
    for n, v in zip(names, defaults, strict=True):
        rule, what = GAINS[n]
        out.append(
            Var(
                n,
                "parameter",
                "tunable",
                f"controller gain {what} (must be {rule}); a change applies from the next sample",
                "V" if n == "u_max" else None,
                float(v),
                min=0.0,
                nominal=float(v) or 1.0,
            )
        )
    return out


def _controller_function(es: EmbeddedSet) -> tuple[cs.Function, cs.Function, _Tunable]:
    """``sfjm_fmu_ctrl_step(t, z, y, r, g, q) -> (u, z_next)`` and ``sfjm_fmu_ctrl_init(y0, r0, q) -> z0`` with the
    gains g and the design q (surface, L) symbolic; checked against the registry's ``sfjm_ctrl_step`` and
    ``sfjm_ctrl_init`` at the default values on random samples (<= 1e-13 relative)."""
    tun = _symbolic_scheme(es)
    t, z, y, r, u, z_next = controller_step_expr(tun.scheme, es.dt)
    g, q = tun.g, tun.q
    f = cs.Function(
        "sfjm_fmu_ctrl_step", [t, z, y, r, g, q], [u, z_next], ["t", "z", "y", "r", "g", "q"], ["u", "z_next"]
    )
    y0, r0 = cs.SX.sym("y0", NX), cs.SX.sym("r0", es.nr)
    init = cs.Function(
        "sfjm_fmu_ctrl_init", [y0, r0, q], [tun.scheme.initial_state(y0, r0[:NX])], ["y0", "r0", "q"], ["z0"]
    )
    rng = np.random.default_rng(0)
    ref, ref_init = es.functions["sfjm_ctrl_step"], es.functions["sfjm_ctrl_init"]
    for _ in range(20):
        args = (rng.uniform(0, 20), rng.normal(size=es.nz) * 0.3, rng.normal(size=NX) * 0.3, rng.normal(size=es.nr))
        pairs = zip(
            [*f(*args, tun.defaults, tun.q_defaults), init(args[2], args[3], tun.q_defaults)],
            [*ref(*args), ref_init(args[2], args[3])],
            strict=True,
        )
        for p_, q_ in pairs:
            d = np.max(np.abs(np.array(p_) - np.array(q_)))
            if d > 1e-13 * max(1.0, float(np.max(np.abs(np.array(q_))))):
                raise SpecError(f"controller with symbolic gains, surface and L differs from the registry's by {d:g}")
    return f, init, tun


def _design_params(tun: _Tunable) -> list[Var]:
    """The :data:`SURFACE` coefficients and the observer gain's entries as tunable parameters."""
    out = []
    for n, v in zip(tun.q_names, tun.q_defaults, strict=True):
        if n in SURFACE:
            rule, what = SURFACE[n]
            desc = f"sliding surface: {what} (must be {rule}); a change applies from the next sample"
            out.append(Var(n, "parameter", "tunable", desc, None, float(v), min=0.0, nominal=float(v) or 1.0))
            continue
        i, j = (int(k) - 1 for k in n.split("_")[1:])
        desc = (
            f"implementable observer gain L[{i + 1},{j + 1}]: weight of the output error of {Y.fmu_names[j]} in "
            f"d/dt {Z.fmu_names[i]} (any finite value: the observer is the one set; a change applies from the "
            "next sample)"
        )
        out.append(Var(n, "parameter", "tunable", desc, None, float(v), nominal=abs(float(v)) or 1.0))
    return out


def _gain_checks_c(names: list[str], c_g: float) -> str:
    """``check_gains``: the :data:`GAINS` rules, the :data:`SURFACE` rules and the Routh-Hurwitz conditions of the
    zero dynamics for every cos(theta_l) (a0 > a2 c_g, a1 a2 > a0, with the design model's c_g)."""
    a2, a1, a0 = (f"m->v[{vr_macro(n)}]" for n in list(SURFACE)[:3])
    hurwitz = (
        f'    if (!({a0} > {a2} * {c_g!r})) {{ logError(m, "sliding surface: zero_dynamics_a0 = %g must be > '
        f"zero_dynamics_a2 c_g = %g (a2 = %g, c_g = {c_g!r}): else the zero dynamics of s = 0 are unstable for some "
        f'cos(theta_l)", {a0}, {a2} * {c_g!r}, {a2}); return Error; }}\n'
        f'    if (!({a1} * {a2} > {a0})) {{ logError(m, "sliding surface: zero_dynamics_a1 zero_dynamics_a2 = %g '
        f'must be > zero_dynamics_a0 = %g (a1 = %g, a2 = %g): else the zero dynamics of s = 0 are unstable", '
        f"{a1} * {a2}, {a0}, {a1}, {a2}); return Error; }}"
    )
    return (
        "static Status check_gains(ModelInstance *m) {\n"
        + _rule_checks(names, {n: GAINS[n][0] for n in names}, "controller gain")
        + "\n"
        + _rule_checks(list(SURFACE), {n: r for n, (r, _) in SURFACE.items()}, "sliding surface:")
        + "\n"
        + hurwitz
        + "\n    return OK;\n}\n"
    )


# ------------------------------------------------------------------ plant (FMI 2.0 / 3.0 CS)
_PLANT_TIMING = (
    "any communication step: whole samples of dt are RK4 steps from t_k = k dt (integer sample counter k, the "
    "signals at t_k, t_k + dt/2, t_k + dt), a remainder is one RK4 step of its length; u and the w inputs are "
    "held over the step"
)


def plant_cs(es: EmbeddedSet, sc: _Scenario, identifier: str = "sfjm_plant", kind: FmiKind = "fmi2-cs") -> FmuSpec:
    """The plant as a co-simulation FMU: ``plant_rk4_expr`` over each sample (and over any remainder of a
    communication step), u an input, the scenario's exogenous signals gated by the (settable) switch times,
    plant parameters and amplitudes tunable."""
    dt = es.dt
    k, tau, h = cs.SX.sym("k"), cs.SX.sym("tau"), cs.SX.sym("h")  # t = k*dt + tau (k: the integer sample counter)
    x, u = cs.SX.sym("x", NX), cs.SX.sym("u")
    exact = cs.SX.sym("exact")  # the stages select their segments at the step's start (exact_switches)
    t, t_half, t1 = k * dt, k * dt + dt / 2, (k + 1) * dt
    x_next = plant_rk4_expr(
        dt, x, u, sc.w(t), sc.w(t_half, cs.if_else(exact, t, t_half)), sc.w(t1, cs.if_else(exact, t, t1)), sc.p
    )
    t0 = k * dt + tau
    x_sub = plant_rk4_piece(h, x, u, lambda s_: sc.w(t0 + s_, cs.if_else(exact, t0, t0 + s_)), sc.p)
    y = default_model().output_expr(x, sc.w(t0))
    blocks = [sc.w_in, sc.T, sc.on, exact, sc.p, sc.A]
    bnames = ["w_in", "T", "on", "exact", "p", "A"]
    step = cs.Function("sfjm_fmu_plant_step", [k, x, u, *blocks], [x_next], ["k", "x", "u", *bnames], ["x_next"])
    sub = cs.Function(
        "sfjm_fmu_plant_substep", [k, tau, h, x, u, *blocks], [x_sub], ["k", "tau", "h", "x", "u", *bnames], ["x_next"]
    )
    out = cs.Function("sfjm_fmu_plant_output", [k, tau, x, *blocks], [y], ["k", "tau", "x", *bnames], ["y"])
    variables = (
        _states(es.scenario.x0)
        + _outputs_y()
        + [_u("input", "held over the communication step")]
        + _exo_inputs("added to the built-in Case 2 value if scenario = true; held over the step")
        + [_scenario_flag(), _exact_flag(True)]
        + _plant_params(es, "tunable: a change applies from the next step")
        + _switch_params(sc.table, True)
        + _amp_params(sc.amps)
    )
    inputs = {_U: u, **_scalars(W.fmu_names, sc.w_in)}
    deps: dict[str, list[str] | None] = {n: [] for n in X.fmu_names}
    deps.update({n: _deps(y[i], inputs) for i, n in enumerate(Y.fmu_names)})
    init_knowns = {**_scalars(X.fmu_names, x), **inputs, **sc.knowns(), "exact_switches": exact}
    ideps: dict[str, list[str] | None] = {n: _deps(y[i], init_knowns) for i, n in enumerate(Y.fmu_names)}
    blk = [f"&m->v[{_VR_W}]", f"&m->v[{_first(sc.table.params[0].name)}]", "&m->v[VR_scenario]"]
    blk.append("&m->v[VR_exact_switches]")
    blk += [f"&m->v[{_VR_P}]", _amp_ptr(sc)]
    state_u = [f"&m->v[{_VR_X}]", f"&m->v[{_VR_U}]"]
    model_c = (
        _check_switches_c(sc.table, sc.table.params[0].name)
        + _check_plant_c()
        + f"""
static Status model_initialize(ModelInstance *m) {{
    if (check_plant(m) != OK) return Error;
    return check_switches(m);
}}

/* y(t) = output of eq (2) at (x, w(t)), w = scenario(t) + w_in, t = k * dt + tau (k = m->sample) */
static Status model_update(ModelInstance *m) {{
{_c_call("sfjm_fmu_plant_output", ["&m->sample", "&m->tau", f"&m->v[{_VR_X}]", *blk], [f"&m->v[{_VR_Y}]"])}
    return OK;
}}

static Status store_state(ModelInstance *m, const double *x_next) {{
    int i;
    for (i = 0; i < {NX}; i++) {{
        if (!isfinite(x_next[i])) {{ logError(m, "plant state %d is not finite at t = %g", i, m->time); return Error; }}
        m->v[{_VR_X} + i] = x_next[i];
    }}
    return OK;
}}

/* x <- RK4 step over the sample [t_k, t_k + dt] (w at k*dt, k*dt + dt/2, (k+1)*dt; k = m->sample), u, w_in held */
static Status model_step(ModelInstance *m) {{
    double x_next[{NX}];
    if (check_plant(m) != OK || check_switches(m) != OK) return Error;
{_c_call("sfjm_fmu_plant_step", ["&m->sample", *state_u, *blk], ["x_next"])}
    return store_state(m, x_next);
}}

/* x <- one RK4 step of length h from t = k*dt + tau (a piece of a sample) */
static Status model_substep(ModelInstance *m, double h) {{
    double x_next[{NX}];
    if (check_plant(m) != OK || check_switches(m) != OK) return Error;
{_c_call("sfjm_fmu_plant_substep", ["&m->sample", "&m->tau", "&h", *state_u, *blk], ["x_next"])}
    return store_state(m, x_next);
}}
"""
    )
    return FmuSpec(
        identifier=identifier,
        kind=kind,
        description=(
            f"SFJM plant eq (2)/(3), preset {es.params.name}: fixed RK4 step of {dt!r} s with the "
            "exogenous signals sampled at t, t+dt/2, t+dt inside the FMU (built-in Case 2, switch times, "
            "amplitudes and plant parameters settable) plus held w inputs"
        ),
        variables=variables,
        functions=[step, sub, out],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        step=dt,
        dependencies=deps,
        initial_dependencies=ideps,
        provenance=f"scenario {es.scenario.name}, dt = {dt!r} s",
        substeps=True,
        timing=_PLANT_TIMING,
    )


def _first(name: str) -> str:
    return vr_macro(name)


def _amp_ptr(sc: _Scenario) -> str:
    return f"&m->v[{vr_macro(sc.amps[0].name)}]" if sc.amps else "NULL"


# ------------------------------------------------------------------ controller (FMI 2.0 / 3.0 CS)
def _guarded(vars_: list[Var]) -> list[Var]:
    """The controller's inputs with the plausibility bound of their unit (registry.PLAUSIBLE) as their guard."""
    for v in vars_:
        v.guard = PLAUSIBLE[v.unit or ""]
    return vars_


_CONTROLLER_TIMING = (
    "sampled at t_k = k dt (integer sample counter k): any communication step; the sample k runs when a step "
    "leaves t_k (with the y, r inputs set at t_k), u and z are held between sample instants"
)


def controller_cs(es: EmbeddedSet, identifier: str = "sfjm_controller", kind: FmiKind = "fmi2-cs") -> FmuSpec:
    """The implementable controller as a co-simulation FMU: ``controller_step_expr`` with the gains as tunable
    parameters at each sample, y and r inputs, u and the state z outputs, the input guard of the C."""
    ctrl, init, tun = _controller_function(es)
    gains, g0 = tun.names, tun.defaults
    z_start = np.array(init(np.zeros(NX), np.zeros(es.nr), tun.q_defaults).full()).ravel()
    variables = (
        _guarded(signal_vars(Y, "input", "continuous", "read at the sample instants", 0.0))
        + _guarded(signal_vars(R, "input", "continuous", "r = [x_r; dx_r/dt], read at the sample instants", 0.0))
        + [_u("output", "u_k = u(z_k, y_k, r_k) of (51) clipped to +-u_max, zero-order hold")]
        + signal_vars(Z, "output", "continuous")
        + [
            Var(
                "input_status",
                "output",
                "discrete",
                "input guard of the last evaluation: 0, or the sum of 2^i for every rejected y entry i and "
                f"2^({NX}+j) for every rejected r entry j (not finite or beyond its plausibility range): then "
                "the state is kept and u is the last good command (sfjm_controller_step's return code)",
                "1",
                min=0.0,
                max=float(2 ** (NX + es.nr) - 1),
            ),
            Var(
                "init_from_y",
                "parameter",
                "fixed",
                "true: z(0) = sfjm_ctrl_init(y(0), r(0)) (x_hat(0) = y(0), the paper's initialisation); "
                "false: z(0) = the *_start parameters",
                None,
                True,
                type="Boolean",
            ),
        ]
        + _gain_params(gains, g0)
        + [
            Var(
                start_name(Z.fmu_name(s.name)),
                "parameter",
                "fixed",
                f"start value of {Z.fmu_name(s.name)}, the {s.description}, if init_from_y = false",
                s.unit,
                float(z),
            )
            for s, z in zip(Z, z_start, strict=True)
        ]
        + _design_params(tun)
    )
    t, z, y, r = (cs.SX.sym("t"), cs.SX.sym("z", es.nz), cs.SX.sym("y", NX), cs.SX.sym("r", es.nr))
    g, q = cs.SX.sym("g", len(gains)), cs.SX.sym("q", len(tun.q_names))
    u = ctrl(t, z, y, r, g, q)[0]
    # u of (51) depends on r and z only (CasADi: not on y, which enters the observer's derivative); y holds u
    # through the input guard (a rejected entry keeps the last good command), so u depends on y as well
    deps: dict[str, list[str] | None] = {
        _U: sorted(
            {*Y.fmu_names, *_deps(u, {**_scalars(Y.fmu_names, y), **_scalars(R.fmu_names, r)})},
            key=[*Y.fmu_names, *R.fmu_names].index,
        )
    }
    deps.update({n: [] for n in Z.fmu_names})
    deps["input_status"] = [*Y.fmu_names, *R.fmu_names]
    vr_g, vr_q = vr_macro(gains[0]), vr_macro(tun.q_names[0])
    model_c = (
        _gain_checks_c(gains, es.params.c_g)
        + f"""
/* the input guard (as sfjm_controller_step of the embedded C): bit i for y entry i, bit {NX} + j for r entry j */
static int input_bits(ModelInstance *m) {{
    int i, bad = 0;
    for (i = 0; i < {NX}; i++) {{
        double v = m->v[{_VR_Y} + i], g = VAR_INFO[{_VR_Y} + i].guard;
        if (!(v <= g && v >= -g)) bad |= 1 << i;
    }}
    for (i = 0; i < {es.nr}; i++) {{
        double v = m->v[{_VR_R} + i], g = VAR_INFO[{_VR_R} + i].guard;
        if (!(v <= g && v >= -g)) bad |= 1 << ({NX} + i);
    }}
    m->v[VR_input_status] = (double)bad;
    return bad;
}}

static Status model_initialize(ModelInstance *m) {{
    int i;
    if (check_gains(m) != OK) return Error;
    m->v[{_VR_U}] = 0.0;  /* the last good command before the first sample */
    if (m->v[VR_init_from_y] != 0.0) {{
        double z0[{es.nz}];
        if (input_bits(m) != 0) {{
            logError(m, "cannot initialise from a measurement or reference that is not finite or implausible "
                        "(input_status %d)", (int)m->v[VR_input_status]);
            return Error;
        }}
        m->arg[0] = &m->v[{_VR_Y}];
        m->arg[1] = &m->v[{_VR_R}];
        m->arg[2] = &m->v[{vr_q}];
        m->res[0] = z0;
        if (callCasadi(m, sfjm_fmu_ctrl_init, "sfjm_fmu_ctrl_init") != OK) return Error;
        for (i = 0; i < {es.nz}; i++) m->v[{_VR_Z} + i] = z0[i];
    }} else {{
        for (i = 0; i < {es.nz}; i++) m->v[{_VR_Z} + i] = m->v[{_VR_Z_START} + i];
    }}
    return OK;
}}

/* at a sample instant: u = u(t_k, z, y, r) with the current inputs; between sample instants u is held;
   a rejected input keeps u (the last good command) */
static Status model_update(ModelInstance *m) {{
    if (m->tau != 0.0 || input_bits(m) != 0) return OK;
    if (check_gains(m) != OK) return Error;
    m->arg[0] = &m->time;
    m->arg[1] = &m->v[{_VR_Z}];
    m->arg[2] = &m->v[{_VR_Y}];
    m->arg[3] = &m->v[{_VR_R}];
    m->arg[4] = &m->v[{vr_g}];
    m->arg[5] = &m->v[{vr_q}];
    m->res[0] = &m->v[{_VR_U}];
    m->res[1] = NULL;
    return callCasadi(m, sfjm_fmu_ctrl_step, "sfjm_fmu_ctrl_step");
}}

/* one sample: (u_k, z_k+1) = ctrl(t_k, z_k, y_k, r_k, gains, surface and L); a rejected input: z and u kept, warning */
static Status model_step(ModelInstance *m) {{
    double z_next[{es.nz}];
    int i, bad = input_bits(m);
    if (check_gains(m) != OK) return Error;
    if (bad != 0) {{
        for (i = 0; i < {NX + es.nr}; i++) {{
            int vr = i < {NX} ? {_VR_Y} + i : {_VR_R} + i - {NX};
            if (bad & (1 << i))
                logWarning(m, "t = %.17g: input %s = %g rejected (not finite or beyond %g): state kept, u held at "
                              "%g", m->time, VAR_INFO[vr].name, m->v[vr], VAR_INFO[vr].guard, m->v[{_VR_U}]);
        }}
        return Warning;
    }}
    m->arg[0] = &m->time;
    m->arg[1] = &m->v[{_VR_Z}];
    m->arg[2] = &m->v[{_VR_Y}];
    m->arg[3] = &m->v[{_VR_R}];
    m->arg[4] = &m->v[{vr_g}];
    m->arg[5] = &m->v[{vr_q}];
    m->res[0] = &m->v[{_VR_U}];
    m->res[1] = z_next;
    if (callCasadi(m, sfjm_fmu_ctrl_step, "sfjm_fmu_ctrl_step") != OK) return Error;
    for (i = 0; i < {es.nz}; i++) {{
        if (!isfinite(z_next[i])) {{
            logError(m, "controller state %d is not finite at t = %g", i, m->time);
            return Error;
        }}
        m->v[{_VR_Z} + i] = z_next[i];
    }}
    return OK;
}}

/* a piece of a sample: the sample runs when leaving the sample instant, nothing in between */
static Status model_substep(ModelInstance *m, double h) {{
    (void)h;
    return m->tau == 0.0 ? model_step(m) : OK;
}}
"""
    )
    return FmuSpec(
        identifier=identifier,
        kind=kind,
        description=(
            "Implementable observer + sliding-mode controller (scheme implementable), sampled at "
            f"{es.dt!r} s, u clipped at u_max with anti-windup, guarded inputs; the scalar gains, the sliding "
            "surface (zero-dynamics coefficients, offset rate) and the observer gain L are tunable parameters "
            f"(defaults: design hash {es.gains_hash()[:16]})"
        ),
        variables=variables,
        functions=[ctrl, init],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        step=es.dt,
        dependencies=deps,
        provenance=f"gains sha256 {es.gains_hash()}, dt = {es.dt!r} s",
        substeps=True,
        timing=_CONTROLLER_TIMING,
    )


# ------------------------------------------------------------------ closed loop (FMI 2.0 / 3.0 CS)
def _ctrl_call(ctrl: cs.Function, g: cs.SX, q: cs.SX) -> Callable:
    return lambda t, z, y, r: ctrl(t, z, y, r, g, q)


def _plant_call(dt: float, p: cs.SX) -> Callable:
    return lambda t, x, u, w0, wh, w1: [plant_rk4_expr(dt, x, u, w0, wh, w1, p)]


def closed_loop_cs(
    es: EmbeddedSet, sc: _Scenario, identifier: str = "sfjm_closed_loop", kind: FmiKind = "fmi2-cs"
) -> FmuSpec:
    """Plant and controller in one co-simulation FMU: the sampled closed loop of the registry's scenario (ideal
    sensor; docs/fmu.md), one :func:`~sfjm_sym.embedded.sampled.closed_loop_sample` per sample, with the plant
    parameters, switch times, amplitudes and gains as parameters and fault inputs added to the scenario."""
    ctrl_f, init_f, tun = _controller_function(es)
    gains, g0 = tun.names, tun.defaults
    dt = es.dt
    g, q = cs.SX.sym("g", len(gains)), cs.SX.sym("q", len(tun.q_names))
    k, x, z = cs.SX.sym("k"), cs.SX.sym("x", NX), cs.SX.sym("z", es.nz)
    t = k * dt  # k: the integer sample counter (as simulate_sampled)
    refs = es.scenario.reference_expr(t, es.params, order=1)
    r = cs.vertcat(refs[0], refs[1])
    exact = cs.SX.sym("exact")
    w = lambda tt: sc.w(tt, cs.if_else(exact, t, tt), switchable=False)  # noqa: E731
    ctrl, plant = _ctrl_call(ctrl_f, g, q), _plant_call(dt, sc.p)
    x_next, z_next, u, y = closed_loop_sample(ctrl, plant, dt, k, x, z, w, r)  # as sampled_closed_loop
    blocks, bnames = [sc.w_in, sc.T, exact, sc.p, sc.A, g, q], ["w_in", "T", "exact", "p", "A", "g", "q"]
    step = cs.Function(
        "sfjm_fmu_cl_step", [k, x, z, *blocks], [x_next, z_next], ["k", "x", "z", *bnames], ["x_next", "z_next"]
    )
    outs = cs.Function(
        "sfjm_fmu_cl_outputs",
        [k, x, z, *blocks],
        [u, y, r[:NX], w(t)],
        ["k", "x", "z", *bnames],
        ["u", "y", "x_ref", "w"],
    )
    # a piece of a sample (any communication step): the controller's sample when leaving t_k, then RK4 pieces of
    # the plant with u_k held (the signals' stages at the piece's times, selected at its start if exact)
    tau, h, u_held = cs.SX.sym("tau"), cs.SX.sym("h"), cs.SX.sym("u_held")
    y_k = default_model().output_expr(x, w(t))
    u_k, z_k1 = ctrl(t, z, y_k, r)
    sample = cs.Function(
        "sfjm_fmu_cl_sample", [k, x, z, *blocks], [u_k, z_k1], ["k", "x", "z", *bnames], ["u", "z_next"]
    )
    t0 = t + tau

    def w_piece(s_):
        tt = t0 + s_
        return sc.w(tt, cs.if_else(exact, t0, tt), switchable=False)

    x_piece = plant_rk4_piece(h, x, u_held, w_piece, sc.p)
    piece = cs.Function(
        "sfjm_fmu_cl_piece",
        [k, tau, h, x, u_held, *blocks],
        [x_piece],
        ["k", "tau", "h", "x", "u", *bnames],
        ["x_next"],
    )
    z0 = cs.Function(
        "sfjm_fmu_cl_init",
        [k, x, *blocks],
        [closed_loop_initial_state(lambda y0, r0: init_f(y0, r0, q), plant, t, x, w, r)],
        ["k", "x", *bnames],
        ["z0"],
    )
    w_in_names = [in_name(n) for n in W.fmu_names]
    variables = (
        _states(es.scenario.x0)
        + [_u("output", "u_k applied over [t_k, t_k + dt)")]
        + _outputs_y()
        + signal_vars(R, "output", "continuous", count=NX)
        + signal_vars(W, "output", "continuous", "applied: built-in Case 2 signal + input")
        + signal_vars(Z, "output", "continuous")
        + signal_vars(
            W,
            "input",
            "continuous",
            "own fault/disturbance added to the built-in signal, held over the step",
            0.0,
            names=w_in_names,
        )
        + [_exact_flag(False)]
        + _plant_params(es, "of the plant (the controller keeps its design model); a change applies from the next step")
        + _switch_params(sc.table, True)
        + _amp_params(sc.amps)
        + _gain_params(gains, g0)
        + _design_params(tun)
    )
    inputs = _scalars(w_in_names, sc.w_in)
    deps: dict[str, list[str] | None] = {v.name: [] for v in variables if v.causality == "output"}
    for i, n in enumerate(Y.fmu_names):
        deps[n] = _deps(y[i], inputs)
    deps[_U] = _deps(u, inputs)
    wt = w(t)
    for i, n in enumerate(W.fmu_names):
        deps[n] = _deps(wt[i], inputs)
    blk = [f"&m->v[{_VR_W_IN}]", f"&m->v[{vr_macro(sc.table.params[0].name)}]", "&m->v[VR_exact_switches]"]
    blk += [f"&m->v[{_VR_P}]", _amp_ptr(sc)]
    blk += [f"&m->v[{vr_macro(gains[0])}]", f"&m->v[{vr_macro(tun.q_names[0])}]"]
    model_c = (
        _check_switches_c(sc.table, sc.table.params[0].name)
        + _check_plant_c()
        + _gain_checks_c(gains, es.params.c_g)
        + f"""
/* z(0) = sfjm_ctrl_init(y(0), r(0)), y(0) the plant output at the start time and state */
static Status model_initialize(ModelInstance *m) {{
    if (check_switches(m) != OK || check_plant(m) != OK || check_gains(m) != OK) return Error;
{_c_call("sfjm_fmu_cl_init", ["&m->sample", f"&m->v[{_VR_X}]", *blk], [f"&m->v[{_VR_Z}]"])}
    return OK;
}}

/* at a sample instant: u_k, y_k, r_k, w(t_k); between sample instants they are held (x, z are states) */
static Status model_update(ModelInstance *m) {{
    if (m->tau != 0.0) return OK;
{
            _c_call(
                "sfjm_fmu_cl_outputs",
                ["&m->sample", f"&m->v[{_VR_X}]", f"&m->v[{_VR_Z}]", *blk],
                [f"&m->v[{_VR_U}]", f"&m->v[{_VR_Y}]", f"&m->v[{_VR_R}]", f"&m->v[{_VR_W}]"],
            )
        }
    return OK;
}}

static Status model_step(ModelInstance *m) {{
    double x_next[{NX}], z_next[{es.nz}];
    int i;
    if (check_plant(m) != OK || check_gains(m) != OK || check_switches(m) != OK) return Error;
{_c_call("sfjm_fmu_cl_step", ["&m->sample", f"&m->v[{_VR_X}]", f"&m->v[{_VR_Z}]", *blk], ["x_next", "z_next"])}
    for (i = 0; i < {NX}; i++) {{
        if (!isfinite(x_next[i])) {{ logError(m, "plant state %d is not finite at t = %g", i, m->time); return Error; }}
        m->v[{_VR_X} + i] = x_next[i];
    }}
    for (i = 0; i < {es.nz}; i++) {{
        if (!isfinite(z_next[i])) {{
            logError(m, "controller state %d is not finite at t = %g", i, m->time);
            return Error;
        }}
        m->v[{_VR_Z} + i] = z_next[i];
    }}
    return OK;
}}

/* a piece of a sample: when leaving t_k the controller's sample (u_k, z_k+1), then an RK4 piece of length h of
   the plant with u_k held */
static Status model_substep(ModelInstance *m, double h) {{
    double x_next[{NX}], z_next[{es.nz}];
    int i;
    if (check_plant(m) != OK || check_gains(m) != OK || check_switches(m) != OK) return Error;
    if (m->tau == 0.0) {{
        if (model_update(m) != OK) return Error;  /* the outputs of the sample instant */
{
            _c_call(
                "sfjm_fmu_cl_sample",
                ["&m->sample", f"&m->v[{_VR_X}]", f"&m->v[{_VR_Z}]", *blk],
                [f"&m->v[{_VR_U}]", "z_next"],
            )
        }
        for (i = 0; i < {es.nz}; i++) {{
            if (!isfinite(z_next[i])) {{
                logError(m, "controller state %d is not finite at t = %g", i, m->time);
                return Error;
            }}
            m->v[{_VR_Z} + i] = z_next[i];
        }}
    }}
{_c_call("sfjm_fmu_cl_piece", ["&m->sample", "&m->tau", "&h", f"&m->v[{_VR_X}]", f"&m->v[{_VR_U}]", *blk], ["x_next"])}
    for (i = 0; i < {NX}; i++) {{
        if (!isfinite(x_next[i])) {{ logError(m, "plant state %d is not finite at t = %g", i, m->time); return Error; }}
        m->v[{_VR_X} + i] = x_next[i];
    }}
    return OK;
}}
"""
    )
    return FmuSpec(
        identifier=identifier,
        kind=kind,
        description=(
            "SFJM plant + implementable observer/sliding-mode controller, Case 2 built in "
            f"(scenario {es.scenario.name}; switch times, amplitudes, plant parameters, gains, the sliding surface "
            "and the observer gain L are parameters, "
            f"own faults are inputs), sampled at {dt!r} s"
        ),
        variables=variables,
        functions=[step, outs, z0, sample, piece],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        step=dt,
        dependencies=deps,
        provenance=f"scenario {es.scenario.name}, gains sha256 {es.gains_hash()}, dt = {dt!r} s",
        substeps=True,
        timing=(
            "any communication step: whole samples as the sampled loop; a step that ends between sample instants: the "
            "controller's sample when leaving t_k, then RK4 pieces of the plant with u_k held; between sample "
            "instants x and z (already z_k+1) move, u, y, the references and w are held at their sample values"
        ),
    )


# ------------------------------------------------------------------ plant (FMI 3.0 / 2.0 ME)
def plant_me(es: EmbeddedSet, sc: _Scenario, identifier: str = "sfjm_plant_me", kind: FmiKind = "fmi3-me") -> FmuSpec:
    """The plant as model exchange: eq (2)'s right-hand side, tunable parameters and amplitudes, switch times as
    time events, directional derivatives by CasADi forward mode."""
    model = default_model()
    t, tg = cs.SX.sym("t"), cs.SX.sym("tg")
    x, u = cs.SX.sym("x", NX), cs.SX.sym("u")
    w = sc.w(t, tg)
    xdot = model.rhs_function(t, x, u, w, sc.p)
    y = model.output_function(t, x, u, w, sc.p)
    blocks = [sc.w_in, sc.p, sc.T, sc.on, sc.A]
    bnames = ["w_in", "p", "T", "on", "A"]
    ev = cs.Function(
        "sfjm_fmu_plant_me_eval", [t, tg, x, u, *blocks], [xdot, y], ["t", "tg", "x", "u", *bnames], ["xdot", "y"]
    )
    known = cs.vertcat(x, u, sc.w_in)
    seed = cs.SX.sym("seed", known.numel())
    dxdot, dy = cs.jtimes(xdot, known, seed), cs.jtimes(y, known, seed)  # forward mode
    fwd = cs.Function(
        "sfjm_fmu_plant_me_fwd",
        [t, tg, x, u, *blocks, seed],
        [dxdot, dy],
        ["t", "tg", "x", "u", *bnames, "seed"],
        ["dxdot", "dy"],
    )
    variables = (
        _states(es.scenario.x0)
        + [
            Var(
                der_name(X.fmu_name(s.name)),
                "local",
                "continuous",
                f"time derivative of the {s.description}",
                rate_unit(s.unit),
                derivative_of=X.fmu_name(s.name),
            )
            for s in X
        ]
        + _outputs_y()
        + [_u("input")]
        + _exo_inputs("added to the built-in Case 2 value if scenario = true")
        + [_scenario_flag()]
        + _plant_params(es, "tunable (in event mode)")
        + _switch_params(sc.table, False)
        + _amp_params(sc.amps)
    )
    knowns = {**_scalars(X.fmu_names, x), _U: u, **_scalars(W.fmu_names, sc.w_in)}
    deps: dict[str, list[str] | None] = {n: [n] for n in X.fmu_names}  # a state output is the state
    deps.update({n: _deps(y[i], knowns) for i, n in enumerate(Y.fmu_names)})
    dder: dict[str, list[str] | None] = {der_name(n): _deps(xdot[i], knowns) for i, n in enumerate(X.fmu_names)}
    init_knowns = {**knowns, **sc.knowns()}
    ideps: dict[str, list[str] | None] = {n: _deps(y[i], init_knowns) for i, n in enumerate(Y.fmu_names)}
    ideps.update({der_name(n): _deps(xdot[i], init_knowns) for i, n in enumerate(X.fmu_names)})
    first_sw = sc.table.params[0].name
    blk = [f"&m->v[{_VR_W}]", f"&m->v[{_VR_P}]", f"&m->v[{vr_macro(first_sw)}]", "&m->v[VR_scenario]", _amp_ptr(sc)]
    args = ["&m->time", "&m->gateTime", f"&m->v[{_VR_X}]", f"&m->v[{_VR_U}]", *blk]
    nk = NX + 1 + NW
    model_c = (
        _check_switches_c(sc.table, first_sw)
        + _check_plant_c()
        + f"""
static Status model_initialize(ModelInstance *m) {{
    if (check_plant(m) != OK) return Error;
    return check_switches(m);
}}

/* der(x), y from sfjm_plant_rhs / sfjm_plant_output at (t, x, u, w, p); the scenario segments
   are those active at gateTime (the last event), their terms are evaluated at t */
static Status model_update(ModelInstance *m) {{
    if (check_plant(m) != OK) return Error;
{_c_call("sfjm_fmu_plant_me_eval", args, [f"&m->v[{_VR_DER_X}]", f"&m->v[{_VR_Y}]"])}
    return OK;
}}

/* the first switch time strictly after `after` (INFINITY if none or the scenario is off) */
static double model_next_event(ModelInstance *m, double after) {{
    double next = INFINITY;
    int i;
    if (m->v[VR_scenario] == 0.0) return INFINITY;
    for (i = 0; i < {sc.table.n}; i++) {{
        double T = m->v[{vr_macro(first_sw)} + i];
        if (T > after && T < next) next = T;
    }}
    return next;
}}

/* event at m->time: select the segments of [time, next event); 1 if a switch time was crossed */
static int model_event(ModelInstance *m) {{
    int i, changed = 0;
    if (m->v[VR_scenario] != 0.0) {{
        for (i = 0; i < {sc.table.n}; i++) {{
            double T = m->v[{vr_macro(first_sw)} + i];
            if (T > m->gateTime && T <= m->time) changed = 1;
        }}
    }}
    m->gateTime = m->time;
    return changed;
}}

/* sensitivities of der(x), y (and of the states themselves) along the knowns x, u, w (CasADi forward mode) */
static Status model_directional(ModelInstance *m, const unsigned *unknowns, size_t nUnknowns, const unsigned *knowns,
                                size_t nKnowns, const double *seed, double *sensitivity) {{
    double s[{nk}], dxdot[{NX}], dy[{NX}];
    size_t i;
    for (i = 0; i < {nk}; i++) s[i] = 0.0;
    for (i = 0; i < nKnowns; i++) {{
        unsigned vr = knowns[i];
        if (vr >= {_VR_X} && vr < {_VR_X} + {NX}) s[vr - {_VR_X}] += seed[i];
        else if (vr == {_VR_U}) s[{NX}] += seed[i];
        else if (vr >= {_VR_W} && vr < {_VR_W} + {NW}) s[{NX + 1} + vr - {_VR_W}] += seed[i];
        else {{ logError(m, "directional derivative: known %u is not a state or an input", vr); return Error; }}
    }}
{_c_call("sfjm_fmu_plant_me_fwd", [*args, "s"], ["dxdot", "dy"])}
    for (i = 0; i < nUnknowns; i++) {{
        unsigned vr = unknowns[i];
        if (vr >= {_VR_DER_X} && vr < {_VR_DER_X} + {NX}) sensitivity[i] = dxdot[vr - {_VR_DER_X}];
        else if (vr >= {_VR_Y} && vr < {_VR_Y} + {NX}) sensitivity[i] = dy[vr - {_VR_Y}];
        else if (vr >= {_VR_X} && vr < {_VR_X} + {NX}) sensitivity[i] = s[vr - {_VR_X}];
        else {{
            logError(m, "directional derivative: unknown %u is not a derivative, an output or a state", vr);
            return Error;
        }}
    }}
    return OK;
}}
"""
    )
    return FmuSpec(
        identifier=identifier,
        kind=kind,
        description=(
            "SFJM plant eq (2)/(3) in continuous time (sfjm_plant_rhs), parameters and amplitudes tunable; "
            "built-in Case 2 signals with time events at their switch times, plus w inputs; directional "
            "derivatives by CasADi forward mode"
        ),
        variables=variables,
        functions=[ev, fwd],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        dependencies=deps,
        derivative_dependencies=dder,
        initial_dependencies=ideps,
        provenance=f"scenario {es.scenario.name}",
        directional=True,
    )


# ------------------------------------------------------------------ reference (FMI 2.0 / 3.0 CS)
def reference_cs(es: EmbeddedSet, identifier: str = "sfjm_reference", kind: FmiKind = "fmi2-cs") -> FmuSpec:
    """The scenario's reference r = [x_r; dx_r/dt] as a co-simulation source (no inputs): r(t_k) of
    :meth:`~sfjm_sym.scenarios.scenario.Scenario.reference_expr` at t_k = k dt (integer sample counter k), the
    sample the controller FMU's reference inputs take (same names)."""
    k = cs.SX.sym("k")
    refs = es.scenario.reference_expr(k * es.dt, es.params, order=1)
    ref = cs.Function("sfjm_fmu_reference", [k], [cs.vertcat(refs[0], refs[1])], ["k"], ["r"])
    variables = signal_vars(R, "output", "discrete", f"r(t_k) at t_k = k dt, dt = {es.dt!r} s, held between samples")
    deps: dict[str, list[str] | None] = {n: [] for n in R.fmu_names}
    model_c = f"""
static Status model_initialize(ModelInstance *m) {{ (void)m; return OK; }}

/* r(t_k), t_k = k * dt (k = m->sample) */
static Status model_update(ModelInstance *m) {{
    m->arg[0] = &m->sample;
    m->res[0] = &m->v[{_VR_R}];
    return callCasadi(m, sfjm_fmu_reference, "sfjm_fmu_reference");
}}

/* no state: the glue advances the sample counter; r is held between sample instants */
static Status model_step(ModelInstance *m) {{ (void)m; return OK; }}
static Status model_substep(ModelInstance *m, double h) {{ (void)m; (void)h; return OK; }}
"""
    return FmuSpec(
        identifier=identifier,
        kind=kind,
        description=(
            f"Reference r = [x_r; dx_r/dt] of scenario {es.scenario.name} (preset {es.params.name}) sampled at "
            f"t_k = k dt, dt = {es.dt!r} s: the reference inputs of sfjm_controller"
        ),
        variables=variables,
        functions=[ref],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        step=es.dt,
        dependencies=deps,
        provenance=f"scenario {es.scenario.name}, dt = {es.dt!r} s",
        substeps=True,
        timing="any communication step: the outputs are r(t_k) of the last sample instant t_k = k dt",
    )


def all_specs(es: EmbeddedSet | None = None) -> list[FmuSpec]:
    """Every FMU spec, in build order (checks the switch-time and amplitude gating against ``sfjm_sil_exo``
    and the controller with symbolic gains against ``sfjm_ctrl_step`` first).

    Parameters
    ----------
    es : EmbeddedSet or None
        The registry (None: :func:`sfjm_sym.embedded.registry.embedded_set`).

    Returns
    -------
    list of FmuSpec
        Plant (2.0 CS, 3.0 CS, 3.0 ME, 2.0 ME), controller (2.0 CS, 3.0 CS), closed loop (2.0 CS, 3.0 CS),
        reference (2.0 CS, 3.0 CS).
    """
    es = es or embedded_set()
    if not isinstance(es, EmbeddedSet):
        raise SpecError(
            f"es must be an EmbeddedSet (sfjm_sym.embedded.registry.embedded_set()), got {type(es).__name__}"
        )
    if len(Z) != es.nz or len(R) != es.nr:
        raise SpecError(
            f"the signal table ({len(Z)} controller states, {len(R)} references) does not match the "
            f"registry ({es.nz}, {es.nr}): update Z/R in sfjm_sym.core.layout"
        )
    table = switch_table(es.scenario)
    if table.n == 0:
        raise SpecError(
            f"scenario {es.scenario.name!r} has no signal switch times; the FMUs parameterise the "
            "switch times of a scenario with switching signals (the registry uses case2-consistent)"
        )
    amps = amplitude_table(es.scenario)
    check_against_registry(es.scenario, table, es.functions["sfjm_sil_exo"], es.scenario.t_end)
    check_against_registry(es.scenario, table, es.functions["sfjm_sil_exo"], es.scenario.t_end, amps)
    sc = _Scenario.of(es, table, amps)
    specs = [
        plant_cs(es, sc),
        plant_cs(es, sc, "sfjm_plant_fmi3", "fmi3-cs"),
        plant_me(es, sc),
        plant_me(es, sc, "sfjm_plant_me_fmi2", "fmi2-me"),
        controller_cs(es),
        controller_cs(es, "sfjm_controller_fmi3", "fmi3-cs"),
        closed_loop_cs(es, sc),
        closed_loop_cs(es, sc, "sfjm_closed_loop_fmi3", "fmi3-cs"),
        reference_cs(es),
        reference_cs(es, "sfjm_reference_fmi3", "fmi3-cs"),
    ]
    tun = _symbolic_scheme(es)
    blocks = [
        X.fmu_names,
        Y.fmu_names,
        R.fmu_names,
        W.fmu_names,
        tuple(in_name(n) for n in W.fmu_names),
        Z.fmu_names,
        P.fmu_names,
        tuple(start_name(n) for n in Z.fmu_names),
        tuple(der_name(n) for n in X.fmu_names),
        tuple(q.name for q in table.params),
        tuple(a.name for a in amps),
        tuple(tun.names),
        tuple(tun.q_names),
    ]
    for spec in specs:
        _check_contiguous(spec, blocks)
    return specs


def _check_contiguous(spec: FmuSpec, blocks: list[tuple[str, ...]]) -> None:
    """The hand-written model C addresses each block as ``&m->v[VR_first]`` + offset: check that every
    block the spec has is a leading run of consecutive value references, in order."""
    have = {v.name for v in spec.variables}
    for names in blocks:
        present = [n for n in names if n in have]
        if not present:
            continue
        vrs = [spec.vr(n) for n in present]
        if present != list(names[: len(present)]) or vrs != list(range(vrs[0], vrs[0] + len(vrs))):
            raise SpecError(
                f"{spec.identifier}: variables {present} must be consecutive value references in this "
                f"order (the model C indexes them from {present[0]!r}); got {vrs}"
            )
