"""The registry of CasADi functions that ``codegen`` emits as C and wraps as FMUs.

``codegen`` only emits what is listed here; it never builds expressions.  The
embedded controller is the ``implementable`` scheme designed for the preset
:data:`EMBEDDED_PRESET` with the default
:class:`~sfjm_sym.control.sliding_mode.ControllerConfig`, built for the SIL scenario
:data:`SIL_SCENARIO` (the realistic rig): with its actuator limit (the law clips u at
``u_max`` and integrates with anti-windup) and an observer designed for its sensor noise.
The SIL harness applies that scenario's measurement chain with ``sfjm_sil_measure``.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from functools import lru_cache

import casadi as cs
import numpy as np

from sfjm_sym.control.tuning import Tuning, tuning_for
from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.validation import finite_number
from sfjm_sym.embedded.sampled import (
    NR,
    NZ,
    controller_delta_function,
    controller_init_function,
    controller_step_function,
    plant_step_function,
)
from sfjm_sym.model.params import Params, load_params
from sfjm_sym.model.plant import default_model
from sfjm_sym.scenarios.scenario import Scenario, load_scenario
from sfjm_sym.simulation.observer_schemes import ImplementableScheme
from sfjm_sym.simulation.schemes import make_scheme

__all__ = ["EMBEDDED_PRESET", "PLAUSIBLE", "SAMPLE_PERIOD", "SIL_SCENARIO", "EmbeddedSet", "embedded_set"]

EMBEDDED_PRESET = "classic"
SIL_SCENARIO = "case2-realistic"
SAMPLE_PERIOD = 1e-3  #: s

#: The input guard of the embedded controller: the largest plausible magnitude of a measurement or
#: reference entry, by unit (``SFJM_Y_ANGLE_MAX``, ``SFJM_Y_SPEED_MAX``, ``SFJM_R_*_MAX`` in sfjm_config.h).
#: For this arm: on Case 2 (faults u_s, d_s included) |y| stays below 4.8 rad and 15 rad/s and the
#: references below 1 rad, 1 rad/s and 2 rad/s²; the no-load motor speed at 12 V is b·u_max/a33 ≈ 207 rad/s.
#: 50 rad (8 turns), 1000 rad/s (5× that speed) and 1e5 rad/s² are beyond anything the rig can do, yet
#: catch a corrupted sample (1e30, a wrapped integer) as well as NaN and inf.
PLAUSIBLE: dict[str, float] = {"rad": 50.0, "rad/s": 1000.0, "rad/s2": 1e5}


@dataclass(frozen=True)
class EmbeddedSet:
    """Everything the C and FMU emitters need: functions, dimensions, provenance."""

    params: Params
    scheme: ImplementableScheme
    scenario: Scenario
    dt: float
    functions: dict[str, cs.Function]
    tuning: Tuning
    u_max: float = float("inf")  #: the actuator limit the controller clips u to (V; inf: none)
    nz: int = NZ
    nr: int = NR

    def gains_hash(self) -> str:
        """SHA-256 of the observer gain L and the controller configuration."""
        blob = json.dumps(
            {"L": np.round(self.scheme.L, 15).tolist(), "config": self.scheme.config.as_dict()}, sort_keys=True
        ).encode()
        return hashlib.sha256(blob).hexdigest()


def _scenario_functions(sc: Scenario, params: Params, dt: float) -> dict[str, cs.Function]:
    from sfjm_sym.simulation.sampled_loop import measured_output

    t = cs.SX.sym("t")
    refs = sc.reference_expr(t, params, order=1)
    y, noise, prev = cs.SX.sym("y_true", 4), cs.SX.sym("noise", 4), cs.SX.sym("prev_angles", 2)
    y_meas, angles = measured_output(sc.measurement, y, noise, prev, dt)
    # sample k as the sampled loop builds it (sfjm_sym.simulation.sampled_loop): t_k = k*dt from the integer
    # counter, the signals at k*dt, k*dt + dt/2, (k+1)*dt, y_true = output of eq (2) at (x, w(t_k)); the same
    # SX graph (CasADi folds dt into the signals' constants), so the C harness and Python agree bit for bit
    k, x = cs.SX.sym("k"), cs.SX.sym("x", 4)
    tk = k * dt
    w0 = sc.exo_expr(tk)
    refs_k = sc.reference_expr(tk, params, order=1)
    sample = [
        default_model().output_expr(x, w0),
        w0,
        sc.exo_expr(tk + dt / 2),
        sc.exo_expr((k + 1) * dt),
        cs.vertcat(refs_k[0], refs_k[1]),
    ]
    return {
        "sfjm_sil_exo": cs.Function("sfjm_sil_exo", [t], [sc.exo_expr(t)], ["t"], ["w"]),
        "sfjm_sil_ref": cs.Function("sfjm_sil_ref", [t], [cs.vertcat(refs[0], refs[1])], ["t"], ["r"]),
        "sfjm_sil_sample": cs.Function(
            "sfjm_sil_sample", [k, x], sample, ["k", "x"], ["y_true", "w0", "wh", "w1", "r"]
        ),
        "sfjm_sil_measure": cs.Function(
            "sfjm_sil_measure",
            [y, noise, prev],
            [y_meas, angles],
            ["y_true", "noise", "prev_angles"],
            ["y_meas", "angles"],
        ),
    }


def embedded_set(
    params: str | Params = EMBEDDED_PRESET,
    scenario: str = SIL_SCENARIO,
    dt: float = SAMPLE_PERIOD,
    tuning: Tuning | None = None,
    u_max: float | None = None,
) -> EmbeddedSet:
    """Build the registry (cached): ``sfjm_ctrl_step``, ``sfjm_ctrl_delta``, ``sfjm_ctrl_init``, ``sfjm_plant_step``,
    ``sfjm_sil_exo`` (scenario signals w(t)), ``sfjm_sil_ref`` (references [x_r; ẋ_r](t)),
    ``sfjm_sil_sample(k, x) -> (y_true, w0, wh, w1, r)`` (sample k of the SIL: t_k = k·dt) and
    ``sfjm_sil_measure(y_true, noise, prev_angles) -> (y_meas, angles)`` (the scenario's sensor chain
    without its delay: :func:`sfjm_sym.simulation.sampled_loop.measured_output`).

    Parameters
    ----------
    params : str or Params
        A preset name or a :class:`~sfjm_sym.model.params.Params` (e.g. from a parameter file); the
        committed ``generated/`` sources are the default, preset :data:`EMBEDDED_PRESET`.
    scenario : str
        The software-in-the-loop scenario (built-in name).
    dt : float
        Sample period [s].
    tuning : Tuning or None
        The implementable scheme's tuning (None: :func:`sfjm_sym.control.tuning.tuning_for` the parameters;
        recorded in the C's MANIFEST.json).
    u_max : float or None
        The actuator limit the controller clips to (V); None: the scenario's ``[actuator]`` (inf: no clipping).
        The observer is designed for the scenario's sensor noise either way.
    """
    if tuning is not None and not isinstance(tuning, Tuning):
        raise ParameterError(
            f"tuning must be a sfjm_sym.control.tuning.Tuning (e.g. from load_tuning), got {type(tuning).__name__}"
        )
    if u_max is not None:
        u_max = finite_number(u_max, "u_max", positive=True, expected="a positive voltage")
    return _embedded_set(load_params(params), scenario, float(dt), tuning, u_max)


@lru_cache(maxsize=8)
def _embedded_set(params: Params, scenario: str, dt: float, tuning: Tuning | None, u_max: float | None) -> EmbeddedSet:
    tuning = tuning_for(params) if tuning is None else tuning
    sc = load_scenario(scenario)
    limit = sc.actuator.u_max if u_max is None else u_max
    scheme = make_scheme(
        "implementable",
        params,
        tuning=tuning,
        u_max=limit if np.isfinite(limit) else None,
        noise=sc.measurement.sigma,
    )
    funs = {
        "sfjm_ctrl_step": controller_step_function(scheme, dt),
        "sfjm_ctrl_delta": controller_delta_function(scheme, dt),
        "sfjm_ctrl_init": controller_init_function(scheme),
        "sfjm_plant_step": plant_step_function(params, dt),
        **_scenario_functions(sc, params, dt),
    }
    return EmbeddedSet(params, scheme, sc, dt, funs, tuning, float(limit))
