"""Design of the implementable observer (:mod:`sfjm_sym.observers.implementable`): the LMI form of a Riccati design.

The **LMI form of a Riccati (Kalman-type) design** with a certified decay rate α.  In X = Σ⁻¹
coordinates with L = X⁻¹ Cᵀ R⁻¹ (R = I₄; so Y = X L = Cᵀ is fixed and the constraint is linear in X)::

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
(:func:`sfjm_sym.observers.open_loop.open_loop_run`).

The solver (cvxpy with Clarabel, the ``design`` extra) is imported only inside
:func:`design_implementable`; the numpy checks (:func:`decay_lmi_normalized_max_eig`, used by the
gains-file checker) need neither.
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from dataclasses import dataclass
from typing import cast

import numpy as np
import scipy.linalg as sla

from sfjm_sym.control.tuning import tuning_for
from sfjm_sym.core.validation import finite_number, finite_numbers
from sfjm_sym.model.params import Params
from sfjm_sym.observers.implementable import ImplMatrices, impl_matrices
from sfjm_sym.synthesis.lmi import InfeasibleDesign, solver_info

__all__ = ["ImplDesign", "decay_lmi_matrix", "decay_lmi_normalized_max_eig", "design_implementable"]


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
    params: Params,
    decay: float | None = None,
    *,
    weights: tuple[float, ...] | None = None,
    margin: float = 1e-4,
    noise_weights: tuple[float, ...] | None = None,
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
    noise_weights : 4 floats > 0, optional
        Measurement weights R = diag(r) of (θ_m, θ_l, w_m, w_l) (default R = I): the design is that of
        the whitened outputs R^(-1/2) y, so L = X⁻¹ Cᵀ R⁻¹ trusts a channel less the larger its r
        (:func:`sfjm_sym.control.tuning.noise_weights` maps a scenario's noise σ to r).

    Raises
    ------
    SfjmError
        For invalid ``decay``, ``margin`` or ``weights``.
    InfeasibleDesign
        If the LMIs have no solution or the numpy re-check fails.
    """
    import cvxpy as cp

    decay = tuning_for(params).observer_decay if decay is None else decay
    weights = tuning_for(params).observer_weights if weights is None else weights

    decay = finite_number(decay, "decay", positive=True)
    margin = finite_number(margin, "margin", positive=True)
    w = finite_numbers(weights, "weights", 8, positive=True, expected="8 finite numbers > 0 (x (4), v, d_l, u_s, d_s)")
    r = (1.0,) * 4 if noise_weights is None else noise_weights
    r = finite_numbers(
        r, "noise_weights", 4, positive=True, expected="4 finite numbers > 0 (theta_m, theta_l, w_m, w_l)"
    )
    m0 = impl_matrices(params)
    Rih = np.diag(1.0 / np.sqrt(np.asarray(r, dtype=float)))  # R^(-1/2)
    m = dataclasses.replace(m0, C=Rih @ m0.C)  # the whitened outputs
    # Preconditioning only: X = D X̃ D with D = diag(Σ_ii^(-1/2)) from the ARE of the same weights
    # (the LMIs below are congruent to the ones in the docstring; the result is re-checked in
    # original coordinates in numpy).
    try:
        Sig = sla.solve_continuous_are((m.A + decay * np.eye(8)).T, m.C.T, np.diag(w), np.eye(4))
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
    Aa = At + decay * np.eye(8)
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
    Xs = cast(np.ndarray, Xv.value)  # set: the status is optimal
    X = D @ (0.5 * (Xs + Xs.T)) @ D
    L = np.linalg.solve(X, m.C.T) @ Rih  # X⁻¹ Cᵀ R⁻¹ in the original outputs
    e = 0.0
    worst = decay_lmi_normalized_max_eig(m0, X, L, decay, e)
    if worst > -margin or np.min(np.linalg.eigvalsh(X)) <= 0:
        raise InfeasibleDesign(
            f"implementable design (decay={decay}): numpy re-check of the decay LMI gives max eigenvalue "
            f"{worst:.3g} > -margin",
            {"scheme": "implementable", "decay": decay, "lmi_max_eig": worst},
        )
    return ImplDesign(params, L, X, e, decay, margin, w, str(prob.status), solver_info(), elapsed)
