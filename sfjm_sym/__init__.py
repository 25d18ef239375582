"""sfjm-sym: the observer-based sliding-mode FTC of a single-link flexible-joint manipulator.

Chen & Guo, "Sliding Mode Fault Tolerant Tracking Control for a Single-Link
Flexible Joint Manipulator System", IEEE Access. Every equation is a CasADi
expression (see README, "Paper equations ↔ modules").
"""

from sfjm_sym.core.errors import ParameterError, RankConditionError, SfjmError, ShapeError
from sfjm_sym.model.params import PRESETS, Params, PhysicalParams, load_params, preset

__version__ = "0.1.0"

__all__ = [
    "PRESETS",
    "ParameterError",
    "Params",
    "PhysicalParams",
    "RankConditionError",
    "SfjmError",
    "ShapeError",
    "__version__",
    "load_params",
    "preset",
]
