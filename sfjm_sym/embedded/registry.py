"""The registry of CasADi functions that ``codegen`` emits as C and wraps as FMUs.

``codegen`` only emits what is listed here; it never builds expressions.  The
embedded controller is the ``implementable`` scheme designed for the preset
:data:`EMBEDDED_PRESET` with the default observer design and
:class:`~sfjm_sym.control.sliding_mode.ControllerConfig`; the SIL scenario is
:data:`SIL_SCENARIO`.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from functools import lru_cache

import casadi as cs
import numpy as np

from sfjm_sym.control.tuning import Tuning, tuning_for
from sfjm_sym.core.errors import ParameterError
from sfjm_sym.embedded.sampled import (
    NR,
    NZ,
    controller_delta_function,
    controller_init_function,
    controller_step_function,
    plant_step_function,
)
from sfjm_sym.model.params import Params, load_params
from sfjm_sym.scenarios.scenario import Scenario, load_scenario
from sfjm_sym.simulation.observer_schemes import ImplementableScheme
from sfjm_sym.simulation.schemes import make_scheme

__all__ = ["EMBEDDED_PRESET", "SAMPLE_PERIOD", "SIL_SCENARIO", "EmbeddedSet", "embedded_set"]

EMBEDDED_PRESET = "classic"
SIL_SCENARIO = "case2-consistent"
SAMPLE_PERIOD = 1e-3  #: s


@dataclass(frozen=True)
class EmbeddedSet:
    """Everything the C and FMU emitters need: functions, dimensions, provenance."""

    params: Params
    scheme: ImplementableScheme
    scenario: Scenario
    dt: float
    functions: dict[str, cs.Function]
    tuning: Tuning
    nz: int = NZ
    nr: int = NR

    def gains_hash(self) -> str:
        """SHA-256 of the observer gain L and the controller configuration."""
        blob = json.dumps(
            {"L": np.round(self.scheme.L, 15).tolist(), "config": self.scheme.config.as_dict()}, sort_keys=True
        ).encode()
        return hashlib.sha256(blob).hexdigest()


def _scenario_functions(sc: Scenario, params: Params) -> dict[str, cs.Function]:
    t = cs.SX.sym("t")
    refs = sc.reference_expr(t, params, order=1)
    return {
        "sfjm_sil_exo": cs.Function("sfjm_sil_exo", [t], [sc.exo_expr(t)], ["t"], ["w"]),
        "sfjm_sil_ref": cs.Function("sfjm_sil_ref", [t], [cs.vertcat(refs[0], refs[1])], ["t"], ["r"]),
    }


def embedded_set(
    params: str | Params = EMBEDDED_PRESET,
    scenario: str = SIL_SCENARIO,
    dt: float = SAMPLE_PERIOD,
    tuning: Tuning | None = None,
) -> EmbeddedSet:
    """Build the registry (cached): ``sfjm_ctrl_step``, ``sfjm_ctrl_delta``, ``sfjm_ctrl_init``, ``sfjm_plant_step``,
    ``sfjm_sil_exo`` (scenario signals w(t)) and ``sfjm_sil_ref`` (references [x_r; ẋ_r](t)).

    Parameters
    ----------
    params : str or Params
        A preset name or a :class:`~sfjm_sym.model.params.Params` (e.g. from a parameter file); the
        committed ``generated/`` sources are the default, preset :data:`EMBEDDED_PRESET`.
    scenario : str
        The software-in-the-loop scenario (built-in name).
    dt : float
        Sample period [s].
    tuning : Tuning or None
        The implementable scheme's tuning (None: :func:`sfjm_sym.control.tuning.tuning_for` the parameters;
        recorded in the C's MANIFEST.json).
    """
    if tuning is not None and not isinstance(tuning, Tuning):
        raise ParameterError(
            f"tuning must be a sfjm_sym.control.tuning.Tuning (e.g. from load_tuning), got {type(tuning).__name__}"
        )
    return _embedded_set(load_params(params), scenario, float(dt), tuning)


@lru_cache(maxsize=4)
def _embedded_set(params: Params, scenario: str, dt: float, tuning: Tuning | None) -> EmbeddedSet:
    tuning = tuning_for(params) if tuning is None else tuning
    scheme = make_scheme("implementable", params, tuning=tuning)
    sc = load_scenario(scenario)
    funs = {
        "sfjm_ctrl_step": controller_step_function(scheme, dt),
        "sfjm_ctrl_delta": controller_delta_function(scheme, dt),
        "sfjm_ctrl_init": controller_init_function(scheme),
        "sfjm_plant_step": plant_step_function(params, dt),
        **_scenario_functions(sc, params),
    }
    return EmbeddedSet(params, scheme, sc, dt, funs, tuning)
