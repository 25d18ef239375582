"""Closed-loop simulation: plant (2) + a scheme (observer + controller), as one CasADi function.

The closed loop is ``Ẋ = F(t, X)`` with ``X = [x; z]`` (plant state, scheme state).
:func:`simulate` integrates it with fixed-step RK4 (default 1 kHz) as one
``mapaccum`` CasADi function; :func:`simulate_reference` integrates the same
right-hand side with a variable-step scipy integrator restarted at every
segment switch of the scenario, used by the tests to bound the fixed-step error.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import casadi as cs
import numpy as np

from sfjm_sym.core import layout
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.integrators import rk4_step
from sfjm_sym.core.jit import compile_function
from sfjm_sym.core.limits import MAX_SAMPLES_PER_RUN
from sfjm_sym.core.validation import finite_number
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.scenarios.scenario import Scenario

__all__ = [
    "ClosedLoop",
    "Scheme",
    "SchemeTerms",
    "SimulationError",
    "Trajectory",
    "check_finite",
    "closed_loop",
    "metrics",
    "simulate",
    "simulate_reference",
    "steps_of",
    "truths",
    "workspace_exit",
]


class SimulationError(SfjmError):
    """A run produced NaN, diverged or left its state bound (names time and signal)."""


@dataclass
class SchemeTerms:
    """What a scheme contributes to the closed loop at one time (SX expressions).

    ``u``: the input; ``dz``: derivative of the scheme state; ``estimates``: name → estimate
    (compared with the truths of the same name in :func:`metrics`); ``extras``: more signals to log.
    """

    u: cs.SX
    dz: cs.SX
    estimates: dict[str, cs.SX] = field(default_factory=dict)
    extras: dict[str, cs.SX] = field(default_factory=dict)


class Scheme(Protocol):
    """An observer + controller: measured y and references in, u out."""

    name: str
    nz: int

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """Initial scheme state."""

    def terms(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], oracle: dict[str, cs.SX]) -> SchemeTerms:
        """Closed-loop contribution; ``oracle`` holds the true x and w, for ``paper``-scheme oracle inputs only."""


@dataclass
class ClosedLoop:
    """The closed loop of one scenario, parameter set and scheme, as CasADi functions."""

    scenario: Scenario
    params: Params
    scheme: Scheme
    rhs: cs.Function  # (t, X) -> Xdot
    outputs: cs.Function  # (t, X) -> logged signals (stacked)
    names: list[str]
    X0: np.ndarray


def truths(model: SFJMModel, x: cs.SX, w: cs.SX, p: cs.DM) -> dict[str, cs.SX]:
    """The true signals an estimate is compared with: x, w (by name) and v = d_m + b u_f (Remark 3).

    Parameters
    ----------
    model : SFJMModel
        The plant model.
    x, w : SX
        State and exogenous signals.
    p : DM
        Parameter vector.

    Returns
    -------
    dict of str to SX
        By the names of :mod:`sfjm_sym.core.layout`, plus ``v``.
    """
    ex = {n: w[i] for i, n in enumerate(layout.W.names)}
    out: dict[str, cs.SX] = {n: x[i] for i, n in enumerate(layout.X.names)}
    out.update(ex)
    out["v"] = model.virtual_fault_expr(w, p)
    return out


def closed_loop(scenario: Scenario, params: Params, scheme: Scheme, model: SFJMModel | None = None) -> ClosedLoop:
    """Assemble ``Ẋ = F(t, X)`` and the logged outputs."""
    model = model or default_model()
    t = cs.SX.sym("t")
    x = cs.SX.sym("x", model.nx)
    z = cs.SX.sym("z", scheme.nz)
    p = cs.DM(params.vector())
    w = scenario.exo_expr(t)
    refs = scenario.reference_expr(t, params, order=3)
    y = model.output_expr(x, w)
    tr = truths(model, x, w, p)
    terms = scheme.terms(t, z, y, refs, {"x": x, "w": w})
    xdot = model.rhs_expr(x, terms.u, w, p)
    X = cs.vertcat(x, z)
    rhs = cs.Function("sfjm_closed_loop_rhs", [t, X], [cs.vertcat(xdot, terms.dz)], ["t", "X"], ["Xdot"])
    logged: dict[str, cs.SX] = {}
    for i, n in enumerate(layout.X.names):
        logged[n] = x[i]
        logged[n + "_ref"] = refs[0][i]
        logged["y_" + n] = y[i]
    logged["u"] = terms.u
    for n, e in terms.estimates.items():
        logged[n + "_hat"] = e
        if n in tr:
            logged[n] = tr[n]
    for n, i in ((n, i) for i, n in enumerate(layout.W.names)):
        logged.setdefault(n, w[i])
    logged["v"] = tr["v"]
    logged.update(terms.extras)
    names = list(logged)
    outputs = cs.Function("sfjm_closed_loop_outputs", [t, X], [cs.vertcat(*logged.values())], ["t", "X"], ["out"])
    X0 = np.concatenate([np.asarray(scenario.x0, dtype=float), scheme.z0(scenario, params)])
    return ClosedLoop(scenario, params, scheme, rhs, outputs, names, X0)


@dataclass
class Trajectory:
    """A simulated run: time grid, logged signals (name → array) and the final state."""

    t: np.ndarray
    data: dict[str, np.ndarray]
    scheme: str
    scenario: str
    params: str
    u_max: float = float("inf")  #: the actuator limit the run had (for the share of samples at the limit)

    def to_csv(self, path: Any) -> None:
        """Write ``t`` and every logged signal as CSV columns."""
        cols = ["t", *self.data]
        arr = np.column_stack([self.t, *self.data.values()])
        np.savetxt(path, arr, delimiter=",", header=",".join(cols), comments="", fmt="%.10g")


def _rk4_step(cl: ClosedLoop, dt: float) -> cs.Function:
    TX = cs.SX.sym("TX", 1 + cl.X0.size)
    t, X = TX[0], TX[1:]
    Xn = rk4_step(cl.rhs, t, X, dt)
    return cs.Function("sfjm_rk4_step", [TX], [cs.vertcat(t + dt, Xn), cl.outputs(t, X)])


def check_finite(traj: np.ndarray, t: np.ndarray, names: list[str], bound: float) -> None:
    """Raise a :class:`SimulationError` naming the first time and signal that is NaN, inf or beyond ``bound``.

    Parameters
    ----------
    traj : ndarray (n, m)
        Logged signals, one row a sample.
    t : ndarray (n,)
        Sample times.
    names : list of str
        The m signal names.
    bound : float
        Largest magnitude accepted.
    """
    bad = ~np.isfinite(traj) | (np.abs(traj) > bound)
    if bad.any():
        k, j = np.argwhere(bad)[0]
        val = traj[k, j]
        what = "NaN" if np.isnan(val) else ("inf" if not np.isfinite(val) else f"{val:.3g} beyond the bound {bound:g}")
        raise SimulationError(f"simulation stopped at t = {t[k]:.4f} s: {names[j]} is {what}")


def steps_of(t_end: float, dt: float) -> int:
    """Number of fixed steps of length ``dt`` over [0, t_end]: at least one and at most
    :data:`~sfjm_sym.core.limits.MAX_SAMPLES_PER_RUN`, else a clear error."""
    dt = finite_number(dt, "step dt", positive=True, expected="a finite number of seconds > 0")
    n = round(t_end / dt) if np.isfinite(t_end) else 0
    if n < 1:
        raise SfjmError(f"horizon t_end={t_end!r} s is shorter than one step dt={dt!r} s; use t_end >= dt")
    if n > MAX_SAMPLES_PER_RUN:
        raise SfjmError(
            f"t_end={t_end!r} s with dt={dt!r} s is {n} steps, beyond the limit MAX_SAMPLES_PER_RUN = "
            f"{MAX_SAMPLES_PER_RUN} (sfjm_sym.core.limits); use a larger dt or a shorter horizon"
        )
    return n


def simulate(
    cl: ClosedLoop, dt: float = 1e-3, t_end: float | None = None, bound: float = 1e6, compiled: bool = False
) -> Trajectory:
    """Fixed-step RK4 of the closed loop as one ``mapaccum`` CasADi function.

    With ``compiled=True`` that function is generated as C, compiled and loaded back
    (:func:`sfjm_sym.core.jit.compile_function`); the result is the same to rounding.

    Raises
    ------
    SimulationError
        If a logged signal becomes NaN/inf or exceeds ``bound`` (naming time and signal).
    """
    dt = finite_number(dt, "step dt", positive=True, expected="a positive number")
    t_end = cl.scenario.t_end if t_end is None else t_end
    n = steps_of(t_end, dt)
    step = _rk4_step(cl, dt)
    sim = step.mapaccum("sfjm_rk4_sim", n)
    if compiled:
        sim = compile_function(sim)
    TXn, outs = sim(np.concatenate([[0.0], cl.X0]))
    outs = np.array(outs.full()).T  # (n, nsignals) at t_k = k dt, k = 0..n-1
    t = np.arange(n) * dt
    check_finite(outs, t, cl.names, bound)
    final = np.array(TXn.full())[:, -1]
    last = np.array(cl.outputs(final[0], final[1:]).full()).ravel()
    outs = np.vstack([outs, last])
    t = np.append(t, final[0])
    check_finite(outs, t, cl.names, bound)
    return Trajectory(
        t, {nm: outs[:, i] for i, nm in enumerate(cl.names)}, cl.scheme.name, cl.scenario.name, cl.params.name
    )


def simulate_reference(
    cl: ClosedLoop, t_eval: np.ndarray, rtol: float = 1e-11, atol: float = 1e-12, method: str = "DOP853"
) -> np.ndarray:
    """Variable-step scipy integration restarted at every segment switch; returns X at ``t_eval``."""
    from scipy.integrate import solve_ivp

    rhs = cl.rhs
    f = lambda t, X: np.array(rhs(t, X).full()).ravel()  # noqa: E731
    t_end = float(t_eval[-1])
    brk = sorted({0.0, t_end, *(b for b in cl.scenario.breakpoints() if b < t_end)})
    X = cl.X0.copy()
    out = np.empty((len(t_eval), X.size))
    for a, b in zip(brk[:-1], brk[1:]):
        last = b == t_end
        mask = (t_eval >= a) & ((t_eval <= b) if last else (t_eval < b))
        te = np.unique(np.append(t_eval[mask], b))
        sol = solve_ivp(f, (a, b), X, method=method, rtol=rtol, atol=atol, t_eval=te)
        if not sol.success:
            raise SimulationError(f"reference integration failed on [{a}, {b}]: {sol.message}")
        out[mask] = sol.y.T[np.searchsorted(te, t_eval[mask])]
        X = sol.y[:, -1]
    return out


def metrics(traj: Trajectory, workspace: float = 2 * np.pi) -> dict[str, Any]:
    """Tracking (RMS, max) on the true state, effort, chattering, saturation, estimation RMS and status.

    ``u_max`` is max |u| (V), ``u_rms`` the RMS of u, ``u_tv`` the total variation of u per second
    Σ|u_{k+1} − u_k| / T (the chattering index), ``sat_fraction`` the share of samples with |u| at the
    actuator limit (0 without one).  ``status`` is ``"lost"`` when |θ_m| or |θ_l| leaves the workspace
    |θ| ≤ ``workspace`` at some sample (``status_reason`` names the angle and the first such time),
    else ``"ok"`` (``status_reason`` None).

    Parameters
    ----------
    traj : Trajectory
        A run (continuous or sampled).
    workspace : float
        Largest |angle| (rad) of the arm's workspace (default 2π: one turn either way).

    Returns
    -------
    dict
        ``<x>_rms``, ``<x>_max`` per state, ``u_max``, ``u_rms``, ``u_tv``, ``sat_fraction``,
        ``estimation_rms`` (name → RMS error of each estimate), ``status`` and ``status_reason``.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> d = {n: np.zeros(11) for n in layout.X.names}
    >>> d.update({n + "_ref": np.zeros(11) for n in layout.X.names}, u=np.zeros(11))
    >>> d["theta_l"] = 10.0 * t
    >>> m = metrics(Trajectory(t, d, "s", "c", "p"))
    >>> m["status"], m["status_reason"]
    ('lost', 'theta_l left the workspace |theta| <= 6.283 rad at t = 0.7 s (theta_l = 7 rad)')
    """
    d = traj.data
    out: dict[str, Any] = {}
    for n in layout.X.names:
        e = d[n] - d[n + "_ref"]
        out[f"{n}_rms"] = float(np.sqrt(np.mean(e**2)))
        out[f"{n}_max"] = float(np.max(np.abs(e)))
    u = d["u"]
    out["u_max"] = float(np.max(np.abs(u)))
    out["u_rms"] = float(np.sqrt(np.mean(u**2)))
    T = traj.t[-1] - traj.t[0]
    out["u_tv"] = float(np.sum(np.abs(np.diff(u))) / T) if T > 0 else 0.0
    limited = np.isfinite(traj.u_max)
    out["sat_fraction"] = float(np.mean(np.abs(u) >= traj.u_max * (1 - 1e-12))) if limited else 0.0
    est = {}
    for n in d:
        if n.endswith("_hat") and n[:-4] in d:
            est[n[:-4]] = float(np.sqrt(np.mean((d[n] - d[n[:-4]]) ** 2)))
    out["estimation_rms"] = est
    out["status"], out["status_reason"] = "ok", None
    exit_ = workspace_exit(traj, workspace)
    if exit_ is not None:
        k, n = exit_
        out["status"] = "lost"
        out["status_reason"] = (
            f"{n} left the workspace |theta| <= {workspace:.4g} rad at t = {traj.t[k]:.4g} s ({n} = {d[n][k]:.4g} rad)"
        )
    return out


def workspace_exit(traj: Trajectory, workspace: float = 2 * np.pi) -> tuple[int, str] | None:
    """(sample index, angle) of the first sample where |θ_m| or |θ_l| exceeds ``workspace``; None if never.

    Parameters
    ----------
    traj : Trajectory
        A run.
    workspace : float
        Largest |angle| (rad).

    Returns
    -------
    (int, str) or None
        The first index k with |θ(t_k)| > ``workspace`` and the angle's name (θ_m first on a tie).

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> d = {"theta_m": np.zeros(11), "theta_l": 10.0 * t}
    >>> workspace_exit(Trajectory(t, d, "s", "c", "p"))
    (7, 'theta_l')
    """
    d = traj.data
    exits = [
        (int(np.argmax(np.abs(d[n]) > workspace)), n)
        for n in ("theta_m", "theta_l")
        if np.any(np.abs(d[n]) > workspace)
    ]
    return min(exits) if exits else None
