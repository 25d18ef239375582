"""The implementable observer as the extended-state observer of a baseline (``observer-lqr``, ``adrc``).

Its state is [x̂ (4); v̂; d̂_l; û_s; d̂_s] (the first 8 names of :data:`sfjm_sym.core.layout.Z`): the plant
model (1)-(3) with the known gravity, the matched total disturbance v (Remark 3) and the link disturbance
d_l as extended states, and the sensor fault u_s and output disturbance d_s as output-bias states.
"""

from __future__ import annotations

from typing import Any, ClassVar

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import ParameterError
from sfjm_sym.model.params import Params
from sfjm_sym.observers.implementable import impl_matrices, implementable_observer_function
from sfjm_sym.simulation.observer_schemes import IMPLEMENTABLE_ESTIMATES

__all__ = ["ESO_ESTIMATES", "ModelESO"]

#: the estimates of the observer state, named as the truths they are compared with
ESO_ESTIMATES: tuple[str, ...] = IMPLEMENTABLE_ESTIMATES


class ModelESO:
    """Mixin: the implementable observer with gain ``L`` (8×4) as the scheme's estimator (state ``z[:8]``)."""

    params: Params
    L: np.ndarray | None
    estimate_names: ClassVar[tuple[str, ...]] = ESO_ESTIMATES

    def _init_observer(self, who: str) -> None:
        """Check ``L`` and build the observer function (call from ``__post_init__``)."""
        if self.L is None or np.shape(self.L) != (8, 4):
            raise ParameterError(f"{who} needs the implementable observer's gain L (8x4)")
        self._obs = implementable_observer_function(self.L)

    def observer_rhs(self, t: Any, zo: Any, y: Any, u: Any) -> Any:
        """The implementable observer's right-hand side at measurement y and applied input u."""
        return self._obs(t, zo, y, u, cs.DM(self.params.vector()))[0]

    def error_matrix(self) -> np.ndarray:
        """A − L C of the observer's linear error dynamics (8×8, :func:`impl_matrices`)."""
        m = impl_matrices(self.params)
        return np.asarray(m.A - np.asarray(self.L) @ m.C)
