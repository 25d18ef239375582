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
"""

from __future__ import annotations

import math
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

__all__ = ["SampledController", "delay_line", "measured_output", "sampled_controller", "simulate_sampled"]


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

    function: cs.Function  #: ``(t, z, y, x, w) -> (u, z_next, logged)``
    estimates: list[str]  #: names of the estimates at the head of ``logged`` (logged as ``<name>_hat``)
    extras: list[str]  #: names of the extra signals after them


def sampled_controller(scheme: Any, scenario: Scenario, params: Params, dt: float) -> SampledController:
    """One controller sample of ``scheme``: ``(t, z, y, x, w) -> (u, z_next, logged)``.

    ``x`` and ``w`` (the true state and exogenous signals at t_k) reach only the ``paper`` scheme's
    oracle inputs.  ``logged`` stacks the scheme's estimates and extras at the sample.

    Parameters
    ----------
    scheme : Scheme
        From :func:`sfjm_sym.simulation.schemes.make_scheme`.
    scenario : Scenario
        For the references (evaluated at the sample, and at the stage times of the controller ODE).
    params : Params
        The plant (references by inverse dynamics depend on it).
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
    refs = scenario.reference_expr(t, params, order=1)
    terms = scheme.terms(t, z, y, refs, {"x": x, "w": w})
    if isinstance(scheme, ImplementableScheme):
        u, z_next = controller_step_function(scheme, dt)(t, z, y, cs.vertcat(refs[0], refs[1]))
    else:
        u = terms.u

        def dz(tau: Any, zz: Any) -> Any:  # y_k (and the oracle's x_k, w_k) held over the sample
            tt = t + tau
            return scheme.terms(tt, zz, y, scenario.reference_expr(tt, params, order=1), {"x": x, "w": w}).dz

        z_next = rk4_step(dz, 0.0, z, dt) if scheme.nz else z
    logged = [terms.estimates[n] for n in terms.estimates] + [terms.extras[n] for n in terms.extras]
    fun = cs.Function(
        "sfjm_sampled_controller", [t, z, y, x, w], [u, z_next, cs.vertcat(*logged) if logged else cs.SX(0, 1)]
    )
    return SampledController(fun, list(terms.estimates), list(terms.extras))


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
) -> Trajectory:
    """Run the sampled closed loop of ``scheme`` on ``scenario`` with its measurement chain and actuator.

    Parameters
    ----------
    scenario : Scenario
        With its ``measurement`` and ``actuator`` tables (ideal ones give the plain sampled loop).
    params : Params
        The plant.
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
    model = default_model()
    p = cs.DM(params.vector())
    nx, ny, nz, d = len(layout.X), len(layout.Y), scheme.nz, meas.delay_samples
    ctrl, est_names, extra_names = sampled_controller(scheme, scenario, params, dt)
    from sfjm_sym.embedded.sampled import plant_step_function

    plant = plant_step_function(params, dt)

    k = cs.SX.sym("k")
    x = cs.SX.sym("x", nx)
    z = cs.SX.sym("z", nz)
    buf = cs.SX.sym("buf", ny * d)
    prev = cs.SX.sym("prev", 2)
    noise = cs.SX.sym("noise", ny)
    t = k * dt
    w0 = scenario.exo_expr(t)
    y_true = model.output_expr(x, w0)
    y_meas, angles = measured_output(meas, y_true, noise, prev, dt)
    y_ctrl, buf_next = delay_line(buf, y_meas, d)
    u_cmd, z_next, logged = ctrl(t, z, y_ctrl, x, w0)
    u = cs.fmin(u_max, cs.fmax(-u_max, u_cmd)) if math.isfinite(u_max) else u_cmd
    x_next = plant(t, x, u, w0, scenario.exo_expr(t + dt / 2), scenario.exo_expr((k + 1) * dt))[0]
    refs = scenario.reference_expr(t, params, order=1)
    tr = truths(model, x, w0, p)
    names: list[str] = []
    cols: list[Any] = []
    for i, nm in enumerate(layout.X.names):
        names += [nm, f"{nm}_ref", f"y_{nm}"]
        cols += [x[i], refs[0][i], y_ctrl[i]]
    names += ["u", "u_cmd"]
    cols += [u, u_cmd]
    for i, nm in enumerate(est_names):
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
    for i, nm in enumerate(extra_names):
        names.append(nm)
        cols.append(logged[len(est_names) + i])
    if log_state:
        z_names = layout.Z.fmu_names if nz == len(layout.Z) else tuple(f"z_{i}" for i in range(nz))
        names += list(z_names)
        cols += [z[i] for i in range(nz)]
    S = cs.vertcat(k, x, z, buf, prev)
    step = cs.Function(
        "sfjm_sampled_loop_step", [S, noise], [cs.vertcat(k + 1, x_next, z_next, buf_next, angles), cs.vertcat(*cols)]
    )
    sim = step.mapaccum("sfjm_sampled_loop", n)
    if compiled:
        from sfjm_sym.core.jit import compile_function

        sim = compile_function(sim)

    noise_k = meas.noise_samples(n + 1)
    x0 = np.asarray(scenario.x0, dtype=float)
    y0_true = np.array(model.output_function(0.0, x0, 0.0, scenario.exo_values(np.array([0.0]))[0], p).full()).ravel()
    meas0 = cs.Function("m0", [noise, prev], list(measured_output(meas, cs.DM(y0_true), noise, prev, dt)))
    _, a0 = meas0(noise_k[0], np.zeros(2))
    y0, _ = meas0(noise_k[0], a0)  # the first difference is 0: the previous angles are the first ones
    y0 = np.array(y0.full()).ravel()
    a0 = np.array(a0.full()).ravel()
    z0 = scheme.z0_from(y0, scenario, params) if hasattr(scheme, "z0_from") else scheme.z0(scenario, params)
    S0 = np.concatenate([[0.0], x0, z0, np.tile(y0, d), a0])
    states, outs = sim(S0, noise_k[:n].T)
    outs = np.array(outs.full()).T
    final = np.array(states.full())[:, -1]
    last = np.array(step(final, noise_k[n])[1].full()).ravel()
    outs = np.vstack([outs, last])
    tk = np.arange(n + 1) * dt
    check_finite(outs, tk, names, bound)
    data = {nm: outs[:, i] for i, nm in enumerate(names)}
    return Trajectory(tk, data, scheme.name, scenario.name, params.name, u_max=u_max)
