"""The random draws of one campaign run, and the scenario and plant that replay it.

Run ``i`` draws everything from ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(i,)))`` (the
``i``-th child of ``SeedSequence(seed).spawn``), in this order: the physical factors and the
normalized parameters (spec order), the fault entry (one uniform number against the cumulative
weights), its onset, duration and magnitude, and the 63-bit seed of its measurement noise.  So a
run's draws depend on ``(seed, i)`` only: not on the worker, the batch or the scheduler.

A physical factor ``f_X`` (``X`` in J_m, J_l, m, q, k, G, k_tau, g) acts on the normalized
coefficients as eq (3) maps them: a31 ·= f_k/f_Jm, a33 ·= f_G/f_Jm, b ·= f_kτ/f_Jm,
a41 ·= f_k/f_Jl, c_g ·= f_m f_g f_q/f_Jl, and the references k, J_m, J_l by their own factor; the
normalized distributions then apply to the result (relative: ×(1 + X), absolute: X).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from sfjm_sym.campaign.spec import CampaignSpec, FaultEntry
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import PARAM_NAMES, Params
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.scenarios.sensing import ActuatorFault, SensorFault
from sfjm_sym.scenarios.signals import Constant, Segment, Signal

__all__ = ["RunDraw", "add_step", "draw_run", "quantity_names", "run_scenario"]

#: the time a fault that is not drawn "starts" (beyond any horizon; its window is empty)
NEVER = 1e30

_PHYS_MAP = {  # normalized coefficient -> (numerator factors, denominator factor)
    "a31": (("k",), "J_m"),
    "a33": (("G",), "J_m"),
    "b": (("k_tau",), "J_m"),
    "a41": (("k",), "J_l"),
    "c_g": (("m", "g", "q"), "J_l"),
    "k": (("k",), None),
    "J_m": (("J_m",), None),
    "J_l": (("J_l",), None),
}


@dataclass(frozen=True)
class RunDraw:
    """Everything run ``run`` drew (module docstring)."""

    run: int
    plant: Params | None  #: the sampled plant (None: the draw is not a valid plant, see ``error``)
    error: str  #: why the draw cannot run ("" if it can)
    fault_index: int  #: the fault library entry
    fault: FaultEntry
    t0: float  #: fault window start, s (NEVER without a fault)
    t1: float  #: fault window end, s (inf: permanent)
    value: float  #: fault size (0 without one)
    noise_seed: int  #: seed of the run's measurement noise
    quantities: dict[str, float]  #: the ``q.<name>`` columns

    @property
    def onset(self) -> float:
        """The fault onset, s (NEVER without a fault)."""
        return self.t0


def quantity_names(spec: CampaignSpec) -> list[str]:
    """The sampled quantity columns of ``spec`` (without the ``q.`` prefix).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.

    Returns
    -------
    list of str
        ``physical.<X>`` factors, normalized parameters, then ``fault.onset``, ``fault.duration``,
        ``fault.magnitude``.
    """
    return (
        [f"physical.{n}" for n, _ in spec.physical]
        + [n for n, _ in spec.parameters]
        + ["fault.onset", "fault.duration", "fault.magnitude"]
    )


def draw_run(spec: CampaignSpec, run: int) -> RunDraw:
    """The draws of run ``run`` (module docstring).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    run : int
        Run index, 0 <= run < spec.runs.

    Returns
    -------
    RunDraw
        The draws, the plant and the fault window.

    Examples
    --------
    >>> from sfjm_sym.campaign.spec import load_spec
    >>> s = load_spec("robustness-classic")
    >>> draw_run(s, 3) == draw_run(s, 3), draw_run(s, 3).noise_seed != draw_run(s, 4).noise_seed
    (True, True)
    """
    rng = np.random.default_rng(np.random.SeedSequence(spec.seed, spawn_key=(int(run),)))
    q: dict[str, float] = {}
    factors: dict[str, float] = {}
    for name, d in spec.physical:
        factors[name] = d.apply(1.0, d.draw(rng))
        q[f"physical.{name}"] = factors[name]
    values = dict(zip(PARAM_NAMES, spec.params.vector()))
    for coeff, (num, den) in _PHYS_MAP.items():
        for f in num:
            if f in factors:
                values[coeff] *= factors[f]
        if den is not None and den in factors:
            values[coeff] /= factors[den]
    for name, d in spec.parameters:
        values[name] = d.apply(values[name], d.draw(rng))
        q[name] = values[name]
    weights = np.array([f.weight for f in spec.faults])
    u = float(rng.random())
    j = min(int(np.searchsorted(np.cumsum(weights) / weights.sum(), u, side="right")), len(weights) - 1)
    entry = spec.faults[j]
    t0, t1, value, err = NEVER, math.inf, 0.0, ""
    onset = duration = magnitude = math.nan
    if entry.kind != "none":
        assert entry.onset is not None
        onset = entry.onset.draw(rng)
        duration = entry.duration.draw(rng) if entry.duration is not None else math.nan
        magnitude = entry.magnitude.draw(rng) if entry.magnitude is not None else math.nan
        t0 = onset
        t1 = onset + duration if entry.duration is not None else math.inf
        value = 0.0 if math.isnan(magnitude) else magnitude
        if onset < 0:
            err = f"drawn fault onset {onset:.6g} s < 0"
        elif entry.duration is not None and not duration > 0:
            err = f"drawn fault duration {duration:.6g} s <= 0"
        elif entry.kind == "actuator-loss" and not 0.0 <= value <= 1.0:
            err = f"drawn lost fraction {value:.6g} outside [0, 1]"
    q.update({"fault.onset": onset, "fault.duration": duration, "fault.magnitude": magnitude})
    noise_seed = int(rng.integers(0, 2**63 - 1))
    plant: Params | None = None
    try:
        plant = spec.params.replace(**values, name=f"{spec.name}-run{run}")
    except SfjmError as exc:
        err = err or f"drawn plant is invalid: {exc}"
    return RunDraw(int(run), plant, err, j, entry, t0, t1, value, noise_seed, q)


def add_step(sig: Signal, t0: float, t1: float, value: float) -> Signal:
    """``sig`` plus ``value`` on ``[t0, t1)`` (segments split at t0 and t1; the step is the last term).

    Parameters
    ----------
    sig : Signal
        The base signal.
    t0, t1 : float
        The window (t1 may be inf).
    value : float
        The step.

    Returns
    -------
    Signal
        The sum.

    Examples
    --------
    >>> s = add_step(Signal.constant(1.0, 0.0, 4.0), 2.0, 6.0, 0.5)
    >>> [float(s.eval(t)) for t in (1.0, 3.0, 5.0, 7.0)]
    [1.0, 1.5, 0.5, 0.0]
    """
    cuts = sorted({t0, t1, *(b for seg in sig.segments for b in (seg.t0, seg.t1))})
    segs = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        if not b > a:
            continue
        base = next((s for s in sig.segments if s.t0 <= a and b <= s.t1), None)
        terms = tuple(base.terms) if base is not None else ()
        if t0 <= a and b <= t1:
            terms = (*terms, Constant(value))
        if base is not None or terms:
            segs.append(Segment(a, b, terms))
    return Signal(tuple(segs), name=sig.name)


def run_scenario(spec: CampaignSpec, draw: RunDraw) -> Scenario:
    """The scenario of one run: the campaign's scenario with the run's fault and noise seed.

    ``sfjm simulate`` of this scenario on the nominal parameters (``--params``) with the run's plant
    (``--plant-params``) replays the run.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    draw : RunDraw
        The run.

    Returns
    -------
    Scenario
        With the fault as a signal step, a ``[[measurement.faults]]`` or ``[[actuator.faults]]`` entry.
    """
    sc = spec.scenario
    meas = replace(sc.measurement, seed=draw.noise_seed)
    changes: dict[str, Any] = {"name": f"{spec.name}-run{draw.run}"}
    where, target = draw.fault.acts_on
    if where == "signal":
        changes[target] = add_step(getattr(sc, target), draw.t0, draw.t1, draw.value)
    elif where == "sensor":
        sf = SensorFault(target, draw.fault.channel, draw.t0, draw.t1, draw.value)
        meas = replace(meas, faults=(*meas.faults, sf))
    elif where == "actuator":
        af = ActuatorFault(target, draw.t0, draw.t1, draw.value)
        changes["actuator"] = replace(sc.actuator, faults=(*sc.actuator.faults, af))
    changes["measurement"] = meas
    desc = (
        f"Run {draw.run} of the campaign {spec.name!r} (seed {spec.seed}): fault {draw.fault.label}"
        + (f" on [{draw.t0:.6g}, {draw.t1:.6g}) s, size {draw.value:.6g}" if where != "none" else "")
        + f"; measurement noise seed {draw.noise_seed}.\n"
    )
    changes["description"] = desc + sc.description
    return replace(sc, **changes)
