"""Δf(x, t) of eq (3) in the paper's physical form: as printed and as corrected (erratum E4).

The model itself never uses these formulas: its Δf is the remainder of eq (2)
after the linear part (:attr:`sfjm_sym.model.plant.SFJMModel.delta_f`).  These are
the paper's closed forms, kept so that tests and ``sfjm verify`` can show that
the corrected one equals the remainder and the printed one does not.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as cs

from sfjm_sym.model.params import normalize

__all__ = ["PhysicalSymbols", "delta_f_corrected", "delta_f_printed", "param_vector", "physical_symbols"]


@dataclass(frozen=True)
class PhysicalSymbols:
    """SX symbols of the physical parameters of eq (2)."""

    J_m: cs.SX
    J_l: cs.SX
    m: cs.SX
    q: cs.SX
    k: cs.SX
    G: cs.SX
    k_tau: cs.SX
    g: cs.SX

    def all(self) -> cs.SX:
        """All symbols stacked."""
        return cs.vertcat(self.J_m, self.J_l, self.m, self.q, self.k, self.G, self.k_tau, self.g)


def physical_symbols() -> PhysicalSymbols:
    """Fresh symbols J_m, J_l, m, q, k, G, k_tau, g."""
    return PhysicalSymbols(*(cs.SX.sym(n) for n in ("J_m", "J_l", "m", "q", "k", "G", "k_tau", "g")))


def param_vector(s: PhysicalSymbols) -> cs.SX:
    """The normalized parameter vector p (PARAM_NAMES order) of physical parameters."""
    return cs.vertcat(*normalize(s.J_m, s.J_l, s.m, s.q, s.k, s.G, s.k_tau, s.g))


def _parts(x: cs.SX, w: cs.SX, s: PhysicalSymbols):
    u_f, dk, dJm, dJl = w[0], w[5], w[6], w[7]
    dJm_p = dJm / (s.J_m * (s.J_m + dJm))  # ΔJ'_m
    dJl_p = dJl / (s.J_l * (s.J_l + dJl))  # ΔJ'_l
    return u_f, dk, dJm, dJl, dJm_p, dJl_p, x[1] - x[0]


def delta_f_printed(x: cs.SX, u: cs.SX, w: cs.SX, s: PhysicalSymbols) -> cs.SX:
    """Δf of eq (3) exactly as printed (with M = I)."""
    u_f, dk, dJm, dJl, dJm_p, dJl_p, spring = _parts(x, w, s)
    df_m = dk / s.J_m * spring + dJm_p * (s.G * x[2] + s.k_tau * (u[0] + u_f))
    df_l = (dk / s.J_l + dJl_p * (s.k + dk)) * spring
    return cs.vertcat(0, 0, df_m / (s.J_m + dJm), -df_l - s.m * s.g * s.q / (s.J_l + dJl) * cs.sin(x[1]))


def delta_f_corrected(x: cs.SX, u: cs.SX, w: cs.SX, s: PhysicalSymbols) -> cs.SX:
    """Δf of eq (3) as the algebra of eq (2) gives it (E4).

    Δf_3 = (Δk/J_m − ΔJ'_m (k+Δk)) (x2 − x1) + ΔJ'_m (G x3 − k_τ (u + u_f))   (no extra 1/J_m)
    Δf_4 = −(Δk/J_l − ΔJ'_l (k+Δk)) (x2 − x1) − mgq/(J_l+ΔJ_l) sin x2
    """
    u_f, dk, _dJm, dJl, dJm_p, dJl_p, spring = _parts(x, w, s)
    df_m = (dk / s.J_m - dJm_p * (s.k + dk)) * spring + dJm_p * (s.G * x[2] - s.k_tau * (u[0] + u_f))
    df_l = (dk / s.J_l - dJl_p * (s.k + dk)) * spring
    return cs.vertcat(0, 0, df_m, -df_l - s.m * s.g * s.q / (s.J_l + dJl) * cs.sin(x[1]))
