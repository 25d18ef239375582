"""Plant parameters of the SFJM (Table 1, Sec. IV) as a frozen, validated dataclass.

The model of eqs (1)-(4) is written in the normalized coefficients

=========  ==================  ==========  ===========================
name       physics             unit        meaning
=========  ==================  ==========  ===========================
``a31``    k / J_m             1/s²        spring on the motor side
``a33``    G / J_m             1/s         viscous friction of the motor
``b``      k_τ / J_m           rad/(V·s²)  input gain
``a41``    k / J_l             1/s²        spring on the link side
``c_g``    m g q / J_l         1/s²        gravity of the link
=========  ==================  ==========  ===========================

and three reference values ``k`` (N·m/rad), ``J_m``, ``J_l`` (kg·m²) that the
uncertainties Δk(t), ΔJ_m(t), ΔJ_l(t) of eq (2) are measured against:
Δk acts as the relative stiffness ``1 + Δk/k`` on a31 and a41, ΔJ_m as the
factor ``J_m/(J_m + ΔJ_m)`` on a31, a33, b, and ΔJ_l as ``J_l/(J_l + ΔJ_l)`` on
a41 and c_g, exactly as eq (2) does with physical parameters.

Presets (see docs/errata.md, E1-E3):

* ``printed``: the numeric A, B of Sec. IV (48.6, 1.25, 21.6, 1.95), c_g = 3.33;
* ``classic``: the same with a41 = 19.5, the benchmark this plant comes from;
* ``table1``: Table 1 physics with G = 4.6e-3 (E1) and q = b/2 = 0.155 m (E3).
"""

from __future__ import annotations

import json
import math
import tomllib
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.layout import P as _LAYOUT_P

__all__ = [
    "PARAM_NAMES",
    "PARAM_UNITS",
    "PRESETS",
    "Params",
    "PhysicalParams",
    "load_params",
    "normalize",
    "preset",
]

#: Order of the parameter vector ``p`` used by every CasADi function (argument order (t, x, u, p));
#: names and units are those of the signal table (:data:`sfjm_sym.core.layout.P`).
PARAM_NAMES: tuple[str, ...] = _LAYOUT_P.names

PARAM_UNITS: dict[str, str] = dict(zip(_LAYOUT_P.names, _LAYOUT_P.units))

_STRICTLY_POSITIVE = ("a31", "b", "a41", "k", "J_m", "J_l")
_NON_NEGATIVE = ("a33", "c_g")


def _check_number(name: str, value: Any, *, strict: bool) -> float:
    """Return ``value`` as float or raise a :class:`ParameterError` naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"parameter {name}={value!r} is not a number")
    v = float(value)
    if not math.isfinite(v):
        raise ParameterError(f"parameter {name}={value!r} is not finite; expected a finite number")
    if strict and v <= 0.0:
        raise ParameterError(f"parameter {name}={value!r} must be > 0")
    if not strict and v < 0.0:
        raise ParameterError(f"parameter {name}={value!r} must be >= 0")
    return v


@dataclass(frozen=True)
class PhysicalParams:
    """Physical parameters of eq (1) / Table 1 (SI units).

    Parameters
    ----------
    J_m : float
        Motor inertia, kg·m² (> 0).
    J_l : float
        Link inertia, kg·m² (> 0).
    m : float
        Link (pointer) mass, kg (≥ 0).
    q : float
        Distance from the rotor to the link's centre of gravity, m (≥ 0).
    k : float
        Torsional spring constant, N·m/rad (> 0).
    G : float
        Viscous friction, N·m·s/rad (≥ 0; Table 1 prints a wrong unit and value, E1).
    k_tau : float
        Amplifier gain, N·m/V (> 0).
    g : float
        Gravity, m/s² (≥ 0).
    """

    J_m: float
    J_l: float
    m: float
    q: float
    k: float
    G: float
    k_tau: float
    g: float = 9.81

    def __post_init__(self) -> None:
        for name in ("J_m", "J_l", "k", "k_tau"):
            object.__setattr__(self, name, _check_number(name, getattr(self, name), strict=True))
        for name in ("m", "q", "G", "g"):
            object.__setattr__(self, name, _check_number(name, getattr(self, name), strict=False))

    def normalized(self, name: str = "physical", tuning_base: str | None = None) -> Params:
        """Map to the normalized coefficients of eq (3) (:func:`normalize`)."""
        return Params(
            **dict(zip(PARAM_NAMES, normalize(self.J_m, self.J_l, self.m, self.q, self.k, self.G, self.k_tau, self.g))),
            name=name,
            tuning_base=tuning_base,
        )


def normalize(J_m: Any, J_l: Any, m: Any, q: Any, k: Any, G: Any, k_tau: Any, g: Any) -> tuple[Any, ...]:
    """Physical → normalized parameters of eq (3), in :data:`PARAM_NAMES` order (numbers or CasADi SX):
    a31 = k/J_m, a33 = G/J_m, b = k_τ/J_m, a41 = k/J_l, c_g = m g q/J_l, k, J_m, J_l."""
    return (k / J_m, G / J_m, k_tau / J_m, k / J_l, m * g * q / J_l, k, J_m, J_l)


@dataclass(frozen=True)
class Params:
    """Normalized SFJM parameters (eq (3)) plus the references of the uncertainties of eq (2).

    Parameters
    ----------
    a31, a33, b, a41, c_g : float
        k/J_m, G/J_m, k_τ/J_m, k/J_l, mgq/J_l (see module docstring for units).
    k, J_m, J_l : float
        Nominal stiffness and inertias against which Δk, ΔJ_m, ΔJ_l act.
    name : str
        Label (preset name, or a parameter file's stem), carried into reports and gains files.
    tuning_base : str or None
        The preset whose tuning (:mod:`sfjm_sym.control.tuning`) this plant uses by default; None: the
        default tuning (classic's).  The presets set their own; a file with ``base = "printed"`` gets
        ``tuning_base = "printed"``.  ``name`` never selects a tuning: it is only a label.

    Raises
    ------
    ParameterError
        If a value is not a finite number, or is ≤ 0 where it must be positive.

    Examples
    --------
    >>> p = preset("printed")
    >>> p.a41
    1.95
    >>> p.vector()[:3]
    [48.6, 1.25, 21.6]
    """

    a31: float
    a33: float
    b: float
    a41: float
    c_g: float
    k: float = 0.18
    J_m: float = 3.7e-3
    J_l: float = 9.3e-3
    name: str = "custom"
    tuning_base: str | None = None

    def __post_init__(self) -> None:
        for n in _STRICTLY_POSITIVE:
            object.__setattr__(self, n, _check_number(n, getattr(self, n), strict=True))
        for n in _NON_NEGATIVE:
            object.__setattr__(self, n, _check_number(n, getattr(self, n), strict=False))
        if not isinstance(self.name, str):
            raise ParameterError(f"parameter name={self.name!r} must be a string")
        if self.tuning_base is not None and self.tuning_base not in PRESET_NAMES:
            raise ParameterError(
                f"tuning_base={self.tuning_base!r}; valid: {', '.join(PRESET_NAMES)} (or leave it out)"
            )

    def vector(self) -> list[float]:
        """The parameter vector ``p`` in the order :data:`PARAM_NAMES`."""
        return [float(getattr(self, n)) for n in PARAM_NAMES]

    def as_dict(self) -> dict[str, Any]:
        """All fields as a JSON-serializable dict."""
        return asdict(self)

    def replace(self, **changes: Any) -> Params:
        """A copy with some fields changed (validated again)."""
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            raise ParameterError(f"unknown parameter(s) {sorted(unknown)}; valid: {[f.name for f in fields(self)]}")
        data = self.as_dict()
        data.update(changes)
        return Params(**data)


def _table1() -> PhysicalParams:
    """Table 1 as printed (:data:`sfjm_sym.model.printed.TABLE1_AS_PRINTED`) with its two corrections:
    G = 4.6e-3 instead of 4.6e-2 (E1) and q = b/2, the link's centre of mass (E3)."""
    from sfjm_sym.model.printed import TABLE1_AS_PRINTED as t  # noqa: N811 (a short table name)

    return PhysicalParams(
        J_m=t["J_m"], J_l=t["J_l"], m=t["m"], q=t["b_link"] / 2, k=t["k"], G=t["G"] / 10, k_tau=t["k_tau"]
    )


_TABLE1 = _table1()

PRESET_NAMES = ("printed", "classic", "table1")  #: the presets (and the tunings of sfjm_sym.control.tuning)

PRESETS: dict[str, Params] = {
    "printed": Params(a31=48.6, a33=1.25, b=21.6, a41=1.95, c_g=3.33, name="printed", tuning_base="printed"),
    "classic": Params(a31=48.6, a33=1.25, b=21.6, a41=19.5, c_g=3.33, name="classic", tuning_base="classic"),
    "table1": _TABLE1.normalized("table1", tuning_base="table1"),
}

#: Table 1 physics as printed (with the corrected G, E1), for reports and tests.
TABLE1_PHYSICAL = _TABLE1


def preset(name: str) -> Params:
    """Return a preset by name.

    Parameters
    ----------
    name : str
        ``printed`` (the paper's Sec. IV matrix), ``classic`` (the benchmark plant, a41 = 19.5) or
        ``table1`` (Table 1 physics, with errata E1, E3).

    Returns
    -------
    Params
        The preset (it names its own tuning, ``tuning_base``).

    Examples
    --------
    >>> preset("printed").a41, preset("printed").tuning_base
    (1.95, 'printed')

    Raises
    ------
    ParameterError
        If ``name`` is not one of :data:`PRESETS`.
    """
    try:
        return PRESETS[name]
    except (KeyError, TypeError):  # TypeError: not hashable (a list from a file)
        raise ParameterError(f"unknown parameter preset {name!r}; valid presets: {', '.join(PRESETS)}") from None


def _from_mapping(data: Mapping[str, Any], source: str) -> Params:
    if not isinstance(data, Mapping):
        raise ParameterError(f"{source}: expected a table of parameters, got {type(data).__name__}")
    if "physical" in data:
        phys = data["physical"]
        if not isinstance(phys, Mapping):
            raise ParameterError(f"{source}: key 'physical' must be a table")
        valid = [f.name for f in fields(PhysicalParams)]
        unknown = set(phys) - set(valid)
        if unknown:
            raise ParameterError(f"{source}: unknown key(s) {sorted(unknown)} in [physical]; valid: {valid}")
        missing = [n for n in valid if n != "g" and n not in phys]
        if missing:
            raise ParameterError(f"{source}: missing key(s) {missing} in [physical]")
        extra = set(data) - {"physical", "name", "tuning_base"}
        if extra:
            raise ParameterError(
                f"{source}: unexpected key(s) {sorted(extra)} next to [physical] (valid there: name, tuning_base)"
            )
        try:
            return PhysicalParams(**phys).normalized(str(data.get("name", Path(source).stem)), data.get("tuning_base"))
        except ParameterError as exc:
            raise ParameterError(f"{source}: {exc}") from None
    base_name = data.get("base")
    try:
        base = preset(base_name) if base_name is not None else None
    except ParameterError as exc:
        raise ParameterError(f"{source}: key 'base': {exc}") from None
    valid = [f.name for f in fields(Params)] + ["base"]
    unknown = set(data) - set(valid)
    if unknown:
        raise ParameterError(f"{source}: unknown key(s) {sorted(unknown)}; valid: {valid} or a [physical] table")
    values = {k: v for k, v in data.items() if k != "base"}
    values.setdefault("name", Path(source).stem)
    if base is not None:
        values.setdefault("tuning_base", base.tuning_base)  # the base's tuning, not classic's
    try:
        if base is not None:
            return base.replace(**values)
        missing = [n for n in ("a31", "a33", "b", "a41", "c_g") if n not in values]
        if missing:
            raise ParameterError(f'missing key(s) {missing} (or give base = "printed")')
        return Params(**values)
    except ParameterError as exc:
        raise ParameterError(f"{source}: {exc}") from None
    except TypeError as exc:  # pragma: no cover - guarded by the key checks above
        raise ParameterError(f"{source}: {exc}") from None


def load_params(spec: str | Path | Params) -> Params:
    """Resolve ``--params``: a preset name, a TOML or JSON file, or a :class:`Params`.

    Files are data, never evaluated: either normalized keys (``a31 = 48.6`` ...,
    optionally ``base = "printed"`` to change a few) or a ``[physical]`` table with
    J_m, J_l, m, q, k, G, k_tau (and optionally g).

    Parameters
    ----------
    spec : str, Path or Params
        A preset name (:data:`PRESETS`), a ``.toml``/``.json`` file, or parameters (returned as is).

    Returns
    -------
    Params
        The validated parameters (a file's stem is their name).

    Raises
    ------
    ParameterError
        Unknown preset, missing file, bad TOML/JSON, unknown key or invalid value (named).

    Examples
    --------
    >>> load_params("classic").a41
    19.5
    """
    if isinstance(spec, Params):
        return spec
    text = str(spec)
    if text in PRESETS:
        return PRESETS[text]
    path = Path(text)
    if path.suffix.lower() not in (".toml", ".json"):
        raise ParameterError(
            f"unknown parameter preset {text!r}; valid presets: {', '.join(PRESETS)}, "
            "or a path to a .toml / .json parameter file"
        )
    if not path.is_file():
        raise ParameterError(f"parameter file {text!r} does not exist")
    try:
        if path.suffix.lower() == ".toml":
            data = tomllib.loads(path.read_text())
        else:
            data = json.loads(path.read_text())
    except (tomllib.TOMLDecodeError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{text}: not valid {path.suffix[1:].upper()}: {exc}") from None
    return _from_mapping(data, text)
