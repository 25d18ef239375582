"""LQG: the LQR-I on a steady-state Kalman filter with a matched disturbance state (:class:`LQG`, scheme ``lqg``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, cast

import casadi as cs
import numpy as np

from sfjm_sym.control.tuning import tuning_for
from sfjm_sym.core.layout import X
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.simulation.baselines.common import kalman_gain, linearized_plant
from sfjm_sym.simulation.baselines.estimator_lqri import EstimatorLQRI
from sfjm_sym.simulation.baselines.knobs import fill_knobs

__all__ = ["LQG", "lqg_model"]


def lqg_model(params: Params) -> tuple[np.ndarray, np.ndarray]:
    """(A_a, C_a) of the Kalman filter of :class:`LQG`: the plant linearized at 0 with a matched disturbance state.

    x_a = [x; d], ẋ = A x + B u + E_m d, ḋ = 0 (d enters like d_m, i.e. like v of Remark 3), y = C x.

    Parameters
    ----------
    params : Params
        The plant.

    Returns
    -------
    (ndarray (5, 5), ndarray (4, 5))
        A_a and C_a.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> A, C = lqg_model(preset("classic"))
    >>> float(A[2, 4]), C.shape
    (1.0, (4, 5))
    """
    A, _ = linearized_plant(params)
    lf = default_model().linear_form(params)
    Aa = np.block([[A, lf.E_m], [np.zeros((1, 5))]])
    Ca = np.hstack([lf.C, np.zeros((4, 1))])
    return Aa, Ca


@dataclass
class LQG(EstimatorLQRI):
    """LQR-I (:class:`EstimatorLQRI`) on a steady-state Kalman filter of [x; d] from measured y.

    Filter: dx̂/dt = f(x̂, u, d̂) (eq (1) with the known gravity and d̂ in the d_m slot) + L_x (y − x̂),
    dd̂/dt = L_d (y − x̂); L = :func:`kalman_gain` of :func:`lqg_model` with process noise
    Q = diag(q_x, q_x, q_x, q_x, q_d) and measurement noise R = diag(s_i² + σ_i²), s the tuning's
    ``observer_noise_scale`` (the rig's σ/√10, the noise-free default) and σ the scenario's ``noise``
    (0 without one).  Knobs q_theta_m, q_theta_l, q_int (LQR) and q_x, q_d (Kalman); None: :data:`BASELINE_KNOBS`.
    """

    params: Params
    q_theta_m: float | None = None
    q_theta_l: float | None = None
    q_int: float | None = None
    q_x: float | None = None
    q_d: float | None = None
    r: float = 1.0
    name: str = "lqg"
    nz: int = 6
    u_max: float | None = None
    noise: tuple[float, ...] | None = None
    estimate_names: ClassVar[tuple[str, ...]] = (*X.names, "v")

    def __post_init__(self) -> None:
        fill_knobs(self, "lqg")

    def measurement_noise(self) -> np.ndarray:
        """R = diag(s² + σ²) (4×4)."""
        s = np.asarray(tuning_for(self.params).observer_noise_scale, dtype=float)
        sigma = np.zeros(4) if self.noise is None else np.asarray(self.noise, dtype=float)
        return np.diag(s**2 + sigma**2)

    def process_noise(self) -> np.ndarray:
        """Q = diag(q_x·1₄, q_d) (5×5)."""
        return np.diag([*[float(cast(float, self.q_x))] * 4, float(cast(float, self.q_d))])

    def kalman(self) -> np.ndarray:
        """The steady-state gain L (5×4) of the filter."""
        A, C = lqg_model(self.params)
        return kalman_gain(A, C, self.process_noise(), self.measurement_noise())

    def observer_rhs(self, t: Any, zo: Any, y: Any, u: Any) -> Any:
        """The filter's right-hand side (model part with gravity + steady-state injection)."""
        model = default_model()
        w = model.exo_from_virtual(cs.vertcat(zo[4], 0, 0, 0))
        pred = cs.vertcat(model.rhs_expr(zo[:4], u, w, cs.DM(self.params.vector())), 0)
        return pred + cs.DM(self.kalman()) @ (y - model.output_expr(zo[:4], w))
