"""The ablation: the implementable scheme's observer feeding an LQR-I (:class:`ObserverLQR`, ``observer-lqr``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from sfjm_sym.model.params import Params
from sfjm_sym.simulation.baselines.estimator_lqri import EstimatorLQRI
from sfjm_sym.simulation.baselines.knobs import fill_knobs
from sfjm_sym.simulation.baselines.model_eso import ESO_ESTIMATES, ModelESO

__all__ = ["ObserverLQR"]


@dataclass
class ObserverLQR(ModelESO, EstimatorLQRI):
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
    estimate_names: ClassVar[tuple[str, ...]] = ESO_ESTIMATES

    def __post_init__(self) -> None:
        self._init_observer("ObserverLQR")
        fill_knobs(self, "observer-lqr")
