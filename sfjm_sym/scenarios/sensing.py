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

The measurement chain acts at the controller's sample instants t_k = k·T_s, in this order on the
plant's output y(t_k) of eq (2) (faults u_s, d_s included): add the noise sample, quantize
(``q·floor(v/q + 1/2)``), replace the velocities by backward differences of the quantized angles
(if asked; the first sample's difference is 0), delay by ``delay_samples`` (the first measurement
stands for the samples before it).  Absent tables mean an ideal sensor and an unlimited actuator.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sfjm_sym.core.layout import Y
from sfjm_sym.scenarios.signals import ScenarioError

__all__ = ["ANGLE_CHANNELS", "Actuator", "Measurement", "actuator_from_data", "measurement_from_data"]

#: channels that may be quantized or differenced (encoder angles)
ANGLE_CHANNELS: tuple[str, ...] = ("theta_m", "theta_l")
_VELOCITY_MODES = ("measured", "difference")
_MEAS_KEYS = ("seed", "delay_samples", "velocity", "noise", "quantization")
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

    def __post_init__(self) -> None:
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
        )

    @property
    def sigma(self) -> tuple[float, ...]:
        """Noise standard deviation per channel of y, in y order."""
        return tuple(float(self.noise.get(n, 0.0)) for n in Y.names)

    @property
    def steps(self) -> tuple[float, ...]:
        """Quantization step per channel of y (0: not quantized), in y order."""
        return tuple(float(self.quantization.get(n, 0.0)) for n in Y.names)

    def noise_samples(self, n: int) -> np.ndarray:
        """The noise of samples 0..n-1: ``(n, 4)``, column j drawn with standard deviation ``sigma[j]``.

        Parameters
        ----------
        n : int
            Number of samples.

        Returns
        -------
        ndarray
            ``sigma * N(0, 1)`` from ``default_rng(SeedSequence(seed))``, one row a sample.
        """
        rng = np.random.default_rng(np.random.SeedSequence(self.seed))
        return rng.standard_normal((int(n), len(Y))) * np.asarray(self.sigma)

    def to_dict(self) -> dict[str, Any]:
        """The table in the TOML layout (only what differs from the ideal sensor)."""
        out: dict[str, Any] = {"seed": self.seed, "delay_samples": self.delay_samples, "velocity": self.velocity}
        if self.noise:
            out["noise"] = dict(self.noise)
        if self.quantization:
            out["quantization"] = dict(self.quantization)
        return out


@dataclass(frozen=True)
class Actuator:
    """The motor driver: symmetric saturation of the applied voltage.

    Parameters
    ----------
    u_max : float
        |u| limit, V (> 0; ``inf``: no limit).

    Examples
    --------
    >>> Actuator(12.0).limited, Actuator().limited
    (True, False)
    """

    u_max: float = math.inf

    def __post_init__(self) -> None:
        v = self.u_max
        if isinstance(v, bool) or not isinstance(v, (int, float)) or math.isnan(v) or v <= 0:
            raise ScenarioError(f"actuator.u_max: expected a number > 0 (V) or inf, got {v!r}")
        object.__setattr__(self, "u_max", float(v))

    @property
    def limited(self) -> bool:
        """True if the voltage saturates."""
        return math.isfinite(self.u_max)

    def to_dict(self) -> dict[str, Any]:
        """The table in the TOML layout."""
        return {"u_max": self.u_max}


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
        if k != "u_max":
            raise ScenarioError(f"{source}: actuator.{k}: unknown key; valid: u_max")
    try:
        return Actuator(**dict(data))
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
