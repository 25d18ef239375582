"""sfjm-sym: the observer-based sliding-mode FTC of a single-link flexible-joint manipulator.

Chen & Guo, "Sliding Mode Fault Tolerant Tracking Control for a Single-Link Flexible Joint
Manipulator System", IEEE Access.  Every equation is a CasADi expression; the package reads as
the pipeline: :mod:`~sfjm_sym.model` → :mod:`~sfjm_sym.structure` → :mod:`~sfjm_sym.observers` /
:mod:`~sfjm_sym.control` → :mod:`~sfjm_sym.synthesis` → :mod:`~sfjm_sym.scenarios` →
:mod:`~sfjm_sym.simulation` → :mod:`~sfjm_sym.campaign` (robustness over many runs) →
:mod:`~sfjm_sym.report` (with :mod:`~sfjm_sym.embedded`, the sampled forms the C and FMU emitter
``sfjm_codegen`` wraps).

>>> import sfjm_sym as sj
>>> p = sj.preset("classic")
>>> sc = sj.load_scenario("case2-consistent")
>>> r = sj.simulate(sc, p, scheme="implementable", t_end=0.02)
>>> float(r.metrics["theta_l_rms"]) < 0.01
True
"""

from sfjm_sym.api import (
    Gains,
    SimulationResult,
    build_fmus,
    check_codegen,
    codegen,
    design,
    diagnose,
    resolve_tuning,
    run_campaign,
    simulate,
    verify,
)
from sfjm_sym.control.tuning import Tuning, load_tuning, tuning_for
from sfjm_sym.core.errors import ParameterError, RankConditionError, SfjmError, ShapeError
from sfjm_sym.core.extras import MissingExtraError
from sfjm_sym.model.params import PRESETS, Params, PhysicalParams, load_params, preset
from sfjm_sym.scenarios.scenario import Scenario, list_scenarios, load_scenario

__version__ = "0.2.0"

__all__ = [
    "PRESETS",
    "Gains",
    "MissingExtraError",
    "ParameterError",
    "Params",
    "PhysicalParams",
    "RankConditionError",
    "Scenario",
    "SfjmError",
    "ShapeError",
    "SimulationResult",
    "Tuning",
    "__version__",
    "build_fmus",
    "check_codegen",
    "codegen",
    "design",
    "diagnose",
    "list_scenarios",
    "load_params",
    "load_scenario",
    "load_tuning",
    "preset",
    "resolve_tuning",
    "run_campaign",
    "simulate",
    "tuning_for",
    "verify",
]
