"""The schemes a closed loop can run: ``implementable``, ``paper`` (oracle), and the baselines.

:func:`make_scheme` is the one place that maps a scheme name to its object: the factories below
design the observer (or read a gains file) and build the scheme classes of
:mod:`sfjm_sym.simulation.observer_schemes` and :mod:`sfjm_sym.simulation.baselines`.  The design
functions import the optional solver (cvxpy with Clarabel, the ``design`` extra) themselves, when a
scheme is designed rather than read from a gains file.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace
from functools import lru_cache
from typing import Any

import numpy as np

from sfjm_sym.control.tuning import Tuning, noise_weights, tuning_for
from sfjm_sym.core.errors import ParameterError, SfjmError
from sfjm_sym.core.validation import finite_number, finite_numbers
from sfjm_sym.model.params import Params
from sfjm_sym.observers.paper import PaperObserverGains
from sfjm_sym.simulation.baselines import ADRC, LQG, ConventionalSMC, LQRIntegral, ObserverLQR, baseline_knobs
from sfjm_sym.simulation.observer_schemes import ImplementableScheme, PaperScheme
from sfjm_sym.simulation.simulate import Trajectory, closed_loop, simulate
from sfjm_sym.synthesis.gains import parse_gains, read_gains
from sfjm_sym.synthesis.implementable import design_implementable
from sfjm_sym.synthesis.lmi import salvage_design

__all__ = ["SCHEMES", "make_scheme", "run_scheme"]


def _no_gains_or_tuning(name: str, gains: Any, tuning: Any) -> None:
    """A baseline has no gains file and no tuning: either is an error, not ignored."""
    for opt, val, schemes in (
        ("--gains", gains, "'implementable', 'paper' and 'observer-lqr'"),
        ("--tuning", tuning, "'implementable', 'paper', 'observer-lqr' and 'adrc'"),
    ):
        if val is not None:
            raise SfjmError(f"{opt} applies to the schemes {schemes}, not the baseline {name!r}")


def _baseline(name: str, cls: Callable[..., Any], *, noise_aware: bool = False) -> Callable[..., Any]:
    """Factory of a baseline without an implementable observer (``knobs``: the class's knob fields, else the
    defaults of :data:`~sfjm_sym.simulation.baselines.BASELINE_KNOBS`; ``noise`` passed on if ``noise_aware``)."""

    def factory(
        params: Params,
        gains: Any = None,
        tuning: Any = None,
        u_max: float | None = None,
        noise: Any = None,
        knobs: Mapping[str, float] | None = None,
    ) -> Any:
        _no_gains_or_tuning(name, gains, tuning)
        kw: dict[str, Any] = dict(knobs or {})
        if noise_aware:
            kw["noise"] = None if noise is None else tuple(float(v) for v in noise)
        return cls(params, u_max=u_max, **kw)

    return factory


def _observer_lqr(
    params: Params,
    gains: str | Mapping[str, Any] | None = None,
    tuning: Tuning | None = None,
    u_max: float | None = None,
    noise: tuple[float, ...] | None = None,
    knobs: Mapping[str, float] | None = None,
) -> ObserverLQR:
    """The ablation ``observer-lqr``: the implementable scheme's L (the same gains file, or the same design with
    the tuning's weights and the noise model) feeding an LQR-I with the knobs ``knobs``."""
    noise_t = None if noise is None else tuple(float(v) for v in noise)
    if gains is None:
        L = _designed_observer_gain(params, tuning, noise_t)
    else:
        L = _implementable(params, gains, tuning, u_max, noise_t).L
    kw: dict[str, Any] = dict(knobs or {})
    return ObserverLQR(params, L=L, u_max=u_max, noise=noise_t, **kw)


def _adrc(
    params: Params,
    gains: Any = None,
    tuning: Tuning | None = None,
    u_max: float | None = None,
    noise: tuple[float, ...] | None = None,
    knobs: Mapping[str, float] | None = None,
) -> ADRC:
    """``adrc``: its ESO is the implementable observer designed at the decay rate ``omega_o`` (the tuning's weights
    and, with ``noise``, the noise model); no gains file (the ESO's bandwidth is a knob of its own)."""
    _no_gains_or_tuning("adrc", gains, None)
    kw: dict[str, Any] = dict(knobs or {})
    omega_o = kw.get("omega_o", baseline_knobs("adrc", params)["omega_o"])
    omega_o = finite_number(omega_o, "adrc knob omega_o", positive=True, error=ParameterError)
    noise_t = None if noise is None else tuple(float(v) for v in noise)
    L = _designed_observer_gain(params, tuning, noise_t, omega_o)
    return ADRC(params, L=L, u_max=u_max, noise=noise_t, **kw)


@lru_cache(maxsize=64)
def _designed_observer_gain(
    params: Params, tuning: Tuning | None, noise: tuple[float, ...] | None, decay: float | None = None
) -> np.ndarray:
    """L of :func:`_implementable` without a gains file, at the tuning's decay or ``decay`` (cached: a search
    builds the scheme once per evaluation)."""
    tn = tuning or tuning_for(params)
    L = _observer_gain(params, tn, noise, tn.observer_decay if decay is None else decay)
    L.setflags(write=False)
    return L


def _observer_gain(params: Params, tn: Tuning, noise: tuple[float, ...] | None, decay: float) -> np.ndarray:
    """The implementable observer's L designed at ``decay`` with the tuning's weights (and, with the sensor noise σ
    ``noise``, the measurement weights :func:`~sfjm_sym.control.tuning.noise_weights`)."""
    r = None if noise is None or not any(noise) else noise_weights(noise, tn.observer_noise_scale)
    return design_implementable(params, decay, weights=tn.observer_weights, noise_weights=r).L


def _read_gains(gains: str | Mapping[str, Any], scheme: str, params: Params) -> dict[str, Any]:
    """A gains file (path) or payload (mapping) of ``scheme`` designed for ``params`` (clear error otherwise)."""
    if isinstance(gains, Mapping):
        data, what = parse_gains(dict(gains), "gains"), "gains"
    else:
        data, what = read_gains(gains), f"gains file {gains!r}"
    if data["scheme"] != scheme:
        raise SfjmError(f"{what} is for scheme {data['scheme']!r}, not {scheme!r}")
    if list(map(float, data["param_vector"])) != params.vector():
        raise SfjmError(
            f"{what} was designed for params {data['params'].name!r}, not {params.name!r}; "
            f"pass --params {data['params'].name} or redesign"
        )
    return data


def _with_limit(tn: Tuning, u_max: float | None) -> Tuning:
    """The tuning with the actuator limit ``u_max`` in its controller (None: the tuning's own)."""
    if u_max is None or not np.isfinite(u_max):
        return tn
    return replace(tn, controller=replace(tn.controller, u_max=float(u_max)))


def _implementable(
    params: Params,
    gains: str | Mapping[str, Any] | None = None,
    tuning: Tuning | None = None,
    u_max: float | None = None,
    noise: tuple[float, ...] | None = None,
) -> ImplementableScheme:
    """The implementable scheme: L from the gains file ``gains``, else designed with the tuning's weights
    (and, with the sensor noise σ ``noise``, the measurement weights :func:`~sfjm_sym.control.tuning.noise_weights`)."""
    tn = _with_limit(tuning or tuning_for(params), u_max)

    if gains is not None:
        L = np.asarray(_read_gains(gains, "implementable", params)["gains"]["L"], dtype=float)
    else:
        L = _observer_gain(params, tn, noise, tn.observer_decay)
    return ImplementableScheme(params, L, tn.controller)


def _paper(
    params: Params,
    gains: str | Mapping[str, Any] | None = None,
    tuning: Tuning | None = None,
    u_max: float | None = None,
    noise: tuple[float, ...] | None = None,
) -> PaperScheme:
    """The paper's scheme: H1, H2, L, P_a, P_w from the gains file ``gains``, else the salvage design."""
    tn = _with_limit(tuning or tuning_for(params), u_max)

    if gains is not None:
        data = _read_gains(gains, "paper", params)
        g = {**data["gains"], **data["certified"]}
        H1, H2, L, P_a, P_w = (np.asarray(g[k], dtype=float) for k in ("H1", "H2", "L", "P_a", "P_w"))
    else:
        d = salvage_design(params, tn.paper_decay, L=np.array(tn.paper_L, dtype=float).reshape(2, 1))
        H1, H2, L, P_a, P_w = d.H1, d.H2, d.L, d.P_a, d.P_w  # L uncertified (E11): a tuning choice
    gains_ = PaperObserverGains(
        H1=H1,
        H2=H2,
        L=L,
        P_a=P_a,
        P_w=P_w,
        f_star=tn.f_star,
        d_star=tn.d_star,
        tau=tn.tau,
        w_delta=tn.w_delta,
        alpha_c=tn.alpha_c,
    )
    return PaperScheme(params, gains_, tn.controller)


#: scheme name -> factory ``factory(params, gains=None, tuning=None, u_max=None, noise=None)`` (the new
#: baselines also take ``knobs``, docs/baselines.md)
_FACTORIES: dict[str, Callable[..., Any]] = {
    "lqr": _baseline("lqr", LQRIntegral),
    "smc": _baseline("smc", ConventionalSMC),
    "implementable": _implementable,
    "paper": _paper,
    "adrc": _adrc,
    "lqg": _baseline("lqg", LQG, noise_aware=True),
    "observer-lqr": _observer_lqr,
}


def SCHEMES() -> list[str]:
    """Names of the available schemes.

    Returns
    -------
    list of str
        The names :func:`make_scheme` accepts.

    Examples
    --------
    >>> SCHEMES()
    ['lqr', 'smc', 'implementable', 'paper', 'adrc', 'lqg', 'observer-lqr']
    """
    return list(_FACTORIES)


def make_scheme(name: str, params: Params, **kw: Any) -> Any:
    """The scheme object for ``name`` (see :func:`SCHEMES`).

    Parameters
    ----------
    name : str
        A scheme name.
    params : Params
        The plant parameters the scheme is built for.
    **kw
        ``gains`` (path of a gains file, or its payload), for ``implementable``, ``paper`` and ``observer-lqr``
        (whose observer is the implementable one) only; ``tuning`` (a :class:`~sfjm_sym.control.tuning.Tuning`),
        for those and ``adrc`` (whose ESO is the implementable observer designed at its own bandwidth);
        ``u_max``: the actuator limit the scheme clips its command to (with anti-windup), any scheme;
        ``noise``: the sensor noise σ (4 values) the implementable observer (also that of ``observer-lqr`` and
        ``adrc``) and the Kalman filter of ``lqg`` are designed for (the paper scheme's design, ``lqr`` and
        ``smc`` take no noise model: their gains stay);
        ``knobs``: for ``adrc``, ``lqg``, ``observer-lqr``, knob name → value instead of the defaults of
        :data:`~sfjm_sym.simulation.baselines.BASELINE_KNOBS` (docs/baselines.md).

    Returns
    -------
    object
        A :class:`~sfjm_sym.simulation.simulate.Scheme`.

    Raises
    ------
    SfjmError
        For an unknown name (listing the valid ones) or an option the scheme does not take.
    """
    try:
        factory = _FACTORIES[name]
    except KeyError:
        raise SfjmError(f"unknown scheme {name!r}; valid: {', '.join(_FACTORIES)}") from None
    return factory(params, **_checked_options(name, params, kw))


def _checked_options(name: str, params: Params, kw: dict[str, Any]) -> dict[str, Any]:
    """``u_max`` (> 0 or inf), ``noise`` (4 finite σ >= 0) and ``knobs`` (the scheme's own names, > 0) checked
    once for every scheme, each bad value a one-line :class:`ParameterError`."""
    out = dict(kw)
    u_max = out.get("u_max")
    if u_max is not None:
        ok = isinstance(u_max, (int, float, np.floating)) and not isinstance(u_max, bool) and float(u_max) > 0
        if not ok:  # NaN fails the comparison too
            raise ParameterError(f"{name}: u_max={u_max!r} must be a number > 0 (V) or inf (no limit)")
        out["u_max"] = float(u_max)
    if out.get("noise") is not None:
        sigma = finite_numbers(
            out["noise"], f"{name}: noise", 4, expected="4 finite standard deviations >= 0", error=ParameterError
        )
        if min(sigma) < 0:
            raise ParameterError(f"{name}: noise={out['noise']!r} must be 4 finite standard deviations >= 0")
        out["noise"] = sigma
    knobs = out.get("knobs")
    if knobs:
        valid = sorted(baseline_knobs(name, params)) if name in ("adrc", "lqg", "observer-lqr") else []
        for k, v in dict(knobs).items():
            if k not in valid:
                names = ", ".join(valid) if valid else "none (this scheme has no knobs)"
                raise ParameterError(f"{name}: unknown knob {k!r}; valid: {names}")
            finite_number(v, f"{name} knob {k}", positive=True, error=ParameterError)
    return out


def run_scheme(
    scenario: Any,
    name: str,
    params: Params,
    *,
    compiled: bool = True,
    dt: float = 1e-3,
    t_end: float | None = None,
    **kw: Any,
) -> Trajectory:
    """Simulate ``scenario`` with scheme ``name`` on ``params``: the one simulation entry.

    An ideal sensor and an unlimited actuator (the paper's scenarios) give the continuous closed
    loop (controller ODE and plant integrated together, RK4, :func:`~sfjm_sym.simulation.simulate.simulate`);
    a scenario with a ``[measurement]`` chain or an ``[actuator]`` limit runs the sampled loop of
    :func:`~sfjm_sym.simulation.sampled_loop.simulate_sampled`, with the limit given to the scheme.

    Parameters
    ----------
    scenario : Scenario
        A :class:`~sfjm_sym.scenarios.scenario.Scenario`.
    name : str
        A scheme name (:func:`SCHEMES`).
    params : Params
        The plant parameters.
    compiled : bool
        Run the closed loop as compiled C.
    dt : float
        Step (continuous loop) or sample period (sampled loop), s.
    t_end : float, optional
        Horizon (default: the scenario's).
    **kw
        ``gains``, ``tuning`` of :func:`make_scheme`.

    Returns
    -------
    Trajectory
        The simulated run.
    """
    from sfjm_sym.simulation.sampled_loop import simulate_sampled

    if scenario.measurement.ideal and not scenario.actuator.limited:
        scheme = make_scheme(name, params, **kw)
        return simulate(closed_loop(scenario, params, scheme), dt=dt, t_end=t_end, compiled=compiled)
    limit = scenario.actuator.u_max if scenario.actuator.limited else None
    scheme = make_scheme(name, params, u_max=limit, noise=scenario.measurement.sigma, **kw)
    return simulate_sampled(scenario, params, scheme, dt, t_end, compiled=compiled)
