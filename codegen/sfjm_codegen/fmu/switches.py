"""Scenario switch times and signal amplitudes as FMU parameters.

The registry's ``sfjm_sil_exo(t)`` has the switch times of the Case 2 signals baked in as
constants.  To expose them as parameters, :func:`exo_gated` rebuilds only the *gating*
of :meth:`sfjm_sym.scenarios.signals.Signal.expr` through its ``gate`` / ``boundary`` arguments, with
the boundaries taken from a symbolic vector ``T``; everything else is the scenario's own expression.
``exo_gated(t, t, T0)`` with the
default switch times ``T0`` is bitwise equal to ``sfjm_sil_exo(t)`` (checked by
:func:`check_against_registry` before anything is emitted, and by the tests).

The amplitudes (:func:`amplitude_table`): every non-zero term of every segment gets a parameter, its
amplitude (``sin``/``cos``/``exp``: ``amplitude``; ``constant``: ``value``; in the signal's unit) or, for
a polynomial, a dimensionless scale factor; ``exo_gated(..., A)`` builds each term as
``A * Signal((Segment(t0, t1, (term at amplitude 1),)),).expr(...)``: the scenario's own expression with
the amplitude taken out (at the default amplitudes bitwise equal to the registry's, checked).

The separate gate time ``tg`` lets the Model Exchange FMU keep the segment selection
fixed between time events (``tg`` = time of the last event), so an integrator that
evaluates the right-hand side exactly at a switch time, from the left, still sees the
left segment.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import casadi as cs
import numpy as np

from sfjm_sym.core.layout import W
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.scenarios.signals import Constant, Polynomial, Segment, Signal

from .spec import SpecError

__all__ = [
    "AmplitudeParam",
    "SwitchParam",
    "SwitchTable",
    "amplitude_table",
    "check_against_registry",
    "exo_gated",
    "switch_table",
]


@dataclass(frozen=True)
class SwitchParam:
    """One switch time parameter: ``name`` (FMU variable), ``signal``, default ``value`` (s)."""

    name: str
    signal: str
    value: float
    description: str


@dataclass(frozen=True)
class SwitchTable:
    """The switch time parameters and, per signal, its ordered boundaries (parameter index or constant)."""

    params: tuple[SwitchParam, ...]
    #: signal -> boundaries in segment order: ("param", index) or ("const", value)
    chains: dict[str, tuple[tuple[str, float], ...]]

    @property
    def n(self) -> int:
        return len(self.params)

    def defaults(self) -> np.ndarray:
        """The switch times' default values, in parameter order."""
        return np.array([p.value for p in self.params], dtype=float)


def switch_table(sc: Scenario) -> SwitchTable:
    """One parameter per distinct finite boundary > 0 of each exogenous signal (shared by adjacent segments)."""
    params: list[SwitchParam] = []
    chains: dict[str, tuple[tuple[str, float], ...]] = {}
    for name, sig in sc.exo_signals().items():
        index: dict[float, int] = {}
        chain: list[tuple[str, float]] = []
        for seg in sig.segments:
            for b in (seg.t0, seg.t1):
                if not math.isfinite(b):
                    continue
                if b <= 0.0:
                    ref: tuple[str, float] = ("const", float(b))
                else:
                    if b not in index:
                        k = sum(1 for p in params if p.signal == name) + 1
                        index[b] = len(params)
                        params.append(
                            SwitchParam(
                                f"switch_{W.fmu_name(name)}_{k}",
                                name,
                                float(b),
                                f"switch time {k} of the {W[name].description} {name} (s), Case 2 value {b!r}",
                            )
                        )
                    ref = ("param", index[b])
                if not chain or chain[-1] != ref:
                    chain.append(ref)
        chains[name] = tuple(chain)
    return SwitchTable(tuple(params), chains)


@dataclass(frozen=True)
class AmplitudeParam:
    """One amplitude parameter: FMU variable ``name``, the term it scales (``signal``, ``segment`` and ``term``
    index), default ``value``, ``unit`` (the signal's, or "1" for a polynomial's scale factor)."""

    name: str
    signal: str
    segment: int
    term: int
    value: float
    unit: str
    description: str


def _unit_term(term):
    """The term at amplitude 1 (and what its parameter is: ``(unit term, value, is_scale)``)."""
    if isinstance(term, Constant):
        return Constant(1.0), term.value, False
    if isinstance(term, Polynomial):
        return term, 1.0, True
    return replace(term, amplitude=1.0), term.amplitude, False


def amplitude_table(sc: Scenario) -> tuple[AmplitudeParam, ...]:
    """One parameter per non-zero term of every segment of every exogenous signal of ``sc``."""
    out = []
    for name, sig in sc.exo_signals().items():
        for j, seg in enumerate(sig.segments):
            for i, term in enumerate(seg.terms):
                if Segment(seg.t0, seg.t1, (term,)).expr(cs.SX.sym("t")).is_zero():
                    continue
                _, value, scale = _unit_term(term)
                what = "scale factor" if scale else ("value" if isinstance(term, Constant) else "amplitude")
                out.append(
                    AmplitudeParam(
                        f"{W.fmu_name(name)}_{j + 1}_{term.kind}{i + 1 if len(seg.terms) > 1 else ''}"
                        + ("_scale" if scale else ""),
                        name,
                        j,
                        i,
                        float(value),
                        "1" if scale else W[name].unit,
                        f"{what} of the {term.kind} term {term!r} of the {W[name].description} {name} on its "
                        f"segment {j + 1} [{seg.t0!r}, {seg.t1!r}) s (Case 2 value {value!r})",
                    )
                )
    return tuple(out)


def exo_gated(
    sc: Scenario,
    table: SwitchTable,
    t: cs.SX,
    tg: cs.SX,
    T: cs.SX,
    A: cs.SX | None = None,
    amps: tuple[AmplitudeParam, ...] = (),
) -> cs.SX:
    """``w`` (8×1, in the order of ``sfjm_sym.core.layout.W``): segment bodies at ``t``, segment selection at
    ``tg`` with boundaries ``T``; with ``A`` (symbols in the order of ``amps``, :func:`amplitude_table`), every
    term's amplitude is ``A``."""
    lookup = {(p.signal, p.value): i for i, p in enumerate(table.params)}

    def bound(name: str, b: float) -> cs.SX | float:
        return b if b <= 0.0 else T[lookup[(name, b)]]

    def boundary_of(name: str) -> Callable[[float], cs.SX | float]:
        return lambda b: bound(name, b)

    if A is None:
        out = [sig.expr(t, gate=tg, boundary=boundary_of(name)) for name, sig in sc.exo_signals().items()]
    else:
        index = {(a.signal, a.segment, a.term): i for i, a in enumerate(amps)}
        out = []
        for name, sig in sc.exo_signals().items():
            acc = cs.SX(0.0)
            for j, seg in enumerate(sig.segments):
                for i, term in enumerate(seg.terms):
                    if (name, j, i) not in index:
                        continue
                    unit = Signal((Segment(seg.t0, seg.t1, (_unit_term(term)[0],)),))
                    acc = acc + A[index[(name, j, i)]] * unit.expr(t, gate=tg, boundary=boundary_of(name))
            out.append(acc)
    if tuple(sc.exo_signals()) != W.names:
        raise SpecError(f"scenario signals {list(sc.exo_signals())} are not in the order of W ({', '.join(W.names)})")
    return cs.vertcat(*out)


def check_against_registry(
    sc: Scenario, table: SwitchTable, exo: cs.Function, t_end: float, amps: tuple[AmplitudeParam, ...] | None = None
) -> float:
    """Max |exo_gated(t, t, T0, A0) − sfjm_sil_exo(t)| on a grid with every switch time and its neighbours
    (``amps``: with the amplitude parameters at their defaults A0).

    Raises SpecError unless the two are bitwise equal.
    """
    t = cs.SX.sym("t")
    T = cs.SX.sym("T", table.n)
    if amps is None:
        f = cs.Function("g", [t, T], [exo_gated(sc, table, t, t, T)])
    else:
        A = cs.SX.sym("A", len(amps))
        g = cs.Function("g", [t, T, A], [exo_gated(sc, table, t, t, T, A, amps)])
        a0 = np.array([a.value for a in amps])
        f = cs.Function("g0", [t, T], [g(t, T, a0)])
    points = list(np.linspace(0.0, t_end, 4001))
    for tb in sc.breakpoints():
        points += [tb, np.nextafter(tb, -np.inf), np.nextafter(tb, np.inf), tb - 5e-4, tb + 5e-4]
    grid = np.array(sorted(points))
    a = np.array(f.map(grid.size)(grid.reshape(1, -1), np.tile(table.defaults().reshape(-1, 1), (1, grid.size))))
    b = np.array(exo.map(grid.size)(grid.reshape(1, -1)))
    if not np.array_equal(a, b):
        raise SpecError(f"switch-parameterised exo differs from sfjm_sil_exo by {np.max(np.abs(a - b))}")
    return float(np.max(np.abs(a - b)))
