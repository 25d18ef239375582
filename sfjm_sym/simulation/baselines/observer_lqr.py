"""The ablation: the implementable scheme's observer feeding an LQR-I (:class:`ObserverLQR`, ``observer-lqr``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.layout import Z
from sfjm_sym.model.params import Params
from sfjm_sym.observers.implementable import implementable_observer_function
from sfjm_sym.simulation.baselines.estimator_lqri import EstimatorLQRI
from sfjm_sym.simulation.baselines.knobs import fill_knobs

__all__ = ["ObserverLQR"]


@dataclass
class ObserverLQR(EstimatorLQRI):
    """Ablation: the implementable observer (:func:`implementable_observer_function` with gain ``L``) + LQR-I.

    Estimates x̂, v̂, d̂_l, û_s, d̂_s exactly as the ``implementable`` scheme's observer (same L, designed
    with the same tuning and noise model by the factory), fed to the LQR-I of :class:`EstimatorLQRI`
    instead of the sliding mode.  Knobs q_theta_m, q_theta_l, q_int; None: :data:`BASELINE_KNOBS`.
    """

    params: Params
    L: np.ndarray | None = None
    q_theta_m: float | None = None
    q_theta_l: float | None = None
    q_int: float | None = None
    r: float = 1.0
    name: str = "observer-lqr"
    nz: int = 9
    u_max: float | None = None
    noise: tuple[float, ...] | None = None
    estimate_names: ClassVar[tuple[str, ...]] = tuple(n.removesuffix("_hat") for n in Z.names[:8])

    def __post_init__(self) -> None:
        if self.L is None:
            raise ParameterError("ObserverLQR needs the implementable observer's gain L (8x4)")
        fill_knobs(self, "observer-lqr")
        self._obs = implementable_observer_function(self.L)

    def observer_rhs(self, t: Any, zo: Any, y: Any, u: Any) -> Any:
        """The implementable observer's right-hand side."""
        return self._obs(t, zo, y, u, cs.DM(self.params.vector()))[0]
