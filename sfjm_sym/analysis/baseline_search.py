"""Tune the observer-based baselines with the surface search's budget and objective (docs/baselines.md).

The implementable scheme's sliding surface was tuned by :func:`sfjm_sym.analysis.surface_search.search_surface`:
Nelder-Mead in log space, 120 closed-loop evaluations (the recorded runs of docs/tuning.md), in-sample
scenarios case1-printed and case1-corrected compared with the better of LQR-I and SMC per angle,
case2-consistent held to absolute caps (docs/tuning.md).
:func:`search_baseline` gives ``adrc``, ``lqg`` and ``observer-lqr`` (:mod:`sfjm_sym.simulation.baselines`) the
same effort over their own knobs (:data:`KNOBS`), minimizing the same worst ratio

    max over scenarios and angles of  RMS(scheme) / reference,

the reference being the better baseline's RMS (compared scenarios) or the cap (:data:`CASE2_CAPS`).  A run that
diverges scores inf.  Candidates whose estimator is faster than the implementable scheme's observer
(:func:`estimator_speed`: fastest error pole, 1620 rad/s on classic, 441 on printed) are never simulated, as
non-robust surfaces are not in the surface search: the search would otherwise push the LESO bandwidth to the
limit of 1-kHz RK4 for a gain in the fourth digit.  The result is in-sample, as the surface's is.

Run it as ``python -m sfjm_sym.analysis.baseline_search SCHEME --params classic --evals 120``.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from sfjm_sym.analysis.surface_search import ANGLES, _references
from sfjm_sym.core.errors import ParameterError, SfjmError
from sfjm_sym.core.validation import finite_number
from sfjm_sym.model.params import Params, load_params
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.baselines import baseline_knobs

__all__ = ["CASE2_CAPS", "KNOBS", "BaselineSearch", "estimator_speed", "evaluate_baseline", "search_baseline"]

#: the knobs each search moves (all > 0, searched in log space)
KNOBS: dict[str, tuple[str, ...]] = {
    "adrc": ("omega_o", "omega_c"),
    "lqg": ("q_theta_m", "q_theta_l", "q_int", "q_x", "q_d"),
    "observer-lqr": ("q_theta_m", "q_theta_l", "q_int"),
}

#: case2-consistent caps (θ_m, θ_l RMS) of the surface searches of docs/tuning.md, per ``tuning_base``
CASE2_CAPS: dict[str, tuple[float, float]] = {"classic": (0.04095, 0.11634), "printed": (1.513, 0.988)}

IN_SAMPLE = ("case1-printed", "case1-corrected")  #: the scenarios compared with LQR-I and SMC


def estimator_speed(scheme: str, params: Params, knobs: Mapping[str, float]) -> float:
    """Fastest error pole |λ| (rad/s) of the scheme's estimator (LESO, Kalman filter or implementable observer).

    Parameters
    ----------
    scheme : str
        ``adrc``, ``lqg``, ``observer-lqr`` or ``implementable``.
    params : Params
        The plant.
    knobs : mapping
        The scheme's knobs (ignored by ``observer-lqr`` and ``implementable``: their L is the tuning's design).

    Returns
    -------
    float
        max |eig| of the linear error dynamics.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> p = preset("classic")
    >>> estimator_speed("adrc", p, {"omega_o": 0.05, "omega_c": 10.0}) == estimator_speed("implementable", p, {})
    True
    """
    from sfjm_sym.observers.implementable import impl_matrices
    from sfjm_sym.simulation.baselines import lqg_model
    from sfjm_sym.simulation.schemes import make_scheme

    if scheme == "adrc":
        return float(np.abs(np.linalg.eigvals(make_scheme("adrc", params, knobs=dict(knobs)).error_matrix())).max())
    if scheme == "lqg":
        A, C = lqg_model(params)
        M = A - make_scheme("lqg", params, knobs=dict(knobs)).kalman() @ C
    else:
        m = impl_matrices(params)
        M = m.A - make_scheme("implementable", params).L @ m.C
    return float(np.abs(np.linalg.eigvals(M)).max())


@dataclass(frozen=True)
class BaselineSearch:
    """Result of :func:`search_baseline`.

    Attributes
    ----------
    scheme : str
        The baseline searched.
    knobs, start : dict
        Best and starting knobs.
    worst_ratio, start_ratio : float
        Their objectives (< 1: better than the best of LQR-I/SMC everywhere and within every cap).
    rms : dict
        ``{scenario: [θ_m RMS, θ_l RMS]}`` at the best knobs.
    reference : dict
        ``{scenario: [θ_m, θ_l]}`` denominators.
    evaluations : int
        Distinct knob sets simulated.
    wall_s : float
        Wall time of the search, s.
    history : list
        ``(evaluation, worst_ratio, knobs)`` at every improvement.
    """

    scheme: str
    knobs: dict[str, float]
    start: dict[str, float]
    worst_ratio: float
    start_ratio: float
    rms: dict[str, list[float]]
    reference: dict[str, list[float]]
    evaluations: int
    wall_s: float
    history: list[tuple[int, float, dict[str, float]]] = field(default_factory=list)


def _angles(scenario: Any, scheme: str, params: Params, knobs: Mapping[str, float]) -> list[float]:
    from sfjm_sym.simulation.schemes import run_scheme
    from sfjm_sym.simulation.simulate import metrics

    m = metrics(run_scheme(scenario, scheme, params, knobs=dict(knobs)))
    return [float(m[a]) for a in ANGLES]


def evaluate_baseline(
    scheme: str, params: Params, knobs: Mapping[str, float], reference: Mapping[str, Sequence[float]]
) -> tuple[float, dict[str, list[float]]]:
    """(worst ratio, ``{scenario: [θ_m, θ_l] RMS}``) of ``scheme`` with ``knobs`` against ``reference``.

    Parameters
    ----------
    scheme : str
        ``adrc``, ``lqg`` or ``observer-lqr``.
    params : Params
        The plant.
    knobs : mapping
        Knob name → value (the others: the defaults).
    reference : mapping
        ``{scenario: (θ_m, θ_l)}`` denominators.

    Returns
    -------
    (float, dict)
        The worst ratio (inf if a run diverges) and the RMS per scenario run.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> w, rms = evaluate_baseline("adrc", preset("classic"), {}, {"case1-corrected": (1.0, 1.0)})
    >>> 0 < w < 1
    True
    """
    from sfjm_sym.simulation.simulate import SimulationError

    worst, rms = 0.0, dict[str, list[float]]()
    for name, den in reference.items():
        try:
            r = _angles(load_scenario(name), scheme, params, knobs)
        except SimulationError:
            return math.inf, rms
        rms[name] = r
        worst = max(worst, *(r[i] / den[i] for i in range(2)))
    return worst, rms


def _budgeted_nelder_mead(objective: Callable[[np.ndarray], float], q0: np.ndarray, max_evals: int) -> None:
    """scipy Nelder-Mead on ``objective``; the objective itself enforces the budget (it caches and refuses)."""
    from scipy.optimize import minimize

    minimize(objective, q0, method="Nelder-Mead", options={"maxfev": 5 * max_evals, "xatol": 1e-3, "fatol": 1e-4})


def search_baseline(
    scheme: str,
    params: Params,
    *,
    start: Mapping[str, float] | None = None,
    scenarios: Sequence[str] = IN_SAMPLE,
    limits: Mapping[str, tuple[float, float]] | None = None,
    max_evals: int = 120,
    progress: Callable[[str], None] | None = None,
) -> BaselineSearch:
    """Nelder-Mead over the log of the knobs :data:`KNOBS` of ``scheme`` (see the module docstring).

    Parameters
    ----------
    scheme : str
        ``adrc``, ``lqg`` or ``observer-lqr``.
    params : Params
        The plant.
    start : mapping, optional
        Starting knobs (default: the scheme's defaults for ``params``).
    scenarios : sequence of str
        Compared with the better of LQR-I and SMC.
    limits : mapping, optional
        ``{scenario: (θ_m cap, θ_l cap)}``; default case2-consistent at :data:`CASE2_CAPS` of
        ``params.tuning_base`` (classic's for another plant).
    max_evals : int
        Budget of distinct knob sets simulated (the start is one).
    progress : callable, optional
        Called with one line per improvement.

    Returns
    -------
    BaselineSearch
        The best knobs and their objective.

    Raises
    ------
    ParameterError
        For an unknown scheme or a bad budget.
    SfjmError
        If every candidate diverged.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> r = search_baseline("adrc", preset("classic"), scenarios=("case1-corrected",), limits={}, max_evals=2)
    >>> r.evaluations, sorted(r.knobs)
    (2, ['omega_c', 'omega_o'])
    """
    if scheme not in KNOBS:
        raise ParameterError(f"no knob search for scheme {scheme!r}; valid: {', '.join(KNOBS)}")
    max_evals = int(finite_number(max_evals, "max_evals", integer=True, minimum=1, error=ParameterError))
    names = KNOBS[scheme]
    if limits is None:
        limits = {"case2-consistent": CASE2_CAPS.get(params.tuning_base or "classic", CASE2_CAPS["classic"])}
    k0 = {**baseline_knobs(scheme, params), **dict(start or {})}
    k0 = {n: float(k0[n]) for n in names}
    reference = _references(params, list(dict.fromkeys([*scenarios, *limits])), dict(limits))
    q0 = np.log([k0[n] for n in names])
    speed_cap = estimator_speed("implementable", params, {})  # no faster estimator than the compared scheme's
    seen: dict[tuple[float, ...], float] = {}
    state: dict[str, Any] = {"best": (math.inf, k0, {}), "history": [], "worst_finite": 1.0}
    t0 = time.perf_counter()

    def objective(q: np.ndarray) -> float:
        key = tuple(float(v) for v in q)
        if key in seen:
            return seen[key]
        if len(seen) >= max_evals:  # budget spent: every new point is worse than the best
            return state["worst_finite"] + 1.0
        knobs = k0 if np.array_equal(q, q0) else {n: float(np.exp(v)) for n, v in zip(names, q, strict=True)}
        speed = estimator_speed(scheme, params, knobs)
        if speed > speed_cap:  # never simulated; worse than anything seen, pointing back into the region
            return 10.0 * state["worst_finite"] + speed / speed_cap
        w, rms = evaluate_baseline(scheme, params, knobs, reference)
        seen[key] = w
        if math.isfinite(w):
            state["worst_finite"] = max(state["worst_finite"], w)
        if w < state["best"][0]:
            state["best"] = (w, knobs, rms)
            state["history"].append((len(seen), w, knobs))
            if progress is not None:
                shown = ", ".join(f"{k} = {v:.4g}" for k, v in knobs.items())
                progress(f"[{len(seen)}/{max_evals}] {scheme} worst ratio {w:.4f} at {shown}")
        return w

    start_ratio = objective(q0)
    _budgeted_nelder_mead(objective, q0, max_evals)
    w, knobs, rms = state["best"]
    if not math.isfinite(w):
        raise SfjmError(f"every candidate of {scheme} diverged ({len(seen)} runs); try another start")
    return BaselineSearch(
        scheme, knobs, k0, w, start_ratio, rms, reference, len(seen), time.perf_counter() - t0, state["history"]
    )


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m sfjm_sym.analysis.baseline_search SCHEME [--params P] [--evals N] [--start k=v,...] [--json F]``.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default: the command line).

    Returns
    -------
    int
        0.

    Examples
    --------
    >>> main(["adrc", "--evals", "1", "--scenario", "case1-corrected", "--no-caps"])  # doctest: +ELLIPSIS
    [1/1] adrc worst ratio ...
    0
    """
    ap = argparse.ArgumentParser(prog="python -m sfjm_sym.analysis.baseline_search", description=__doc__)
    ap.add_argument("scheme", choices=list(KNOBS))
    ap.add_argument("--params", default="classic")
    ap.add_argument("--evals", type=int, default=120)
    ap.add_argument("--start", default=None, help="knob=value,... (default: the scheme's defaults)")
    ap.add_argument("--scenario", action="append", default=None, help="compared scenario (repeatable)")
    ap.add_argument("--no-caps", action="store_true", help="no case2-consistent caps")
    ap.add_argument("--json", default=None, help="write the result as JSON to this file")
    ns = ap.parse_args(argv)
    start = None
    if ns.start:
        start = {k: float(v) for k, v in (item.split("=") for item in ns.start.split(","))}
    r = search_baseline(
        ns.scheme,
        load_params(ns.params),
        start=start,
        scenarios=tuple(ns.scenario or IN_SAMPLE),
        limits={} if ns.no_caps else None,
        max_evals=ns.evals,
        progress=print,
    )
    if ns.json:
        with open(ns.json, "w") as fh:
            json.dump(asdict(r), fh, indent=2)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
