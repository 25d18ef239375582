"""Sampled (fixed-period) forms of the implementable controller and of the plant, for C and FMUs.

* ``sfjm_ctrl_step(t, z, y, r) -> (u, z_next)``: one sample of the implementable observer +
  sliding-mode controller at period ``dt``: u_k = u(z_k, y_k, r_k) of (51), held over the
  period (zero-order hold), and z_{k+1} from the observer/controller ODE with y_k, r_k and u_k
  frozen, by the explicit midpoint rule (RK2, default) or RK4.  ``r = [x_r; ẋ_r]`` (8 values:
  θ_mr, θ_lr, w_mr, w_lr and their rates).

  Why RK2: the fastest error pole of the implementable observer is −1620 rad/s (classic), so
  λ·dt = −1.62 at 1 kHz, inside the midpoint rule's stability region (|R| = 0.69); on Case 2 the
  closed loop's RMS errors equal RK4's to 3e-5 rad (θ_m 0.038958 vs 0.038969, θ_l 0.104826 vs
  0.104804) at half the operations (427 vs 841 after CSE), which is what the embedded step costs.
* ``sfjm_ctrl_delta(t, z, y, r) -> (u, dz)``: the same sample as an increment (z_next = z + dz),
  for compensated summation in single precision.
* ``sfjm_ctrl_init(y0, r0) -> z0``: x̂(0) = y(0), estimates and ∫s̃ zero, u_n(0), k̂(0) from the
  config, φ(0) = λ·(y(0) − x_r(0)) if the surface offset is on (E21), else 0; ``r0`` is the
  reference sample at the start time (only its first 4 entries, x_r(0), are used).
* ``sfjm_plant_step(t, x, u, w0, wh, w1) -> (x_next, y)``: RK4 of eq (2) over one period with
  the exogenous signals sampled at t, t + dt/2, t + dt; y = output at (x, w0).

:func:`sampled_closed_loop` is the Python reference of the software-in-the-loop tests: the one
sampled loop, :func:`sfjm_sym.simulation.sampled_loop.simulate_sampled`, which runs exactly these
functions at t_k = k·dt behind the scenario's sensor chain and actuator limit, with z logged.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import casadi as cs

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.integrators import INCREMENTS, rk4_step, stage_sampled
from sfjm_sym.core.validation import finite_number
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.simulation.observer_schemes import ImplementableScheme

__all__ = [
    "NR",
    "NZ",
    "closed_loop_initial_state",
    "closed_loop_sample",
    "controller_delta_function",
    "controller_init_function",
    "controller_step_expr",
    "controller_step_function",
    "plant_rk4_expr",
    "plant_rk4_piece",
    "plant_step_function",
]

NR = 8  #: reference sample size [x_r; ẋ_r]
NZ = ImplementableScheme.nz  #: controller state size [x̂ (4); v̂, d̂_l, û_s, d̂_s; ∫s̃, u_n, k̂_ξ, φ]


def _check_dt(dt: float) -> float:
    return finite_number(dt, "sample period dt", positive=True, expected="a positive number of seconds")


def _controller_parts(scheme: ImplementableScheme, dt: float, method: str):
    """Symbols (t, z, y, r) and the CSE'd (u, dz) of one sample, z_next = z + dz."""
    dt = _check_dt(dt)
    if method not in INCREMENTS:
        raise SfjmError(f"method={method!r}; valid: 'rk2' (explicit midpoint), 'rk4'")
    t = cs.SX.sym("t")
    z = cs.SX.sym("z", scheme.nz)
    y = cs.SX.sym("y", 4)
    r = cs.SX.sym("r", NR)
    refs = (r[:4], r[4:])
    u = scheme.control(t, z, y, refs)
    dz = INCREMENTS[method](lambda tt, zz: scheme.state_derivative(tt, zz, y, refs, u), t, z, dt)
    # common-subexpression elimination on the graph itself (the stages share most of their
    # work): the Python reference and the emitted C then run the same, smaller graph
    u, dz = cs.cse([u, dz])
    return t, z, y, r, u, dz


def controller_step_expr(
    scheme: ImplementableScheme, dt: float = 1e-3, method: str = "rk2"
) -> tuple[cs.SX, cs.SX, cs.SX, cs.SX, cs.SX, cs.SX]:
    """The symbols and expressions of ``sfjm_ctrl_step``: ``(t, z, y, r, u, z_next)``.

    For a scheme whose configuration (gains, ``zero_dynamics``, ``surface_offset_rate``) or observer gain ``L`` holds
    SX symbols (the tunable parameters of the FMUs), the expressions depend on those symbols as well;
    ``controller_step_function`` is ``Function([t, z, y, r], [u, z_next])``.

    Parameters
    ----------
    scheme : ImplementableScheme
        The scheme.
    dt : float
        Sample period (s).
    method : {"rk2", "rk4"}
        Integration of z over the sample.

    Returns
    -------
    tuple of SX
        ``(t, z, y, r, u, z_next)``.

    Examples
    --------
    >>> from sfjm_sym.embedded.registry import embedded_set
    >>> t, z, y, r, u, z_next = controller_step_expr(embedded_set().scheme)
    >>> u.shape, z_next.shape
    ((1, 1), (12, 1))
    """
    t, z, y, r, u, dz = _controller_parts(scheme, dt, method)
    return t, z, y, r, u, z + dz


def controller_step_function(scheme: ImplementableScheme, dt: float = 1e-3, method: str = "rk2") -> cs.Function:
    """``sfjm_ctrl_step(t, z, y, r) -> (u, z_next)`` (see module docstring); ``method`` is "rk2" or "rk4"."""
    t, z, y, r, u, z_next = controller_step_expr(scheme, dt, method)
    return cs.Function("sfjm_ctrl_step", [t, z, y, r], [u, z_next], ["t", "z", "y", "r"], ["u", "z_next"])


def controller_delta_function(scheme: ImplementableScheme, dt: float = 1e-3, method: str = "rk2") -> cs.Function:
    """``sfjm_ctrl_delta(t, z, y, r) -> (u, dz)``: the same sample as the increment z_next − z.

    The single-precision embedded controller adds ``dz`` to its state with compensated
    (Kahan) summation, so that the rounding of z + dz does not accumulate in the slow
    observer modes (docs/embedded.md); ``sfjm_ctrl_step`` is ``z + dz`` of the same graph.
    """
    t, z, y, r, u, dz = _controller_parts(scheme, dt, method)
    return cs.Function("sfjm_ctrl_delta", [t, z, y, r], [u, dz], ["t", "z", "y", "r"], ["u", "dz"])


def controller_init_function(scheme: ImplementableScheme) -> cs.Function:
    """``sfjm_ctrl_init(y0, r0) -> z0``: :meth:`ImplementableScheme.initial_state` (as the simulation's z0)."""
    y0 = cs.SX.sym("y0", 4)
    r0 = cs.SX.sym("r0", NR)
    return cs.Function("sfjm_ctrl_init", [y0, r0], [scheme.initial_state(y0, r0[:4])], ["y0", "r0"], ["z0"])


def plant_rk4_piece(h: Any, x: cs.SX, u: cs.SX, w_of: Callable[[Any], cs.SX], p: cs.SX | cs.DM) -> cs.SX:
    """x after one RK4 step of eq (2) of length ``h`` (a number or SX) with the exogenous signals ``w_of(τ)``
    at the stage's local time τ (0, h/2, h) and the parameter vector ``p``: the one RK4 of the plant.

    Parameters
    ----------
    h : float or SX
        Step (s).
    x, u : SX
        State (4) and the input held over the step.
    w_of : callable
        τ -> the exogenous signals (8) at the stage's local time.
    p : SX or DM
        Plant parameters (PARAM_NAMES order).

    Returns
    -------
    SX
        The state at the end of the step.

    Examples
    --------
    >>> import casadi as cs
    >>> x, u, w = cs.SX.sym("x", 4), cs.SX.sym("u"), cs.SX.sym("w", 8)
    >>> plant_rk4_piece(cs.SX.sym("h"), x, u, lambda tau: w, cs.SX.sym("p", 8)).shape
    (4, 1)
    """
    m = default_model()
    return rk4_step(lambda tau, xx: m.rhs_expr(xx, u, w_of(tau), p), 0.0, x, h)


def plant_rk4_expr(dt: float, x: cs.SX, u: cs.SX, w0: cs.SX, wh: cs.SX, w1: cs.SX, p: cs.SX | cs.DM) -> cs.SX:
    """x_next of one RK4 step of eq (2) over ``dt`` with the exogenous signals sampled at the stage times
    (``w0``, ``wh``, ``w1`` at 0, dt/2, dt) and the parameter vector ``p`` (numbers or SX symbols).

    Parameters
    ----------
    dt : float
        Step (s).
    x, u, w0, wh, w1 : SX
        State (4), input, exogenous signals (8 each) at the stage times.
    p : SX or DM
        Plant parameters (PARAM_NAMES order).

    Returns
    -------
    SX
        The state at the end of the step.

    Examples
    --------
    >>> import casadi as cs
    >>> x, u, w = cs.SX.sym("x", 4), cs.SX.sym("u"), cs.SX.sym("w", 8)
    >>> plant_rk4_expr(1e-3, x, u, w, w, w, cs.SX.sym("p", 8)).shape
    (4, 1)
    """
    return plant_rk4_piece(dt, x, u, stage_sampled(dt, w0, wh, w1), p)  # w at the stage times 0, dt/2, dt


def plant_step_function(params: Params, dt: float = 1e-3) -> cs.Function:
    """``sfjm_plant_step(t, x, u, w0, wh, w1) -> (x_next, y)``: RK4 of eq (2), parameters embedded."""
    dt = _check_dt(dt)
    m = default_model()
    p = cs.DM(params.vector())
    t = cs.SX.sym("t")
    x = cs.SX.sym("x", 4)
    u = cs.SX.sym("u")
    w0, wh, w1 = (cs.SX.sym(n, m.nw) for n in ("w0", "wh", "w1"))
    x_next = plant_rk4_expr(dt, x, u, w0, wh, w1, p)
    x_next, y = cs.cse([x_next, m.output_expr(x, w0)])
    return cs.Function(
        "sfjm_plant_step", [t, x, u, w0, wh, w1], [x_next, y], ["t", "x", "u", "w0", "wh", "w1"], ["x_next", "y"]
    )


def closed_loop_sample(
    ctrl: cs.Function | Callable[..., Any],
    plant: cs.Function | Callable[..., Any],
    dt: float,
    k: cs.SX,
    x: cs.SX,
    z: cs.SX,
    w: Callable[[cs.SX], cs.SX],
    r: cs.SX,
) -> tuple[cs.SX, cs.SX, cs.SX, cs.SX]:
    """One sample of the sampled closed loop with an ideal sensor, as the closed-loop FMU runs it and as
    :func:`sfjm_sym.simulation.sampled_loop.simulate_sampled` runs it for an ideal measurement: t_k = k·dt
    (``k`` the integer sample counter, never an accumulated sum); y_k = output at (x_k, w(t_k));
    (u_k, z_{k+1}) = ``ctrl(t_k, z_k, y_k, r_k)``; x_{k+1} = ``plant`` (RK4 over [t_k, t_k + dt] with w at
    k·dt, k·dt + dt/2, (k + 1)·dt, u_k held; ``ctrl`` clips u_k itself when built with a limit).

    Returns ``(x_next, z_next, u, y)``.
    """
    t = k * dt
    y = default_model().output_expr(x, w(t))  # as simulate_sampled builds y_true (the same SX graph)
    u, z_next = ctrl(t, z, y, r)
    x_next = plant(t, x, u, w(t), w(t + dt / 2), w((k + 1) * dt))[0]
    return x_next, z_next, u, y


def closed_loop_initial_state(
    init: cs.Function | Callable[..., Any],
    plant: cs.Function | Callable[..., Any],
    t: cs.SX,
    x: cs.SX,
    w: Callable[[cs.SX], cs.SX],
    r: cs.SX,
) -> cs.SX:
    """z(t_0) = ``init(y(t_0), r(t_0))`` with y the plant output at (x(t_0), w(t_0)) (as the C SIL starts)."""
    return init(default_model().output_expr(x, w(t)), r)
