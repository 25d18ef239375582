"""The implementable observer run open loop on the plant with the Case 2 signals (its own simulator).

The plant (eq (2)) is integrated by ``scipy.integrate.solve_ivp`` (DOP853, restarted at the
breakpoints); the observer, from X̂(0) = 0, by classical RK4 (:func:`sfjm_sym.core.integrators.rk4_step`)
on the CasADi Function :func:`~sfjm_sym.observers.implementable.implementable_observer_function`,
with y and u sampled on the half-step grid.  The errors are compared with the zero direction of
:func:`~sfjm_sym.observers.zero_limit.zero_limit`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.integrators import rk4_step, stage_sampled
from sfjm_sym.core.layout import X, Z
from sfjm_sym.core.validation import finite_array, finite_number, finite_numbers
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import EXO_NAMES, default_model
from sfjm_sym.observers.implementable import implementable_observer_function
from sfjm_sym.observers.zero_limit import zero_limit
from sfjm_sym.scenarios.scenario import load_scenario

__all__ = ["open_loop_run"]

#: the observer state X̂ (the first 8 entries of the controller state Z), named as the truths it estimates
_ESTIMATED: tuple[str, ...] = tuple(n.removesuffix("_hat") for n in Z.names[:8])


def _case2():
    """The Case 2 signals of Sec. IV, from the scenario data (``case2-printed``, readings E18)."""
    return load_scenario("case2-printed")


def _open_loop_input(params: Params) -> Callable[[float], float]:
    """The known open-loop input: u = −2/b + 0.1 sin(0.5 t) (offsets the mean of d_m = 2)."""
    b = params.b
    return lambda t: -2.0 / b + 0.1 * np.sin(0.5 * t)


def open_loop_run(
    params: Params,
    L: np.ndarray,
    *,
    t_end: float = 20.0,
    dt: float = 5e-4,
    with_dk: bool = True,
    x0: tuple[float, ...] = (0.0, 0.01, 0.01, 0.01),
) -> dict[str, Any]:
    """Run the implementable observer open loop on the plant (eq (2)) with the Case 2 signals.

    The plant is integrated by ``scipy.integrate.solve_ivp`` (DOP853, restarted at the
    breakpoints); the observer, from X̂(0) = 0, by classical RK4 with step ``dt`` on the CasADi
    Function :func:`implementable_observer_function`.

    Returns
    -------
    dict
        ``t``, ``err`` (N×8, X̂ − X), ``true`` (N×8), ``rms`` (per signal name), ``signal_rms``,
        ``rms_outside_zero_direction`` (w-errors after removing their projection on the zero
        direction w0, per signal), ``windows`` (RMS per constant-signal window).
    """
    from scipy.integrate import solve_ivp

    t_end = finite_number(t_end, "t_end", positive=True)
    dt = finite_number(dt, "dt", positive=True)
    if not dt <= t_end:
        raise SfjmError(f"dt={dt!r} must not exceed t_end={t_end!r}")
    x_start = finite_numbers(x0, "x0", 4, expected=f"4 finite numbers ({', '.join(X.names)})")
    L = finite_array(L, "observer gain L", (8, 4), kind="matrix")
    model = default_model()
    f = model.rhs_function
    h = model.output_function
    pv = params.vector()
    u_in = _open_loop_input(params)

    sc = _case2()
    exo = sc.exo_function()

    def sig(t: float) -> np.ndarray:
        w = np.array(exo(t).full()).ravel()
        if not with_dk:
            w[EXO_NAMES.index("dk")] = 0.0
        return w

    n = round(t_end / dt)
    tg = np.linspace(0.0, n * dt, 2 * n + 1)
    Xg = np.zeros((tg.size, 4))
    x = np.array(x_start, dtype=float)
    breaks = [0.0] + [b for b in sc.breakpoints() if b < t_end] + [t_end]
    for a, b in zip(breaks[:-1], breaks[1:]):
        k = (tg >= a) & ((tg < b) if b < t_end else (tg <= b))
        sol = solve_ivp(
            lambda t, xx: np.asarray(f(t, xx, u_in(t), sig(t), pv)).ravel(),
            (a, b),
            x,
            method="DOP853",
            rtol=1e-10,
            atol=1e-12,
            dense_output=True,
        )
        Xg[k] = sol.sol(tg[k]).T
        x = sol.y[:, -1]
    Wg = np.array([sig(t) for t in tg])
    Ug = np.array([u_in(t) for t in tg])
    Yg = np.asarray(h(0, Xg.T, 0, Wg.T, pv)).T
    F = implementable_observer_function(L).expand()
    Xh = np.zeros(8)
    out = np.zeros((n + 1, 8))
    half = stage_sampled(dt, 0, 1, 2)  # y, u at the stage times: the half-step grid tg[2i], tg[2i+1], tg[2i+2]
    for i in range(n):
        j = 2 * i
        t0 = tg[j]

        def rhs(tau: float, X: np.ndarray, t0: float = t0, j: int = j) -> np.ndarray:
            return np.asarray(F(t0 + tau, X, Yg[j + half(tau)], Ug[j + half(tau)], pv)[0]).ravel()

        Xh = rk4_step(rhs, 0.0, Xh, dt)
        out[i + 1] = Xh
    ts = tg[::2]
    # the estimated unknown inputs [v, d_l, u_s, d_s] from w, with v of Remark 3 from the model (E6)
    W = Wg[::2].T
    v = np.array(
        cs.Function("sfjm_v", [model.w, model.p], [model.virtual_fault_expr(model.w, model.p)])
        .map(W.shape[1])(W, pv)
        .full()
    ).ravel()
    true = np.column_stack([Xg[::2], v] + [Wg[::2, EXO_NAMES.index(n)] for n in ("d_l", "u_s", "d_s")])
    err = out - true
    zl = zero_limit(params, q_grid=())
    w0 = np.array(list(zl["direction_w"].values()))
    ew = err[:, 4:]
    resid = ew - np.outer(ew @ w0, w0)
    rms = np.sqrt(np.mean(err**2, axis=0))
    windows = {}
    for a, b in zip(breaks[:-1], breaks[1:]):
        k = (ts >= a + 1.0) & (ts < b)
        if np.any(k):
            windows[f"[{a + 1:g},{b:g})"] = dict(zip(_ESTIMATED, np.sqrt(np.mean(err[k] ** 2, axis=0)).tolist()))
    return {
        "t": ts,
        "err": err,
        "true": true,
        "xhat": out,
        "rms": dict(zip(_ESTIMATED, rms.tolist())),
        "signal_rms": dict(zip(_ESTIMATED, np.sqrt(np.mean(true**2, axis=0)).tolist())),
        "rms_outside_zero_direction": dict(zip(_ESTIMATED[4:], np.sqrt(np.mean(resid**2, axis=0)).tolist())),
        "windows": windows,
    }
