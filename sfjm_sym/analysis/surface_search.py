"""Search for the sliding surface's zero dynamics against the baselines (the procedure of docs/tuning.md).

The λ of (48) come from the zero-dynamics cubic s³ + a2 s² + a1 s + a0 (E16,
:func:`sfjm_sym.control.sliding_mode.zero_dynamics_gains`).  On inconsistent references (E17) this cubic sets how the
unavoidable error splits between θ_m and θ_l, so it is the knob that decides a comparison with LQR-I and SMC.
:func:`search_surface` is the search used for the shipped tunings: Nelder-Mead (scipy) over
(log a2, log a1, log a0), each evaluation a compiled closed-loop run of every scenario, minimizing the
worst ratio

    max over scenarios and angles of  RMS(implementable) / RMS(best baseline)

with optional absolute caps on scenarios that are not compared with the baselines (e.g. Case 2:
``limits={"case2-consistent": (0.06, 0.12)}`` adds θ_m/0.06 and θ_l/0.12 to the maximum).  Cubics that are
not Hurwitz for every cos θ_l (with a 2 % margin on the Routh conditions) are never simulated.
``sfjm tune-surface`` runs it and writes a tuning file for ``--tuning``.

The result is in-sample for the scenarios it was given (docs/tuning.md, :mod:`sfjm_sym.analysis.held_out`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, cast

import numpy as np

from sfjm_sym.control.sliding_mode import DEFAULT_OMEGA, robustness_ratios, zero_dynamics_coefficients
from sfjm_sym.control.tuning import Tuning, tuning_for
from sfjm_sym.core.errors import ParameterError, SfjmError
from sfjm_sym.core.validation import finite_number, finite_numbers
from sfjm_sym.model.params import Params
from sfjm_sym.scenarios.scenario import load_scenario

__all__ = ["SurfaceSearch", "evaluate_surface", "search_surface", "with_surface", "write_tuning_file"]

ANGLES = ("theta_m_rms", "theta_l_rms")
ROUTH_MARGIN = 1.02  #: candidates must meet a0 > 1.02 a2 c_g and a1 a2 > 1.02 a0


@dataclass(frozen=True)
class SurfaceSearch:
    """Result of :func:`search_surface`.

    Attributes
    ----------
    coefficients : (a2, a1, a0)
        Best cubic found.
    worst_ratio : float
        Its objective (< 1: better than the best baseline on every compared scenario and angle, and within
        every cap).
    start_ratio : float
        The objective of the starting cubic.
    rms : dict
        ``{scenario: [θ_m RMS, θ_l RMS]}`` of the best cubic.
    reference : dict
        ``{scenario: [θ_m, θ_l]}`` denominators: the best baseline's RMS, or the cap.
    evaluations : int
        Closed-loop evaluations made (rejected, non-robust candidates not counted).
    history : list
        ``(evaluation, worst_ratio, coefficients)`` each time the best improved.
    """

    coefficients: tuple[float, float, float]
    worst_ratio: float
    start_ratio: float
    rms: dict[str, list[float]]
    reference: dict[str, list[float]]
    evaluations: int
    history: list[tuple[int, float, tuple[float, float, float]]] = field(default_factory=list)

    def poles(self) -> np.ndarray:
        """Roots of s³ + a2 s² + a1 s + a0 (the nominal zero dynamics, cos θ_l = 0)."""
        return np.roots([1.0, *self.coefficients])


def _robust(params: Params, c: Sequence[float]) -> bool:
    return min(robustness_ratios(params, c)) > ROUTH_MARGIN


def _rms(scenario: Any, scheme: str, params: Params, tuning: Tuning | None) -> list[float]:
    from sfjm_sym.simulation.schemes import run_scheme
    from sfjm_sym.simulation.simulate import metrics

    kw: dict[str, Any] = {} if tuning is None else {"tuning": tuning}
    m = metrics(run_scheme(scenario, scheme, params, **kw))
    return [float(m[a]) for a in ANGLES]


def _references(
    params: Params, scenarios: Sequence[str], limits: Mapping[str, tuple[float, float]]
) -> dict[str, list[float]]:
    """Denominators: the cap where given, else the better baseline's RMS per angle."""
    ref = {}
    for name in scenarios:
        if name in limits:
            ref[name] = [float(v) for v in limits[name]]
            continue
        sc = load_scenario(name)
        runs = [_rms(sc, b, params, None) for b in ("lqr", "smc")]
        ref[name] = [min(r[i] for r in runs) for i in range(2)]
    return ref


def with_surface(base: Tuning, coefficients: Sequence[float]) -> Tuning:
    """``base`` with the zero-dynamics cubic ``coefficients`` (and ω cleared)."""
    cubic = cast(tuple[float, float, float], tuple(coefficients))  # checked by ControllerConfig
    return replace(base, controller=replace(base.controller, omega=None, zero_dynamics=cubic))


def evaluate_surface(
    params: Params, coefficients: Sequence[float], reference: Mapping[str, Sequence[float]], base: Tuning | None = None
) -> tuple[float, dict[str, list[float]]]:
    """(worst ratio, ``{scenario: [θ_m, θ_l] RMS}``) of the implementable scheme with this zero-dynamics cubic.

    A run that diverges (:class:`~sfjm_sym.simulation.simulate.SimulationError`) gives ratio inf; any other
    error is raised.
    """
    from sfjm_sym.simulation.simulate import SimulationError

    tn = with_surface(tuning_for(params) if base is None else base, coefficients)
    worst, rms = 0.0, dict[str, list[float]]()
    for name, den in reference.items():
        try:
            r = _rms(load_scenario(name), "implementable", params, tn)
        except SimulationError:
            return math.inf, rms
        rms[name] = r
        worst = max(worst, *(r[i] / den[i] for i in range(2)))
    return worst, rms


def search_surface(
    params: Params,
    scenarios: Sequence[str] = ("case1-printed", "case1-corrected"),
    *,
    start: float | Sequence[float] | None = None,
    limits: Mapping[str, tuple[float, float]] | None = None,
    max_evals: int = 100,
    base: Tuning | None = None,
    progress: Callable[[str], None] | None = None,
) -> SurfaceSearch:
    """Nelder-Mead search of the zero-dynamics cubic (see the module docstring).

    Parameters
    ----------
    params : Params
        The plant.
    scenarios : sequence of str
        Scenarios compared with the baselines (built-in names or scenario files).
    start : float, 3 floats or None
        ω of (s + ω)³ or (a2, a1, a0) to start from; None: the tuning's current surface.
    limits : mapping, optional
        ``{scenario: (θ_m cap, θ_l cap)}``: further scenarios held to absolute RMS caps instead of being
        compared with the baselines (a scenario cannot be in both).
    max_evals : int
        Budget of distinct closed-loop evaluations (each one run per scenario; the start is one of them).
    base : Tuning, optional
        The rest of the tuning (default :func:`sfjm_sym.control.tuning.tuning_for` the plant).
    progress : callable, optional
        Called with one line per improvement.
    """
    from scipy.optimize import minimize

    base = tuning_for(params) if base is None else base
    if isinstance(scenarios, (str, Path)):  # one scenario, not its characters
        scenarios = (str(scenarios),)
    limits = dict(limits or {})
    for k, v in limits.items():
        finite_numbers(
            v,
            f"limits[{k!r}]",
            2,
            positive=True,
            expected="(theta_m cap, theta_l cap), two finite numbers > 0",
            error=ParameterError,
        )
    both = sorted(set(scenarios) & set(limits))
    if both:
        raise ParameterError(
            f"scenario(s) {both} given both to compare with the baselines and with caps (limits); "
            "give each one either way, not both"
        )
    max_evals = int(finite_number(max_evals, "max_evals", integer=True, minimum=1, error=ParameterError))
    names = list(dict.fromkeys([*scenarios, *limits]))
    if not names:
        raise ParameterError("search_surface needs at least one scenario")
    for name in names:  # every scenario loads (clear error) before any run
        load_scenario(name)
    if start is None:
        cfg = base.controller
        start = cfg.zero_dynamics if cfg.zero_dynamics is not None else (cfg.omega or DEFAULT_OMEGA)
    c0 = zero_dynamics_coefficients(start)
    if not _robust(params, c0):
        raise ParameterError(
            f"start {c0} is not robust for this plant (needs a0 > {ROUTH_MARGIN} a2 c_g and "
            f"a1 a2 > {ROUTH_MARGIN} a0, c_g = {params.c_g:g}); give another start"
        )
    reference = _references(params, names, limits)
    q0 = np.log(c0)
    seen: dict[tuple[float, ...], float] = {}
    state: dict[str, Any] = {"best": (math.inf, c0, {}), "history": [], "worst_finite": 1.0}

    def objective(q: np.ndarray) -> float:
        c = c0 if np.array_equal(q, q0) else tuple(float(v) for v in np.exp(q))
        if not _robust(params, c):  # never simulated; worse than anything seen, pointing back into the region
            return 10.0 * state["worst_finite"] + sum(1.0 / r for r in robustness_ratios(params, c))
        if c in seen:
            return seen[c]
        if len(seen) >= max_evals:  # budget spent: every new point is worse than the best
            return state["worst_finite"] + 1.0
        w, rms = evaluate_surface(params, c, reference, base)
        seen[c] = w
        if math.isfinite(w):
            state["worst_finite"] = max(state["worst_finite"], w)
        if w < state["best"][0]:
            state["best"] = (w, c, rms)
            state["history"].append((len(seen), w, c))
            if progress is not None:
                progress(
                    f"[{len(seen)}/{max_evals}] worst ratio {w:.4f} at (a2, a1, a0) = "
                    f"({c[0]:.4g}, {c[1]:.4g}, {c[2]:.4g})"
                )
        return w

    start_ratio = objective(q0)
    minimize(objective, q0, method="Nelder-Mead", options={"maxfev": 5 * max_evals, "xatol": 1e-3, "fatol": 1e-4})
    w, c, rms = state["best"]
    if not math.isfinite(w):
        raise SfjmError(
            f"every candidate surface diverged on {', '.join(names)} ({len(seen)} runs); "
            "try another start or a larger budget"
        )
    return SurfaceSearch(c, w, start_ratio, rms, reference, len(seen), state["history"])


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string
    if isinstance(v, (tuple, list)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(float(v))


def write_tuning_file(path: str | Path, result: SurfaceSearch, params: Params, base: Tuning | None = None) -> Path:
    """A tuning file (``sfjm simulate --tuning``) with the whole tuning the search ran: ``base`` (default: the
    plant's preset tuning) with the found cubic.  Loading it over any preset tuning gives that tuning back."""
    tuning = with_surface(tuning_for(params) if base is None else base, result.coefficients)
    path = Path(path)
    d = tuning.as_dict()
    ctl = {k: v for k, v in d.pop("controller").items() if v is not None}
    lines = [
        f"# written by `sfjm tune-surface` for parameters {params.name!r}: worst ratio {result.worst_ratio:.4f} "
        f"(start {result.start_ratio:.4f}) on {', '.join(result.reference)}",
        "# in-sample for these scenarios (docs/tuning.md); zero-dynamics poles "
        + ", ".join(f"{z.real:.4g}{z.imag:+.4g}j" if abs(z.imag) > 1e-12 else f"{z.real:.4g}" for z in result.poles()),
        "",
    ]
    lines += [f"{k} = {_toml_value(v)}" for k, v in d.items() if v is not None]
    lines += ["", "[controller]"] + [f"{k} = {_toml_value(v)}" for k, v in ctl.items()] + [""]
    try:
        path.write_text("\n".join(lines))
    except OSError as exc:
        raise SfjmError(f"cannot write the tuning file {str(path)!r}: {exc.strerror or exc}") from None
    return path
