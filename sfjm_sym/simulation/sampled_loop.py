"""The closed loop as it runs on a rig: a sampled controller behind a real sensor and motor driver.

The plant stays continuous (RK4 of eq (2) over each sample, ``sfjm_plant_step``); the controller
runs at the sample instants t_k = k·T_s (k an integer counter, never an accumulated sum) and holds
its command over the sample.  Between the two sit the scenario's measurement chain and actuator
(:mod:`sfjm_sym.scenarios.sensing`):

    y_k  = output of eq (2) at (x(t_k), w(t_k)) + noise_k → quantized → velocities by differences → delayed
    u_k  = controller(t_k, z_k, y_k, r_k),   u applied = clip(u_k, ±u_max)

One sample is one CasADi function of the state ``S = [k; x; z; delay line; previous angles]`` and
of the noise sample; :func:`simulate_sampled` runs it with ``mapaccum`` (compiled if asked), the
noise drawn beforehand on the host from ``SeedSequence(seed)`` so that the C harness can be fed the
same numbers.  The implementable scheme's sample is the embedded controller step itself
(:func:`sfjm_sym.embedded.sampled.controller_step_function`, the C's function); the other schemes
integrate their continuous controller over the sample with y_k, u_k held (RK4).

The scenario's sensor faults (bias, drift, stuck, dropout of a channel) act inside the chain and its
actuator faults (loss of effectiveness) on the torque the applied voltage makes
(:mod:`sfjm_sym.scenarios.sensing`).
The plant may differ from the parameters the controller and the references are designed for
(``plant=``): the robustness campaigns (:mod:`sfjm_sym.campaign`) run their sampled plants against
the controller of the nominal parameters, and :func:`sample_graph` is the one sample both this
module and the campaign kernel are built from.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import casadi as cs
import numpy as np

from sfjm_sym.core import layout
from sfjm_sym.core.integrators import rk4_step
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.scenarios.sensing import Measurement
from sfjm_sym.simulation.simulate import Trajectory, check_finite, steps_of, truths

__all__ = [
    "ChainFault",
    "SampleGraph",
    "SampledController",
    "actuator_faults",
    "apply_actuator",
    "chain_faults",
    "delay_line",
    "effective_input",
    "measured_output",
    "parametric_plant_step",
    "sample_graph",
    "sampled_controller",
    "sensor_chain",
    "simulate_sampled",
]


def measured_output(meas: Measurement, y_true: Any, noise: Any, prev_angles: Any, dt: float) -> tuple[Any, Any]:
    """What the sensor reports at one sample: noise, quantization, velocities by differences.

    Parameters
    ----------
    meas : Measurement
        The scenario's measurement table.
    y_true : SX (4,)
        The plant output of eq (2) at the sample (faults u_s, d_s included).
    noise : SX (4,)
        The noise sample (already scaled by σ).
    prev_angles : SX (2,)
        The previous sample's quantized angles (for ``velocity = "difference"``).
    dt : float
        Sample period, s.

    Returns
    -------
    (SX, SX)
        The measurement y_k and the angles to remember for the next sample.

    Examples
    --------
    >>> m = Measurement(quantization={"theta_m": 0.5}, velocity="difference")
    >>> y, prev = measured_output(m, cs.DM([1.3, 0.2, 9.0, 9.0]), cs.DM.zeros(4), cs.DM([0.5, 0.1]), 0.5)
    >>> [float(v) for v in cs.evalf(y).full().ravel()]
    [1.5, 0.2, 2.0, 0.2]
    """
    y = y_true + noise
    parts = [y[i] for i in range(y.shape[0])]
    for i, q in enumerate(meas.steps):
        if q > 0:
            parts[i] = q * cs.floor(parts[i] / q + 0.5)
    angles = cs.vertcat(parts[0], parts[1])
    if meas.velocity == "difference":
        parts[2] = (parts[0] - prev_angles[0]) / dt
        parts[3] = (parts[1] - prev_angles[1]) / dt
    return cs.vertcat(*parts), angles


class ChainFault(NamedTuple):
    """A sensor or actuator fault as the loop's graph uses it (times and value may be CasADi symbols)."""

    kind: str  #: bias, drift, stuck, dropout (sensor) or loss (actuator)
    channel: int  #: channel of y (sensor faults; -1 for the actuator)
    t0: Any  #: start of the window, s
    t1: Any  #: end of the window, s (inf: none)
    value: Any  #: size (bias, drift rate, lost fraction; 0 for stuck, dropout)

    def active(self, t: Any) -> Any:
        """1 while t0 <= t < t1."""
        return cs.logic_and(self.t0 <= t, t < self.t1)


def chain_faults(meas: Measurement) -> list[ChainFault]:
    """The sensor faults of ``meas`` as :class:`ChainFault` (numbers).

    Parameters
    ----------
    meas : Measurement
        A measurement table.

    Returns
    -------
    list of ChainFault
        In the table's order.
    """
    return [ChainFault(f.kind, f.index, f.t0, f.t1, f.value) for f in meas.faults]


def actuator_faults(act: Any) -> list[ChainFault]:
    """The actuator faults of an :class:`~sfjm_sym.scenarios.sensing.Actuator` as :class:`ChainFault`.

    Parameters
    ----------
    act : Actuator
        An actuator table.

    Returns
    -------
    list of ChainFault
        In the table's order.
    """
    return [ChainFault(f.kind, -1, f.t0, f.t1, f.value) for f in act.faults]


class ChainOutput(NamedTuple):
    """One sample of the sensor chain."""

    y: Any  #: the measurement before the delay line
    angles: Any  #: the reported angles (for the next sample's differences)
    hold: Any  #: the held readings of the stuck faults, for the next sample


def sensor_chain(
    meas: Measurement,
    y_true: Any,
    noise: Any,
    prev_angles: Any,
    dt: float,
    t: Any = 0.0,
    hold: Any = None,
    faults: Sequence[ChainFault] | None = None,
) -> ChainOutput:
    """The sensor chain of one sample with its faults (:mod:`sfjm_sym.scenarios.sensing` for the order).

    Without faults this is :func:`measured_output` (the same operations).

    Parameters
    ----------
    meas : Measurement
        Quantization steps and velocity mode (its faults unless ``faults`` is given).
    y_true, noise : SX (4,)
        The plant output at the sample and the noise sample.
    prev_angles : SX (2,)
        The previous sample's reported angles.
    dt : float
        Sample period, s.
    t : SX or float
        The sample time (for the fault windows).
    hold : SX (n_stuck,), optional
        The held reading of each ``stuck`` fault (default: the current reading, a fault starting now).
    faults : sequence of ChainFault, optional
        Instead of ``meas.faults`` (the campaign kernel passes symbolic ones).

    Returns
    -------
    ChainOutput
        The measurement, the reported angles and the readings to hold.

    Examples
    --------
    >>> m = Measurement(faults=({"kind": "bias", "channel": "theta_l", "t0": 1.0, "value": 0.5},))
    >>> out = sensor_chain(m, cs.DM([1.0, 2.0, 0.0, 0.0]), cs.DM.zeros(4), cs.DM.zeros(2), 1e-3, t=1.0)
    >>> [float(v) for v in cs.evalf(out.y).full().ravel()]
    [1.0, 2.5, 0.0, 0.0]
    """
    faults = chain_faults(meas) if faults is None else list(faults)
    parts = [y_true[i] for i in range(y_true.shape[0])]
    for f in faults:
        if f.kind == "bias":
            parts[f.channel] = parts[f.channel] + cs.if_else(f.active(t), f.value, 0.0)
        elif f.kind == "drift":
            parts[f.channel] = parts[f.channel] + cs.if_else(f.active(t), f.value * (t - f.t0), 0.0)
    parts = [parts[i] + noise[i] for i in range(len(parts))]
    for i, q in enumerate(meas.steps):
        if q > 0:
            parts[i] = q * cs.floor(parts[i] / q + 0.5)
    held: list[Any] = []
    for f in faults:
        if f.kind == "stuck":
            last = parts[f.channel] if hold is None else hold[len(held)]
            parts[f.channel] = cs.if_else(f.active(t), last, parts[f.channel])
            held.append(parts[f.channel])
        elif f.kind == "dropout":
            parts[f.channel] = cs.if_else(f.active(t), 0.0, parts[f.channel])
    angles = cs.vertcat(parts[0], parts[1])
    if meas.velocity == "difference":
        parts[2] = (parts[0] - prev_angles[0]) / dt
        parts[3] = (parts[1] - prev_angles[1]) / dt
    return ChainOutput(cs.vertcat(*parts), angles, cs.vertcat(*held) if held else cs.SX(0, 1))


def apply_actuator(u_cmd: Any, u_max: float) -> Any:
    """The voltage the driver applies: ``clip(u_cmd, ±u_max)`` (the command itself without a limit).

    Parameters
    ----------
    u_cmd : SX
        The controller's command.
    u_max : float
        The driver's limit (inf: none).

    Returns
    -------
    SX
        The applied voltage.

    Examples
    --------
    >>> float(cs.evalf(apply_actuator(cs.DM(20.0), 12.0)))
    12.0
    """
    return cs.fmin(u_max, cs.fmax(-u_max, u_cmd)) if math.isfinite(u_max) else u_cmd


def effective_input(u: Any, t: Any, faults: Sequence[ChainFault] = ()) -> Any:
    """The input the plant gets from the applied voltage ``u``: times ``1 − value`` of each active loss fault.

    A loss of effectiveness (a weaker motor, a demagnetized field) scales the torque per volt, not the
    voltage: the logged ``u`` stays the driver's voltage (so its limit still shows), the plant's eq (2)
    gets ``(1 − value)·u``.

    Parameters
    ----------
    u : SX
        The applied voltage.
    t : SX or float
        The sample time.
    faults : sequence of ChainFault
        Loss-of-effectiveness faults.

    Returns
    -------
    SX
        The plant's input.

    Examples
    --------
    >>> f = ChainFault("loss", -1, 0.0, math.inf, 0.25)
    >>> float(cs.evalf(effective_input(cs.DM(12.0), 1.0, [f])))
    9.0
    """
    for f in faults:
        u = u * (1.0 - cs.if_else(f.active(t), f.value, 0.0))
    return u


def delay_line(buffer: Any, y: Any, samples: int) -> tuple[Any, Any]:
    """A transport delay of ``samples`` samples: (what the controller gets now, the next buffer).

    Parameters
    ----------
    buffer : SX (4·samples,)
        The last ``samples`` measurements, oldest first.
    y : SX (4,)
        The newest measurement.
    samples : int
        Delay, samples (0: ``y`` itself).

    Returns
    -------
    (SX, SX)
        y delayed, and the shifted buffer.

    Examples
    --------
    >>> out, buf = delay_line(cs.DM([1, 1, 1, 1, 2, 2, 2, 2]), cs.DM([3, 3, 3, 3]), 2)
    >>> float(out[0]), [float(v) for v in buf.full().ravel()[::4]]
    (1.0, [2.0, 3.0])
    """
    if samples == 0:
        return y, buffer
    n = y.shape[0]
    return buffer[:n], cs.vertcat(buffer[n:], y)


class SampledController(NamedTuple):
    """One controller sample as a CasADi function and the names of what its ``logged`` output stacks."""

    function: cs.Function  #: ``(t, z, y, x, w, r) -> (u, z_next, logged)``
    estimates: list[str]  #: names of the estimates at the head of ``logged`` (logged as ``<name>_hat``)
    extras: list[str]  #: names of the extra signals after them


def sampled_controller(scheme: Any, scenario: Scenario, params: Params, dt: float) -> SampledController:
    """One controller sample of ``scheme``: ``(t, z, y, x, w, r) -> (u, z_next, logged)``.

    ``x`` and ``w`` (the true state and exogenous signals at t_k) reach only the ``paper`` scheme's
    oracle inputs; ``r = [x_r; ẋ_r]`` is the reference sample at t_k (the references at the stage
    times of a controller ODE come from the scenario).  ``logged`` stacks the scheme's estimates and
    extras at the sample.

    Parameters
    ----------
    scheme : Scheme
        From :func:`sfjm_sym.simulation.schemes.make_scheme`.
    scenario : Scenario
        For the references at the stage times of the controller ODE.
    params : Params
        The parameters the references are made for (references by inverse dynamics depend on them).
    dt : float
        Sample period, s.

    Returns
    -------
    SampledController
        The sample and the names of its logged signals.
    """
    from sfjm_sym.embedded.sampled import controller_step_function
    from sfjm_sym.simulation.observer_schemes import ImplementableScheme

    t = cs.SX.sym("t")
    z = cs.SX.sym("z", scheme.nz)
    y = cs.SX.sym("y", len(layout.Y))
    x = cs.SX.sym("x", len(layout.X))
    w = cs.SX.sym("w", len(layout.W))
    r = cs.SX.sym("r", 2 * len(layout.X))
    refs = (r[: len(layout.X)], r[len(layout.X) :])
    terms = scheme.terms(t, z, y, refs, {"x": x, "w": w})
    if isinstance(scheme, ImplementableScheme):
        u, z_next = controller_step_function(scheme, dt)(t, z, y, r)
    else:
        u = terms.u

        def dz(tau: Any, zz: Any) -> Any:  # y_k (and the oracle's x_k, w_k) held over the sample
            tt = t + tau
            return scheme.terms(tt, zz, y, scenario.reference_expr(tt, params, order=1), {"x": x, "w": w}).dz

        z_next = rk4_step(dz, 0.0, z, dt) if scheme.nz else z
    logged = [terms.estimates[n] for n in terms.estimates] + [terms.extras[n] for n in terms.extras]
    fun = cs.Function(
        "sfjm_sampled_controller",
        [t, z, y, x, w, r],
        [u, z_next, cs.vertcat(*logged) if logged else cs.SX(0, 1)],
    )
    return SampledController(fun, list(terms.estimates), list(terms.extras))


def parametric_plant_step(dt: float) -> cs.Function:
    """``sfjm_plant_step_p(t, x, u, w0, wh, w1, p) -> x_next``: RK4 of eq (2) over one sample, ``p`` an input.

    :func:`sfjm_sym.embedded.sampled.plant_step_function` with the parameter vector as an input instead
    of embedded constants (the campaign kernel's plant differs from run to run); the same RK4 of the
    same right-hand side.

    Parameters
    ----------
    dt : float
        Sample period, s.

    Returns
    -------
    casadi.Function
        The step.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> from sfjm_sym.embedded.sampled import plant_step_function
    >>> p = preset("classic")
    >>> a = parametric_plant_step(1e-3)(0, [0.1, 0.2, 0, 0], 1.0, *[[0.0] * 8] * 3, p.vector())
    >>> b = plant_step_function(p, 1e-3)(0, [0.1, 0.2, 0, 0], 1.0, *[[0.0] * 8] * 3)[0]
    >>> float(cs.norm_inf(a - b)) < 1e-15
    True
    """
    from sfjm_sym.embedded.sampled import plant_rk4_expr

    m = default_model()
    t, x, u, p = cs.SX.sym("t"), cs.SX.sym("x", m.nx), cs.SX.sym("u"), cs.SX.sym("p", len(layout.P))
    w0, wh, w1 = (cs.SX.sym(n, m.nw) for n in ("w0", "wh", "w1"))
    x_next = cs.cse(plant_rk4_expr(dt, x, u, w0, wh, w1, p))
    return cs.Function("sfjm_plant_step_p", [t, x, u, w0, wh, w1, p], [x_next])


class SampleGraph(NamedTuple):
    """One sample of the sampled loop as SX: ``S_next = f(S, noise, ...)`` and the logged columns.

    ``S = [k; x; z; delay line; previous angles; held readings]``.
    """

    S: Any  #: the loop state
    noise: Any  #: the noise sample (4)
    S_next: Any  #: the next state
    names: list[str]  #: names of the logged columns
    cols: list[Any]  #: the logged columns at the sample
    t: Any  #: t_k = k·dt
    x: Any  #: the true state
    z: Any  #: the controller state
    y: Any  #: the measurement the controller used
    u: Any  #: the applied voltage
    u_cmd: Any  #: the controller's command
    x_ref: Any  #: the references x_r at t_k


def sample_graph(
    scenario: Scenario,
    ctrl: SampledController,
    nz: int,
    dt: float,
    *,
    plant_next: Callable[..., Any],
    exo: Callable[[Any], tuple[Any, Any, Any]],
    refs: Callable[[Any], Any],
    sensor_faults: Sequence[ChainFault],
    act_faults: Sequence[ChainFault],
    p_truth: Any,
) -> SampleGraph:
    """Build one sample of the loop (the graph :func:`simulate_sampled` and the campaign kernel run).

    Parameters
    ----------
    scenario : Scenario
        Its measurement chain (delay, quantization, velocity mode) and actuator limit.
    ctrl : SampledController
        From :func:`sampled_controller`.
    nz : int
        Size of the controller state.
    dt : float
        Sample period, s.
    plant_next : callable
        ``(t, x, u, w0, wh, w1) -> x_next``.
    exo : callable
        ``t_k -> (w(t_k), w(t_k + dt/2), w(t_{k+1}))`` given the sample counter ``k``.
    refs : callable
        ``k -> [x_r; ẋ_r]`` at t_k (8 values).
    sensor_faults, act_faults : sequence of ChainFault
        Faults of the chain and of the driver.
    p_truth : DM or SX
        The plant's parameter vector (for the logged virtual fault v = d_m + b·u_f).

    Returns
    -------
    SampleGraph
        The sample.
    """
    meas, u_max = scenario.measurement, scenario.actuator.u_max
    model = default_model()
    nx, ny, d = len(layout.X), len(layout.Y), meas.delay_samples
    n_hold = sum(f.kind == "stuck" for f in sensor_faults)
    k = cs.SX.sym("k")
    x = cs.SX.sym("x", nx)
    z = cs.SX.sym("z", nz)
    buf = cs.SX.sym("buf", ny * d)
    prev = cs.SX.sym("prev", 2)
    hold = cs.SX.sym("hold", n_hold)
    noise = cs.SX.sym("noise", ny)
    t = k * dt
    w0, wh, w1 = exo(k)
    y_true = model.output_expr(x, w0)
    chain = sensor_chain(meas, y_true, noise, prev, dt, t, hold, sensor_faults)
    y_ctrl, buf_next = delay_line(buf, chain.y, d)
    r = refs(k)
    u_cmd, z_next, logged = ctrl.function(t, z, y_ctrl, x, w0, r)
    u = apply_actuator(u_cmd, u_max)
    x_next = plant_next(t, x, effective_input(u, t, act_faults), w0, wh, w1)
    tr = truths(model, x, w0, p_truth)
    names: list[str] = []
    cols: list[Any] = []
    for i, nm in enumerate(layout.X.names):
        names += [nm, f"{nm}_ref", f"y_{nm}"]
        cols += [x[i], r[i], y_ctrl[i]]
    names += ["u", "u_cmd"]
    cols += [u, u_cmd]
    for i, nm in enumerate(ctrl.estimates):
        names.append(f"{nm}_hat")
        cols.append(logged[i])
        if nm in tr and nm not in names:
            names.append(nm)
            cols.append(tr[nm])
    for nm in layout.W.names:
        if nm not in names:
            names.append(nm)
            cols.append(w0[layout.W.index(nm)])
    if "v" not in names:
        names.append("v")
        cols.append(tr["v"])
    for i, nm in enumerate(ctrl.extras):
        names.append(nm)
        cols.append(logged[len(ctrl.estimates) + i])
    S = cs.vertcat(k, x, z, buf, prev, hold)
    S_next = cs.vertcat(k + 1, x_next, z_next, buf_next, chain.angles, chain.hold)
    return SampleGraph(S, noise, S_next, names, cols, t, x, z, y_ctrl, u, u_cmd, r[:nx])


def initial_loop_state(
    scenario: Scenario,
    params: Params,
    scheme: Any,
    dt: float,
    noise0: np.ndarray,
    sensor_faults: Sequence[ChainFault],
) -> np.ndarray:
    """The loop state S_0 of :class:`SampleGraph` for the first noise sample ``noise0`` (numbers).

    The first measurement (the previous angles are its own: the first difference is 0; a stuck fault
    active at t = 0 holds it) initializes the controller (``z0_from``) and fills the delay line.

    Parameters
    ----------
    scenario : Scenario
        x0, the measurement chain.
    params : Params
        The design parameters (the controller's initial state uses its references).
    scheme : Scheme
        The controller.
    dt : float
        Sample period, s.
    noise0 : ndarray (4,)
        The noise of sample 0.
    sensor_faults : sequence of ChainFault
        With numeric windows and values.

    Returns
    -------
    ndarray
        ``[0; x0; z0; y0 (delay times); angles; held readings]``.
    """
    meas = scenario.measurement
    model = default_model()
    x0 = np.asarray(scenario.x0, dtype=float)
    w_0 = scenario.exo_values(np.array([0.0]))[0]
    y0_true = np.array(model.output_function(0.0, x0, 0.0, w_0, cs.DM(params.vector())).full()).ravel()
    noise, prev = cs.SX.sym("noise", len(layout.Y)), cs.SX.sym("prev", 2)
    first = sensor_chain(meas, cs.DM(y0_true), noise, prev, dt, 0.0, None, sensor_faults)
    meas0 = cs.Function("m0", [noise, prev], [first.y, first.angles, first.hold])
    _, a0, _ = meas0(noise0, np.zeros(2))
    y0, _, h0 = meas0(noise0, a0)  # the first difference is 0: the previous angles are the first ones
    y0 = np.array(y0.full()).ravel()
    z0 = scheme.z0_from(y0, scenario, params) if hasattr(scheme, "z0_from") else scheme.z0(scenario, params)
    parts = [[0.0], x0, z0, np.tile(y0, meas.delay_samples), np.array(a0.full()).ravel()]
    return np.concatenate([*parts, np.array(h0.full()).ravel()])


def simulate_sampled(
    scenario: Scenario,
    params: Params,
    scheme: Any,
    dt: float = 1e-3,
    t_end: float | None = None,
    *,
    compiled: bool = False,
    bound: float = 1e6,
    log_state: bool = False,
    plant: Params | None = None,
) -> Trajectory:
    """Run the sampled closed loop of ``scheme`` on ``scenario`` with its measurement chain and actuator.

    Parameters
    ----------
    scenario : Scenario
        With its ``measurement`` and ``actuator`` tables (ideal ones give the plain sampled loop).
    params : Params
        The parameters the controller and the references are designed for, and (without ``plant``) the plant.
    scheme : Scheme
        The controller (built with the scenario's actuator limit by :func:`~sfjm_sym.simulation.schemes.run_scheme`).
    dt : float
        Sample period, s.
    t_end : float, optional
        Horizon (default: the scenario's).
    compiled : bool
        Generate and compile the loop as C.
    bound : float
        A logged magnitude beyond it stops the run with a :class:`SimulationError`.
    log_state : bool
        Also log the controller state z_k at every sample, as ``z_<name>`` (the names of
        :data:`sfjm_sym.core.layout.Z` when the scheme's state has that layout, else ``z_0``, ``z_1``, …);
        the software-in-the-loop comparison of the embedded C uses it.
    plant : Params, optional
        A plant other than ``params`` (a sampled plant of a robustness campaign): the controller and
        the references stay those of ``params``.

    Returns
    -------
    Trajectory
        At t_k: the true state and references, the measurement ``y_<x>`` the controller used, the
        applied ``u`` and the command ``u_cmd``, the scheme's estimates ``<w>_hat`` next to their
        truths, and its extras; ``u_max`` recorded for the metrics.

    Raises
    ------
    SimulationError
        NaN or divergence (time and signal named).

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> from sfjm_sym.scenarios.scenario import load_scenario
    >>> from sfjm_sym.simulation.schemes import make_scheme
    >>> p = preset("classic")
    >>> tr = simulate_sampled(load_scenario("case1-printed"), p, make_scheme("lqr", p), t_end=0.01)
    >>> tr.t[:3].tolist()
    [0.0, 0.001, 0.002]
    """
    meas, u_max = scenario.measurement, scenario.actuator.u_max
    n = steps_of(scenario.t_end if t_end is None else t_end, dt)
    nz = scheme.nz
    ctrl = sampled_controller(scheme, scenario, params, dt)
    if plant is None:
        from sfjm_sym.embedded.sampled import plant_step_function

        step_fn = plant_step_function(params, dt)
        plant_vec = cs.DM(params.vector())

        def plant_next(*a: Any) -> Any:
            return step_fn(*a)[0]
    else:
        step_p = parametric_plant_step(dt)
        plant_vec = cs.DM(plant.vector())

        def plant_next(*a: Any) -> Any:
            return step_p(*a, plant_vec)

    def exo(k: Any) -> tuple[Any, Any, Any]:
        return scenario.exo_expr(k * dt), scenario.exo_expr(k * dt + dt / 2), scenario.exo_expr((k + 1) * dt)

    def refs(k: Any) -> Any:
        r = scenario.reference_expr(k * dt, params, order=1)
        return cs.vertcat(r[0], r[1])

    faults = chain_faults(meas)
    g = sample_graph(
        scenario,
        ctrl,
        nz,
        dt,
        plant_next=plant_next,
        exo=exo,
        refs=refs,
        sensor_faults=faults,
        act_faults=actuator_faults(scenario.actuator),
        p_truth=plant_vec,
    )
    names, cols = list(g.names), list(g.cols)
    if log_state:
        z_names = layout.Z.fmu_names if nz == len(layout.Z) else tuple(f"z_{i}" for i in range(nz))
        names += list(z_names)
        cols += [g.z[i] for i in range(nz)]
    step = cs.Function("sfjm_sampled_loop_step", [g.S, g.noise], [g.S_next, cs.vertcat(*cols)])
    sim = step.mapaccum("sfjm_sampled_loop", n)
    if compiled:
        from sfjm_sym.core.jit import compile_function

        sim = compile_function(sim)

    noise_k = meas.noise_samples(n + 1)
    S0 = initial_loop_state(scenario, params, scheme, dt, noise_k[0], faults)
    states, outs = sim(S0, noise_k[:n].T)
    outs = np.array(outs.full()).T
    final = np.array(states.full())[:, -1]
    last = np.array(step(final, noise_k[n])[1].full()).ravel()
    outs = np.vstack([outs, last])
    tk = np.arange(n + 1) * dt
    check_finite(outs, tk, names, bound)
    data = {nm: outs[:, i] for i, nm in enumerate(names)}
    label = params.name if plant is None else plant.name
    return Trajectory(tk, data, scheme.name, scenario.name, label, u_max=u_max)
