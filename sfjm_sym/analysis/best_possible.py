"""Why independent θ_m and θ_l references cannot both be tracked (erratum E17), with a number.

Along any trajectory of the link equation of (1) (no d_l), the tracking errors
e_m = θ_m − θ_mr, e_l = θ_l − θ_lr satisfy

    ë_l = a41 (e_m − e_l) − c_g (sin θ_l − sin θ_lr) − δ(t),
    δ(t) = ẇ_lr − a41 (θ_mr − θ_lr) + c_g sin θ_lr           (the references' own residual)

so, with |sin a − sin b| ≤ |a − b| and RMS over a window (triangle inequality),

    a41 · rms(e_m) + (a41 + c_g) · rms(e_l) + rms(ë_l) ≥ rms(δ).

A controller cannot make both RMS errors small when rms(δ) is large: the references are
inconsistent.  :func:`inconsistency_bound` evaluates both sides from a trajectory.

How small both can be made at best is :func:`best_possible`: the optimal-control problem

    min  w ∫ e_m² dt + (1 − w) ∫ e_l² dt + r ∫ u² dt,   subject to eq (1) from x0, |u| ≤ u_max,

solved over the whole horizon with the whole reference known in advance (non-causal, no
disturbances).  For every w, no controller (causal or not) has a smaller
w·rms(e_m)² + (1 − w)·rms(e_l)² than the optimum: the optima over w bound from below every point
(rms(e_m), rms(e_l)) a controller can reach on the nominal plant.

Case 2 (``signals="known"`` / ``"v"``): the same problem on the faulty, disturbed plant (2),
driven by the scenario's exogenous signals w(t) on the grid, all of them known to the optimiser
in advance.  With ``"v"`` the plant sees d_m and u_f only through the identifiable virtual fault
v = d_m + b·u_f (E6; v in the d_m slot, u_f = 0); since eq (2) depends on (d_m, u_f) only through
v, the two optima coincide: not being able to separate d_m from u_f costs nothing.  The sensor
signals u_s, d_s do not enter the dynamics, so the bound (on the true state) does not see them.
The optimum bounds from below what any controller can reach on that plant with those signals,
whatever it knows (docs/observer.md, "Case 2 on the printed plant: the bound").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.validation import finite_number
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import EXO_NAMES, SFJMModel, default_model
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.simulation.simulate import Trajectory

__all__ = ["SIGNAL_MODES", "BestPossible", "best_possible", "exo_grid", "inconsistency_bound", "reference_residual"]

#: What drives the plant in :func:`best_possible`: ``none`` (nominal eq (1), Case 1), ``known``
#: (eq (2) with every signal of the scenario) or ``v`` (eq (2) with d_m, u_f replaced by v = d_m + b·u_f).
SIGNAL_MODES: tuple[str, ...] = ("none", "known", "v")


def reference_residual(traj: Trajectory, params: Params, model: SFJMModel | None = None) -> np.ndarray:
    """δ(t) of the module docstring from the logged references (ẇ_lr by central differences):
    ẇ_lr minus the link row of eq (1) evaluated at the reference state (``model.f_nominal``)."""
    m = model or default_model()
    t = traj.t
    d = traj.data
    x_r = np.vstack([d[f"{n}_ref"] for n in ("theta_m", "theta_l", "w_m", "w_l")])
    link = cs.Function("sfjm_link_row", [m.x, m.u, m.p], [m.f_nominal[3]]).map(x_r.shape[1])
    f_l = np.array(link(x_r, 0.0, params.vector()).full()).ravel()
    return np.gradient(d["w_l_ref"], t) - f_l


def inconsistency_bound(traj: Trajectory, params: Params, window: tuple[float, float]) -> dict[str, float]:
    """Both sides of the inequality on ``window`` (a window without reference switches)."""
    t = traj.t
    k = (t >= window[0]) & (t <= window[1])
    d = traj.data
    e_m = d["theta_m"] - d["theta_m_ref"]
    e_l = d["theta_l"] - d["theta_l_ref"]
    edd = np.gradient(np.gradient(e_l, t), t)
    rms = lambda a: float(np.sqrt(np.mean(a[k] ** 2)))  # noqa: E731
    lhs = params.a41 * rms(e_m) + (params.a41 + params.c_g) * rms(e_l) + rms(edd)
    return {"lhs": lhs, "rms_delta": rms(reference_residual(traj, params)), "rms_e_m": rms(e_m), "rms_e_l": rms(e_l)}


@dataclass(frozen=True)
class BestPossible:
    """Optimum of :func:`best_possible`: RMS angle errors over the horizon, max |u|, the solver status,
    the optimal input ``u`` (held over each interval of the grid ``t``), the optimal state ``x``
    (4 × len(t)) and the signal mode (:data:`SIGNAL_MODES`)."""

    weight: float
    theta_m_rms: float
    theta_l_rms: float
    u_max: float
    status: str
    t: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    u: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    x: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((4, 0)))
    signals: str = "none"

    def cost(self) -> float:
        """w·rms(θ_m error)² + (1 − w)·rms(θ_l error)²: no controller's run has a smaller value."""
        return self.weight * self.theta_m_rms**2 + (1 - self.weight) * self.theta_l_rms**2

    def summary(self) -> dict[str, float | str]:
        """The scalar fields (for JSON)."""
        return {
            "weight": self.weight,
            "theta_m_rms": self.theta_m_rms,
            "theta_l_rms": self.theta_l_rms,
            "u_max": self.u_max,
            "status": self.status,
        }


def best_possible(
    scenario: Scenario,
    params: Params,
    weight: float = 0.5,
    *,
    dt: float = 0.01,
    u_max: float | None = None,
    r: float = 1e-6,
    model: SFJMModel | None = None,
    signals: str = "none",
) -> BestPossible:
    """The non-causal optimum of the module docstring (trapezoidal collocation on a grid ``dt``, IPOPT).

    Parameters
    ----------
    scenario, params
        References and x0 of ``scenario`` on the plant of ``params``.
    weight : float
        w ∈ (0, 1) on e_m; 1 − w on e_l.
    dt : float
        Collocation step (the RMS are taken on this grid).
    u_max : float or None
        Optional input bound.
    r : float
        Small input weight (regularisation).
    model : SFJMModel, optional
        The plant model (default: Sec. IV).
    signals : str
        ``"none"``: the nominal plant (1), the scenario's signals are not used (Case 1);
        ``"known"``: eq (2) driven by all the scenario's signals, known in advance (Case 2);
        ``"v"``: the same with d_m, u_f entering only as v = d_m + b·u_f (E6).  The signals are
        evaluated at both ends of every interval (left limit at the right end, so a jump at a grid
        point belongs to the interval after it).

    Returns
    -------
    BestPossible
        The optimum.

    Raises
    ------
    SfjmError
        For a bad argument, or when IPOPT fails.
    """

    weight = finite_number(weight, "weight", positive=True, below=1.0, expected="a number in (0, 1)")
    dt = finite_number(dt, "dt", positive=True)
    if scenario.t_end / dt > 20000:
        raise SfjmError(f"dt={dt!r} must be > 0 and give at most 20000 intervals over t_end = {scenario.t_end}")
    r = finite_number(r, "r", nonnegative=True)
    if u_max is not None:
        u_max = finite_number(u_max, "u_max", positive=True, expected="> 0 (or None for no bound)")
    if signals not in SIGNAL_MODES:
        raise SfjmError(f"signals={signals!r} must be one of {', '.join(SIGNAL_MODES)}")
    m = model or default_model()
    n = round(scenario.t_end / dt)
    t = np.arange(n + 1) * dt
    ref = np.asarray(scenario.reference_values(t, params, order=1))[0]
    p = cs.DM(params.vector())
    opti = cs.Opti()
    X, U = opti.variable(4, n + 1), opti.variable(1, n)
    opti.subject_to(X[:, 0] == np.asarray(scenario.x0, dtype=float))
    if signals == "none":
        F = cs.Function("sfjm_nominal", [m.x, m.u, m.p], [m.f_nominal]).map(n)
        fx0, fx1 = F(X[:, :-1], U, p), F(X[:, 1:], U, p)  # u held over each interval
    else:
        F = cs.Function("sfjm_faulty", [m.x, m.u, m.w, m.p], [m.f]).map(n)
        w0, w1 = (exo_grid(scenario, params, tt, signals).T for tt in (t[:-1], t[1:] - 1e-9 * dt))
        fx0, fx1 = F(X[:, :-1], U, w0, p), F(X[:, 1:], U, w1, p)
    opti.subject_to(X[:, 1:] == X[:, :-1] + dt / 2 * (fx0 + fx1))
    if u_max is not None:
        opti.subject_to(opti.bounded(-u_max, U, u_max))
    e_m, e_l = X[0, :] - ref[:, 0].reshape(1, -1), X[1, :] - ref[:, 1].reshape(1, -1)
    opti.minimize(dt * (weight * cs.sumsqr(e_m) + (1 - weight) * cs.sumsqr(e_l) + r * cs.sumsqr(U)))
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "max_iter": 1000})
    try:
        sol = opti.solve()
    except RuntimeError as exc:
        raise SfjmError(
            f"best_possible({scenario.name}, weight={weight}): IPOPT failed: {opti.stats().get('return_status', exc)}"
        ) from None
    Xv, Uv = np.atleast_2d(sol.value(X)), np.atleast_1d(sol.value(U))
    rms = lambda a: float(np.sqrt(np.mean(a**2)))  # noqa: E731
    return BestPossible(
        weight,
        rms(Xv[0] - ref[:, 0]),
        rms(Xv[1] - ref[:, 1]),
        float(np.max(np.abs(Uv))),
        str(opti.stats()["return_status"]),
        t=t,
        u=Uv,
        x=Xv,
        signals=signals,
    )


def exo_grid(scenario: Scenario, params: Params, t: np.ndarray, signals: str = "known") -> np.ndarray:
    """The exogenous signals w of ``scenario`` at the times ``t`` as :func:`best_possible` uses them.

    Parameters
    ----------
    scenario, params
        The signals and the plant (b of v = d_m + b·u_f).
    t : ndarray
        Times, s.
    signals : str
        ``"known"``: w as in the scenario; ``"v"``: v = d_m + b·u_f in the d_m slot and u_f = 0 (E6).

    Returns
    -------
    ndarray (len(t), 8)
        w in the order of :data:`sfjm_sym.model.plant.EXO_NAMES`.
    """
    w = np.array(scenario.exo_values(t), dtype=float)
    if signals == "v":
        i_f, i_m = EXO_NAMES.index("u_f"), EXO_NAMES.index("d_m")
        w[:, i_m] = w[:, i_m] + params.b * w[:, i_f]
        w[:, i_f] = 0.0
    elif signals != "known":
        raise SfjmError(f"signals={signals!r} must be 'known' or 'v'")
    return w
