"""The four sfjm FMUs as :class:`~sfjm_codegen.fmu.spec.FmuSpec` objects, built from the registry.

* ``sfjm_plant``      FMI 2.0 CS: the plant, one RK4 step of ``sfjm_plant_step`` per 1 ms.
* ``sfjm_plant_me``   FMI 3.0 ME: the continuous plant ``sfjm_plant_rhs`` with time events.
* ``sfjm_controller`` FMI 2.0 CS: ``sfjm_ctrl_step`` sampled at 1 ms.
* ``sfjm_closed_loop`` FMI 2.0 CS: plant + controller with Case 2 built in (the loop of
  :func:`sfjm_sym.embedded.sil_reference.sampled_closed_loop`).

Every CasADi function emitted here is a composition of registry / model functions called
symbolically (no math is rewritten); the only new construction is the switch-time gating of
:mod:`sfjm_codegen.fmu.switches`.  Output dependencies are read from CasADi sparsity.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as cs
import numpy as np

from sfjm_sym.core.layout import P, R, SignalVector, U, W, X, Y, Z, rate_unit
from sfjm_sym.embedded.registry import PLAUSIBLE, EmbeddedSet, embedded_set
from sfjm_sym.embedded.sampled import closed_loop_initial_state, closed_loop_sample
from sfjm_sym.model.plant import default_model

from .spec import FmuSpec, SpecError, Var, vr_macro
from .switches import SwitchTable, check_against_registry, exo_gated, switch_table

__all__ = ["all_specs", "der_name", "signal_vars", "start_name"]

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
    return [
        Var(
            vec.fmu_name(s.name),
            causality,
            variability,
            s.description if note is None else f"{s.description}; {note}",
            s.unit,
            v,
            initial=initial,
        )
        for s, v in zip(sigs, values, strict=True)
    ]


#: value-reference macros of the first variable of each block the model C indexes from
_VR_X, _VR_Y, _VR_W, _VR_R, _VR_Z, _VR_P = (vr_macro(v.fmu_names[0]) for v in (X, Y, W, R, Z, P))
_VR_U = vr_macro(U.fmu_names[0])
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


def _switch_params(table: SwitchTable) -> list[Var]:
    return [Var(p.name, "parameter", "fixed", p.description, "s", p.value) for p in table.params]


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


def _exo_function(es: EmbeddedSet, table: SwitchTable):
    """(t, tg, T, on, w_in) -> w = (on ? exo_gated(t, tg, T) : 0) + w_in as a callable on SX."""

    def w(t, tg, T, on, w_in):
        return cs.if_else(on, exo_gated(es.scenario, table, t, tg, T), cs.SX.zeros(NW)) + w_in

    return w


# ------------------------------------------------------------------ sfjm_plant (FMI 2.0 CS)
def plant_cs(es: EmbeddedSet, table: SwitchTable) -> FmuSpec:
    """The plant as FMI 2.0 co-simulation: ``sfjm_plant_step`` over each 1-ms sample, u an input, the scenario's
    exogenous signals gated by the (settable) switch times of ``table``."""
    plant = es.functions["sfjm_plant_step"]
    dt = es.dt
    exo = _exo_function(es, table)
    k, on = cs.SX.sym("k"), cs.SX.sym("on")  # k: the integer sample counter, t_k = k*dt (as simulate_sampled)
    x, u = cs.SX.sym("x", NX), cs.SX.sym("u")
    w_in, T = cs.SX.sym("w_in", NW), cs.SX.sym("T", table.n)
    t, t_half, t1 = k * dt, k * dt + dt / 2, (k + 1) * dt
    w0 = exo(t, t, T, on, w_in)
    x_next = plant(t, x, u, w0, exo(t_half, t_half, T, on, w_in), exo(t1, t1, T, on, w_in))[0]
    y = default_model().output_expr(x, w0)
    step = cs.Function(
        "sfjm_fmu_plant_step", [k, x, u, w_in, T, on], [x_next], ["k", "x", "u", "w_in", "T", "on"], ["x_next"]
    )
    out = cs.Function("sfjm_fmu_plant_output", [k, x, w_in, T, on], [y], ["k", "x", "w_in", "T", "on"], ["y"])
    variables = (
        _states(es.scenario.x0)
        + _outputs_y()
        + [_u("input", "held over the communication step")]
        + _exo_inputs("added to the built-in Case 2 value if scenario = true; held over the step")
        + [_scenario_flag()]
        + _switch_params(table)
    )
    inputs = {_U: u, **_scalars(W.fmu_names, w_in)}
    deps: dict[str, list[str] | None] = {n: [] for n in X.fmu_names}
    deps.update({n: _deps(y[i], inputs) for i, n in enumerate(Y.fmu_names)})
    model_c = (
        _check_switches_c(table, table.params[0].name)
        + f"""
static Status model_initialize(ModelInstance *m) {{ return check_switches(m); }}

/* y(t_k) = output of eq (2) at (x, w(t_k)), w = scenario(t_k) + w_in, t_k = k * dt (k = m->sample) */
static Status model_update(ModelInstance *m) {{
    m->arg[0] = &m->sample;
    m->arg[1] = &m->v[{_VR_X}];
    m->arg[2] = &m->v[{_VR_W}];
    m->arg[3] = &m->v[{vr_macro(table.params[0].name)}];
    m->arg[4] = &m->v[VR_scenario];
    m->res[0] = &m->v[{_VR_Y}];
    return callCasadi(m, sfjm_fmu_plant_output, "sfjm_fmu_plant_output");
}}

/* x <- RK4 step of sfjm_plant_step over FIXED_SOLVER_STEP from t_k = k * dt (w at k*dt, k*dt + dt/2,
   (k+1)*dt; k = m->sample), u and w_in held */
static Status model_step(ModelInstance *m) {{
    double x_next[{NX}];
    int i;
    m->arg[0] = &m->sample;
    m->arg[1] = &m->v[{_VR_X}];
    m->arg[2] = &m->v[{_VR_U}];
    m->arg[3] = &m->v[{_VR_W}];
    m->arg[4] = &m->v[{vr_macro(table.params[0].name)}];
    m->arg[5] = &m->v[VR_scenario];
    m->res[0] = x_next;
    if (callCasadi(m, sfjm_fmu_plant_step, "sfjm_fmu_plant_step") != OK) return Error;
    for (i = 0; i < {NX}; i++) {{
        if (!isfinite(x_next[i])) {{ logError(m, "plant state %d is not finite at t = %g", i, m->time); return Error; }}
        m->v[{_VR_X} + i] = x_next[i];
    }}
    return OK;
}}
"""
    )
    return FmuSpec(
        identifier="sfjm_plant",
        kind="fmi2-cs",
        description=(
            f"SFJM plant eq (2)/(3), preset {es.params.name}: fixed RK4 step of {dt!r} s with the "
            "exogenous signals sampled at t, t+dt/2, t+dt inside the FMU (built-in Case 2) plus held w inputs"
        ),
        variables=variables,
        functions=[step, out],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        step=dt,
        dependencies=deps,
        provenance=f"scenario {es.scenario.name}, dt = {dt!r} s",
    )


# ------------------------------------------------------------------ sfjm_controller (FMI 2.0 CS)
def _guarded(vars_: list[Var]) -> list[Var]:
    """The controller's inputs with the plausibility bound of their unit (registry.PLAUSIBLE) as their guard."""
    for v in vars_:
        v.guard = PLAUSIBLE[v.unit or ""]
    return vars_


def controller_cs(es: EmbeddedSet) -> FmuSpec:
    """The implementable controller as FMI 2.0 co-simulation: ``sfjm_ctrl_step`` at each sample, y and r inputs,
    u and the state z outputs, the input guard of the C (warning and hold on a bad input)."""
    ctrl, init = es.functions["sfjm_ctrl_step"], es.functions["sfjm_ctrl_init"]
    z_start = np.array(init(np.zeros(NX), np.zeros(es.nr)).full()).ravel()
    u_max = float(es.u_max) if np.isfinite(es.u_max) else 1.7976931348623157e308
    variables = (
        _guarded(signal_vars(Y, "input", "continuous", "held over the sample", 0.0))
        + _guarded(signal_vars(R, "input", "continuous", "r = [x_r; dx_r/dt], held over the sample", 0.0))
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
            ),
            Var(
                "u_max",
                "parameter",
                "fixed",
                "actuator limit: u is clipped to [-u_max, u_max] inside the compiled controller (with "
                "anti-windup); read-only: it is compiled in, a different value is refused at initialisation",
                "V",
                u_max,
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
    )
    t, z, y, r = (cs.SX.sym("t"), cs.SX.sym("z", es.nz), cs.SX.sym("y", NX), cs.SX.sym("r", es.nr))
    u = ctrl(t, z, y, r)[0]
    deps: dict[str, list[str] | None] = {_U: _deps(u, {**_scalars(Y.fmu_names, y), **_scalars(R.fmu_names, r)})}
    deps.update({n: [] for n in Z.fmu_names})
    deps["input_status"] = [*Y.fmu_names, *R.fmu_names]
    model_c = f"""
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
    if (m->v[VR_u_max] != VAR_INFO[VR_u_max].start) {{
        logError(m, "u_max = %g: the limit is compiled into the controller (%g V); build the FMU for another "
                    "limit (sfjm fmu)", m->v[VR_u_max], VAR_INFO[VR_u_max].start);
        return Error;
    }}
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
        m->res[0] = z0;
        if (callCasadi(m, sfjm_ctrl_init, "sfjm_ctrl_init") != OK) return Error;
        for (i = 0; i < {es.nz}; i++) m->v[{_VR_Z} + i] = z0[i];
    }} else {{
        for (i = 0; i < {es.nz}; i++) m->v[{_VR_Z} + i] = m->v[{_VR_Z_START} + i];
    }}
    return OK;
}}

/* u = sfjm_ctrl_step(t, z, y, r).u with the current inputs; a rejected input keeps u (the last good command) */
static Status model_update(ModelInstance *m) {{
    if (input_bits(m) != 0) return OK;
    m->arg[0] = &m->time;
    m->arg[1] = &m->v[{_VR_Z}];
    m->arg[2] = &m->v[{_VR_Y}];
    m->arg[3] = &m->v[{_VR_R}];
    m->res[0] = &m->v[{_VR_U}];
    m->res[1] = NULL;
    return callCasadi(m, sfjm_ctrl_step, "sfjm_ctrl_step");
}}

/* one sample: (u_k, z_k+1) = sfjm_ctrl_step(t_k, z_k, y_k, r_k); a rejected input: z and u kept, warning */
static Status model_step(ModelInstance *m) {{
    double z_next[{es.nz}];
    int i, bad = input_bits(m);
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
    m->res[0] = &m->v[{_VR_U}];
    m->res[1] = z_next;
    if (callCasadi(m, sfjm_ctrl_step, "sfjm_ctrl_step") != OK) return Error;
    for (i = 0; i < {es.nz}; i++) {{
        if (!isfinite(z_next[i])) {{
            logError(m, "controller state %d is not finite at t = %g", i, m->time);
            return Error;
        }}
        m->v[{_VR_Z} + i] = z_next[i];
    }}
    return OK;
}}
"""
    return FmuSpec(
        identifier="sfjm_controller",
        kind="fmi2-cs",
        description=(
            "Implementable observer + sliding-mode controller (scheme implementable), sampled at "
            f"{es.dt!r} s, u clipped at {es.u_max!r} V with anti-windup, guarded inputs; gains compiled in "
            f"(gains hash {es.gains_hash()[:16]})"
        ),
        variables=variables,
        functions=[ctrl, init],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        step=es.dt,
        dependencies=deps,
        provenance=f"gains sha256 {es.gains_hash()}, dt = {es.dt!r} s",
    )


# ------------------------------------------------------------------ sfjm_closed_loop (FMI 2.0 CS)
def closed_loop_cs(es: EmbeddedSet, table: SwitchTable) -> FmuSpec:
    """Plant and controller in one FMI 2.0 co-simulation FMU: the sampled closed loop of the registry's
    scenario (ideal sensor; docs/fmu.md), one :func:`~sfjm_sym.embedded.sampled.closed_loop_sample` per step."""
    plant, ctrl, init = (es.functions[k] for k in ("sfjm_plant_step", "sfjm_ctrl_step", "sfjm_ctrl_init"))
    dt = es.dt
    k, x, z, T = cs.SX.sym("k"), cs.SX.sym("x", NX), cs.SX.sym("z", es.nz), cs.SX.sym("T", table.n)
    w = lambda tt: exo_gated(es.scenario, table, tt, tt, T)  # noqa: E731
    t = k * dt  # k: the integer sample counter (as simulate_sampled)
    refs = es.scenario.reference_expr(t, es.params, order=1)
    r = cs.vertcat(refs[0], refs[1])
    x_next, z_next, u, y = closed_loop_sample(ctrl, plant, dt, k, x, z, w, r)  # as sampled_closed_loop
    step = cs.Function("sfjm_fmu_cl_step", [k, x, z, T], [x_next, z_next], ["k", "x", "z", "T"], ["x_next", "z_next"])
    outs = cs.Function(
        "sfjm_fmu_cl_outputs", [k, x, z, T], [u, y, r[:NX], w(t)], ["k", "x", "z", "T"], ["u", "y", "x_ref", "w"]
    )
    z0 = cs.Function(
        "sfjm_fmu_cl_init", [k, x, T], [closed_loop_initial_state(init, plant, t, x, w, r)], ["k", "x", "T"], ["z0"]
    )
    variables = (
        _states(es.scenario.x0)
        + [_u("output", "u_k applied over [t_k, t_k + dt)")]
        + _outputs_y()
        + signal_vars(R, "output", "continuous", count=NX)
        + signal_vars(W, "output", "continuous", "built-in Case 2 signal")
        + signal_vars(Z, "output", "continuous")
        + _switch_params(table)
    )
    deps: dict[str, list[str] | None] = {v.name: [] for v in variables if v.causality == "output"}  # no inputs
    model_c = (
        _check_switches_c(table, table.params[0].name)
        + f"""
/* z(0) = sfjm_ctrl_init(y(0), r(0)), y(0) the plant output at the start time and state */
static Status model_initialize(ModelInstance *m) {{
    if (check_switches(m) != OK) return Error;
    m->arg[0] = &m->sample;
    m->arg[1] = &m->v[{_VR_X}];
    m->arg[2] = &m->v[{vr_macro(table.params[0].name)}];
    m->res[0] = &m->v[{_VR_Z}];
    return callCasadi(m, sfjm_fmu_cl_init, "sfjm_fmu_cl_init");
}}

static Status model_update(ModelInstance *m) {{
    m->arg[0] = &m->sample;
    m->arg[1] = &m->v[{_VR_X}];
    m->arg[2] = &m->v[{_VR_Z}];
    m->arg[3] = &m->v[{vr_macro(table.params[0].name)}];
    m->res[0] = &m->v[{_VR_U}];
    m->res[1] = &m->v[{_VR_Y}];
    m->res[2] = &m->v[{_VR_R}];
    m->res[3] = &m->v[{_VR_W}];
    return callCasadi(m, sfjm_fmu_cl_outputs, "sfjm_fmu_cl_outputs");
}}

static Status model_step(ModelInstance *m) {{
    double x_next[{NX}], z_next[{es.nz}];
    int i;
    m->arg[0] = &m->sample;
    m->arg[1] = &m->v[{_VR_X}];
    m->arg[2] = &m->v[{_VR_Z}];
    m->arg[3] = &m->v[{vr_macro(table.params[0].name)}];
    m->res[0] = x_next;
    m->res[1] = z_next;
    if (callCasadi(m, sfjm_fmu_cl_step, "sfjm_fmu_cl_step") != OK) return Error;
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
"""
    )
    return FmuSpec(
        identifier="sfjm_closed_loop",
        kind="fmi2-cs",
        description=(
            "SFJM plant + implementable observer/sliding-mode controller, Case 2 built in "
            f"(scenario {es.scenario.name}; switch times are parameters), sampled at {dt!r} s"
        ),
        variables=variables,
        functions=[step, outs, z0],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        step=dt,
        dependencies=deps,
        provenance=f"scenario {es.scenario.name}, gains sha256 {es.gains_hash()}, dt = {dt!r} s",
    )


# ------------------------------------------------------------------ sfjm_plant_me (FMI 3.0 ME)
def plant_me(es: EmbeddedSet, table: SwitchTable) -> FmuSpec:
    """The plant as FMI 3.0 model exchange: eq (2)'s right-hand side, settable parameters, switch times as
    time events."""
    from sfjm_sym.model.params import _NON_NEGATIVE, _STRICTLY_POSITIVE  # the same validity rules as Params

    model = default_model()
    exo = _exo_function(es, table)
    t, tg, on = cs.SX.sym("t"), cs.SX.sym("tg"), cs.SX.sym("on")
    x, u = cs.SX.sym("x", NX), cs.SX.sym("u")
    w_in, p, T = cs.SX.sym("w_in", NW), cs.SX.sym("p", len(P)), cs.SX.sym("T", table.n)
    w = exo(t, tg, T, on, w_in)
    xdot = model.rhs_function(t, x, u, w, p)
    y = model.output_function(t, x, u, w, p)
    ev = cs.Function(
        "sfjm_fmu_plant_me_eval",
        [t, tg, x, u, w_in, p, T, on],
        [xdot, y],
        ["t", "tg", "x", "u", "w_in", "p", "T", "on"],
        ["xdot", "y"],
    )
    pv = es.params.vector()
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
        + signal_vars(P, "parameter", "fixed", f"plant parameter, preset {es.params.name}", pv)
        + _switch_params(table)
    )
    knowns = {**_scalars(X.fmu_names, x), _U: u, **_scalars(W.fmu_names, w_in)}
    deps: dict[str, list[str] | None] = {n: None for n in X.fmu_names}  # a state output: conservative (all knowns)
    deps.update({n: _deps(y[i], knowns) for i, n in enumerate(Y.fmu_names)})
    dder: dict[str, list[str] | None] = {der_name(n): _deps(xdot[i], knowns) for i, n in enumerate(X.fmu_names)}
    first_sw = table.params[0].name
    checks = "\n".join(
        f"    if (!(m->v[{vr_macro(n)}] {'>' if n in _STRICTLY_POSITIVE else '>='} 0.0)) {{ "
        f'logError(m, "parameter {n} = %g must be {"> 0" if n in _STRICTLY_POSITIVE else ">= 0"}", '
        f"m->v[{vr_macro(n)}]); return Error; }}"
        for n in P.fmu_names
        if n in _STRICTLY_POSITIVE or n in _NON_NEGATIVE
    )
    model_c = (
        _check_switches_c(table, first_sw)
        + f"""
static Status model_initialize(ModelInstance *m) {{
{checks}
    return check_switches(m);
}}

/* der(x), y from sfjm_plant_rhs / sfjm_plant_output at (t, x, u, w, p); the scenario segments
   are those active at gateTime (the last event), their terms are evaluated at t */
static Status model_update(ModelInstance *m) {{
    m->arg[0] = &m->time;
    m->arg[1] = &m->gateTime;
    m->arg[2] = &m->v[{_VR_X}];
    m->arg[3] = &m->v[{_VR_U}];
    m->arg[4] = &m->v[{_VR_W}];
    m->arg[5] = &m->v[{_VR_P}];
    m->arg[6] = &m->v[{vr_macro(first_sw)}];
    m->arg[7] = &m->v[VR_scenario];
    m->res[0] = &m->v[{_VR_DER_X}];
    m->res[1] = &m->v[{_VR_Y}];
    return callCasadi(m, sfjm_fmu_plant_me_eval, "sfjm_fmu_plant_me_eval");
}}

/* the first switch time strictly after `after` (INFINITY if none or the scenario is off) */
static double model_next_event(ModelInstance *m, double after) {{
    double next = INFINITY;
    int i;
    if (m->v[VR_scenario] == 0.0) return INFINITY;
    for (i = 0; i < {table.n}; i++) {{
        double T = m->v[{vr_macro(first_sw)} + i];
        if (T > after && T < next) next = T;
    }}
    return next;
}}

/* event at m->time: select the segments of [time, next event); 1 if a switch time was crossed */
static int model_event(ModelInstance *m) {{
    int i, changed = 0;
    if (m->v[VR_scenario] != 0.0) {{
        for (i = 0; i < {table.n}; i++) {{
            double T = m->v[{vr_macro(first_sw)} + i];
            if (T > m->gateTime && T <= m->time) changed = 1;
        }}
    }}
    m->gateTime = m->time;
    return changed;
}}
"""
    )
    return FmuSpec(
        identifier="sfjm_plant_me",
        kind="fmi3-me",
        description=(
            "SFJM plant eq (2)/(3) in continuous time (sfjm_plant_rhs), parameters settable; built-in "
            "Case 2 signals with time events at their switch times, plus w inputs"
        ),
        variables=variables,
        functions=[ev],
        model_c=model_c,
        stop_time=es.scenario.t_end,
        dependencies=deps,
        derivative_dependencies=dder,
        tolerance=1e-8,
        provenance=f"scenario {es.scenario.name}",
    )


# ------------------------------------------------------------------ sfjm_reference (FMI 2.0 CS)
def reference_cs(es: EmbeddedSet) -> FmuSpec:
    """The scenario's reference r = [x_r; dx_r/dt] as an FMI 2.0 co-simulation source (no inputs): r(t_k) of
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

/* no state: the glue advances the sample counter */
static Status model_step(ModelInstance *m) {{ (void)m; return OK; }}
"""
    return FmuSpec(
        identifier="sfjm_reference",
        kind="fmi2-cs",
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
    )


def all_specs(es: EmbeddedSet | None = None) -> list[FmuSpec]:
    """The four FMU specs (checks the switch-time gating against ``sfjm_sil_exo`` first)."""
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
    check_against_registry(es.scenario, table, es.functions["sfjm_sil_exo"], es.scenario.t_end)
    specs = [plant_cs(es, table), controller_cs(es), closed_loop_cs(es, table), plant_me(es, table), reference_cs(es)]
    blocks = [
        X.fmu_names,
        Y.fmu_names,
        R.fmu_names,
        W.fmu_names,
        Z.fmu_names,
        P.fmu_names,
        tuple(start_name(n) for n in Z.fmu_names),
        tuple(der_name(n) for n in X.fmu_names),
        tuple(q.name for q in table.params),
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
