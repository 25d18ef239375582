"""Benchmark: 20-s Case 2 closed loop (implementable scheme), compiled simulation vs a plain numpy RK4 loop.

Both integrate the same closed-loop right-hand side (``sfjm_sym.simulation.simulate.closed_loop``): the
compiled run is the C-generated ``mapaccum`` of RK4 steps; the numpy run is an RK4 loop in
Python whose right-hand side is the same SX graph evaluated with numpy calls
(``numpy_eval.numpy_step``).  The numpy loop is timed on ``--numpy-steps`` steps and
extrapolated to 20 s (it would take minutes).  Prints ratios against the baseline measured in
the same run; targets (issue 4): ratio >= 100, compiled <= 50 ms.

Run: ``python benchmarks/bench_simulate.py``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from numpy_eval import numpy_step

from sfjm_sym.core.jit import compile_function
from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.schemes import make_scheme
from sfjm_sym.simulation.simulate import _rk4_step, closed_loop


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--numpy-steps", type=int, default=200)
    a = ap.parse_args()
    p = preset("classic")
    sc = load_scenario("case2-consistent")
    cl = closed_loop(sc, p, make_scheme("implementable", p))
    dt, n = 1e-3, round(sc.t_end / 1e-3)
    step = _rk4_step(cl, dt)
    sim = compile_function(step.mapaccum("sfjm_rk4_sim", n))
    X0 = np.concatenate([[0.0], cl.X0])
    sim(X0)  # warm up (load)
    walls = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        sim(X0)
        walls.append(time.perf_counter() - t0)
    t_c = statistics.median(walls)

    f = numpy_step(cl.rhs)
    X = cl.X0.copy()
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(a.numpy_steps):
        k1 = f(np.array([t]), X)[0]
        k2 = f(np.array([t + dt / 2]), X + dt / 2 * k1)[0]
        k3 = f(np.array([t + dt / 2]), X + dt / 2 * k2)[0]
        k4 = f(np.array([t + dt]), X + dt * k3)[0]
        X = X + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += dt
    t_np = (time.perf_counter() - t0) / a.numpy_steps * n
    # same arithmetic: the numpy loop's state after numpy_steps equals the compiled run's
    ref = np.array(step.mapaccum("chk", a.numpy_steps)(X0)[0].full())[1:, -1]
    err = float(np.max(np.abs(ref - X)))
    print(
        f"Case 2 closed loop, implementable, classic, {sc.t_end:g} s at 1 kHz ({n} RK4 steps, "
        f"{cl.rhs.n_instructions()} SX ops per rhs)"
    )
    print(
        f"  compiled (C, mapaccum):   {t_c * 1e3:9.2f} ms  (median of {a.repeat})  target <= 50 ms: "
        f"{'met' if t_c <= 0.05 else 'MISSED'}"
    )
    print(
        f"  numpy RK4 loop:           {t_np:9.2f} s   (extrapolated from {a.numpy_steps} steps; "
        f"state agrees to {err:.1e})"
    )
    print(
        f"  ratio numpy / compiled:   {t_np / t_c:9.0f} x   target >= 100: {'met' if t_np / t_c >= 100 else 'MISSED'}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
