"""The default knobs of the observer-based baselines, per preset (found by
:func:`sfjm_sym.analysis.baseline_search.search_baseline`, docs/baselines.md)."""

from __future__ import annotations

from typing import Any

from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.validation import finite_number
from sfjm_sym.model.params import Params

__all__ = ["BASELINE_KNOBS", "baseline_knobs", "fill_knobs"]

#: Knobs of the observer-based baselines per ``params.tuning_base`` (classic's for any other plant), as found by
#: :func:`sfjm_sym.analysis.baseline_search.search_baseline` with the surface search's 120-evaluation budget
#: (docs/baselines.md).
BASELINE_KNOBS: dict[str, dict[str, dict[str, float]]] = {
    "adrc": {
        "classic": {"omega_o": 5.286e-07, "omega_c": 12.30},
        "printed": {"omega_o": 0.04669, "omega_c": 5.134},
    },
    "lqg": {
        "classic": {"q_theta_m": 0.005679, "q_theta_l": 1.617e04, "q_int": 1.315e06, "q_x": 1.031e-19, "q_d": 0.007773},
        "printed": {"q_theta_m": 2.647, "q_theta_l": 109.0, "q_int": 62.81, "q_x": 3.621e-08, "q_d": 53.06},
    },
    "observer-lqr": {
        "classic": {"q_theta_m": 248.5, "q_theta_l": 0.5324, "q_int": 5.109},
        "printed": {"q_theta_m": 34.74, "q_theta_l": 486.2, "q_int": 0.4772},
    },
}


def baseline_knobs(scheme: str, params: Params) -> dict[str, float]:
    """The default knobs of ``scheme`` for ``params`` (:data:`BASELINE_KNOBS` at ``params.tuning_base``).

    Parameters
    ----------
    scheme : str
        ``adrc``, ``lqg`` or ``observer-lqr``.
    params : Params
        The plant; its ``tuning_base`` selects the row (classic's when it has none or another).

    Returns
    -------
    dict of str to float
        Knob name → value.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> sorted(baseline_knobs("adrc", preset("printed")))
    ['omega_c', 'omega_o']
    """
    table = BASELINE_KNOBS[scheme]
    return dict(table.get(params.tuning_base or "classic", table["classic"]))


def fill_knobs(obj: Any, scheme: str) -> None:
    """Set every knob field of ``obj`` left at None to its default; check that all are finite and > 0."""
    defaults = baseline_knobs(scheme, obj.params)
    for k, v in defaults.items():
        val = v if getattr(obj, k) is None else getattr(obj, k)
        setattr(obj, k, finite_number(val, f"{scheme} knob {k}", positive=True, error=ParameterError))
