"""The campaign specification: a TOML data file (or a built-in name) read with strict checks.

Layout (every key is checked; docs/campaign.md has the reference)::

    name = "robustness-classic"
    description = "..."
    runs = 1000                  # >= 1
    seed = 2024                  # run i draws from numpy SeedSequence(seed, spawn_key=(i,))
    schemes = ["implementable", "lqr"]
    main_metric = "theta_l_rms_after_fault"
    batch_size = 50              # optional: runs per Dask task (default: the rule of engine.batch_size_for)

    [base]
    scenario = "case2-realistic" # a built-in name or a scenario file
    params = "classic"           # the nominal plant: the controllers are designed for it
    exogenous = "none"           # "scenario" keeps the scenario's faults and disturbances, "none" drops them
    t_end = 20.0                 # optional horizon
    tuning = "my-tuning.toml"    # optional tuning file of the implementable/paper schemes

    [measurement]                # optional: replaces the scenario's table (same format, no faults)
    [actuator]                   # optional: replaces the scenario's table

    [parameters.a41]             # a normalized parameter (sfjm_sym.model.params.PARAM_NAMES)
    dist = "uniform"             # uniform (low, high), normal (mean, sigma), lognormal (mu, sigma)
    mode = "relative"            # relative: base*(1 + X) (lognormal: base*X); absolute: X
    low = -0.2
    high = 0.2
    [parameters.physical.J_l]    # a physical parameter (J_m, J_l, m, q, k, G, k_tau, g): relative factor

    [[faults]]                   # the fault library: each run draws one entry by weight
    kind = "sensor-stuck"        # FAULT_KINDS
    channel = "theta_l"          # sensor faults only
    weight = 1.0
    onset = { dist = "uniform", low = 2.0, high = 15.0 }   # or a number
    duration = 3.0               # optional (absent: permanent)
    magnitude = { dist = "normal", mean = 0.0, sigma = 1.0 }  # kinds with a size only

    [criteria.tracking]          # pass criteria on metrics (the run also has to stay in the workspace)
    metric = "theta_l_rms_after_fault"
    max = 0.1
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import PARAM_NAMES, Params, load_params
from sfjm_sym.scenarios.scenario import Scenario, load_scenario
from sfjm_sym.scenarios.sensing import actuator_from_data, measurement_from_data
from sfjm_sym.scenarios.signals import ZERO

__all__ = [
    "FAULT_KINDS",
    "METRICS",
    "PHYSICAL_NAMES",
    "CampaignSpec",
    "CampaignSpecError",
    "Criterion",
    "Distribution",
    "FaultEntry",
    "builtin_specs",
    "load_spec",
]

#: largest run count of one campaign (a bound on the work asked for)
MAX_RUNS = 10_000_000

#: fault kind -> (where it acts, target): ``signal`` adds a step to that exogenous signal of w
#: (sfjm_sym.core.layout.W), ``sensor`` is a fault of the measurement chain, ``actuator`` of the driver
FAULT_KINDS: dict[str, tuple[str, str]] = {
    "none": ("none", ""),
    "actuator-bias": ("signal", "u_f"),
    "actuator-loss": ("actuator", "loss"),
    "sensor-bias": ("sensor", "bias"),
    "sensor-drift": ("sensor", "drift"),
    "sensor-stuck": ("sensor", "stuck"),
    "sensor-dropout": ("sensor", "dropout"),
    "matched-disturbance": ("signal", "d_m"),
    "unmatched-disturbance": ("signal", "d_l"),
    "stiffness-change": ("signal", "dk"),
}
_NO_MAGNITUDE = ("none", "sensor-stuck", "sensor-dropout")

#: the metrics of every run (columns ``m.<name>``)
METRICS: tuple[str, ...] = (
    "theta_m_rms",
    "theta_l_rms",
    "theta_m_max",
    "theta_l_max",
    "theta_l_rms_after_fault",
    "u_max_abs",
    "u_rms",
    "u_tv",
    "sat_fraction",
)

#: physical parameters a campaign may spread (relative factors, mapped onto the normalized ones)
PHYSICAL_NAMES: tuple[str, ...] = ("J_m", "J_l", "m", "q", "k", "G", "k_tau", "g")

_TOP = (
    "name",
    "description",
    "runs",
    "seed",
    "schemes",
    "main_metric",
    "batch_size",
    "base",
    "measurement",
    "actuator",
    "parameters",
    "faults",
    "criteria",
)
_BASE = ("scenario", "params", "exogenous", "t_end", "tuning")
_DISTS = {"uniform": ("low", "high"), "normal": ("mean", "sigma"), "lognormal": ("mu", "sigma")}
_CHANNELS = ("theta_m", "theta_l", "w_m", "w_l")


class CampaignSpecError(SfjmError):
    """A malformed campaign specification (names the file, the key and what would be valid)."""


def _number(v: Any, where: str, *, positive: bool = False, nonneg: bool = False) -> float:
    ok = not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)
    if ok and positive:
        ok = v > 0
    if ok and nonneg:
        ok = v >= 0
    if not ok:
        what = "a finite number" + (" > 0" if positive else " >= 0" if nonneg else "")
        raise CampaignSpecError(f"{where}: expected {what}, got {v!r}")
    return float(v)


def _int(v: Any, where: str, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise CampaignSpecError(f"{where}: expected an integer in [{lo}, {hi}], got {v!r}")
    return int(v)


def _table(v: Any, where: str, keys: Sequence[str]) -> Mapping[str, Any]:
    if not isinstance(v, Mapping):
        raise CampaignSpecError(f"{where}: expected a table with keys among {', '.join(keys)}, got {v!r}")
    for k in v:
        if k not in keys:
            raise CampaignSpecError(f"{where}.{k}: unknown key; valid: {', '.join(keys)}")
    return v


@dataclass(frozen=True)
class Distribution:
    """A scalar distribution: ``uniform(low, high)``, ``normal(mean, sigma)``, ``lognormal(mu, sigma)`` or a constant.

    Parameters
    ----------
    dist : {"uniform", "normal", "lognormal", "constant"}
        The family (``lognormal``: exp of a normal(mu, sigma)).
    a, b : float
        (low, high), (mean, sigma), (mu, sigma), or (value, 0) for a constant.
    mode : {"absolute", "relative"}
        How a parameter uses the draw X: ``absolute`` X itself, ``relative`` base·(1 + X) (lognormal base·X).

    Examples
    --------
    >>> d = Distribution("uniform", -0.2, 0.2, "relative")
    >>> rng = np.random.default_rng(0)
    >>> 0.8 * 19.5 <= d.apply(19.5, d.draw(rng)) <= 1.2 * 19.5
    True
    """

    dist: str
    a: float
    b: float
    mode: str = "absolute"

    def draw(self, rng: np.random.Generator) -> float:
        """One draw X (always exactly one value from ``rng`` except for a constant)."""
        if self.dist == "constant":
            return self.a
        if self.dist == "uniform":
            return float(rng.uniform(self.a, self.b))
        g = float(rng.normal(self.a, self.b))
        return math.exp(g) if self.dist == "lognormal" else g

    def apply(self, base: float, x: float) -> float:
        """The parameter value for the draw ``x`` on the nominal ``base``."""
        if self.mode == "absolute":
            return x
        return base * x if self.dist == "lognormal" else base * (1.0 + x)

    def describe(self) -> str:
        """One line, e.g. ``uniform(-0.2, 0.2) relative``."""
        if self.dist == "constant":
            return f"{self.a:g}"
        return f"{self.dist}({self.a:g}, {self.b:g})" + (" relative" if self.mode == "relative" else "")


def _distribution(v: Any, where: str, *, parameter: bool) -> Distribution:
    if not parameter and not isinstance(v, Mapping):
        return Distribution("constant", _number(v, where), 0.0)
    keys = (
        ("dist", "mode", "low", "high", "mean", "sigma", "mu")
        if parameter
        else ("dist", "low", "high", "mean", "sigma", "mu")
    )
    v = _table(v, where, keys)
    dist = v.get("dist")
    if dist not in _DISTS:
        raise CampaignSpecError(f"{where}.dist: {dist!r}; valid: {', '.join(_DISTS)}")
    need = _DISTS[dist]
    for k in v:
        if k not in ("dist", "mode", *need):
            raise CampaignSpecError(f"{where}.{k}: not a key of dist = {dist!r} (it takes {', '.join(need)})")
    for k in need:
        if k not in v:
            raise CampaignSpecError(f"{where}.{k}: missing (dist = {dist!r} takes {', '.join(need)})")
    a = _number(v[need[0]], f"{where}.{need[0]}")
    b = _number(v[need[1]], f"{where}.{need[1]}", positive=dist != "uniform")
    if dist == "uniform" and not b > a:
        raise CampaignSpecError(f"{where}: uniform needs low < high, got low = {a!r}, high = {b!r}")
    mode = v.get("mode", "relative")
    if mode not in ("relative", "absolute"):
        raise CampaignSpecError(f"{where}.mode: {mode!r}; valid: relative, absolute")
    return Distribution(dist, a, b, mode if parameter else "absolute")


@dataclass(frozen=True)
class FaultEntry:
    """One entry of the fault library (module docstring).

    Parameters
    ----------
    kind : str
        A key of :data:`FAULT_KINDS`.
    label : str
        The ``fault`` column of its runs (kind, and ``:channel`` for a sensor fault).
    weight : float
        Relative probability of the entry.
    channel : str
        Sensor channel (sensor faults), else "".
    onset, duration, magnitude : Distribution or None
        Draws of the onset (s), the duration (s; None: permanent) and the size (None: no size).
    """

    kind: str
    label: str
    weight: float
    channel: str = ""
    onset: Distribution | None = None
    duration: Distribution | None = None
    magnitude: Distribution | None = None

    @property
    def acts_on(self) -> tuple[str, str]:
        """(``signal`` / ``sensor`` / ``actuator`` / ``none``, target) from :data:`FAULT_KINDS`."""
        return FAULT_KINDS[self.kind]


def _fault(v: Any, where: str) -> FaultEntry:
    v = _table(v, where, ("kind", "channel", "weight", "onset", "duration", "magnitude"))
    kind = v.get("kind")
    if kind not in FAULT_KINDS:
        raise CampaignSpecError(f"{where}.kind: {kind!r}; valid: {', '.join(FAULT_KINDS)}")
    weight = _number(v.get("weight", 1.0), f"{where}.weight", positive=True)
    sensor = FAULT_KINDS[kind][0] == "sensor"
    channel = v.get("channel", "")
    if sensor and channel not in _CHANNELS:
        raise CampaignSpecError(f"{where}.channel: {channel!r}; a {kind} fault needs one of {', '.join(_CHANNELS)}")
    if not sensor and "channel" in v:
        raise CampaignSpecError(f"{where}.channel: only sensor faults have a channel (kind = {kind!r})")
    if kind == "none":
        for k in ("onset", "duration", "magnitude"):
            if k in v:
                raise CampaignSpecError(f"{where}.{k}: kind = 'none' has no {k}")
        return FaultEntry(kind, "none", weight)
    if "onset" not in v:
        raise CampaignSpecError(f"{where}.onset: missing (a number or a distribution table, s)")
    if kind in _NO_MAGNITUDE and "magnitude" in v:
        raise CampaignSpecError(f"{where}.magnitude: a {kind} fault has no magnitude")
    if kind not in _NO_MAGNITUDE and "magnitude" not in v:
        raise CampaignSpecError(f"{where}.magnitude: missing (a {kind} fault needs its size)")
    return FaultEntry(
        kind,
        f"{kind}:{channel}" if sensor else kind,
        weight,
        channel,
        _distribution(v["onset"], f"{where}.onset", parameter=False),
        _distribution(v["duration"], f"{where}.duration", parameter=False) if "duration" in v else None,
        _distribution(v["magnitude"], f"{where}.magnitude", parameter=False) if "magnitude" in v else None,
    )


@dataclass(frozen=True)
class Criterion:
    """A pass criterion: ``metric <= max`` or ``metric >= min`` (a NaN metric, not applicable, holds)."""

    name: str
    metric: str
    bound: float
    upper: bool

    def holds(self, value: float) -> bool:
        """Whether the criterion holds for the metric value ``value``."""
        if math.isnan(value):
            return True
        return value <= self.bound if self.upper else value >= self.bound

    @property
    def rule(self) -> str:
        """``metric <= bound`` (the text the results report)."""
        return f"{self.metric} {'<=' if self.upper else '>='} {self.bound:g}"


def _criterion(name: str, v: Any, where: str) -> Criterion:
    v = _table(v, where, ("metric", "max", "min"))
    metric = v.get("metric")
    if metric not in METRICS:
        raise CampaignSpecError(f"{where}.metric: {metric!r}; valid: {', '.join(METRICS)}")
    if ("max" in v) == ("min" in v):
        raise CampaignSpecError(f"{where}: give exactly one of max, min")
    upper = "max" in v
    return Criterion(name, metric, _number(v["max" if upper else "min"], f"{where}.{'max' if upper else 'min'}"), upper)


@dataclass(frozen=True)
class CampaignSpec:
    """A parsed, checked campaign specification (module docstring)."""

    name: str
    description: str
    runs: int
    seed: int
    schemes: tuple[str, ...]
    main_metric: str
    batch_size: int | None
    scenario: Scenario  #: the campaign's base scenario (tables and horizon applied)
    params: Params  #: the nominal plant the controllers are designed for
    params_spec: str  #: how the spec named it (a preset or a file)
    tuning: str | None  #: a tuning file, or None
    tuning_obj: Any  #: that tuning, read (a Tuning; None: the plant's default)
    parameters: tuple[tuple[str, Distribution], ...]  #: normalized parameter -> distribution
    physical: tuple[tuple[str, Distribution], ...]  #: physical parameter -> distribution (relative)
    faults: tuple[FaultEntry, ...]
    criteria: tuple[Criterion, ...]
    data: Mapping[str, Any] = field(repr=False, hash=False, compare=False)  #: the parsed TOML
    source: str = ""
    text: str = field(default="", repr=False, compare=False)  #: the file's text (written next to the results)

    @property
    def hash(self) -> str:
        """SHA-256 of the spec's data (canonical JSON)."""
        return hashlib.sha256(json.dumps(self.data, sort_keys=True, default=str).encode()).hexdigest()

    def with_runs(self, runs: int | None) -> CampaignSpec:
        """The spec with another run count (``--runs``).

        Parameters
        ----------
        runs : int or None
            The new count (None: unchanged).

        Returns
        -------
        CampaignSpec
            The changed spec.
        """
        if runs is None:
            return self
        return replace(self, runs=_int(runs, "--runs", 1, MAX_RUNS))

    def criteria_rules(self) -> dict[str, str]:
        """Criterion name -> rule text, ``not_lost`` first (the campaign's ``c.<name>`` columns)."""
        return {
            "not_lost": "status == ok (stays in the workspace, no error)",
            **{c.name: c.rule for c in self.criteria},
        }


def _base(data: Any, where: str, root: Path | None) -> tuple[Scenario, Params, str, str | None, str]:
    b = _table(data, where, _BASE)
    if "scenario" not in b:
        raise CampaignSpecError(f"{where}.scenario: missing (a built-in scenario name or a .toml file)")

    def path_of(v: Any, key: str) -> str:
        if not isinstance(v, str) or not v:
            raise CampaignSpecError(f"{where}.{key}: expected a name or a file path, got {v!r}")
        if root is not None and v.endswith(".toml") and not Path(v).is_absolute() and (root / v).exists():
            return str(root / v)
        return v

    try:
        sc = load_scenario(path_of(b["scenario"], "scenario"))
        params_spec = path_of(b.get("params", "classic"), "params")
        params = load_params(params_spec)
    except SfjmError as exc:
        raise CampaignSpecError(f"{where}: {str(exc).splitlines()[0]}") from None
    exo = b.get("exogenous", "scenario")
    if exo not in ("scenario", "none"):
        raise CampaignSpecError(f"{where}.exogenous: {exo!r}; valid: scenario, none")
    tuning = path_of(b["tuning"], "tuning") if "tuning" in b else None
    if tuning is not None and not Path(tuning).is_file():
        raise CampaignSpecError(f"{where}.tuning: file {tuning!r} does not exist")
    return sc, params, params_spec, tuning, exo


def _read_tuning(params: Params, tuning: str | None, where: str) -> Any:
    if tuning is None:
        return None
    from sfjm_sym.control.tuning import load_tuning, tuning_for

    try:
        return load_tuning(tuning, base=tuning_for(params), params=params)
    except SfjmError as exc:
        raise CampaignSpecError(f"{where}.tuning: {str(exc).splitlines()[0]}") from None


def _campaign_scenario(sc: Scenario, exo: str, data: Mapping[str, Any], src: str) -> Scenario:
    changes: dict[str, Any] = {}
    if exo == "none":
        changes.update({n: ZERO for n in sc.exo_signals()})
    if "t_end" in data["base"]:
        changes["t_end"] = _number(data["base"]["t_end"], f"{src}: base.t_end", positive=True)
    for key, parse in (("measurement", measurement_from_data), ("actuator", actuator_from_data)):
        if key in data:
            if isinstance(data[key], Mapping) and "faults" in data[key]:
                raise CampaignSpecError(f"{src}: {key}.faults: the faults of a campaign come from [[faults]]")
            try:
                changes[key] = parse(data[key], src)
            except SfjmError as exc:
                raise CampaignSpecError(str(exc)) from None
    try:
        out = replace(sc, **changes)
    except SfjmError as exc:
        raise CampaignSpecError(f"{src}: {exc}") from None
    if out.measurement.ideal and not out.actuator.limited:
        raise CampaignSpecError(
            f"{src}: the campaign's scenario has an ideal sensor and an unlimited actuator; a campaign runs the "
            "sampled loop of a rig: give a [measurement] chain or an [actuator] u_max (here or in the base scenario)"
        )
    return out


def spec_from_dict(
    data: Mapping[str, Any], source: str = "<dict>", root: Path | None = None, text: str = ""
) -> CampaignSpec:
    """Check and build a :class:`CampaignSpec` from parsed TOML data.

    Parameters
    ----------
    data : mapping
        The parsed file.
    source : str
        The file (messages).
    root : Path, optional
        Folder that relative file names in ``base`` are resolved against (if the file exists there).
    text : str
        The file's text, if any.

    Returns
    -------
    CampaignSpec
        The checked spec.

    Raises
    ------
    CampaignSpecError
        Naming the key and what would be valid.
    """
    from sfjm_sym.simulation.schemes import SCHEMES

    src = source
    data = _table(data, src, _TOP)
    for k in ("name", "runs", "seed", "schemes", "base"):
        if k not in data:
            raise CampaignSpecError(f"{src}: {k}: missing (a campaign needs name, runs, seed, schemes and [base])")
    name = data["name"]
    if not isinstance(name, str) or not name.strip():
        raise CampaignSpecError(f"{src}: name: expected a non-empty string, got {name!r}")
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise CampaignSpecError(f"{src}: description: expected a string, got {desc!r}")
    runs = _int(data["runs"], f"{src}: runs", 1, MAX_RUNS)
    seed = _int(data["seed"], f"{src}: seed", 0, 2**63 - 1)
    schemes = data["schemes"]
    valid = SCHEMES()
    if not isinstance(schemes, list) or not schemes or len(set(map(str, schemes))) != len(schemes):
        raise CampaignSpecError(f"{src}: schemes: expected a non-empty list of distinct names among {', '.join(valid)}")
    for s in schemes:
        if s not in valid:
            raise CampaignSpecError(f"{src}: schemes: unknown scheme {s!r}; valid: {', '.join(valid)}")
    main = data.get("main_metric", "theta_l_rms_after_fault")
    if main not in METRICS:
        raise CampaignSpecError(f"{src}: main_metric: {main!r}; valid: {', '.join(METRICS)}")
    batch = _int(data["batch_size"], f"{src}: batch_size", 1, 100_000) if "batch_size" in data else None
    sc, params, params_spec, tuning, exo = _base(data["base"], f"{src}: base", root)
    scenario = _campaign_scenario(sc, exo, data, src)

    pars = data.get("parameters", {})
    if not isinstance(pars, Mapping):
        raise CampaignSpecError(f"{src}: parameters: expected a table of distributions, got {pars!r}")
    normalized: list[tuple[str, Distribution]] = []
    physical: list[tuple[str, Distribution]] = []
    for k, v in pars.items():
        if k == "physical":
            if not isinstance(v, Mapping):
                raise CampaignSpecError(f"{src}: parameters.physical: expected a table of distributions")
            for pk, pv in v.items():
                if pk not in PHYSICAL_NAMES:
                    raise CampaignSpecError(
                        f"{src}: parameters.physical.{pk}: unknown physical parameter; "
                        f"valid: {', '.join(PHYSICAL_NAMES)}"
                    )
                d = _distribution(pv, f"{src}: parameters.physical.{pk}", parameter=True)
                if d.mode != "relative":
                    raise CampaignSpecError(
                        f"{src}: parameters.physical.{pk}.mode: physical parameters are spread relatively (a factor on "
                        "the normalized coefficients); use mode = 'relative' or an absolute normalized parameter"
                    )
                physical.append((pk, d))
        elif k in PARAM_NAMES:
            normalized.append((k, _distribution(v, f"{src}: parameters.{k}", parameter=True)))
        else:
            raise CampaignSpecError(
                f"{src}: parameters.{k}: unknown parameter; valid: {', '.join(PARAM_NAMES)} "
                "or a [parameters.physical] table"
            )

    faults_data = data.get("faults", [{"kind": "none"}])
    if not isinstance(faults_data, list) or not faults_data:
        raise CampaignSpecError(f"{src}: faults: expected a non-empty list of [[faults]] tables")
    faults = tuple(_fault(f, f"{src}: faults[{i}]") for i, f in enumerate(faults_data))
    crit_data = data.get("criteria", {})
    if not isinstance(crit_data, Mapping):
        raise CampaignSpecError(f"{src}: criteria: expected a table of criteria")
    criteria = []
    for cname, cv in crit_data.items():
        if cname == "not_lost" or not cname.replace("_", "").isalnum():
            raise CampaignSpecError(
                f"{src}: criteria.{cname}: expected a name of letters, digits and _ (not 'not_lost')"
            )
        criteria.append(_criterion(cname, cv, f"{src}: criteria.{cname}"))
    return CampaignSpec(
        name=name,
        description=desc,
        runs=runs,
        seed=seed,
        schemes=tuple(schemes),
        main_metric=main,
        batch_size=batch,
        scenario=scenario,
        params=params,
        params_spec=params_spec,
        tuning=tuning,
        tuning_obj=_read_tuning(params, tuning, f"{src}: base"),
        parameters=tuple(normalized),
        physical=tuple(physical),
        faults=faults,
        criteria=tuple(criteria),
        data=data,
        source=source,
        text=text,
    )


def _builtin_dir() -> Any:
    return resources.files("sfjm_sym.campaign").joinpath("data")


def builtin_specs() -> list[str]:
    """Names of the built-in campaign specifications.

    Returns
    -------
    list of str
        The ``*.toml`` stems of ``sfjm_sym/campaign/data``.

    Examples
    --------
    >>> builtin_specs()
    ['robustness-classic', 'robustness-printed']
    """
    d = _builtin_dir()
    return sorted(p.name[:-5] for p in d.iterdir() if p.name.endswith(".toml")) if d.is_dir() else []


def load_spec(spec: str | Path | Mapping[str, Any] | CampaignSpec) -> CampaignSpec:
    """A campaign specification from a built-in name, a TOML file, parsed data or a spec.

    Parameters
    ----------
    spec : str, Path, mapping or CampaignSpec
        A name of :func:`builtin_specs`, a ``.toml`` file (data, never evaluated), its parsed content,
        or a spec (returned as is).

    Returns
    -------
    CampaignSpec
        The checked spec.

    Raises
    ------
    CampaignSpecError
        Unknown name, missing file, invalid TOML or content (one line naming the key).

    Examples
    --------
    >>> s = load_spec("robustness-classic")
    >>> s.schemes[0], s.params.name
    ('implementable', 'classic')
    """
    if isinstance(spec, CampaignSpec):
        return spec
    if isinstance(spec, Mapping):
        return spec_from_dict(spec)
    text = str(spec)
    if isinstance(spec, str) and text in builtin_specs():
        res = _builtin_dir().joinpath(f"{text}.toml")
        source, root, raw = text, None, res.read_text(encoding="utf-8")
    else:
        path = Path(text)
        if not path.is_file():
            raise CampaignSpecError(
                f"unknown campaign {text!r}; built-in campaigns: {', '.join(builtin_specs())}, "
                "or a path to a .toml file"
            )
        try:
            raw = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise CampaignSpecError(f"{text}: cannot be read: {exc}") from None
        source, root = text, path.parent
    try:
        data = tomllib.loads(raw)
    except tomllib.TOMLDecodeError as exc:
        raise CampaignSpecError(f"{source}: not valid TOML: {exc}") from None
    return spec_from_dict(data, source, root, raw)
