"""LQR with integral action on measured y (:class:`LQRIntegral`, scheme ``lqr``; E22)."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as cs
import numpy as np

from sfjm_sym.model.params import Params
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.simulation.baselines.common import lqri_gain, lqri_law
from sfjm_sym.simulation.simulate import SchemeTerms

__all__ = ["LQRIntegral"]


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
        """K = R⁻¹ Bᵀ P of the continuous-time Riccati equation (:func:`lqri_gain`)."""
        return lqri_gain(self.params, self.q, self.r)

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """Integrator starts at 0."""
        return np.zeros(1)

    def terms(self, t, z, y, refs, oracle) -> SchemeTerms:
        """LQR-I law on measured y."""
        u, dz = lqri_law(cs.DM(self.gain()), y - refs[0], z[0], self.u_max)
        return SchemeTerms(u=u, dz=dz)
