"""The Python reference of the software-in-the-loop tests: the sampled closed loop with its controller state.

:func:`sampled_closed_loop` is :func:`sfjm_sym.simulation.sampled_loop.simulate_sampled` (the one sampled
loop: integer counter t_k = k·dt, the scenario's sensor chain and actuator limit, the controller step
``sfjm_ctrl_step`` of the C) with the controller state z logged, in the layout of the C harness's CSV;
:func:`write_sil_noise` writes the noise samples the harness reads (``sfjm_sil ... --noise FILE``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from sfjm_sym.core import layout
from sfjm_sym.embedded.sampled import _check_dt
from sfjm_sym.model.params import Params
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.scenarios.sensing import Measurement
from sfjm_sym.simulation.observer_schemes import ImplementableScheme
from sfjm_sym.simulation.sampled_loop import simulate_sampled
from sfjm_sym.simulation.simulate import steps_of

__all__ = ["SampledRun", "sampled_closed_loop", "write_sil_noise"]


@dataclass
class SampledRun:
    """Result of :func:`sampled_closed_loop`: t_k, x_k, u_k, z_k (k = 0..N-1), refs, and y_k as the controller got."""

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    z: np.ndarray
    x_ref: np.ndarray
    y: np.ndarray | None = None


def sampled_closed_loop(
    scenario: Scenario,
    params: Params,
    scheme: ImplementableScheme,
    dt: float = 1e-3,
    t_end: float | None = None,
    *,
    ideal_sensor: bool = False,
) -> SampledRun:
    """The Python reference of the SIL tests: :func:`sfjm_sym.simulation.sampled_loop.simulate_sampled` (the one
    sampled loop: integer counter t_k = k·dt, the scenario's sensor chain and actuator limit, the controller step
    ``sfjm_ctrl_step`` of the C) with the controller state logged, as the N = t_end/dt samples k = 0..N-1.

    ``ideal_sensor``: run the scenario without its ``[measurement]`` table (the closed-loop FMU's sensor).
    """
    dt = _check_dt(dt)
    t_end = scenario.t_end if t_end is None else t_end
    n = steps_of(t_end, dt)
    sc = replace(scenario, measurement=Measurement()) if ideal_sensor else scenario
    tr = simulate_sampled(sc, params, scheme, dt, t_end, log_state=True)
    d = tr.data
    col = lambda names: np.column_stack([d[nm] for nm in names])[:n]  # noqa: E731
    return SampledRun(
        t=tr.t[:n],
        x=col(layout.X.names),
        u=d["u"][:n],
        z=col(layout.Z.fmu_names),
        x_ref=col([f"{nm}_ref" for nm in layout.X.names]),
        y=col([f"y_{nm}" for nm in layout.X.names]),
    )


def write_sil_noise(path: str | Path, scenario: Scenario, n: int) -> Path:
    """Write the noise of samples 0..n-1 of ``scenario`` (``scenario.measurement.noise_samples(n)``) for the
    C harness (``sfjm_sil ... --noise PATH``): one row per sample, 4 comma-separated values (``%.17g``, exact).

    Parameters
    ----------
    path : str or Path
        The CSV to write.
    scenario : Scenario
        Its ``[measurement]`` table gives σ and the seed.
    n : int
        Number of samples (the harness needs one row per sample it runs).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    np.savetxt(path, scenario.measurement.noise_samples(int(n)), delimiter=",", fmt="%.17g")
    return path
