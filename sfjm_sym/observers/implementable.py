"""Scheme ``implementable``: an observer that uses measured y and u only (deployable).

Model (linear part of eq (3) + the known gravity term, virtual fault of Remark 3)::

    X = [x (4); v; d_l; u_s; d_s] ∈ R⁸,   v = d_m + b·u_f   (E6: only v is identifiable)
    Ẋ = A_X X + B_X u + M_g g(θ_l) ,      y = C_X X,      (unknown inputs modelled as ẇ = 0)
    g(θ_l) = −c_g sin θ_l  (row of ẇ_l; M_g = e4)

Observer::

    dX̂/dt = A_X X̂ + B_X u + M_g g(θ̂_l) + L (y − C_X X̂)

Design (:func:`design_implementable`): the **LMI form of a Riccati (Kalman-type) design**
with a certified decay rate α.  In X = Σ⁻¹ coordinates with L = X⁻¹ Cᵀ R⁻¹ (R = I₄; so
Y = X L = Cᵀ is fixed and the constraint is linear in X)::

    [[X (A + αI) + (A + αI)ᵀ X − Cᵀ C,  X G W^½], [*, −I]] ≼ 0,   X ≻ 0,   maximise trace X

(shifted Riccati inequality; W = diag(q_x·1₄, q_v, q_dl, q_us, q_ds) are process weights,
G = I₈).  Its maximal solution is the stabilizing solution of the shifted ARE, i.e. the
Kalman gain of (A + αI, C) — checked against ``scipy.linalg.solve_continuous_are`` in the
tests.  With L = X⁻¹Cᵀ it gives X(A − LC) + (·)ᵀ + 2αX ≼ −CᵀC − XGWGᵀX ≺ 0: the linear
error dynamics decay at rate > α (checked in numpy, :func:`decay_lmi_normalized_max_eig`).

The gravity term is kept in the observer but **not** covered by the certificate: the
Lipschitz-robust version (S-procedure on |Δg| ≤ c_g |e_θl|) was infeasible at α = 0.5 and 2 and,
for small α, either degenerates (cond X ~ 1e13) or gives a min-gain design that is 3-10×
worse on Case 2 (docs/observer.md).  The nonlinear behaviour is verified by simulation
(:func:`open_loop_run`).

The +0.5 invariant zero (E7) limits every such observer: see :func:`zero_limit`.

The CasADi right-hand side :func:`implementable_observer_function` embeds the gains L
as **numeric constants**; ``p`` stays a symbolic input.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as cs
import numpy as np
import scipy.linalg as sla

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import EXO_NAMES, default_model
from sfjm_sym.structure.diagnose import invariant_zeros, unknown_input_system

__all__ = [
    "XHAT_NAMES",
    "ImplDesign",
    "ImplMatrices",
    "decay_lmi_matrix",
    "decay_lmi_normalized_max_eig",
    "design_implementable",
    "impl_matrices",
    "implementable_observer_function",
    "open_loop_run",
    "zero_limit",
]

#: Observer state layout.
XHAT_NAMES: tuple[str, ...] = ("theta_m", "theta_l", "w_m", "w_l", "v", "d_l", "u_s", "d_s")

#: Process weights of (θ_m, θ_l, w_m, w_l, v̇, ḋ_l, u̇_s, ḋ_s) (see docs/observer.md for the choice);
#: the state weights stand for the unknown part of Δf (Δk, ΔJ) and keep the Riccati LMI bounded.


@dataclass(frozen=True)
class ImplMatrices:
    """A_X (8×8), B_X (8×1), C_X (4×8), G = I₈ (process-noise input), M_g (8×1), γ = c_g (Lipschitz)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    G: np.ndarray
    M_g: np.ndarray
    gamma: float


def impl_matrices(params: Params) -> ImplMatrices:
    """Matrices of the augmented model above, from the Jacobian-derived unknown-input system."""
    sys = unknown_input_system(params, virtual=True)
    lf = default_model().linear_form(params)
    A, C = sys.extended()
    B = np.vstack([lf.B, np.zeros((4, 1))])
    G = np.eye(8)
    M = np.zeros((8, 1))
    model = default_model()
    rows = [i for i in range(model.nx) if not model.gravity[i].is_zero()]  # where the known nonlinearity enters
    M[rows, 0] = 1.0
    return ImplMatrices(A, B, C, G, M, float(params.c_g))


def decay_lmi_matrix(m: ImplMatrices, X: np.ndarray, L: np.ndarray, decay: float, eps: float) -> np.ndarray:
    """[[X(A−LC) + (·)ᵀ + 2αX + ε γ² e2e2ᵀ, X M_g], [*, −ε]] (9×9), numpy, for any gain L."""
    S = np.zeros((8, 8))
    S[1, 1] = m.gamma**2
    F = X @ (m.A - L @ m.C)
    top = F + F.T + 2.0 * decay * X + eps * S
    M = np.block([[top, X @ m.M_g], [m.M_g.T @ X, -eps * np.eye(1)]])
    return 0.5 * (M + M.T)


def decay_lmi_normalized_max_eig(m: ImplMatrices, X: np.ndarray, L: np.ndarray, decay: float, eps: float) -> float:
    """max eig of N^(−1/2) M N^(−1/2), M = :func:`decay_lmi_matrix`, N = blkdiag(X, ε) (numpy).

    ≤ −margin certifies V̇ ≤ −(2α + margin) V for V = eᵀXe under the Lipschitz gravity error.
    """
    if eps == 0.0:  # linear error dynamics only (gravity not certified, see module docstring)
        F = X @ (m.A - L @ m.C)
        M, N = F + F.T + 2.0 * decay * X, X
        M = 0.5 * (M + M.T)
    else:
        M = decay_lmi_matrix(m, X, L, decay, eps)
        N = sla.block_diag(X, np.array([[eps]]))
    lam, U = np.linalg.eigh(N)
    if np.min(lam) <= 0:
        return float("inf")
    Nih = U @ np.diag(lam**-0.5) @ U.T
    return float(np.max(np.linalg.eigvalsh(Nih @ M @ Nih)))


@dataclass
class ImplDesign:
    """Result of :func:`design_implementable`: gain L (8×4), certified X, ε, α, margin."""

    params: Params
    L: np.ndarray
    X: np.ndarray
    eps: float
    decay: float
    margin: float
    weights: tuple[float, ...]
    status: str
    solver: dict[str, str]
    solve_time_s: float

    def error_matrix(self) -> np.ndarray:
        """A_X − L C_X (linear part of the error dynamics)."""
        m = impl_matrices(self.params)
        return m.A - self.L @ m.C


def design_implementable(
    params: Params, decay: float | None = None, *, weights: tuple[float, ...] | None = None, margin: float = 1e-4
) -> ImplDesign:
    """Design the implementable observer (LMI form of the Riccati design, Clarabel).

    Parameters
    ----------
    params : Params
    decay : float
        Certified decay rate α > 0 of the (nonlinear, ẇ = 0) error.
    weights : 8 floats > 0
        Process weights of (θ_m, θ_l, w_m, w_l, v, d_l, u_s, d_s).
    margin : float
        Relative strictness margin of the decay LMI (see :func:`decay_lmi_normalized_max_eig`).

    Raises
    ------
    SfjmError
        For invalid ``decay``, ``margin`` or ``weights``.
    InfeasibleDesign
        If the LMIs have no solution or the numpy re-check fails.
    """
    import cvxpy as cp

    from sfjm_sym.control.tuning import tuning_for
    from sfjm_sym.design.lmi import InfeasibleDesign, solver_info

    decay = tuning_for(params).observer_decay if decay is None else decay
    weights = tuning_for(params).observer_weights if weights is None else weights

    for name, val in (("decay", decay), ("margin", margin)):
        if isinstance(val, bool) or not isinstance(val, (int, float)) or not np.isfinite(val) or val <= 0:
            raise SfjmError(f"{name}={val!r} must be a finite number > 0")
    try:
        w = tuple(float(x) for x in weights)
    except (TypeError, ValueError):
        w = ()
    if len(w) != 8 or not all(np.isfinite(x) and x > 0 for x in w):
        raise SfjmError(f"weights={weights!r} must be 8 finite numbers > 0 (x (4), v, d_l, u_s, d_s)")
    m = impl_matrices(params)
    # Preconditioning only: X = D X̃ D with D = diag(Σ_ii^(-1/2)) from the ARE of the same weights
    # (the LMIs below are congruent to the ones in the docstring; the result is re-checked in
    # original coordinates in numpy).
    try:
        Sig = sla.solve_continuous_are((m.A + float(decay) * np.eye(8)).T, m.C.T, np.diag(w), np.eye(4))
        with np.errstate(invalid="ignore", divide="ignore"):  # a non-positive diagonal is reported below
            d = 1.0 / np.sqrt(np.diag(Sig))
    except (ValueError, np.linalg.LinAlgError) as exc:
        d, why = np.array([np.nan]), str(exc)
    else:
        why = "its Riccati equation has no positive definite solution"
    if not np.all(np.isfinite(d)):
        raise InfeasibleDesign(
            f"implementable design (decay={decay}, weights={w}): {why}; try a smaller decay "
            f"(the tuning uses {tuning_for(params).observer_decay})",
            {"scheme": "implementable", "decay": decay, "status": "are_failed"},
        )
    D, Di = np.diag(d), np.diag(1.0 / d)
    At, Ct, Gt = D @ m.A @ Di, m.C @ Di, D @ m.G
    Xv = cp.Variable((8, 8), symmetric=True)
    Ws = np.diag(np.sqrt(w))
    Aa = At + float(decay) * np.eye(8)
    top = Xv @ Aa + Aa.T @ Xv - Ct.T @ Ct
    Ric = cp.bmat([[top, Xv @ Gt @ Ws], [Ws @ Gt.T @ Xv, -np.eye(8)]])
    cons = [0.5 * (Ric + Ric.T) << 0, Xv >> 1e-9 * np.eye(8)]
    prob = cp.Problem(cp.Maximize(cp.trace(D @ Xv @ D)), cons)
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            prob.solve(solver=cp.CLARABEL)
    except cp.error.SolverError as exc:
        raise InfeasibleDesign(f"implementable design: solver CLARABEL failed: {exc}") from None
    elapsed = time.perf_counter() - t0
    if prob.status not in ("optimal", "optimal_inaccurate"):
        raise InfeasibleDesign(
            f"implementable design (decay={decay}) is {prob.status}",
            {"scheme": "implementable", "decay": decay, "status": prob.status},
        )
    X = D @ (0.5 * (Xv.value + Xv.value.T)) @ D
    L = np.linalg.solve(X, m.C.T)
    e = 0.0
    worst = decay_lmi_normalized_max_eig(m, X, L, float(decay), e)
    if worst > -float(margin) or np.min(np.linalg.eigvalsh(X)) <= 0:
        raise InfeasibleDesign(
            f"implementable design (decay={decay}): numpy re-check of the decay LMI gives max eigenvalue "
            f"{worst:.3g} > -margin",
            {"scheme": "implementable", "decay": decay, "lmi_max_eig": worst},
        )
    return ImplDesign(params, L, X, e, float(decay), float(margin), w, str(prob.status), solver_info(), elapsed)


def implementable_observer_function(params_or_gain: ImplDesign | np.ndarray) -> cs.Function:
    """``sfjm_impl_observer_rhs(t, xhat, y, u, p) -> (xhat_dot, x_hat, w_hat)``.

    Parameters
    ----------
    params_or_gain : ImplDesign or ndarray (8, 4)
        The gain L, embedded as numeric constants.  ``p`` (PARAM_NAMES order) is symbolic, so
        A_X, B_X and the gravity term −c_g sin θ̂_l follow the parameter vector passed at run time.

    Notes
    -----
    ``w_hat = [v̂, d̂_l, û_s, d̂_s]``; d_m and u_f are not separately identifiable (E6).
    """
    L = params_or_gain.L if isinstance(params_or_gain, ImplDesign) else np.asarray(params_or_gain, dtype=float)
    if L.shape != (8, 4) or not np.all(np.isfinite(L)):
        raise SfjmError(f"implementable observer gain L must be a finite 8x4 matrix, got shape {L.shape}")
    model = default_model()
    t = cs.SX.sym("t")
    xh = cs.SX.sym("xhat", 8)
    y = cs.SX.sym("y", 4)
    u = cs.SX.sym("u", 1)
    p = model.p
    x, w4 = xh[:4], xh[4:]
    # plant expression with (u_f, d_m, d_l, u_s, d_s) = (0, v, d_l, u_s, d_s) and no uncertainty:
    w_full = model.exo_from_virtual(w4)
    xdot = model.rhs_expr(x, u, w_full, p)  # contains −c_g sin θ̂_l (the known gravity)
    yhat = model.output_expr(x, w_full)
    Ld = cs.DM(L)
    innov = Ld @ (y - yhat)
    rhs = cs.vertcat(xdot, cs.DM.zeros(4, 1)) + innov
    return cs.Function(
        "sfjm_impl_observer_rhs",
        [t, xh, y, u, p],
        [rhs, x, w4],
        ["t", "xhat", "y", "u", "p"],
        ["xhat_dot", "x_hat", "w_hat"],
    )


# ----------------------------------------------------------------------------- the +0.5 limit
def zero_limit(params: Params, q_grid: tuple[float, ...] = (1e2, 1e4, 1e6, 1e8)) -> dict[str, Any]:
    """Quantify what the +0.5 invariant zero (E7) leaves to any observer built from y and u.

    Returns
    -------
    dict
        ``zero`` (the invariant zero), ``direction_w`` (w0 over (v, d_l, u_s, d_s), normalized to
        unit 2-norm: the poorly estimated combination), ``direction_x``; ``interpolation``: for
        every stable observer the error transfer T from ẇ to e = X − X̂ satisfies
        T(z) G w̃0 = X0 with X0 = [x0; w0] the zero direction and w̃0 = z w0 (independent of L),
        hence ‖T‖∞ ≥ ‖X0‖/‖z w0‖ and ‖T_w‖∞ ≥ ‖w0‖/‖z w0‖ = 1/z for the w-part;
        ``cheap_limit_slowest_pole``: slowest error pole of the Kalman design with weights q·I
        for q in ``q_grid`` (tends to the mirror image −z).
    """
    zs = invariant_zeros(unknown_input_system(params, virtual=True))
    rhp = [z for z in zs if z["re"] > 0]
    if not rhp:
        raise SfjmError(f"params={params.name}: no right-half-plane invariant zero found")
    z = rhp[0]
    zval = complex(z["re"], z["im"])
    names = ["v", "d_l", "u_s", "d_s"]
    w0 = np.array([z["w0"][n] for n in names])
    x0 = np.array(z["x0"])
    nrm = np.linalg.norm(np.concatenate([x0, w0]))
    m = impl_matrices(params)
    X0 = np.concatenate([x0, w0])
    poles = {}
    for q in q_grid:
        Qn = sla.block_diag(np.zeros((4, 4)), q * np.eye(4)) + 1e-9 * np.eye(8)
        S = sla.solve_continuous_are(m.A.T, m.C.T, Qn, np.eye(4))
        Lk = S @ m.C.T
        poles[f"{q:g}"] = float(np.max(np.linalg.eigvals(m.A - Lk @ m.C).real))
    # interpolation check with an arbitrary stabilizing gain: (zI − A + LC) X0 = G (z w0)
    Gw = np.vstack([np.zeros((4, 4)), np.eye(4)])
    resid = float(np.linalg.norm((zval * np.eye(8) - m.A) @ X0 - Gw @ (zval * w0)))
    return {
        "zero": [zval.real, zval.imag],
        "direction_w": dict(zip(names, (w0 / np.linalg.norm(w0)).tolist())),
        "direction_x": (x0 / nrm).tolist(),
        "interpolation_residual": resid,
        "C_X0_norm": float(np.linalg.norm(m.C @ X0)),
        "hinf_lower_bound_w": float(1.0 / abs(zval)),
        "hinf_lower_bound_full": float(np.linalg.norm(X0) / np.linalg.norm(zval * w0)),
        "cheap_limit_slowest_pole": poles,
        "mirror_pole": -zval.real,
    }


# ----------------------------------------------------------------------------- Case 2, open loop
def _case2():
    """The Case 2 signals of Sec. IV, from the scenario data (``case2-printed``, readings E18)."""
    from sfjm_sym.scenarios.scenario import load_scenario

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

    for name, val in (("t_end", t_end), ("dt", dt)):
        if isinstance(val, bool) or not isinstance(val, (int, float)) or not np.isfinite(val) or val <= 0:
            raise SfjmError(f"{name}={val!r} must be a finite number > 0")
    if not dt <= t_end:
        raise SfjmError(f"dt={dt!r} must not exceed t_end={t_end!r}")
    x0 = np.asarray(x0, dtype=float).ravel()
    if x0.shape != (4,) or not np.all(np.isfinite(x0)):
        raise SfjmError(f"x0={x0.tolist()!r} must be 4 finite numbers (theta_m, theta_l, w_m, w_l)")
    L = np.asarray(L, dtype=float)
    if L.shape != (8, 4):
        raise SfjmError(f"observer gain L has shape {L.shape}; expected (8, 4)")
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

    n = int(round(t_end / dt))
    tg = np.linspace(0.0, n * dt, 2 * n + 1)
    Xg = np.zeros((tg.size, 4))
    x = np.array(x0, dtype=float)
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
    rhs = lambda t, X, y, u: np.asarray(F(t, X, y, u, pv)[0]).ravel()  # noqa: E731
    for i in range(n):
        j = 2 * i
        t0 = tg[j]
        k1 = rhs(t0, Xh, Yg[j], Ug[j])
        k2 = rhs(t0 + dt / 2, Xh + dt / 2 * k1, Yg[j + 1], Ug[j + 1])
        k3 = rhs(t0 + dt / 2, Xh + dt / 2 * k2, Yg[j + 1], Ug[j + 1])
        k4 = rhs(t0 + dt, Xh + dt * k3, Yg[j + 2], Ug[j + 2])
        Xh = Xh + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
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
            windows[f"[{a + 1:g},{b:g})"] = dict(zip(XHAT_NAMES, np.sqrt(np.mean(err[k] ** 2, axis=0)).tolist()))
    return {
        "t": ts,
        "err": err,
        "true": true,
        "xhat": out,
        "rms": dict(zip(XHAT_NAMES, rms.tolist())),
        "signal_rms": dict(zip(XHAT_NAMES, np.sqrt(np.mean(true**2, axis=0)).tolist())),
        "rms_outside_zero_direction": dict(zip(XHAT_NAMES[4:], np.sqrt(np.mean(resid**2, axis=0)).tolist())),
        "windows": windows,
    }
