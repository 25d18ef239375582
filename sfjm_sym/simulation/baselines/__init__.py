"""Baseline controllers: LQR with integral action and a conventional SMC on measured y, and three
observer-based ones an expert would try first (docs/baselines.md).

* :class:`LQRIntegral`, :class:`ConventionalSMC`: no observer; both see the sensor fault u_s and output
  disturbance d_s in y, which is what the paper's scheme is meant to beat (Sec. IV compares with [5],
  [18], [24]);
* :class:`ADRC`: linear active disturbance rejection control of the link (a model-based extended-state
  observer + the link chain's law with the total disturbance cancelled, bandwidths ω_o, ω_c);
* :class:`LQG`: the LQR-I on a steady-state Kalman filter with a matched disturbance state;
* :class:`ObserverLQR` (ablation): the implementable scheme's observer feeding an LQR-I instead of the
  sliding mode.

The knobs of the last three come from :func:`sfjm_sym.analysis.baseline_search.search_baseline` (the surface
search's budget and objective), stored per preset in :data:`BASELINE_KNOBS`.

One module a baseline (``lqr_integral``, ``smc``, ``adrc``, ``lqg``, ``observer_lqr``), the shared pieces
once (``common``, ``estimator_lqri``, ``model_eso``, ``knobs``); everything is re-exported here.
"""

from sfjm_sym.simulation.baselines.adrc import ADRC, FlatChain, flat_chain
from sfjm_sym.simulation.baselines.common import (
    binomial_gains,
    clip_input,
    conditional_integration,
    kalman_gain,
    linearized_plant,
    lqri_gain,
)
from sfjm_sym.simulation.baselines.estimator_lqri import SPEED_WEIGHT
from sfjm_sym.simulation.baselines.knobs import BASELINE_KNOBS, baseline_knobs
from sfjm_sym.simulation.baselines.lqg import LQG, lqg_model
from sfjm_sym.simulation.baselines.lqr_integral import LQRIntegral
from sfjm_sym.simulation.baselines.observer_lqr import ObserverLQR
from sfjm_sym.simulation.baselines.smc import ConventionalSMC

__all__ = [
    "ADRC",
    "BASELINE_KNOBS",
    "LQG",
    "SPEED_WEIGHT",
    "ConventionalSMC",
    "FlatChain",
    "LQRIntegral",
    "ObserverLQR",
    "baseline_knobs",
    "binomial_gains",
    "clip_input",
    "conditional_integration",
    "flat_chain",
    "kalman_gain",
    "linearized_plant",
    "lqg_model",
    "lqri_gain",
]
