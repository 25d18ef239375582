"""Scheme ``paper``: the composite observer (22)-(25) and reconstruction (47) as CasADi SX.

**Simulation only.**  The injections (24) and (25) need e_q = z_q − ẑ_q and
e_w = d_p − d̂_p, which contain unmeasured states and disturbances (erratum E12).
They are therefore explicit inputs of the observer function, named
``oracle_z_q`` (the true z_q = [z2; z3]) and ``oracle_d_p`` (the true
d_p = [d_l; d_s]); a simulator feeds them from the plant.  Nothing here can run
on a real plant: use :mod:`sfjm_sym.observers.implementable` for that.

Observer state ``xo = [ẑ_p (2); g (2); ẑ_q (6)]`` (g is the intermediate state the
paper calls v in (23); d̂_p = g + L s_p).  Measured inputs ``s_p = s3`` and
``s_q = z3`` are the integrals of the transformed outputs (E9), which the
simulator integrates from y.  Dimensional corrections (E10): L ∈ R^{2×1},
P_w ∈ R^{2×2}, and M̄1 → M̄2 in (23) (C_p M̄1 is undefined; C_p M̄2 = 0).
The only part of Δf the observer uses is the known gravity term (E4):
Δf(ϕ⁻¹ẑ, t) := [0, 0, 0, −c_g sin θ̂_l].

Gains are **numeric constants** embedded in the Function (H1, H2, L, P_a, P_w,
f*, τ, d*, w_δ, α_c); the plant parameters stay a symbolic input ``p``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as cs
import numpy as np

from sfjm_sym.control.tuning import Tuning
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.validation import finite_array, finite_number
from sfjm_sym.structure.augmented import AugmentedSystem, augmented_system

__all__ = ["XO_NAMES", "PaperObserver", "PaperObserverGains", "paper_observer"]

#: Layout of the observer state xo.
XO_NAMES: tuple[str, ...] = ("zp_hat_z1", "zp_hat_s3", "g_dl", "g_ds") + tuple(f"zq_hat_{i}" for i in range(6))


_DEFAULTS = Tuning()


def _mat(value: object, shape: tuple[int, int], name: str) -> np.ndarray:
    return finite_array(value, f"paper observer gain {name}", shape, kind="matrix", note=" (E10)")


def _pos(value: float, name: str, *, strict: bool) -> float:
    return finite_number(value, f"paper observer constant {name}", positive=strict, nonnegative=not strict)


@dataclass(frozen=True)
class PaperObserverGains:
    """Gains and constants of (22)-(25), (47).

    Parameters
    ----------
    H1 : (2, 1)
    H2 : (6, 3)
    L : (2, 1)
        E10: printed as the scalar 1.2.
    P_a : (6, 6)
        Symmetric positive definite (used in (24)/(47)).
    P_w : (2, 2)
        E10: printed as the scalar 9.5154.
    f_star, d_star : float
        Bounds ‖f_q‖ ≤ f*, ‖d_p‖ ≤ d* (Remark 8; never given, E16).
    tau, w_delta : float
        τ of (24) (Case 2: τ = 7) and w_δ of (25) (Sec. IV: 1).
    alpha_c : float
        Smoothing of (47) (> 0); the same smoothing is applied to (25).  ``0`` gives the
        discontinuous (24)/(25) with the convention 0/0 := 0.

    The constants default to :class:`sfjm_sym.control.tuning.Tuning`'s (one place for them, E16).
    """

    H1: np.ndarray
    H2: np.ndarray
    L: np.ndarray
    P_a: np.ndarray
    P_w: np.ndarray
    f_star: float = _DEFAULTS.f_star
    d_star: float = _DEFAULTS.d_star
    tau: float = _DEFAULTS.tau
    w_delta: float = _DEFAULTS.w_delta
    alpha_c: float = _DEFAULTS.alpha_c

    def __post_init__(self) -> None:
        for name, shape in (("H1", (2, 1)), ("H2", (6, 3)), ("L", (2, 1)), ("P_a", (6, 6)), ("P_w", (2, 2))):
            object.__setattr__(self, name, _mat(getattr(self, name), shape, name))
        for name in ("P_a", "P_w"):
            M = getattr(self, name)
            if np.max(np.abs(M - M.T)) > 1e-9 * max(1.0, np.max(np.abs(M))):
                raise SfjmError(f"paper observer gain {name} must be symmetric")
            if np.min(np.linalg.eigvalsh(M)) <= 0:
                raise SfjmError(
                    f"paper observer gain {name} must be positive definite, min eig {np.min(np.linalg.eigvalsh(M)):.3g}"
                )
        for name in ("f_star", "d_star", "tau", "w_delta"):
            object.__setattr__(self, name, _pos(getattr(self, name), name, strict=False))
        object.__setattr__(self, "alpha_c", _pos(self.alpha_c, "alpha_c", strict=False))


class PaperObserver:
    """The composite observer (22)-(25)/(47) for one set of gains.

    Attributes
    ----------
    function : casadi.Function
        ``sfjm_paper_observer_rhs(t, xo, s_p, s_q, u, p, oracle_z_q, oracle_d_p)
        -> (xo_dot, f_q_hat, d_p_hat, x_hat, delta)``.
    """

    def __init__(self, gains: PaperObserverGains, aug: AugmentedSystem | None = None) -> None:
        self.gains = gains
        self.aug = aug or augmented_system()
        m = self.aug.model
        self.t = cs.SX.sym("t")
        self.xo = cs.SX.sym("xo", 10)
        self.s_p = cs.SX.sym("s_p", 1)
        self.s_q = cs.SX.sym("s_q", 3)
        self.u = cs.SX.sym("u", 1)
        self.p = m.p
        self.oracle_z_q = cs.SX.sym("oracle_z_q", 6)
        self.oracle_d_p = cs.SX.sym("oracle_d_p", 2)

    @cached_property
    def blocks(self) -> dict[str, cs.SX]:
        """Matrices of (20)-(21) as SX in p (Jacobians of the plant expression)."""
        return self.aug.jacobians()

    def _gravity(self, zp_hat: cs.SX, zq_hat: cs.SX) -> cs.SX:
        """Known part of Δf(ϕ⁻¹ẑ, t): gravity at x̂ = ϕ⁻¹[ẑ1; ẑ2] (E4)."""
        m = self.aug.model
        xhat = self.x_hat_expr(zp_hat, zq_hat)
        return cs.substitute(m.gravity, m.x, xhat)

    def x_hat_expr(self, zp_hat: cs.SX, zq_hat: cs.SX) -> cs.SX:
        """x̂ = ϕ⁻¹ [ẑ1; ẑ2]."""
        return self.aug.x_of_xi(cs.vertcat(zp_hat, zq_hat))

    @cached_property
    def expressions(self) -> dict[str, cs.SX]:
        """All observer expressions: ``zp_dot, g_dot, zq_dot, f_q_hat, d_p_hat, delta, x_hat``."""
        b = self.blocks
        G = self.gains
        Ap, A2p, Ep, Cp, M2 = b["A_p"], b["A_2p"], b["E_p"], b["C_p"], b["M2_bar"]
        Aq, A1q, Bq, Bf, Cq, M1 = b["A_q"], b["A_1q"], b["B_q"], b["B_f"], b["C_q"], b["M1_bar"]
        H1, H2, L, Pa, Pw = (cs.DM(x) for x in (G.H1, G.H2, G.L, G.P_a, G.P_w))
        zp, g, zq = self.xo[0:2], self.xo[2:4], self.xo[4:10]
        sp, sq, u = self.s_p, self.s_q, self.u
        dfh = self._gravity(zp, zq)
        d_p_hat = g + L @ sp  # (22), third line
        e_q = self.oracle_z_q - zq  # oracle (E12)
        e_w = self.oracle_d_p - d_p_hat  # oracle (E12)
        # (24)/(47): f̂_q = B_fᵀ P_a e_q / (‖e_qᵀ P_a B_f‖ + α_c) (f* + τ)
        nq = cs.norm_2(Bf.T @ Pa @ e_q)
        # (25) with the same smoothing: δ = P_wᵀ e_w / (‖e_wᵀ P_w‖ + α_c) (d* + w_δ)
        nw = cs.norm_2(Pw.T @ e_w)
        if G.alpha_c > 0:
            f_q_hat = Bf.T @ Pa @ e_q / (nq + G.alpha_c) * (G.f_star + G.tau)
            delta = Pw.T @ e_w / (nw + G.alpha_c) * (G.d_star + G.w_delta)
        else:
            f_q_hat = cs.if_else(nq > 0, Bf.T @ Pa @ e_q / cs.fmax(nq, 1e-300), 0) * (G.f_star + G.tau)
            delta = cs.if_else(nw > 0, Pw.T @ e_w / cs.fmax(nw, 1e-300), 0) * (G.d_star + G.w_delta)
        zp_dot = Ap @ zp + A2p @ zq + Ep @ d_p_hat + M2 @ dfh + H1 @ (sp - Cp @ zp)  # (22)
        LCp = L @ Cp
        g_dot = -LCp @ Ep @ g - LCp @ Ep @ L @ sp - LCp @ Ap @ zp - LCp @ (A2p @ zq + M2 @ dfh) + delta  # (23), E10
        zq_dot = Aq @ zq + A1q @ zp + Bf @ f_q_hat + H2 @ (sq - Cq @ zq) + Bq @ u + M1 @ dfh  # (23)
        return {
            "zp_dot": zp_dot,
            "g_dot": g_dot,
            "zq_dot": zq_dot,
            "f_q_hat": f_q_hat,
            "d_p_hat": d_p_hat,
            "delta": delta,
            "x_hat": self.x_hat_expr(zp, zq),
            "e_q": e_q,
            "e_w": e_w,
        }

    @cached_property
    def function(self) -> cs.Function:
        """``sfjm_paper_observer_rhs`` (see class docstring)."""
        e = self.expressions
        return cs.Function(
            "sfjm_paper_observer_rhs",
            [self.t, self.xo, self.s_p, self.s_q, self.u, self.p, self.oracle_z_q, self.oracle_d_p],
            [cs.vertcat(e["zp_dot"], e["g_dot"], e["zq_dot"]), e["f_q_hat"], e["d_p_hat"], e["x_hat"], e["delta"]],
            ["t", "xo", "s_p", "s_q", "u", "p", "oracle_z_q", "oracle_d_p"],
            ["xo_dot", "f_q_hat", "d_p_hat", "x_hat", "delta"],
        )


def paper_observer(gains: PaperObserverGains) -> PaperObserver:
    """Build the paper-scheme observer for ``gains`` (Sec. IV model)."""
    if not isinstance(gains, PaperObserverGains):
        raise SfjmError(f"gains must be a PaperObserverGains, got {type(gains).__name__}")
    return PaperObserver(gains)
