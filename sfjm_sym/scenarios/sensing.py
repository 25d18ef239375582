"""What the controller sees and what the motor gets: the measurement and actuator tables of a scenario.

A scenario may carry (``docs/scenarios.md``)::

    [measurement]
    seed = 7                   # every random draw from numpy SeedSequence(seed)
    delay_samples = 1          # y reaches the controller this many samples late
    velocity = "measured"      # or "difference": w_m, w_l from the backward difference of the angles
    [measurement.noise]        # zero-mean Gaussian, standard deviation per channel, drawn per sample
    theta_m = 1e-3
    [measurement.quantization] # step in the channel's unit (2*pi/4096 for a 4096-count encoder)
    theta_m = 1.534e-3
    [actuator]
    u_max = 12.0               # V, symmetric saturation of the applied voltage
    [[measurement.faults]]     # sensor faults on one channel during [t0, t1) (robustness campaigns)
    kind = "stuck"             # bias, drift, stuck, dropout
    channel = "theta_l"
    t0 = 5.0
    t1 = inf
    [[actuator.faults]]        # loss of effectiveness: the motor makes (1 - value) of its torque per volt
    kind = "loss"
    t0 = 5.0
    value = 0.3

The measurement chain acts at the controller's sample instants t_k = k·T_s, in this order on the
plant's output y(t_k) of eq (2) (faults u_s, d_s included): add the sensor faults ``bias`` (+ value)
and ``drift`` (+ value·(t − t0)) of their channel, add the noise sample, quantize
(``q·floor(v/q + 1/2)``), apply ``stuck`` (the channel keeps the reading of the last sample before
t0) and ``dropout`` (the channel reads 0), replace the velocities by backward differences of the
reported angles (if asked; the first sample's difference is 0), delay by ``delay_samples`` (the
first measurement stands for the samples before it).  An actuator fault ``loss`` scales the input
the plant's eq (2) gets by ``1 − value`` during its window (the motor's torque per volt; the
applied, clipped voltage ``u`` is unchanged).  Absent tables mean an ideal sensor
and an unlimited actuator.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sfjm_sym.core.layout import Y
from sfjm_sym.scenarios.signals import ScenarioError

__all__ = [
    "ACTUATOR_FAULT_KINDS",
    "ANGLE_CHANNELS",
    "SENSOR_FAULT_KINDS",
    "Actuator",
    "ActuatorFault",
    "Measurement",
    "SensorFault",
    "actuator_from_data",
    "measurement_from_data",
]

#: channels that may be quantized or differenced (encoder angles)
ANGLE_CHANNELS: tuple[str, ...] = ("theta_m", "theta_l")
_VELOCITY_MODES = ("measured", "difference")
_MEAS_KEYS = ("seed", "delay_samples", "velocity", "noise", "quantization", "faults")
#: sensor fault kinds of ``[[measurement.faults]]`` (module docstring)
SENSOR_FAULT_KINDS: tuple[str, ...] = ("bias", "drift", "stuck", "dropout")
#: actuator fault kinds of ``[[actuator.faults]]``
ACTUATOR_FAULT_KINDS: tuple[str, ...] = ("loss",)
_FAULT_KEYS = ("kind", "channel", "t0", "t1", "value")
#: the largest delay accepted (samples): a delay line of this length is part of the simulated state
MAX_DELAY_SAMPLES = 100


def _channel_table(data: Any, where: str, valid: tuple[str, ...], *, strict: bool) -> dict[str, float]:
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{where}: expected a table with keys among {', '.join(valid)}, got {data!r}")
    out = {}
    for k, v in data.items():
        if k not in valid:
            raise ScenarioError(f"{where}.{k}: unknown channel; valid: {', '.join(valid)}")
        ok = (
            not isinstance(v, bool)
            and isinstance(v, (int, float))
            and math.isfinite(v)
            and (v > 0 if strict else v >= 0)
        )
        if not ok:
            what = "a finite number > 0 (the step)" if strict else "a finite number >= 0 (the standard deviation)"
            raise ScenarioError(f"{where}.{k}: expected {what}, got {v!r}")
        out[str(k)] = float(v)
    return out


def _fault_number(v: Any, where: str, *, allow_inf: bool = False) -> float:
    ok = not isinstance(v, bool) and isinstance(v, (int, float, np.floating, np.integer)) and not math.isnan(v)
    if not ok or (not allow_inf and not math.isfinite(v)):
        raise ScenarioError(f"{where}: expected a finite number{' (or inf)' if allow_inf else ''}, got {v!r}")
    return float(v)


def _check_window(where: str, t0: Any, t1: Any) -> tuple[float, float]:
    a = _fault_number(t0, f"{where}.t0")
    b = _fault_number(t1, f"{where}.t1", allow_inf=True)
    if a < 0 or b <= a:
        raise ScenarioError(f"{where}: window [t0, t1) = [{a!r}, {b!r}) must have 0 <= t0 < t1 (t1 may be inf)")
    return a, b


@dataclass(frozen=True)
class SensorFault:
    """A fault of one sensor channel during ``[t0, t1)`` (module docstring for the order of the chain).

    Parameters
    ----------
    kind : {"bias", "drift", "stuck", "dropout"}
        ``bias``: the reading + ``value``; ``drift``: + ``value·(t − t0)`` (unit of the channel per s);
        ``stuck``: the reading of the last sample before ``t0`` is repeated; ``dropout``: the channel reads 0.
    channel : str
        A channel of y (:data:`sfjm_sym.core.layout.Y`: theta_m, theta_l, w_m, w_l).
    t0, t1 : float
        The window, s (``t1`` may be inf).
    value : float
        Size of a bias or drift (0 and unused for stuck and dropout).

    Examples
    --------
    >>> SensorFault("drift", "theta_l", 2.0, value=0.01).index
    1
    """

    kind: str
    channel: str
    t0: float
    t1: float = math.inf
    value: float = 0.0

    def __post_init__(self) -> None:
        where = "measurement.faults"
        if self.kind not in SENSOR_FAULT_KINDS:
            raise ScenarioError(f"{where}.kind: {self.kind!r}; valid: {', '.join(SENSOR_FAULT_KINDS)}")
        if self.channel not in Y.names:
            raise ScenarioError(f"{where}.channel: {self.channel!r}; valid: {', '.join(Y.names)}")
        t0, t1 = _check_window(where, self.t0, self.t1)
        v = _fault_number(self.value, f"{where}.value")
        if self.kind in ("stuck", "dropout") and v != 0.0:
            raise ScenarioError(f"{where}.value: a {self.kind!r} fault has no value (leave it out), got {v!r}")
        object.__setattr__(self, "t0", t0)
        object.__setattr__(self, "t1", t1)
        object.__setattr__(self, "value", v)

    @property
    def index(self) -> int:
        """Position of the channel in y."""
        return Y.index(self.channel)

    def to_dict(self) -> dict[str, Any]:
        """The ``[[measurement.faults]]`` entry."""
        out: dict[str, Any] = {"kind": self.kind, "channel": self.channel, "t0": self.t0, "t1": self.t1}
        if self.kind in ("bias", "drift"):
            out["value"] = self.value
        return out


@dataclass(frozen=True)
class ActuatorFault:
    """A fault of the actuator during ``[t0, t1)``: ``loss`` of effectiveness, the plant gets (1 − value)·u.

    Parameters
    ----------
    kind : {"loss"}
        The only kind.
    t0, t1 : float
        The window, s (``t1`` may be inf).
    value : float
        Lost fraction of the voltage, 0 <= value <= 1.

    Examples
    --------
    >>> ActuatorFault("loss", 3.0, value=0.25).t1
    inf
    """

    kind: str
    t0: float
    t1: float = math.inf
    value: float = 0.0

    def __post_init__(self) -> None:
        where = "actuator.faults"
        if self.kind not in ACTUATOR_FAULT_KINDS:
            raise ScenarioError(f"{where}.kind: {self.kind!r}; valid: {', '.join(ACTUATOR_FAULT_KINDS)}")
        t0, t1 = _check_window(where, self.t0, self.t1)
        v = _fault_number(self.value, f"{where}.value")
        if not 0.0 <= v <= 1.0:
            raise ScenarioError(f"{where}.value: the lost fraction must be in [0, 1], got {v!r}")
        object.__setattr__(self, "t0", t0)
        object.__setattr__(self, "t1", t1)
        object.__setattr__(self, "value", v)

    def to_dict(self) -> dict[str, Any]:
        """The ``[[actuator.faults]]`` entry."""
        return {"kind": self.kind, "t0": self.t0, "t1": self.t1, "value": self.value}


def _faults_from_data(data: Any, where: str, cls: type, keys: tuple[str, ...]) -> tuple[Any, ...]:
    """A list of fault tables (or fault objects) as a tuple of ``cls``."""
    if not isinstance(data, (list, tuple)):
        raise ScenarioError(f"{where}: expected a list of fault tables ([[{where}]]), got {data!r}")
    out = []
    for i, f in enumerate(data):
        if isinstance(f, cls):
            out.append(f)
            continue
        if not isinstance(f, Mapping):
            raise ScenarioError(f"{where}[{i}]: expected a table with keys among {', '.join(keys)}, got {f!r}")
        for k in f:
            if k not in keys:
                raise ScenarioError(f"{where}[{i}].{k}: unknown key; valid: {', '.join(keys)}")
        for k in ("kind", "t0"):
            if k not in f:
                raise ScenarioError(f"{where}[{i}].{k}: missing")
        try:
            out.append(cls(**dict(f)))
        except ScenarioError as exc:
            raise ScenarioError(str(exc).replace(where, f"{where}[{i}]", 1)) from None
    return tuple(out)


@dataclass(frozen=True)
class Measurement:
    """The sensor chain of a scenario (module docstring).

    Parameters
    ----------
    seed : int
        Seed of ``numpy.random.SeedSequence``: the same seed gives the same noise.
    delay_samples : int
        Samples of transport delay between sensor and controller (0 .. MAX_DELAY_SAMPLES).
    velocity : {"measured", "difference"}
        ``difference``: w_m, w_l are the backward differences of the quantized angles over T_s.
    noise : dict of str to float
        Standard deviation per channel of y (names of :data:`sfjm_sym.core.layout.Y`), unit of the channel.
    quantization : dict of str to float
        Quantization step per angle channel (``theta_m``, ``theta_l``).
    faults : tuple of SensorFault
        Sensor faults (bias, drift, stuck, dropout), applied in this order within each kind's stage.

    Examples
    --------
    >>> m = Measurement(seed=7, noise={"theta_m": 1e-3})
    >>> m.sigma
    (0.001, 0.0, 0.0, 0.0)
    >>> bool(abs(m.noise_samples(20_000)[:, 0].std() / 1e-3 - 1) < 0.05)
    True
    """

    seed: int = 0
    delay_samples: int = 0
    velocity: str = "measured"
    noise: Mapping[str, float] = field(default_factory=dict, hash=False)
    quantization: Mapping[str, float] = field(default_factory=dict, hash=False)
    faults: tuple[SensorFault, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "faults", _faults_from_data(self.faults, "measurement.faults", SensorFault, _FAULT_KEYS)
        )
        for name, v in (("seed", self.seed), ("delay_samples", self.delay_samples)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
                raise ScenarioError(f"measurement.{name}: expected a non-negative integer, got {v!r}")
        if self.delay_samples > MAX_DELAY_SAMPLES:
            raise ScenarioError(
                f"measurement.delay_samples: {self.delay_samples} exceeds MAX_DELAY_SAMPLES = {MAX_DELAY_SAMPLES}"
            )
        if self.velocity not in _VELOCITY_MODES:
            raise ScenarioError(f"measurement.velocity: {self.velocity!r}; valid: {', '.join(_VELOCITY_MODES)}")
        object.__setattr__(self, "noise", _channel_table(self.noise, "measurement.noise", Y.names, strict=False))
        object.__setattr__(
            self,
            "quantization",
            _channel_table(self.quantization, "measurement.quantization", ANGLE_CHANNELS, strict=True),
        )

    @property
    def ideal(self) -> bool:
        """True when the controller sees y(t_k) exactly (no noise, quantization, differencing or delay)."""
        return (
            not any(self.noise.values())
            and not self.quantization
            and self.velocity == "measured"
            and self.delay_samples == 0
            and not self.faults
        )

    @property
    def sigma(self) -> tuple[float, ...]:
        """Noise standard deviation per channel of y, in y order."""
        return tuple(float(self.noise.get(n, 0.0)) for n in Y.names)

    @property
    def steps(self) -> tuple[float, ...]:
        """Quantization step per channel of y (0: not quantized), in y order."""
        return tuple(float(self.quantization.get(n, 0.0)) for n in Y.names)

    def noise_samples(self, n: int, out: np.ndarray | None = None) -> np.ndarray:
        """The noise of samples 0..n-1: ``(n, 4)``, column j drawn with standard deviation ``sigma[j]``.

        Parameters
        ----------
        n : int
            Number of samples.
        out : ndarray, optional
            A C-contiguous ``(n, 4)`` float64 array to draw into (the same numbers, no temporaries).

        Returns
        -------
        ndarray
            ``sigma * N(0, 1)`` from ``default_rng(SeedSequence(seed))``, one row a sample (``out`` if given).

        Examples
        --------
        >>> m = Measurement(noise={"theta_m": 1e-3}, seed=7)
        >>> m.noise_samples(500, out=np.empty((500, 4))).tobytes() == m.noise_samples(500).tobytes()
        True
        """
        rng = np.random.default_rng(np.random.SeedSequence(self.seed))
        if out is None:
            return rng.standard_normal((int(n), len(Y))) * np.asarray(self.sigma)
        if out.shape != (int(n), len(Y)) or out.dtype != np.float64 or not out.flags.c_contiguous:
            raise ValueError(f"noise_samples: out must be a C-contiguous ({int(n)}, {len(Y)}) float64 array")
        rng.standard_normal(out=out)
        return np.multiply(out, np.asarray(self.sigma), out=out)

    def to_dict(self) -> dict[str, Any]:
        """The table in the TOML layout (only what differs from the ideal sensor)."""
        out: dict[str, Any] = {"seed": self.seed, "delay_samples": self.delay_samples, "velocity": self.velocity}
        if self.noise:
            out["noise"] = dict(self.noise)
        if self.quantization:
            out["quantization"] = dict(self.quantization)
        if self.faults:
            out["faults"] = [f.to_dict() for f in self.faults]
        return out


@dataclass(frozen=True)
class Actuator:
    """The motor driver: symmetric saturation of the applied voltage.

    Parameters
    ----------
    u_max : float
        |u| limit, V (> 0; ``inf``: no limit).
    faults : tuple of ActuatorFault
        Loss-of-effectiveness windows.

    Examples
    --------
    >>> Actuator(12.0).limited, Actuator().limited
    (True, False)
    """

    u_max: float = math.inf
    faults: tuple[ActuatorFault, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(
            self,
            "faults",
            _faults_from_data(self.faults, "actuator.faults", ActuatorFault, ("kind", "t0", "t1", "value")),
        )
        v = self.u_max
        if isinstance(v, bool) or not isinstance(v, (int, float)) or math.isnan(v) or v <= 0:
            raise ScenarioError(f"actuator.u_max: expected a number > 0 (V) or inf, got {v!r}")
        object.__setattr__(self, "u_max", float(v))

    @property
    def limited(self) -> bool:
        """True if the voltage saturates."""
        return math.isfinite(self.u_max)

    @property
    def ideal(self) -> bool:
        """True without a limit and without faults."""
        return not self.limited and not self.faults

    def to_dict(self) -> dict[str, Any]:
        """The table in the TOML layout."""
        out: dict[str, Any] = {"u_max": self.u_max}
        if self.faults:
            out["faults"] = [f.to_dict() for f in self.faults]
        return out


def measurement_from_data(data: Any, source: str) -> Measurement:
    """The ``[measurement]`` table of a scenario file.

    Parameters
    ----------
    data : mapping
        The parsed table.
    source : str
        File name, for messages.

    Returns
    -------
    Measurement
        The validated table.

    Raises
    ------
    ScenarioError
        Unknown key, negative σ, non-positive step, a delay that is not a non-negative integer.
    """
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{source}: measurement: expected a table, got {type(data).__name__}")
    for k in data:
        if k not in _MEAS_KEYS:
            raise ScenarioError(f"{source}: measurement.{k}: unknown key; valid: {', '.join(_MEAS_KEYS)}")
    try:
        return Measurement(**dict(data))
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: {exc}") from None


def actuator_from_data(data: Any, source: str) -> Actuator:
    """The ``[actuator]`` table of a scenario file.

    Parameters
    ----------
    data : mapping
        The parsed table (key ``u_max``).
    source : str
        File name, for messages.

    Returns
    -------
    Actuator
        The validated table.

    Raises
    ------
    ScenarioError
        Unknown key or a bad limit.
    """
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{source}: actuator: expected a table, got {type(data).__name__}")
    for k in data:
        if k not in ("u_max", "faults"):
            raise ScenarioError(f"{source}: actuator.{k}: unknown key; valid: u_max, faults")
    try:
        return Actuator(**dict(data))
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
