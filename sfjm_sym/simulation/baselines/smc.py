"""The conventional sliding-mode controller on measured y, no observer (:class:`ConventionalSMC`, ``smc``; E22)."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as cs
import numpy as np

from sfjm_sym.control.sliding_mode import zero_dynamics_gains
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.simulation.baselines.common import clip_input
from sfjm_sym.simulation.simulate import SchemeTerms

__all__ = ["ConventionalSMC"]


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
        return SchemeTerms(u=clip_input(u, self.u_max), dz=cs.SX.zeros(0), extras={"s": s})
