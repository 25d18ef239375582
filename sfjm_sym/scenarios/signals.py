"""Piecewise signals of time from a closed vocabulary, as CasADi SX expressions and numpy.

A :class:`Signal` is a tuple of non-overlapping half-open segments ``[t0, t1)``
(``t1`` may be ``inf``); on each segment it is a *sum of terms* from the closed
vocabulary

==============  ==============================================  ===========================
term            value                                            parameters
==============  ==============================================  ===========================
``constant``    ``value``                                        value
``sin``         ``amplitude · sin(omega · t + phase)``           amplitude, omega, phase = 0
``cos``         ``amplitude · cos(omega · t + phase)``           amplitude, omega, phase = 0
``exp``         ``amplitude · exp(rate · (t − t_ref))``          amplitude, rate, t_ref = 0
``polynomial``  ``Σ_i coeffs[i] · ((t − t_ref) / scale)^i``      coeffs, t_ref = 0, scale = 1
==============  ==============================================  ===========================

**Outside all segments the signal is 0** (before the first ``t0``, after the
last ``t1``, and in any gap between segments).  An empty sum of terms is 0 too.

Everything is data: the terms are frozen dataclasses, so a signal can be
compared, hashed and printed, and the only way to turn it into numbers is one
of

* :meth:`Signal.expr` — a CasADi SX expression of a (symbolic) ``t``, piecewise
  with ``if_else`` (C code ``c ? x : 0``, so a large ``exp`` outside its
  segment never produces ``0·inf``);
* :meth:`Signal.eval` — an independent numpy evaluator;
* :meth:`Signal.derivative` — the exact n-th time derivative, *again a*
  :class:`Signal` obtained by term rules (``sin → cos``, ``exp → exp``,
  polynomial → polynomial), hence again an SX expression and a numpy function.

The derivative is the pointwise derivative inside each segment: the Dirac
impulses a jump at a segment switch would produce are **not** represented (the
switch times are returned by :meth:`Signal.breakpoints`, and a simulation
integrates piecewise between them; :meth:`Signal.jumps` measures the jumps).

:func:`signal_from_data` builds a signal from parsed TOML / JSON data and
raises :class:`ScenarioError` naming the key of any malformed entry.  A data
segment may also be a *blend* (``blend = n``): a polynomial of degree 2n+1 that
joins the neighbouring segments with n continuous derivatives (two-point Hermite
interpolation, computed in closed form at load time; the neighbour of a missing
side is the signal 0).  This is the analytic prefilter of ``case2-consistent``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.limits import MAX_SEGMENTS_PER_SIGNAL, MAX_TERMS_PER_SEGMENT

__all__ = [
    "TERM_KINDS",
    "ZERO",
    "Constant",
    "Cos",
    "Exp",
    "Polynomial",
    "ScenarioError",
    "Segment",
    "Signal",
    "Sin",
    "Term",
    "hermite_blend",
    "signal_from_data",
]


class ScenarioError(SfjmError):
    """A signal or scenario (file, dict or object) is malformed.

    The message names the source (file), the key (e.g. ``signals.d_m[1].terms[0].kind``)
    and what would be valid.
    """


ArrayLike = float | Sequence[float] | np.ndarray


def _finite(value: float, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ScenarioError(f"{what}: expected a number, got {type(value).__name__} {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ScenarioError(f"{what}: expected a finite number, got {value!r}")
    return v


# ---------------------------------------------------------------------------- terms
@dataclass(frozen=True)
class Constant:
    """``value`` (constant term).

    Parameters
    ----------
    value : float
        The constant.
    """

    value: float

    kind = "constant"

    def __post_init__(self) -> None:
        object.__setattr__(self, "value", _finite(self.value, "constant.value"))

    def expr(self, t: cs.SX) -> cs.SX:
        """The term as an SX expression of ``t``."""
        return cs.SX(self.value)

    def eval(self, t: np.ndarray) -> np.ndarray:
        """The term at the times ``t`` (numpy)."""
        return np.full(np.shape(t), self.value, dtype=float)

    def derivative(self) -> Term:
        """The exact time derivative (a term)."""
        return Constant(0.0)


@dataclass(frozen=True)
class _Trig:
    """``amplitude · f(omega · t + phase)`` with f = sin (:class:`Sin`) or cos (:class:`Cos`).

    Parameters
    ----------
    amplitude : float
        Amplitude (units of the signal).
    omega : float
        Angular frequency, rad/s.
    phase : float, optional
        Phase, rad (default 0).
    """

    amplitude: float
    omega: float
    phase: float = 0.0

    kind = ""
    _cs: ClassVar[Any] = staticmethod(cs.sin)
    _np: ClassVar[Any] = staticmethod(np.sin)

    def __post_init__(self) -> None:
        for n in ("amplitude", "omega", "phase"):
            object.__setattr__(self, n, _finite(getattr(self, n), f"{self.kind}.{n}"))

    def expr(self, t: cs.SX) -> cs.SX:
        """The term as an SX expression of ``t``."""
        return self.amplitude * self._cs(self.omega * t + self.phase)

    def eval(self, t: np.ndarray) -> np.ndarray:
        """The term at the times ``t`` (numpy)."""
        return self.amplitude * self._np(self.omega * np.asarray(t, dtype=float) + self.phase)


@dataclass(frozen=True)
class Sin(_Trig):
    """``amplitude · sin(omega · t + phase)`` (see :class:`_Trig` for the parameters)."""

    kind = "sin"

    def derivative(self) -> Term:
        """The exact time derivative: ``amplitude·omega · cos(omega t + phase)``."""
        return Cos(self.amplitude * self.omega, self.omega, self.phase)


@dataclass(frozen=True)
class Cos(_Trig):
    """``amplitude · cos(omega · t + phase)`` (see :class:`_Trig` for the parameters)."""

    kind = "cos"
    _cs: ClassVar[Any] = staticmethod(cs.cos)
    _np: ClassVar[Any] = staticmethod(np.cos)

    def derivative(self) -> Term:
        """The exact time derivative: ``−amplitude·omega · sin(omega t + phase)``."""
        return Sin(-self.amplitude * self.omega, self.omega, self.phase)


@dataclass(frozen=True)
class Exp:
    """``amplitude · exp(rate · (t − t_ref))``.

    Parameters
    ----------
    amplitude : float
        Value at ``t = t_ref``.
    rate : float
        Exponential rate, 1/s (negative: decay).
    t_ref : float, optional
        Time offset, s (default 0).
    """

    amplitude: float
    rate: float
    t_ref: float = 0.0

    kind = "exp"

    def __post_init__(self) -> None:
        for n in ("amplitude", "rate", "t_ref"):
            object.__setattr__(self, n, _finite(getattr(self, n), f"exp.{n}"))

    def expr(self, t: cs.SX) -> cs.SX:
        """The term as an SX expression of ``t``."""
        return self.amplitude * cs.exp(self.rate * (t - self.t_ref))

    def eval(self, t: np.ndarray) -> np.ndarray:
        """The term at the times ``t`` (numpy)."""
        with np.errstate(over="ignore"):
            return self.amplitude * np.exp(self.rate * (np.asarray(t, dtype=float) - self.t_ref))

    def derivative(self) -> Term:
        """The exact time derivative: ``amplitude·rate · exp(rate (t − t_ref))``."""
        return Exp(self.amplitude * self.rate, self.rate, self.t_ref)


@dataclass(frozen=True)
class Polynomial:
    """``Σ_i coeffs[i] · ((t − t_ref) / scale)^i`` (i = 0, 1, ...).

    Parameters
    ----------
    coeffs : sequence of float
        Coefficients in ascending powers (at least one).
    t_ref : float, optional
        Origin of the local time, s (default 0).
    scale : float, optional
        Time scale, s (> 0, default 1); ``t_ref`` and ``scale`` keep high degrees
        well conditioned on a short segment.
    """

    coeffs: tuple[float, ...]
    t_ref: float = 0.0
    scale: float = 1.0

    kind = "polynomial"

    def __post_init__(self) -> None:
        if isinstance(self.coeffs, (str, bytes)) or not isinstance(self.coeffs, Iterable):
            raise ScenarioError(f"polynomial.coeffs: expected a list of numbers, got {self.coeffs!r}")
        coeffs = tuple(_finite(c, f"polynomial.coeffs[{i}]") for i, c in enumerate(self.coeffs))
        if not coeffs:
            raise ScenarioError("polynomial.coeffs: expected at least one coefficient, got []")
        object.__setattr__(self, "coeffs", coeffs)
        object.__setattr__(self, "t_ref", _finite(self.t_ref, "polynomial.t_ref"))
        scale = _finite(self.scale, "polynomial.scale")
        if scale <= 0.0:
            raise ScenarioError(f"polynomial.scale: expected a number > 0, got {self.scale!r}")
        object.__setattr__(self, "scale", scale)

    def expr(self, t: cs.SX) -> cs.SX:
        """The term as an SX expression of ``t`` (Horner scheme)."""
        s = (t - self.t_ref) / self.scale if (self.t_ref != 0.0 or self.scale != 1.0) else t
        acc = cs.SX(self.coeffs[-1])
        for c in reversed(self.coeffs[:-1]):
            acc = acc * s + c
        return acc

    def eval(self, t: np.ndarray) -> np.ndarray:
        """The term at the times ``t`` (numpy, Horner scheme)."""
        s = (np.asarray(t, dtype=float) - self.t_ref) / self.scale
        acc = np.full(np.shape(s), self.coeffs[-1], dtype=float)
        for c in reversed(self.coeffs[:-1]):
            acc = acc * s + c
        return acc

    def derivative(self) -> Term:
        """The exact time derivative (a polynomial of one degree less)."""
        if len(self.coeffs) == 1:
            return Polynomial((0.0,), self.t_ref, self.scale)
        return Polynomial(tuple(i * c / self.scale for i, c in enumerate(self.coeffs) if i > 0), self.t_ref, self.scale)


Term = Constant | Sin | Cos | Exp | Polynomial

#: The closed vocabulary: data ``kind`` → term class.
TERM_KINDS: dict[str, type] = {
    "constant": Constant,
    "sin": Sin,
    "cos": Cos,
    "exp": Exp,
    "polynomial": Polynomial,
}

#: Per kind: (required keys, optional keys with defaults) of the data format.
_TERM_KEYS: dict[str, tuple[tuple[str, ...], dict[str, float]]] = {
    "constant": (("value",), {}),
    "sin": (("amplitude", "omega"), {"phase": 0.0}),
    "cos": (("amplitude", "omega"), {"phase": 0.0}),
    "exp": (("amplitude", "rate"), {"t_ref": 0.0}),
    "polynomial": (("coeffs",), {"t_ref": 0.0, "scale": 1.0}),
}


def _is_zero_term(term: Term) -> bool:
    if isinstance(term, Constant):
        return term.value == 0.0
    if isinstance(term, Polynomial):
        return all(c == 0.0 for c in term.coeffs)
    return term.amplitude == 0.0


# ---------------------------------------------------------------------------- segments
@dataclass(frozen=True)
class Segment:
    """A sum of terms on the half-open interval ``[t0, t1)``.

    Parameters
    ----------
    t0 : float
        Start (finite), s.
    t1 : float
        End, s (``> t0``; may be ``inf``).
    terms : tuple of Term
        The terms summed on the segment (empty: 0).

    Raises
    ------
    ScenarioError
        If ``t0`` is not finite, ``t1 <= t0`` or ``t1`` is NaN, or a term is not of the vocabulary.
    """

    t0: float
    t1: float
    terms: tuple[Term, ...] = ()

    def __post_init__(self) -> None:
        t0 = _finite(self.t0, "segment.t0")
        if isinstance(self.t1, bool) or not isinstance(self.t1, (int, float, np.floating, np.integer)):
            raise ScenarioError(f"segment.t1: expected a number, got {self.t1!r}")
        t1 = float(self.t1)
        if math.isnan(t1) or t1 == -math.inf:
            raise ScenarioError(f"segment.t1: expected a number > t0 or inf, got {self.t1!r}")
        if not t1 > t0:
            raise ScenarioError(f"segment [t0, t1) = [{t0}, {t1}): t1 must be > t0")
        terms = tuple(self.terms)
        if len(terms) > MAX_TERMS_PER_SEGMENT:
            raise ScenarioError(
                f"segment [{t0}, {t1}): {len(terms)} terms exceed the limit MAX_TERMS_PER_SEGMENT = "
                f"{MAX_TERMS_PER_SEGMENT} (sfjm_sym.core.limits)"
            )
        for i, term in enumerate(terms):
            if not isinstance(term, tuple(TERM_KINDS.values())):
                raise ScenarioError(f"segment.terms[{i}]: {term!r} is not a term; valid: {', '.join(TERM_KINDS)}")
        object.__setattr__(self, "t0", t0)
        object.__setattr__(self, "t1", t1)
        object.__setattr__(self, "terms", terms)

    def expr(self, t: cs.SX) -> cs.SX:
        """The sum of the terms as an SX expression (ignoring the interval)."""
        acc = cs.SX(0.0)
        for term in self.terms:
            if not _is_zero_term(term):
                acc = acc + term.expr(t)
        return acc

    def eval(self, t: np.ndarray) -> np.ndarray:
        """The sum of the terms at ``t`` (numpy, ignoring the interval)."""
        t = np.asarray(t, dtype=float)
        acc = np.zeros(t.shape)
        for term in self.terms:
            acc = acc + term.eval(t)
        return acc

    def derivative(self) -> Segment:
        """The segment of the term-wise exact derivatives (zero terms dropped)."""
        terms = tuple(d for d in (term.derivative() for term in self.terms) if not _is_zero_term(d))
        return Segment(self.t0, self.t1, terms)

    def derivative_n(self, n: int) -> Segment:
        """The n-th term-wise derivative (n >= 0)."""
        seg = self
        for _ in range(n):
            seg = seg.derivative()
        return seg

    def contains(self, t: np.ndarray) -> np.ndarray:
        """Boolean mask of ``t0 <= t < t1``."""
        t = np.asarray(t, dtype=float)
        return (t >= self.t0) & (t < self.t1)


# ---------------------------------------------------------------------------- signals
@dataclass(frozen=True)
class Signal:
    """A piecewise signal: sums of terms on non-overlapping ``[t0, t1)`` segments, 0 elsewhere.

    Parameters
    ----------
    segments : tuple of Segment
        In increasing time, non-overlapping (``segments[i].t1 <= segments[i+1].t0``);
        gaps are allowed and are 0.
    name : str, optional
        Label used in messages and plots (does not take part in equality).

    Raises
    ------
    ScenarioError
        If the segments are out of order or overlap.

    Examples
    --------
    >>> s = Signal((Segment(0.0, 2.0, (Sin(1.0, 1.0),)), Segment(2.0, math.inf, (Constant(3.0),))))
    >>> float(s.eval(1.0)), float(s.eval(5.0)), float(s.eval(-1.0))
    (0.8414709848078965, 3.0, 0.0)
    >>> s.breakpoints()
    (0.0, 2.0)
    """

    segments: tuple[Segment, ...] = ()
    name: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        segs = tuple(self.segments)
        if len(segs) > MAX_SEGMENTS_PER_SIGNAL:
            raise ScenarioError(
                f"signal {self.name or '?'}: {len(segs)} segments exceed the limit MAX_SEGMENTS_PER_SIGNAL = "
                f"{MAX_SEGMENTS_PER_SIGNAL} (sfjm_sym.core.limits)"
            )
        for i, seg in enumerate(segs):
            if not isinstance(seg, Segment):
                raise ScenarioError(f"signal {self.name or '?'}: segments[{i}] is not a Segment: {seg!r}")
        for i in range(1, len(segs)):
            if segs[i].t0 < segs[i - 1].t1:
                raise ScenarioError(
                    f"signal {self.name or '?'}: segments[{i}] = [{segs[i].t0}, {segs[i].t1}) overlaps "
                    f"or precedes segments[{i - 1}] = [{segs[i - 1].t0}, {segs[i - 1].t1}); segments must be "
                    "in increasing time with t0 >= the previous t1"
                )
        object.__setattr__(self, "segments", segs)

    # -------------------------------------------------------------- constructors
    @classmethod
    def constant(cls, value: float, t0: float = 0.0, t1: float = math.inf, name: str = "") -> Signal:
        """``value`` on ``[t0, t1)`` (default ``[0, inf)``), 0 elsewhere."""
        return cls((Segment(t0, t1, (Constant(value),)),), name)

    @classmethod
    def zero(cls, name: str = "") -> Signal:
        """The zero signal (no segments)."""
        return cls((), name)

    def named(self, name: str) -> Signal:
        """A copy with another name."""
        return Signal(self.segments, name)

    # -------------------------------------------------------------- queries
    @property
    def is_zero(self) -> bool:
        """True if every segment is an empty or all-zero sum."""
        return all(all(_is_zero_term(term) for term in seg.terms) for seg in self.segments)

    def breakpoints(self) -> tuple[float, ...]:
        """Sorted distinct finite segment boundaries (every ``t0`` and finite ``t1``).

        A simulation integrates with breakpoints at these times; the signal may be
        continuous at some of them (see :meth:`jumps`).
        """
        pts = set()
        for seg in self.segments:
            pts.add(seg.t0)
            if math.isfinite(seg.t1):
                pts.add(seg.t1)
        return tuple(sorted(pts))

    def segment_at(self, t: float) -> Segment | None:
        """The segment containing ``t`` (``None`` outside all segments)."""
        for seg in self.segments:
            if seg.t0 <= t < seg.t1:
                return seg
        return None

    # -------------------------------------------------------------- evaluation
    def expr(self, t: cs.SX, *, gate: cs.SX | None = None, boundary: Callable[[float], Any] | None = None) -> cs.SX:
        """The signal as a CasADi SX expression of the scalar ``t``.

        Each segment contributes ``if_else(t0 <= t < t1, sum_of_terms, 0)`` (generated C:
        ``(c ? x : 0)``).  Outside all segments the expression is 0.

        Parameters
        ----------
        gate : SX, optional
            Time at which the segment is selected (default ``t``); an FMU holds it at the last
            time event so that an integrator sees one segment between events.
        boundary : callable, optional
            Maps each finite segment boundary to the expression used in the selection (default:
            the number itself); an FMU maps them to its switch-time parameters.
        """
        g = t if gate is None else gate
        b = (lambda v: v) if boundary is None else boundary
        acc = cs.SX(0.0)
        for seg in self.segments:
            body = seg.expr(t)
            if body.is_zero():
                continue
            cond = g >= b(seg.t0)
            if math.isfinite(seg.t1):
                cond = cs.logic_and(cond, g < b(seg.t1))
            acc = acc + cs.if_else(cond, body, 0.0)
        return acc

    def eval(self, t: ArrayLike) -> np.ndarray:
        """The signal at the times ``t`` (numpy; same shape as ``t``; 0 outside all segments)."""
        t = np.asarray(t, dtype=float)
        out = np.zeros(t.shape)
        for seg in self.segments:
            mask = seg.contains(t)
            if np.any(mask):
                out[mask] = seg.eval(t[mask])
        return out

    def derivative(self, n: int = 1) -> Signal:
        """The exact n-th time derivative, by term rules, as a :class:`Signal` (same segments).

        Inside each segment this is the classical derivative; jumps at the switches
        are not represented as impulses.
        """
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise ScenarioError(f"derivative order must be an integer >= 0, got {n!r}")
        sig = self
        for _ in range(n):
            sig = Signal(tuple(seg.derivative() for seg in sig.segments), sig.name)
        return Signal(sig.segments, f"d{n}({self.name})" if n and self.name else self.name)

    def derivative_expr(self, t: cs.SX, n: int = 1) -> cs.SX:
        """The n-th time derivative as an SX expression of ``t`` (term rules, exact)."""
        return self.derivative(n).expr(t)

    def jet_expr(self, t: cs.SX, order: int) -> cs.SX:
        """``[s, ṡ, ..., s^(order)]`` as an (order+1)-vector SX of ``t``."""
        return cs.vertcat(*(self.derivative(k).expr(t) for k in range(order + 1)))

    def jumps(self, order: int = 0) -> dict[float, float]:
        """Jump ``s^(order)(t⁺) − s^(order)(t⁻)`` at every breakpoint (0 outside segments)."""
        d = self.derivative(order)
        out: dict[float, float] = {}
        for tb in self.breakpoints():
            right = d.segment_at(tb)
            r = float(right.eval(np.array([tb]))[0]) if right is not None else 0.0
            left_seg = None
            for seg in d.segments:
                if seg.t0 < tb <= seg.t1:
                    left_seg = seg
            lv = float(left_seg.eval(np.array([tb]))[0]) if left_seg is not None else 0.0
            out[tb] = r - lv
        return out

    def function(self, name: str | None = None) -> cs.Function:
        """``name(t) -> value`` as a CasADi Function of the scalar t."""
        t = cs.SX.sym("t")
        return cs.Function(name or (self.name or "signal"), [t], [self.expr(t)], ["t"], ["value"])


#: The zero signal.
ZERO = Signal.zero()


# ---------------------------------------------------------------------------- blends
def hermite_blend(t0: float, t1: float, left: Sequence[float], right: Sequence[float]) -> Polynomial:
    """The polynomial of degree 2n+1 on ``[t0, t1]`` with given derivatives 0..n at both ends.

    Parameters
    ----------
    t0, t1 : float
        Finite interval, ``t1 > t0``.
    left, right : sequence of float, length n+1
        ``[f(t0), f'(t0), ..., f^(n)(t0)]`` and the same at ``t1``.

    Returns
    -------
    Polynomial
        In the local variable ``s = (t − t0)/(t1 − t0)`` (``t_ref = t0``, ``scale = t1 − t0``).

    Notes
    -----
    Solves the (2n+2)×(2n+2) confluent Vandermonde system of two-point Hermite
    interpolation exactly in floating point (it is well conditioned on s ∈ [0, 1]
    for the orders used here, n ≤ 8).
    """
    n = len(left) - 1
    if len(right) != n + 1 or n < 0:
        raise ScenarioError("hermite_blend: left and right need the same number (>= 1) of derivatives")
    h = float(t1) - float(t0)
    if not (math.isfinite(h) and h > 0):
        raise ScenarioError(f"hermite_blend: need a finite interval with t1 > t0, got [{t0}, {t1})")
    deg = 2 * n + 1
    rows, rhs = [], []
    for s_end, vals in ((0.0, left), (1.0, right)):
        for k in range(n + 1):
            row = np.zeros(deg + 1)
            for i in range(k, deg + 1):
                row[i] = math.perm(i, k) * (s_end ** (i - k) if i > k else 1.0)
            rows.append(row)
            rhs.append(float(vals[k]) * h**k)
    coeffs = np.linalg.solve(np.array(rows), np.array(rhs))
    return Polynomial(tuple(float(c) for c in coeffs), float(t0), h)


# ---------------------------------------------------------------------------- data
def _where(source: str, key: str) -> str:
    return f"{source}: {key}" if source else key


def _number(value: Any, source: str, key: str, *, allow_inf: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{_where(source, key)}: expected a number, got {type(value).__name__} {value!r}")
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)):
        valid = "a finite number or inf" if allow_inf else "a finite number"
        raise ScenarioError(f"{_where(source, key)}: expected {valid}, got {value!r}")
    return v


def _term_from_data(data: Any, source: str, key: str) -> Term:
    if not isinstance(data, Mapping):
        raise ScenarioError(
            f"{_where(source, key)}: expected a table {{kind = ..., ...}}, got {type(data).__name__} {data!r}"
        )
    if "kind" not in data:
        raise ScenarioError(f"{_where(source, key + '.kind')}: missing; valid kinds: {', '.join(TERM_KINDS)}")
    kind = data["kind"]
    if not isinstance(kind, str) or kind not in TERM_KINDS:
        raise ScenarioError(
            f"{_where(source, key + '.kind')}: unknown term kind {kind!r}; valid kinds: {', '.join(TERM_KINDS)}"
        )
    required, optional = _TERM_KEYS[kind]
    valid_keys = ("kind",) + required + tuple(optional)
    for k in data:
        if k not in valid_keys:
            raise ScenarioError(
                f"{_where(source, key + '.' + str(k))}: unknown key for a {kind!r} term; valid keys: "
                f"{', '.join(valid_keys)}"
            )
    for k in required:
        if k not in data:
            raise ScenarioError(
                f"{_where(source, key + '.' + k)}: missing (a {kind!r} term needs {', '.join(required)})"
            )
    args: dict[str, Any] = {}
    for k in required + tuple(optional):
        if k not in data:
            continue
        v = data[k]
        if k == "coeffs":
            if not isinstance(v, list) or not v:
                raise ScenarioError(
                    f"{_where(source, key + '.coeffs')}: expected a non-empty list of numbers, got {v!r}"
                )
            args[k] = tuple(_number(c, source, f"{key}.coeffs[{i}]") for i, c in enumerate(v))
        else:
            args[k] = _number(v, source, f"{key}.{k}")
    if kind == "polynomial" and "scale" in args and args["scale"] <= 0.0:
        raise ScenarioError(f"{_where(source, key + '.scale')}: expected a number > 0, got {args['scale']!r}")
    return TERM_KINDS[kind](**args)


_SEGMENT_KEYS = ("t0", "t1", "terms", "blend")


def signal_from_data(data: Any, source: str = "", key: str = "signal", name: str | None = None) -> Signal:
    """Build a :class:`Signal` from parsed data (a list of segment tables).

    Parameters
    ----------
    data : list of mapping
        Each segment: ``{t0 = ..., t1 = ..., terms = [{kind = ..., ...}, ...]}`` or
        ``{t0 = ..., t1 = ..., blend = n}``.  ``t1`` may be ``inf``; ``terms = []`` is 0.
        A bare number ``c`` is accepted as shorthand for the constant ``c`` for all t >= 0.
    source : str
        File name (or ``"<dict>"``) for messages.
    key : str
        Key path of ``data`` for messages (e.g. ``signals.d_m``).
    name : str, optional
        Name of the signal (default: the last component of ``key``).

    Raises
    ------
    ScenarioError
        Naming ``source``, the key (``signals.d_m[1].terms[0].kind``) and what is valid.
    """
    sig_name = name if name is not None else key.rsplit(".", 1)[-1]
    if isinstance(data, (int, float)) and not isinstance(data, bool):
        value = _number(data, source, key)
        return Signal((Segment(0.0, math.inf, (Constant(value),)),), sig_name)
    if not isinstance(data, list):
        raise ScenarioError(
            f"{_where(source, key)}: expected a list of segments [{{t0 = ..., t1 = ..., terms = [...]}}, ...] "
            f"or a number, got {type(data).__name__} {data!r}"
        )
    raw: list[tuple[float, float, tuple[Term, ...] | None, int | None]] = []
    for i, seg in enumerate(data):
        skey = f"{key}[{i}]"
        if not isinstance(seg, Mapping):
            raise ScenarioError(
                f"{_where(source, skey)}: expected a table {{t0 = ..., t1 = ..., terms = [...]}}, "
                f"got {type(seg).__name__} {seg!r}"
            )
        for k in seg:
            if k not in _SEGMENT_KEYS:
                raise ScenarioError(
                    f"{_where(source, skey + '.' + str(k))}: unknown key; valid keys: t0, t1, and terms or blend"
                )
        for k in ("t0", "t1"):
            if k not in seg:
                raise ScenarioError(f"{_where(source, skey + '.' + k)}: missing (each segment needs t0 and t1)")
        t0 = _number(seg["t0"], source, f"{skey}.t0")
        t1 = _number(seg["t1"], source, f"{skey}.t1", allow_inf=True)
        if not t1 > t0:
            raise ScenarioError(f"{_where(source, skey + '.t1')}: t1 = {t1} must be > t0 = {t0}")
        if raw and t0 < raw[-1][1]:
            raise ScenarioError(
                f"{_where(source, skey + '.t0')}: segment [{t0}, {t1}) overlaps or precedes the previous "
                f"segment [{raw[-1][0]}, {raw[-1][1]}); segments must be in increasing time with t0 >= the "
                "previous t1"
            )
        has_terms, has_blend = "terms" in seg, "blend" in seg
        if has_terms == has_blend:
            raise ScenarioError(
                f"{_where(source, skey)}: give exactly one of 'terms' (a list of terms) or 'blend' "
                "(an integer smoothness order)"
            )
        if has_terms:
            terms = seg["terms"]
            if not isinstance(terms, list):
                raise ScenarioError(
                    f"{_where(source, skey + '.terms')}: expected a list of terms, got {type(terms).__name__} {terms!r}"
                )
            raw.append(
                (t0, t1, tuple(_term_from_data(tm, source, f"{skey}.terms[{j}]") for j, tm in enumerate(terms)), None)
            )
        else:
            order = seg["blend"]
            if isinstance(order, bool) or not isinstance(order, int) or not 0 <= order <= 8:
                raise ScenarioError(
                    f"{_where(source, skey + '.blend')}: expected an integer 0..8 (number of continuous "
                    f"derivatives), got {order!r}"
                )
            if not math.isfinite(t1):
                raise ScenarioError(f"{_where(source, skey + '.t1')}: a blend segment needs a finite t1")
            raw.append((t0, t1, None, order))
    segments: list[Segment] = []
    for i, (t0, t1, terms, order) in enumerate(raw):
        if terms is not None:
            segments.append(Segment(t0, t1, terms))
            continue
        assert order is not None
        neighbours = []
        for j, at in ((i - 1, t0), (i + 1, t1)):
            if 0 <= j < len(raw) and (raw[j][1] == t0 if j < i else raw[j][0] == t1):
                if raw[j][2] is None:
                    raise ScenarioError(
                        f"{_where(source, f'{key}[{i}].blend')}: the neighbouring segment {key}[{j}] is a blend "
                        "too; a blend must join segments with terms (or the zero signal)"
                    )
                neighbour = Segment(raw[j][0], raw[j][1], tuple(raw[j][2] or ()))
            else:
                neighbour = Segment(at - 1.0, at + 1.0, ())  # the signal is 0 there
            neighbours.append([float(neighbour.derivative_n(k).eval(np.array([at]))[0]) for k in range(order + 1)])
        segments.append(Segment(t0, t1, (hermite_blend(t0, t1, neighbours[0], neighbours[1]),)))
    return Signal(tuple(segments), sig_name)
