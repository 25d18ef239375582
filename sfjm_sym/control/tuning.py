"""Every number the paper does not give (erratum E16), in one documented, overridable place.

The paper prints β1..β3 (0.5, 0.45, 0.5), τ = 7, ϖ_δ = w_δ = 1 and μ = 1; it never gives
λ1, λ2, k_a, η, γ, ρ, f*, d*, α_c, the observer gains of a working design, or initial
states.  The values below were chosen by this project (search over the Case 2 closed loop,
documented in docs/tuning.md) and are used by :func:`sfjm_sym.simulation.schemes.make_scheme` for each
preset; pass ``tuning=`` (or a TOML file to ``sfjm simulate --tuning``) to change them.

Initial states (also E16): observers start at x̂(0) = y(0) with all unknown-input estimates
0; ∫s̃(0) = 0, u_n(0) = 0, k̂_ξ(0) = 0; φ(0) = λ·(x̂(0) − x_r(0)) where the surface offset is on (E21).
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from sfjm_sym.control.sliding_mode import ControllerConfig, surface_weights
from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.validation import finite_numbers
from sfjm_sym.model.params import Params

__all__ = ["DEFAULT_TUNING", "TUNINGS", "Tuning", "load_tuning", "noise_weights", "tuning_for"]


@dataclass(frozen=True)
class Tuning:
    """Design choices of both schemes.

    Parameters
    ----------
    observer_weights : 8 floats
        Process weights (θ_m, θ_l, w_m, w_l, v, d_l, u_s, d_s) of the implementable observer's
        Riccati LMI (:func:`sfjm_sym.synthesis.implementable.design_implementable`).
    observer_decay : float
        Certified decay rate α of the implementable observer.
    observer_noise_scale : 4 floats
        Noise level s_i of (θ_m, θ_l, w_m, w_l) at which the implementable observer's measurement weight
        r_i = 1 + (σ_i/s_i)² doubles (:func:`noise_weights`; σ from a scenario's ``[measurement.noise]``,
        0 without one: R = I).  The default is the realistic rig's σ/√10 (docs/observer.md, "Noise").
    controller : ControllerConfig
        λ (through ω or the zero-dynamics cubic), k_a, η, γ, ρ, switching of (48)-(53), (57), the
        surface offset rate (E21);
        β1..β3 as printed.
    paper_decay : float
        Decay rate of the paper scheme's salvage LMI (docs/observer.md).
    paper_L : 2 floats
        L of (22) (2×1, E10); uncertified by construction (E11).
    f_star, d_star, alpha_c : float
        Bounds of Remark 8 and the smoothing of (47) (also applied to (25)); τ = 7, w_δ = 1 as printed.
    """

    observer_weights: tuple[float, ...] = (10.0, 10.0, 2.0, 2.0, 1e6, 1e4, 5e5, 1e5)
    observer_decay: float = 0.05
    observer_noise_scale: tuple[float, ...] = (3.16e-4, 3.16e-4, 3.16e-3, 3.16e-3)
    # zero dynamics (s + 45)(s² + 7.2 s + 39): poles −45, −3.6 ± 5.1j (docs/tuning.md)
    controller: ControllerConfig = field(
        default_factory=lambda: ControllerConfig(
            zero_dynamics=(52.2, 363.0, 1755.0), k_a=8.0, eta=1.8, eps=0.1, surface_offset_rate=6.0
        )
    )
    paper_decay: float = 1.0
    paper_L: tuple[float, float] = (0.0, 300.0)
    f_star: float = 5.5
    d_star: float = 25.0
    tau: float = 7.0
    w_delta: float = 1.0
    alpha_c: float = 1.0

    def __post_init__(self) -> None:
        w = tuple(self.observer_weights) if isinstance(self.observer_weights, (list, tuple)) else ()
        if len(w) != 8 or not all(isinstance(v, (int, float)) and np.isfinite(v) and v > 0 for v in w):
            raise ParameterError(f"observer_weights={self.observer_weights!r} must be 8 finite numbers > 0")
        object.__setattr__(self, "observer_weights", tuple(float(v) for v in w))
        object.__setattr__(
            self,
            "observer_noise_scale",
            finite_numbers(
                self.observer_noise_scale, "tuning observer_noise_scale", 4, positive=True, error=ParameterError
            ),
        )
        for name in ("observer_decay", "paper_decay", "f_star", "d_star", "tau", "w_delta", "alpha_c"):
            v = getattr(self, name)
            if (
                isinstance(v, bool)
                or not isinstance(v, (int, float))
                or not np.isfinite(v)
                or v < 0
                or (v == 0 and name.endswith("decay"))
            ):
                raise ParameterError(
                    f"tuning {name}={v!r} must be a finite number {'> 0' if name.endswith('decay') else '>= 0'}"
                )
            object.__setattr__(self, name, float(v))
        L = tuple(self.paper_L) if isinstance(self.paper_L, (list, tuple)) else ()
        if len(L) != 2 or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) for v in L
        ):
            raise ParameterError(f"paper_L={self.paper_L!r} must be 2 finite numbers (L is 2x1, E10)")
        object.__setattr__(self, "paper_L", tuple(float(v) for v in L))

    def as_dict(self) -> dict[str, Any]:
        """Plain-data form (the controller config as a dict)."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d["controller"] = self.controller.as_dict()
        return d


#: Per-preset tunings (a parameter file uses its base preset's, or its tuning_base's, else ``classic``'s).
TUNINGS: dict[str, Tuning] = {
    "classic": Tuning(),
    # table1 (c_g = 34.3): classic's zero dynamics would need a0 > a2 c_g; (s + 12)³ is robust (144 > 3 c_g = 103)
    "table1": Tuning(controller=ControllerConfig(omega=12.0, k_a=8.0, eta=1.8, eps=0.1, surface_offset_rate=6.0)),
    # soft spring (a41 = 1.95): large surface weights λ ~ ω³/a41 amplify the w_l estimation error,
    # so an observer that trusts the states less, and zero dynamics (s + 18)(s² + 3.6 s + 9.25)
    # (poles −18, −1.8 ± 2.45j) instead of (s + ω)³: with (s + 5)³ LQR-I kept one angle on each
    # Case 1 scenario (docs/tuning.md)
    "printed": Tuning(
        observer_weights=(0.02, 0.02, 2.8, 2.8, 8e5, 320.0, 3.7e4, 430.0),
        controller=ControllerConfig(zero_dynamics=(21.6, 74.05, 166.5), k_a=2.3, eta=0.58, eps=0.09),
    ),
}


#: the tuning of a parameter set that names none (``Params.tuning_base = None``)
DEFAULT_TUNING = "classic"


def tuning_for(params: Params) -> Tuning:
    """The default tuning of ``params``: that of ``params.tuning_base``, else classic's.

    The presets name their own tuning (``preset("printed").tuning_base == "printed"``), a
    parameter file with ``base = "printed"`` gets printed's, a ``[physical]`` file may name one
    (``tuning_base = "table1"``).  ``params.name`` is only a label: it never selects numbers.
    Pass ``tuning=`` to the API (or ``--tuning FILE``) for any other tuning.

    Parameters
    ----------
    params : Params
        The plant.

    Returns
    -------
    Tuning
        The tuning of ``params.tuning_base`` or :data:`DEFAULT_TUNING`.

    Examples
    --------
    >>> from sfjm_sym.model.params import Params, preset
    >>> tuning_for(preset("printed")) is TUNINGS["printed"]
    True
    >>> tuning_for(preset("printed").replace(name="printed", tuning_base=None)) is TUNINGS["classic"]
    True
    """
    return TUNINGS[params.tuning_base or DEFAULT_TUNING]


def noise_weights(sigma: Any, scale: Any) -> tuple[float, ...]:
    """Measurement weights r_i = 1 + (σ_i/s_i)² of the implementable observer's design from the noise σ.

    Parameters
    ----------
    sigma : 4 floats
        Noise standard deviations of (θ_m, θ_l, w_m, w_l) (a scenario's ``Measurement.sigma``).
    scale : 4 floats
        :attr:`Tuning.observer_noise_scale`.

    Returns
    -------
    tuple of 4 floats
        The diagonal of R (1 where a channel is noise-free: the design of the paper's scenarios).

    Examples
    --------
    >>> noise_weights((1e-3, 0.0, 0.0, 0.0), (1e-3, 1.0, 1.0, 1.0))
    (2.0, 1.0, 1.0, 1.0)
    """
    return tuple(1.0 + (float(s) / float(c)) ** 2 for s, c in zip(sigma, scale, strict=True))


def load_tuning(path: str | Path, base: Tuning | None = None, params: Params | None = None) -> Tuning:
    """Read a TOML tuning file (data only): top-level keys of :class:`Tuning`, ``[controller]`` table.

    With ``params``, the file's sliding surface is also checked against that plant (zero dynamics
    robust for all cos θ_l, :func:`sfjm_sym.control.sliding_mode.surface_weights`), so that an unstable
    choice is reported with the file's name before any design work.

    Parameters
    ----------
    path : str or Path
        The TOML file.
    base : Tuning, optional
        The tuning the file changes (default: :class:`Tuning`'s defaults, classic's).
    params : Params, optional
        The plant to check the surface against.

    Returns
    -------
    Tuning
        ``base`` with the file's values.

    Raises
    ------
    ParameterError
        Missing file, bad TOML, unknown key, invalid value or an unstable surface (the file named).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     f = pathlib.Path(d) / "t.toml"
    ...     _ = f.write_text("[controller]\\nk_a = 3.0\\n")
    ...     load_tuning(f).controller.k_a
    3.0
    """
    p = Path(path)
    if not p.is_file():
        raise ParameterError(f"tuning file {str(p)!r} does not exist")
    try:
        data: Mapping[str, Any] = tomllib.loads(p.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{p}: not valid TOML: {exc}") from None
    base = base or Tuning()
    valid = {f.name for f in fields(Tuning)}
    unknown = set(data) - valid
    if unknown:
        raise ParameterError(f"{p}: unknown key(s) {sorted(unknown)}; valid: {sorted(valid)}")
    changes = dict(data)
    try:
        if "controller" in changes:
            ctl = changes["controller"]
            cvalid = {f.name for f in fields(ControllerConfig)}
            if not isinstance(ctl, Mapping) or set(ctl) - cvalid:
                raise ParameterError(f"[controller] keys must be among {sorted(cvalid)}")
            ctl = dict(ctl)
            # ω and zero_dynamics are two ways to give the same surface: the file's choice replaces the base's
            for key, other in (("omega", "zero_dynamics"), ("zero_dynamics", "omega")):
                if key in ctl and other not in ctl:
                    ctl[other] = None
            changes["controller"] = replace(base.controller, **ctl)
        tuning = replace(base, **changes)
        if params is not None:
            surface_weights(params, tuning.controller)
        return tuning
    except (TypeError, ParameterError) as exc:
        raise ParameterError(f"{p}: {exc}") from None
