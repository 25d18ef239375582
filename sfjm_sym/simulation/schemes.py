"""The schemes a closed loop can run: ``implementable``, ``paper`` (oracle), and the baselines.

:func:`make_scheme` is the one place that maps a scheme name to its object.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import Params
from sfjm_sym.simulation.baselines import ConventionalSMC, LQRIntegral

__all__ = ["SCHEMES", "make_scheme", "register", "run_scheme"]


def _baseline(name: str, cls: Callable[[Params], Any]) -> Callable[..., Any]:
    """Factory of a baseline: it has no gains file and no tuning, so either is an error, not ignored."""

    def factory(params: Params, gains: Any = None, tuning: Any = None) -> Any:
        for opt, val in (("--gains", gains), ("--tuning", tuning)):
            if val is not None:
                raise SfjmError(f"{opt} applies to the schemes 'implementable' and 'paper', not the baseline {name!r}")
        return cls(params)

    return factory


_FACTORIES: dict[str, Callable[..., Any]] = {
    "lqr": _baseline("lqr", LQRIntegral),
    "smc": _baseline("smc", ConventionalSMC),
}


def register(name: str, factory: Callable[..., Any]) -> None:
    """Register a scheme factory ``factory(params, gains=None, tuning=None)``."""
    _FACTORIES[name] = factory


def SCHEMES() -> list[str]:
    """Names of the available schemes."""
    _load_optional()
    return list(_FACTORIES)


def _load_optional() -> None:
    try:
        from sfjm_sym.simulation import observer_schemes  # noqa: F401  (registers implementable and paper)
    except ImportError as exc:  # pragma: no cover - only when the design extra is missing
        if "cvxpy" not in str(exc) and "clarabel" not in str(exc):
            raise


def make_scheme(name: str, params: Params, **kw: Any) -> Any:
    """The scheme object for ``name`` (see :data:`SCHEMES`)."""
    _load_optional()
    try:
        factory = _FACTORIES[name]
    except KeyError:
        raise SfjmError(f"unknown scheme {name!r}; valid: {', '.join(_FACTORIES)}") from None
    return factory(params, **kw)


def run_scheme(scenario: Any, name: str, params: Params, *, compiled: bool = True, **kw: Any) -> Any:
    """Simulate ``scenario`` (a :class:`~sfjm_sym.scenarios.scenario.Scenario`) with scheme ``name`` on ``params``:
    the :class:`~sfjm_sym.simulation.simulate.Trajectory` of the compiled fixed-step closed loop (``kw``: gains, tuning)."""
    from sfjm_sym.simulation.simulate import closed_loop, simulate

    return simulate(closed_loop(scenario, params, make_scheme(name, params, **kw)), compiled=compiled)
