"""Simulation scenarios as data: faults, disturbances, uncertainties, references, x0, horizon.

A :class:`Scenario` is a frozen description of one simulation run of Sec. IV:

* the eight exogenous signals of eq (2)/(3) in :data:`sfjm_sym.model.plant.EXO_NAMES` order
  ``w = [u_f, d_m, d_l, u_s, d_s, Δk, ΔJ_m, ΔJ_l]`` (each a piecewise
  :class:`~sfjm_sym.scenarios.signals.Signal`, default 0);
* the references ``x_r = [θ_mr, θ_lr, w_mr, w_lr]`` (state order), either given
  explicitly (:class:`ExplicitReferences`) or derived from a smooth link reference
  by the link's inverse dynamics (:class:`InverseDynamicsReferences`, E17), which
  depends on the plant parameters a41, c_g;
* the initial state ``x0`` and the horizon ``t_end``.

Scenarios are read from TOML (``tomllib``; files are data, never evaluated as
Python) or from a dict with the same layout; the built-ins live in
``sfjm_sym/scenarios/*.toml`` and load by name (:func:`load_scenario`,
:func:`list_scenarios`).  Every malformed input raises :class:`ScenarioError`
naming the file, the key and what would be valid.  See ``docs/scenarios.md``.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

import casadi as cs
import numpy as np

from sfjm_sym.core.limits import MAX_T_END
from sfjm_sym.model.params import PARAM_NAMES, Params
from sfjm_sym.model.plant import EXO_NAMES
from sfjm_sym.scenarios.sensing import Actuator, Measurement, actuator_from_data, measurement_from_data
from sfjm_sym.scenarios.signals import (
    ZERO,
    Constant,
    Cos,
    Exp,
    Polynomial,
    ScenarioError,
    Signal,
    Sin,
    signal_from_data,
)

__all__ = [
    "REFERENCE_NAMES",
    "ExplicitReferences",
    "InverseDynamicsReferences",
    "References",
    "Scenario",
    "ScenarioError",
    "ScenarioInfo",
    "builtin_names",
    "list_scenarios",
    "load_scenario",
    "scenario_from_dict",
]

#: Order of the reference vector (the state order of :data:`sfjm_sym.model.plant.STATE_NAMES`).
REFERENCE_NAMES: tuple[str, ...] = ("theta_mr", "theta_lr", "w_mr", "w_lr")

_TOP_KEYS = ("name", "description", "t_end", "x0", "signals", "references", "measurement", "actuator")
_REFERENCE_KINDS = ("explicit", "inverse-dynamics")

ParamsLike = Params | cs.SX | Sequence[float] | np.ndarray | None


def _link_params(params: ParamsLike, who: str) -> tuple[Any, Any]:
    """(a41, c_g) from a :class:`Params`, a symbolic/numeric p vector (PARAM_NAMES order)."""
    ia, ic = PARAM_NAMES.index("a41"), PARAM_NAMES.index("c_g")
    if params is None:
        raise ScenarioError(
            f"{who}: the references come from the link's inverse dynamics and need the plant "
            "parameters (a41, c_g): pass a Params or the parameter vector p"
        )
    if isinstance(params, Params):
        return params.a41, params.c_g
    if isinstance(params, cs.SX):
        if params.numel() != len(PARAM_NAMES):
            raise ScenarioError(f"{who}: p must have {len(PARAM_NAMES)} entries {PARAM_NAMES}, got {params.shape}")
        return params[ia], params[ic]
    arr = np.asarray(cs.DM(params).full() if isinstance(params, cs.DM) else params, dtype=float).ravel()
    if arr.size != len(PARAM_NAMES):
        raise ScenarioError(f"{who}: p must have {len(PARAM_NAMES)} entries {PARAM_NAMES}, got {arr.size}")
    return float(arr[ia]), float(arr[ic])


# ---------------------------------------------------------------------------- references
@dataclass(frozen=True)
class ExplicitReferences:
    """Four independently given references (as in the paper's printed cases).

    Parameters
    ----------
    theta_mr, theta_lr, w_mr, w_lr : Signal
        Motor / link angle and velocity references.  Nothing forces ``w_mr = θ̇_mr``
        (the printed Case 1 violates it, E18); :meth:`expr` differentiates each
        signal separately.
    """

    theta_mr: Signal = ZERO
    theta_lr: Signal = ZERO
    w_mr: Signal = ZERO
    w_lr: Signal = ZERO

    kind = "explicit"
    needs_params = False

    def signals(self) -> dict[str, Signal]:
        """The four signals by name (:data:`REFERENCE_NAMES` order)."""
        return {n: getattr(self, n) for n in REFERENCE_NAMES}

    def breakpoints(self) -> tuple[float, ...]:
        """Union of the signals' switch times."""
        return tuple(sorted({b for s in self.signals().values() for b in s.breakpoints()}))

    def expr(self, t: cs.SX, params: ParamsLike = None, order: int = 3) -> tuple[cs.SX, ...]:
        """``(x_r, ẋ_r, ..., x_r^(order))``, each a 4×1 SX of ``t`` (params unused)."""
        sigs = self.signals()
        return tuple(cs.vertcat(*(sigs[n].derivative(k).expr(t) for n in REFERENCE_NAMES)) for k in range(order + 1))

    def to_data(self) -> dict[str, Any]:
        """The ``[references]`` table (inverse of the parser)."""
        out: dict[str, Any] = {"kind": self.kind}
        out.update({n: _signal_to_data(s) for n, s in self.signals().items()})
        return out


@dataclass(frozen=True)
class InverseDynamicsReferences:
    """References from a smooth link reference θ_lr by the link's inverse dynamics (E17).

    With the link equation of eq (2) at nominal parameters and zero disturbance,
    ``θ̈_l = −a41 (θ_l − θ_m) − c_g sin θ_l``, the motor angle that makes the link
    follow θ_lr exactly is ::

        θ_mr = θ_lr + (θ̈_lr + c_g sin θ_lr) / a41,   w_lr = θ̇_lr,   w_mr = θ̇_mr,

    so both angle references are reachable by the single input.  θ_lr needs
    continuous derivatives up to order 2 + 1 + (order of the reference derivatives
    used) for x_r and its derivatives to be continuous; the built-in
    ``case2-consistent`` uses a C⁶ blend.

    Parameters
    ----------
    theta_lr : Signal
        The link angle reference.
    """

    theta_lr: Signal = ZERO

    kind = "inverse-dynamics"
    needs_params = True

    def breakpoints(self) -> tuple[float, ...]:
        """The switch times of θ_lr."""
        return self.theta_lr.breakpoints()

    def expr(self, t: cs.SX, params: ParamsLike = None, order: int = 3) -> tuple[cs.SX, ...]:
        """``(x_r, ẋ_r, ..., x_r^(order))``, each a 4×1 SX of ``t`` (and of ``p`` if symbolic).

        The time derivatives of θ_mr are exact: the total derivative of
        ``θ_mr(q0, q2) = q0 + (q2 + c_g sin q0)/a41`` along the jet ``q_k = θ_lr^(k)``
        (``casadi.jacobian`` times the shifted jet), with the jet from term rules.
        """
        a41, c_g = _link_params(params, "inverse-dynamics references")
        K = order + 3  # w_mr^(order) = θ_mr^(order+1) needs θ_lr^(order+3)
        q = cs.SX.sym("q", K + 1)
        g = [q[0] + (q[2] + c_g * cs.sin(q[0])) / a41]
        for _ in range(order + 1):
            g.append(cs.jtimes(g[-1], q[:K], q[1 : K + 1]))
        jet = self.theta_lr.jet_expr(t, K)
        theta_mr = cs.substitute(cs.vertcat(*g), q, jet)
        return tuple(cs.vertcat(theta_mr[k], jet[k], theta_mr[k + 1], jet[k + 1]) for k in range(order + 1))

    def to_data(self) -> dict[str, Any]:
        """The ``[references]`` table (inverse of the parser)."""
        return {"kind": self.kind, "theta_lr": _signal_to_data(self.theta_lr)}


References = ExplicitReferences | InverseDynamicsReferences


# ---------------------------------------------------------------------------- scenario
@dataclass(frozen=True)
class Scenario:
    """One simulation scenario (see module docstring and ``docs/scenarios.md``).

    Parameters
    ----------
    name : str
        Identifier (the file stem for the built-ins).
    description : str
        Free text; the first line is the summary shown by ``sfjm scenarios``.
        Deviations from the paper cite their erratum id (E5, E17, E18, E19).
    t_end : float
        Horizon, s (> 0); the run is on ``[0, t_end]``.
    x0 : tuple of 4 float
        Initial state ``[θ_m, θ_l, w_m, w_l]``.
    u_f, d_m, d_l, u_s, d_s, dk, dJ_m, dJ_l : Signal
        Exogenous signals of eq (2)/(3) (default 0); ``dk`` is Δk (N·m/rad),
        ``dJ_m``, ``dJ_l`` are ΔJ_m, ΔJ_l (kg·m²).
    references : ExplicitReferences or InverseDynamicsReferences
        The references x_r = [θ_mr, θ_lr, w_mr, w_lr].
    measurement : Measurement
        The sensor chain (noise, quantization, velocity by differences, delay); default ideal.
    actuator : Actuator
        The motor driver's voltage limit; default unlimited.
    source : str
        File the scenario came from (messages only; not compared).

    Raises
    ------
    ScenarioError
        If a field has the wrong type or value.
    """

    name: str
    description: str = ""
    t_end: float = 20.0
    x0: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    u_f: Signal = ZERO
    d_m: Signal = ZERO
    d_l: Signal = ZERO
    u_s: Signal = ZERO
    d_s: Signal = ZERO
    dk: Signal = ZERO
    dJ_m: Signal = ZERO
    dJ_l: Signal = ZERO
    references: References = field(default_factory=ExplicitReferences)
    measurement: Measurement = field(default_factory=Measurement)
    actuator: Actuator = field(default_factory=Actuator)
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        who = self.source or f"scenario {self.name!r}"
        if not isinstance(self.name, str) or not self.name:
            raise ScenarioError(f"{who}: name: expected a non-empty string, got {self.name!r}")
        if not isinstance(self.description, str):
            raise ScenarioError(f"{who}: description: expected a string, got {self.description!r}")
        if (
            isinstance(self.t_end, bool)
            or not isinstance(self.t_end, (int, float))
            or not (math.isfinite(self.t_end) and self.t_end > 0)
        ):
            raise ScenarioError(f"{who}: t_end: expected a finite number > 0, got {self.t_end!r}")
        if self.t_end > MAX_T_END:
            raise ScenarioError(
                f"{who}: t_end = {self.t_end!r} s exceeds the limit MAX_T_END = {MAX_T_END:g} s "
                "(sfjm_sym.core.limits; split a longer study into runs)"
            )
        object.__setattr__(self, "t_end", float(self.t_end))
        x0 = tuple(self.x0) if isinstance(self.x0, (list, tuple, np.ndarray)) else None
        if (
            x0 is None
            or len(x0) != 4
            or not all(
                not isinstance(v, bool) and isinstance(v, (int, float, np.floating)) and math.isfinite(v) for v in x0
            )
        ):
            raise ScenarioError(f"{who}: x0: expected 4 finite numbers [theta_m, theta_l, w_m, w_l], got {self.x0!r}")
        object.__setattr__(self, "x0", tuple(float(v) for v in x0))
        for n in EXO_NAMES:
            if not isinstance(getattr(self, n), Signal):
                raise ScenarioError(f"{who}: signals.{n}: expected a Signal, got {getattr(self, n)!r}")
            object.__setattr__(self, n, getattr(self, n).named(n))
        if not isinstance(self.measurement, Measurement):
            raise ScenarioError(f"{who}: measurement: expected a Measurement, got {self.measurement!r}")
        if not isinstance(self.actuator, Actuator):
            raise ScenarioError(f"{who}: actuator: expected an Actuator, got {self.actuator!r}")
        if self.actuator.faults and self.measurement.ideal and not self.actuator.limited:
            raise ScenarioError(
                f"{who}: actuator.faults act in the sampled loop only: give actuator.u_max (inf is no limit, "
                "but then add a [measurement] chain) or a [measurement] table"
            )
        if not isinstance(self.references, (ExplicitReferences, InverseDynamicsReferences)):
            raise ScenarioError(
                f"{who}: references: expected ExplicitReferences or InverseDynamicsReferences, got {self.references!r}"
            )

    # -------------------------------------------------------------- queries
    @property
    def summary(self) -> str:
        """First non-empty line of the description."""
        for line in self.description.splitlines():
            if line.strip():
                return line.strip()
        return ""

    @property
    def needs_params(self) -> bool:
        """True if the references depend on the plant parameters (inverse dynamics)."""
        return self.references.needs_params

    def exo_signals(self) -> dict[str, Signal]:
        """The eight exogenous signals in :data:`EXO_NAMES` order."""
        return {n: getattr(self, n) for n in EXO_NAMES}

    def breakpoints(self, include_ends: bool = False) -> tuple[float, ...]:
        """Sorted switch times of all signals and references strictly inside ``(0, t_end)``.

        With ``include_ends`` the result starts with 0 and ends with ``t_end``, ready
        to be the integration intervals of a variable-step reference simulation.
        """
        pts = {b for s in self.exo_signals().values() for b in s.breakpoints()}
        pts |= set(self.references.breakpoints())
        inner = sorted(b for b in pts if 0.0 < b < self.t_end)
        return tuple([0.0, *inner, self.t_end]) if include_ends else tuple(inner)

    # -------------------------------------------------------------- exogenous w(t)
    def exo_expr(self, t: cs.SX) -> cs.SX:
        """``w(t)`` as an 8×1 SX in :data:`EXO_NAMES` order."""
        return cs.vertcat(*(s.expr(t) for s in self.exo_signals().values()))

    def exo_derivative_expr(self, t: cs.SX, n: int = 1) -> cs.SX:
        """``w^(n)(t)`` (pointwise, term rules) as an 8×1 SX."""
        return cs.vertcat(*(s.derivative(n).expr(t) for s in self.exo_signals().values()))

    def exo_values(self, t: Any) -> np.ndarray:
        """``w`` at the times ``t`` (numpy evaluator), shape ``(len(t), 8)``."""
        tt = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        return np.stack([s.eval(tt) for s in self.exo_signals().values()], axis=1)

    def exo_function(self) -> cs.Function:
        """``<name>_exo(t) -> w`` (8×1), a CasADi Function (code-generatable)."""
        t = cs.SX.sym("t")
        return cs.Function(_cname(self.name) + "_exo", [t], [self.exo_expr(t)], ["t"], ["w"])

    # -------------------------------------------------------------- references
    def reference_expr(self, t: cs.SX, params: ParamsLike = None, order: int = 3) -> tuple[cs.SX, ...]:
        """``(x_r, ẋ_r, ẍ_r, x_r⁽³⁾)`` (for ``order = 3``), each a 4×1 SX of ``t``.

        Parameters
        ----------
        t : casadi.SX
            Symbolic (or numeric) scalar time.
        params : Params or casadi.SX or sequence of float, optional
            Plant parameters, or the parameter vector p (PARAM_NAMES order, may be
            symbolic); required if :attr:`needs_params`.
        order : int
            Highest time derivative returned.

        Returns
        -------
        tuple of casadi.SX
            ``order + 1`` vectors ``[θ_mr, θ_lr, w_mr, w_lr]^(k)``, k = 0..order.
        """
        if isinstance(order, bool) or not isinstance(order, int) or order < 0:
            raise ScenarioError(f"reference order must be an integer >= 0, got {order!r}")
        return self.references.expr(t, params, order)

    def reference_function(self, order: int = 3) -> cs.Function:
        """``<name>_ref(t, p) -> (r0, r1, ..., r_order)``, p the 8-vector of PARAM_NAMES."""
        t = cs.SX.sym("t")
        p = cs.SX.sym("p", len(PARAM_NAMES))
        outs = self.reference_expr(t, p, order)
        return cs.Function(
            _cname(self.name) + "_ref", [t, p], list(outs), ["t", "p"], [f"r{k}" for k in range(order + 1)]
        )

    def reference_values(self, t: Any, params: ParamsLike = None, order: int = 3) -> np.ndarray:
        """References and derivatives at the times ``t``, shape ``(order + 1, len(t), 4)``."""
        tt = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        if self.needs_params:
            a41, c_g = _link_params(params, f"scenario {self.name!r}")
        else:
            a41, c_g = 1.0, 0.0
        pv = np.zeros(len(PARAM_NAMES))
        pv[PARAM_NAMES.index("a41")] = a41
        pv[PARAM_NAMES.index("c_g")] = c_g
        fun = self.reference_function(order).map(tt.size)
        res = fun(tt.reshape(1, -1), np.tile(pv.reshape(-1, 1), (1, tt.size)))
        res = res if isinstance(res, (list, tuple)) else [res]
        return np.stack([np.array(r.full()).T for r in res], axis=0)

    # -------------------------------------------------------------- data
    def to_dict(self) -> dict[str, Any]:
        """The scenario in the data layout of the TOML files (blends appear as polynomials)."""
        return {
            "name": self.name,
            "description": self.description,
            "t_end": self.t_end,
            "x0": list(self.x0),
            "signals": {n: _signal_to_data(s) for n, s in self.exo_signals().items() if s.segments},
            "references": self.references.to_data(),
            **({"measurement": self.measurement.to_dict()} if self.measurement != Measurement() else {}),
            **({"actuator": self.actuator.to_dict()} if not self.actuator.ideal else {}),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<dict>") -> Scenario:
        """Same as :func:`scenario_from_dict`."""
        return scenario_from_dict(data, source)


def _cname(name: str) -> str:
    out = "".join(c if c.isalnum() else "_" for c in name)
    return out if out and out[0].isalpha() else "s_" + out


def _term_to_data(term: Any) -> dict[str, Any]:
    if isinstance(term, Constant):
        return {"kind": "constant", "value": term.value}
    if isinstance(term, (Sin, Cos)):
        return {"kind": term.kind, "amplitude": term.amplitude, "omega": term.omega, "phase": term.phase}
    if isinstance(term, Exp):
        return {"kind": "exp", "amplitude": term.amplitude, "rate": term.rate, "t_ref": term.t_ref}
    if isinstance(term, Polynomial):
        return {"kind": "polynomial", "coeffs": list(term.coeffs), "t_ref": term.t_ref, "scale": term.scale}
    raise ScenarioError(f"not a term: {term!r}")  # pragma: no cover - Segment validates terms


def _signal_to_data(sig: Signal) -> list[dict[str, Any]]:
    return [{"t0": seg.t0, "t1": seg.t1, "terms": [_term_to_data(tm) for tm in seg.terms]} for seg in sig.segments]


# ---------------------------------------------------------------------------- parsing
def _w(source: str, key: str) -> str:
    return f"{source}: {key}"


def scenario_from_dict(data: Mapping[str, Any], source: str = "<dict>") -> Scenario:
    """Build a :class:`Scenario` from parsed data (the layout of the TOML files).

    Parameters
    ----------
    data : mapping
        Keys ``name`` (str), ``description`` (str, optional), ``t_end`` (number > 0),
        ``x0`` (4 numbers, default zeros), ``signals`` (table of segment lists for
        any of u_f, d_m, d_l, u_s, d_s, dk, dJ_m, dJ_l; missing ones are 0),
        ``references`` (table: ``kind = "explicit"`` with theta_mr, theta_lr, w_mr,
        w_lr, or ``kind = "inverse-dynamics"`` with theta_lr).
    source : str
        Name of the file for messages.

    Raises
    ------
    ScenarioError
        Naming ``source``, the key and what would be valid.
    """
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{source}: expected a table of scenario keys, got {type(data).__name__}")
    for k in data:
        if k not in _TOP_KEYS:
            raise ScenarioError(f"{_w(source, str(k))}: unknown key; valid keys: {', '.join(_TOP_KEYS)}")
    for k in ("name", "t_end", "references"):
        if k not in data:
            raise ScenarioError(f"{_w(source, k)}: missing (a scenario needs name, t_end and references)")
    name = data["name"]
    if not isinstance(name, str) or not name.strip():
        raise ScenarioError(f"{_w(source, 'name')}: expected a non-empty string, got {name!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ScenarioError(f"{_w(source, 'description')}: expected a string, got {type(description).__name__}")
    t_end = data["t_end"]
    if isinstance(t_end, bool) or not isinstance(t_end, (int, float)) or not (math.isfinite(t_end) and t_end > 0):
        raise ScenarioError(f"{_w(source, 't_end')}: expected a finite number > 0, got {t_end!r}")
    if t_end > MAX_T_END:
        raise ScenarioError(
            f"{_w(source, 't_end')}: {t_end!r} s exceeds the limit MAX_T_END = {MAX_T_END:g} s (sfjm_sym.core.limits)"
        )
    x0 = data.get("x0", [0.0, 0.0, 0.0, 0.0])
    if not isinstance(x0, list) or len(x0) != 4:
        raise ScenarioError(
            f"{_w(source, 'x0')}: expected a list of 4 finite numbers [theta_m, theta_l, w_m, w_l], got {x0!r}"
        )
    for i, v in enumerate(x0):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ScenarioError(f"{_w(source, f'x0[{i}]')}: expected a finite number, got {v!r}")
    sigs_data = data.get("signals", {})
    if not isinstance(sigs_data, Mapping):
        raise ScenarioError(
            f"{_w(source, 'signals')}: expected a table with keys among {', '.join(EXO_NAMES)}, "
            f"got {type(sigs_data).__name__}"
        )
    signals: dict[str, Any] = {}
    for k, v in sigs_data.items():
        if k not in EXO_NAMES:
            raise ScenarioError(
                f"{_w(source, f'signals.{k}')}: unknown signal; valid: {', '.join(EXO_NAMES)} "
                "(u_f is the actuator fault f_a, u_s the sensor fault f_s, dk is Δk)"
            )
        signals[k] = signal_from_data(v, source, f"signals.{k}", name=k)
    references = _references_from_data(data["references"], source)
    sensing: dict[str, Any] = {}
    if "measurement" in data:
        sensing["measurement"] = measurement_from_data(data["measurement"], source)
    if "actuator" in data:
        sensing["actuator"] = actuator_from_data(data["actuator"], source)
    return Scenario(
        name=name,
        description=description,
        t_end=float(t_end),
        x0=tuple(float(v) for v in x0),  # type: ignore[arg-type]
        references=references,
        source=source,
        **sensing,
        **signals,
    )


def _references_from_data(data: Any, source: str) -> References:
    if not isinstance(data, Mapping):
        raise ScenarioError(
            f'{_w(source, "references")}: expected a table (kind = "explicit" with theta_mr, theta_lr, w_mr, '
            f'w_lr, or kind = "inverse-dynamics" with theta_lr), got {type(data).__name__}'
        )
    kind = data.get("kind", "explicit")
    if not isinstance(kind, str) or kind not in _REFERENCE_KINDS:
        raise ScenarioError(
            f"{_w(source, 'references.kind')}: unknown reference kind {kind!r}; valid kinds: "
            f"{', '.join(_REFERENCE_KINDS)}"
        )
    wanted = REFERENCE_NAMES if kind == "explicit" else ("theta_lr",)
    for k in data:
        if k != "kind" and k not in wanted:
            raise ScenarioError(
                f"{_w(source, f'references.{k}')}: unknown key for kind {kind!r}; valid keys: kind, "
                f"{', '.join(wanted)}"
                + (" (theta_mr, w_mr, w_lr are derived by the inverse dynamics)" if kind != "explicit" else "")
            )
    for k in wanted:
        if k not in data:
            raise ScenarioError(
                f"{_w(source, f'references.{k}')}: missing (kind {kind!r} needs {', '.join(wanted)}; "
                "write [] for a zero reference)"
            )
    sigs = {k: signal_from_data(data[k], source, f"references.{k}", name=k) for k in wanted}
    if kind == "explicit":
        return ExplicitReferences(**sigs)
    return InverseDynamicsReferences(**sigs)


# ---------------------------------------------------------------------------- files
class ScenarioInfo(NamedTuple):
    """A row of ``sfjm scenarios``: name, one-line summary, file."""

    name: str
    summary: str
    path: str


def _builtin_dir() -> Any:
    return resources.files("sfjm_sym.scenarios").joinpath("data")


def builtin_names() -> list[str]:
    """Names of the built-in scenarios (the ``*.toml`` stems of ``sfjm_sym/scenarios``), sorted."""
    d = _builtin_dir()
    if not d.is_dir():
        return []
    return sorted(p.name[: -len(".toml")] for p in d.iterdir() if p.name.endswith(".toml"))


def _load_text(text: str, source: str) -> Scenario:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{source}: not valid TOML: {exc}") from None
    return scenario_from_dict(data, source)


def _load_file(path: Path) -> Scenario:
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"{path}: not a UTF-8 text file: {exc}") from None
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot be read: {exc.strerror or exc}") from None
    return _load_text(text, str(path))


def load_scenario(spec: str | Path | Scenario | Mapping[str, Any]) -> Scenario:
    """Resolve a scenario: a built-in name, a path to a TOML file, a dict, or a :class:`Scenario`.

    Parameters
    ----------
    spec : str, Path, mapping or Scenario
        A built-in name (:func:`builtin_names`), a TOML file (data, never evaluated), a dict in the
        same layout (:func:`scenario_from_dict`) or a scenario (returned as is).

    Returns
    -------
    Scenario
        The validated scenario.

    Examples
    --------
    >>> sc = load_scenario("case2-realistic")
    >>> sc.t_end, sc.actuator.u_max, sc.measurement.delay_samples
    (20.0, 12.0, 1)

    Raises
    ------
    ScenarioError
        Unknown name / missing file (listing the built-ins), invalid TOML, or malformed content.
    """
    if isinstance(spec, Scenario):
        return spec
    if isinstance(spec, Mapping):
        return scenario_from_dict(spec, "<dict>")
    if not isinstance(spec, (str, Path)):
        raise ScenarioError(f"expected a scenario name, a path or a dict, got {type(spec).__name__}")
    text = str(spec)
    names = builtin_names()
    if isinstance(spec, str) and text in names:
        res = _builtin_dir().joinpath(f"{text}.toml")
        return _load_text(res.read_text(encoding="utf-8"), f"{text} ({res})")
    path = Path(text)
    if path.is_file():
        return _load_file(path)
    if path.suffix.lower() == ".toml" or path.exists():
        raise ScenarioError(f"scenario file {text!r} does not exist (or is not a file)")
    raise ScenarioError(f"unknown scenario {text!r}; built-in scenarios: {', '.join(names)}; or a path to a .toml file")


def list_scenarios() -> list[ScenarioInfo]:
    """The built-in scenarios (name, summary, file), sorted by name.

    Returns
    -------
    list of ScenarioInfo
        ``(name, summary, path)`` per built-in scenario (``sfjm scenarios``).

    Examples
    --------
    >>> [i.name for i in list_scenarios()][:2]
    ['case1-corrected', 'case1-printed']
    """
    out = []
    for n in builtin_names():
        sc = load_scenario(n)
        out.append(ScenarioInfo(n, sc.summary, str(_builtin_dir().joinpath(f"{n}.toml"))))
    return out
