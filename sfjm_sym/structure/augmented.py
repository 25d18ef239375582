"""Subsystems (18)-(19) and augmented systems (20)-(21) as CasADi expressions.

With z = ϕx = [z1; z2] and s = ψy = [s1; s2] (Theorem 1), the paper adds the
integrals of the transformed outputs as states (erratum E9: ṡ3 = s1, ż3 = s2;
the printed "ŝ3 = C22 z1 + Dδ d_s" is the derivative, not the value):

    z_p = [z1; s3],  ż_p = A_p z_p + A_2p z_q + E_p d_p + M̄2 Δf,   s_p = C_p z_p = s3      (20)
    z_q = [z2; z3],  ż_q = A_q z_q + A_1q z_p + B_q u + B_f f_q + M̄1 Δf,  s_q = C_q z_q = z3   (21)

with d_p = [d_l; d_s], f_q = [d_m; u_f; u_s].  The matrices are obtained twice:
as Jacobians of the transformed plant expression (:meth:`AugmentedSystem.jacobians`)
and from the block formulas of the paper (:meth:`AugmentedSystem.formulas`);
``sfjm verify`` checks that the two agree.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as cs
import numpy as np
import scipy.linalg as sla

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.structure.transform import Theorem1, theorem1

__all__ = ["BLOCK_NAMES", "D_P_NAMES", "F_Q_NAMES", "AugmentedSystem", "augmented_system"]

#: Unknown inputs of the p-subsystem (20) and of the q-subsystem (21), in order.
D_P_NAMES: tuple[str, ...] = ("d_l", "d_s")
F_Q_NAMES: tuple[str, ...] = ("d_m", "u_f", "u_s")

BLOCK_NAMES: tuple[str, ...] = (
    "A_p",
    "A_2p",
    "E_p",
    "C_p",
    "M2_bar",
    "A_q",
    "A_1q",
    "B_q",
    "B_f",
    "C_q",
    "M1_bar",
)


@dataclass
class AugmentedSystem:
    """The augmented systems (20)-(21) of one model and one Theorem 1 transformation."""

    model: SFJMModel
    th: Theorem1

    @property
    def nzp(self) -> int:
        """Dimension of z_p = [z1; s3]."""
        return 2 * self.th.q

    @property
    def nzq(self) -> int:
        """Dimension of z_q = [z2; z3]."""
        return (self.th.n - self.th.q) + (self.th.p - self.th.q)

    @cached_property
    def xi(self) -> cs.SX:
        """Augmented state ξ = [z_p; z_q] = [z1; s3; z2; z3] (symbol)."""
        return cs.SX.sym("xi", self.nzp + self.nzq)

    @cached_property
    def dfsym(self) -> cs.SX:
        """A free symbol standing for Δf in ẋ = f_linear + M Δf (to extract M̄1, M̄2)."""
        return cs.SX.sym("df", self.model.nx)

    def _split(self, xi: cs.SX) -> tuple[cs.SX, cs.SX, cs.SX, cs.SX]:
        q, n = self.th.q, self.th.n
        z1 = xi[:q]
        s3 = xi[q : 2 * q]
        z2 = xi[2 * q : 2 * q + n - q]
        z3 = xi[2 * q + n - q :]
        return z1, s3, z2, z3

    def x_of_xi(self, xi: cs.SX) -> cs.SX:
        """x = ϕ⁻¹ z, z = [z1; z2] taken from ξ."""
        z1, _s3, z2, _z3 = self._split(xi)
        return self.th.phi_inv @ cs.vertcat(z1, z2)

    def rhs_expr(self, xi: cs.SX, xdot: cs.SX, y: cs.SX) -> cs.SX:
        """ξ̇ = [ż1; ṡ3; ż2; ż3] = [(ϕẋ)_1; (ψy)_1; (ϕẋ)_2; (ψy)_2] (E9: derivative reading)."""
        q = self.th.q
        zdot = self.th.phi @ xdot
        s = self.th.psi @ y
        return cs.vertcat(zdot[:q], s[:q], zdot[q:], s[q:])

    @cached_property
    def f(self) -> cs.SX:
        """Full nonlinear augmented dynamics ξ̇(ξ, u, w, p) (eq (2) transformed)."""
        m = self.model
        x = self.x_of_xi(self.xi)
        return self.rhs_expr(self.xi, m.rhs_expr(x, m.u, m.w, m.p), m.output_expr(x, m.w))

    @cached_property
    def f_linear_df(self) -> cs.SX:
        """ξ̇ with ẋ = f_linear + Δf (Δf a free symbol): the form (20)-(21)."""
        m = self.model
        x = self.x_of_xi(self.xi)
        lin = cs.substitute(m.f_linear, m.x, x) + self.dfsym
        return self.rhs_expr(self.xi, lin, m.output_expr(x, m.w))

    def _exo(self, names: tuple[str, ...]) -> cs.SX:
        return cs.vertcat(*(self.model.exo(n) for n in names))

    def jacobians(self) -> dict[str, cs.SX]:
        """The matrices of (20)-(21) as Jacobians of :attr:`f_linear_df` (SX in p)."""
        F = self.f_linear_df
        np_ = self.nzp
        zp, zq = self.xi[:np_], self.xi[np_:]
        Fp, Fq = F[:np_], F[np_:]
        q = self.th.q
        sp = self.xi[q : 2 * q]
        sq = self.xi[np_ + self.th.n - q :]
        d_p = self._exo(D_P_NAMES)
        f_q = self._exo(F_Q_NAMES)
        return {
            "A_p": cs.jacobian(Fp, zp),
            "A_2p": cs.jacobian(Fp, zq),
            "E_p": cs.jacobian(Fp, d_p),
            "C_p": cs.jacobian(sp, zp),
            "M2_bar": cs.jacobian(Fp, self.dfsym),
            "A_q": cs.jacobian(Fq, zq),
            "A_1q": cs.jacobian(Fq, zp),
            "B_q": cs.jacobian(Fq, self.model.u),
            "B_f": cs.jacobian(Fq, f_q),
            "C_q": cs.jacobian(sq, zq),
            "M1_bar": cs.jacobian(Fq, self.dfsym),
            # what (20) must not contain (Remark 6): inputs and faults in the p-subsystem,
            # disturbances in the q-subsystem
            "p_from_u": cs.jacobian(Fp, self.model.u),
            "p_from_f_q": cs.jacobian(Fp, f_q),
            "q_from_d_p": cs.jacobian(Fq, d_p),
        }

    def formulas(self) -> dict[str, cs.SX]:
        """The matrices of (20)-(21) from the paper's block formulas and Theorem 1's blocks."""
        m = self.model.matrices_sym
        b = self.th.blocks(m["A"], m["B"], m["M"], m["B_a"])
        th = self.th
        q, n, p = th.q, th.n, th.p
        nq, r_N, r_s = n - q, th.D_N.shape[1], th.D_s.shape[1]
        Z = cs.SX.zeros
        return {
            "A_p": cs.blockcat([[b.A1, Z(q, q)], [cs.SX(th.C22), Z(q, q)]]),
            "A_2p": cs.blockcat([[b.A2, Z(q, p - q)], [Z(q, nq), Z(q, p - q)]]),
            "E_p": cs.diagcat(cs.SX(th.E2), cs.SX(th.D_delta)),
            "C_p": cs.horzcat(Z(q, q), cs.SX.eye(q)),
            "M2_bar": cs.vertcat(b.M2, Z(q, n)),
            "A_q": cs.blockcat([[b.A4, Z(nq, p - q)], [cs.SX(th.C3), Z(p - q, p - q)]]),
            "A_1q": cs.blockcat([[b.A3, Z(nq, q)], [Z(p - q, q), Z(p - q, q)]]),
            "B_q": cs.vertcat(b.B1, Z(p - q, 1)),
            "B_f": cs.diagcat(b.Ba1, cs.SX(th.D_s1)),
            "C_q": cs.horzcat(Z(p - q, nq), cs.SX.eye(p - q)),
            "M1_bar": cs.vertcat(b.M1, Z(p - q, n)),
            "p_from_u": Z(2 * q, 1),
            "p_from_f_q": Z(2 * q, 2 + r_s),
            "q_from_d_p": Z(nq + p - q, q + r_N),
        }

    def numeric(self, pvec: list[float]) -> dict[str, np.ndarray]:
        """Jacobian-derived matrices evaluated at parameter vector ``pvec`` (numpy arrays)."""
        jac = self.jacobians()
        names = list(BLOCK_NAMES)
        fun = cs.Function("sfjm_augmented_matrices", [self.model.p], [jac[k] for k in names])
        return {k: np.array(v.full()) for k, v in zip(names, fun(pvec))}

    def numeric_pair(self, pvec: list[float]) -> tuple[np.ndarray, np.ndarray]:
        """(A_ξ, C_ξ) of the coupled subsystems (20)-(21), ξ = [z_p; z_q], at ``pvec`` (numpy):
        A_ξ = [[A_p, A_2p], [A_1q, A_q]], C_ξ = blkdiag(C_p, C_q)."""
        b = self.numeric(pvec)
        return (np.block([[b["A_p"], b["A_2p"]], [b["A_1q"], b["A_q"]]]), sla.block_diag(b["C_p"], b["C_q"]))


def augmented_system(model: SFJMModel | None = None) -> AugmentedSystem:
    """Augmented systems of ``model`` (default: Sec. IV) with its Theorem 1 transformation."""
    model = model or default_model()
    mats = model.matrices_sym
    const = cs.Function("const", [model.p], [mats["E_l"], mats["C"], mats["D_s"], mats["D_N"]])
    # E_l, C, D_s, D_N do not depend on the parameters: evaluate at any p.
    for name, mat in zip(("E_l", "C", "D_s", "D_N"), (mats["E_l"], mats["C"], mats["D_s"], mats["D_N"])):
        if cs.depends_on(mat, model.p):
            raise SfjmError(f"{name} of the model depends on the parameters; Theorem 1 needs it constant")
    El, C, Ds, DN = (np.array(v.full()) for v in const([1.0] * model.np_))
    return AugmentedSystem(model, theorem1(El, C, Ds, DN))
