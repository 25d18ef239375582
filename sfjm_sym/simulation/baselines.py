"""Baseline controllers on measured y only: LQR with integral action, and a conventional SMC.

Neither uses an observer; both see the sensor fault u_s and output disturbance d_s
in y, which is what the paper's scheme is meant to beat (Sec. IV compares with [5], [18], [24]).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as cs
import numpy as np
from scipy.linalg import solve_continuous_are

from sfjm_sym.control.sliding_mode import zero_dynamics_gains
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.simulation.simulate import SchemeTerms

__all__ = ["ConventionalSMC", "LQRIntegral", "linearized_plant"]


def linearized_plant(params: Params, model: SFJMModel | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(A − c_g e4 e2ᵀ, B): the Jacobian of eq (1) at x = 0, from the model expressions."""
    model = model or default_model()
    J = cs.Function(
        "sfjm_linearize",
        [model.x, model.u, model.p],
        [cs.jacobian(model.f_nominal, model.x), cs.jacobian(model.f_nominal, model.u)],
    )
    A, B = J(np.zeros(4), 0.0, params.vector())
    return np.array(A.full()), np.array(B.full())


@dataclass
class LQRIntegral:
    """u = −K_x (y − x_r) − K_i ∫(y_θl − θ_lr): LQR on the plant linearized at 0 plus an integrator.

    ``q`` weighs [e_θm, e_θl, e_wm, e_wl, ∫e_θl]; ``r`` weighs u.
    """

    params: Params
    q: tuple[float, ...] = (10.0, 100.0, 0.1, 0.1, 50.0)
    r: float = 1.0
    name: str = "lqr"
    nz: int = 1
    u_max: float | None = None  #: actuator limit: u clipped, the integrator stops in the direction of the limit

    def gain(self) -> np.ndarray:
        """K = R⁻¹ Bᵀ P of the continuous-time Riccati equation (scipy)."""
        A, B = linearized_plant(self.params)
        Aa = np.block([[A, np.zeros((4, 1))], [np.array([[0, 1, 0, 0, 0]])]])
        Ba = np.vstack([B, [[0.0]]])
        P = solve_continuous_are(Aa, Ba, np.diag(self.q), np.array([[self.r]]))
        return (Ba.T @ P) / self.r

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """Integrator starts at 0."""
        return np.zeros(1)

    def terms(self, t, z, y, refs, oracle) -> SchemeTerms:
        """LQR-I law on measured y."""
        K = cs.DM(self.gain())
        e = y - refs[0]
        u = -(K[:, :4] @ e) - K[:, 4] * z[0]
        dz = e[1]
        if self.u_max is not None:
            u_cmd, u = u, cs.fmin(self.u_max, cs.fmax(-self.u_max, u))
            # conditional integration: du/d∫e = −K_i, so stop when the integral pushes u further out
            dz = cs.if_else(cs.sign(u_cmd - u) * (-K[:, 4]) * dz > 0, 0, dz)
        return SchemeTerms(u=u, dz=dz)


@dataclass
class ConventionalSMC:
    """s = λ·(y − x_r), u = (λ·ẋ_r − λ·f₀(y) − K tanh(s/ε)) / (λ·B): SMC on measured y, no observer.

    f₀ is the nominal eq (1) drift (with gravity); λ is the zero-dynamics design of
    :func:`sfjm_sym.control.sliding_mode.zero_dynamics_gains`.
    """

    params: Params
    omega: float | None = (
        None  #: None: max(5, 1.5·sqrt(3 c_g)) (5 on printed/classic; the zero dynamics need ω² > 3 c_g)
    )
    K: float = 20.0
    eps: float = 0.05
    name: str = "smc"
    nz: int = 0
    u_max: float | None = None  #: actuator limit: u clipped (no integrating state to wind up)

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """No state."""
        return np.zeros(0)

    def terms(self, t, z, y, refs, oracle) -> SchemeTerms:
        """Conventional SMC law."""
        model = default_model()
        omega = max(5.0, 1.5 * float(np.sqrt(3 * self.params.c_g))) if self.omega is None else self.omega
        lam = cs.DM(zero_dynamics_gains(self.params, omega)).T
        p = cs.DM(self.params.vector())
        f0 = cs.substitute(model.f_nominal, cs.vertcat(model.x, model.u, model.p), cs.vertcat(y, 0, p))
        Bv = cs.substitute(cs.jacobian(model.f_nominal, model.u), model.p, p)
        s = lam @ (y - refs[0])
        u = (lam @ refs[1] - lam @ f0 - self.K * cs.tanh(s / self.eps)) / (lam @ Bv)
        if self.u_max is not None:
            u = cs.fmin(self.u_max, cs.fmax(-self.u_max, u))
        return SchemeTerms(u=u, dz=cs.SX.zeros(0), extras={"s": s})
