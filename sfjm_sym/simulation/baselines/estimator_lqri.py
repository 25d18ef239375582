"""LQR-I on the state of an estimator with a matched-disturbance estimate (shared by ``lqg`` and ``observer-lqr``)."""

from __future__ import annotations

from typing import Any, ClassVar, cast

import casadi as cs
import numpy as np

from sfjm_sym.model.params import Params
from sfjm_sym.simulation.baselines.common import MeasuredStart, lqri_gain, lqri_law
from sfjm_sym.simulation.simulate import SchemeTerms

__all__ = ["SPEED_WEIGHT", "EstimatorLQRI"]

#: LQR weight of each speed error (w_m, w_l) of the estimator-based LQR-I schemes, as
#: :class:`~sfjm_sym.simulation.baselines.lqr_integral.LQRIntegral`'s
SPEED_WEIGHT = 0.1


class EstimatorLQRI(MeasuredStart):
    """u = −K_x (x̂ − x_r) − K_i ∫(x̂_θl − θ_lr) − v̂/b from an estimator whose state starts [x̂ (4); v̂; …].

    K of :func:`lqri_gain` with weights (q_theta_m, q_theta_l, SPEED_WEIGHT, SPEED_WEIGHT, q_int) and r;
    v̂ the estimate of the matched (motor-side) disturbance, compensated like a disturbance feed-forward.
    Scheme state z = [estimator state; ∫e_θl]; estimator state (0) = [y(0); 0 …], ∫ = 0.  With ``u_max``
    the command is clipped, the estimator gets the applied u and the integrator stops in the direction
    of the limit (:func:`~sfjm_sym.simulation.baselines.common.lqri_law`).
    """

    params: Params
    q_theta_m: float | None
    q_theta_l: float | None
    q_int: float | None
    r: float
    u_max: float | None
    nz: int
    estimate_names: ClassVar[tuple[str, ...]]

    @property
    def q(self) -> tuple[float, ...]:
        """The LQR weights of [e_θm, e_θl, e_wm, e_wl, ∫e_θl]."""
        return (
            float(cast(float, self.q_theta_m)),
            float(cast(float, self.q_theta_l)),
            SPEED_WEIGHT,
            SPEED_WEIGHT,
            float(cast(float, self.q_int)),
        )

    def gain(self) -> np.ndarray:
        """K (1×5) of :func:`lqri_gain`."""
        return lqri_gain(self.params, self.q, self.r)

    def observer_rhs(self, t: Any, zo: Any, y: Any, u: Any) -> Any:
        """Derivative of the estimator state at measurement y and applied input u."""
        raise NotImplementedError

    def terms(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], oracle: dict[str, cs.SX]) -> SchemeTerms:
        """LQR-I on x̂ with the feed-forward −v̂/b; the estimator's right-hand side at the applied u."""
        zo, zi = z[: self.nz - 1], z[self.nz - 1]
        u, dzi = lqri_law(cs.DM(self.gain()), zo[:4] - refs[0], zi, self.u_max, zo[4] / self.params.b)
        return SchemeTerms(
            u=u,
            dz=cs.vertcat(self.observer_rhs(t, zo, y, u), dzi),
            estimates={n: zo[i] for i, n in enumerate(self.estimate_names)},
        )
