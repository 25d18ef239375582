"""FMU benchmark (not a test; prints, asserts nothing about wall time).

Wall time of fmpy simulating 20 s (Case 2) of each FMU, as a ratio to the Python closed loop
:func:`sfjm_sym.embedded.sil_reference.sampled_closed_loop` (CasADi mapaccum) measured in the same run.
Median of N runs each (one warm-up).  FMUs are built fresh into a temporary folder.

* ``sfjm_closed_loop`` (FMI 2) and ``sfjm_closed_loop_fmi3``: fmpy CS master, output every 1 ms;
* ``sfjm_plant``: fmpy CS master, 1 ms, u = 0 (open loop, built-in Case 2);
* ``sfjm_controller``: fmpy CS master, 1 ms, inputs held at their start values;
* ``sfjm_plant`` with 0.5-ms communication steps (each sample in two RK4 pieces);
* ``sfjm_plant_me`` (FMI 3) and ``sfjm_plant_me_fmi2``: fmpy CVode (rtol 1e-8), output every 10 ms, u = 0, time
  events at the switches;
* co-simulation: the Python master of the tests (plant CS + controller CS, 1 ms).

Run:  .venv/bin/python benchmarks/bench_fmu.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fmpy import simulate_fmu

from sfjm_codegen.fmu.build import build_all
from sfjm_sym.embedded.registry import embedded_set
from sfjm_sym.embedded.sil_reference import sampled_closed_loop

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time

T_END = 20.0


def _cosim(fmus: dict[str, Path], es) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from helpers import cosim  # the master of the tests (tests/helpers.py)

    cosim(fmus, es, T_END)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    es = embedded_set()
    with tempfile.TemporaryDirectory() as tmp:
        fmus = {f.stem: f for f in build_all(Path(tmp) / "src", Path(tmp) / "fmu")}
        base = median_time(lambda: sampled_closed_loop(es.scenario, es.params, es.scheme, es.dt, T_END), a.repeat)
        runs = {
            "sfjm_closed_loop (CS, 1 ms)": lambda: simulate_fmu(
                str(fmus["sfjm_closed_loop"]), stop_time=T_END, output_interval=es.dt
            ),
            "sfjm_closed_loop_fmi3 (CS, 1 ms)": lambda: simulate_fmu(
                str(fmus["sfjm_closed_loop_fmi3"]), stop_time=T_END, output_interval=es.dt
            ),
            "sfjm_plant (CS, 1 ms)": lambda: simulate_fmu(
                str(fmus["sfjm_plant"]), stop_time=T_END, output_interval=es.dt
            ),
            "sfjm_plant (CS, 0.5-ms steps)": lambda: simulate_fmu(
                str(fmus["sfjm_plant"]), stop_time=T_END, output_interval=es.dt / 2
            ),
            "sfjm_controller (CS, 1 ms)": lambda: simulate_fmu(
                str(fmus["sfjm_controller"]), stop_time=T_END, output_interval=es.dt
            ),
            "sfjm_plant_me (ME, CVode)": lambda: simulate_fmu(
                str(fmus["sfjm_plant_me"]),
                fmi_type="ModelExchange",
                stop_time=T_END,
                output_interval=0.01,
                relative_tolerance=1e-8,
            ),
            "sfjm_plant_me_fmi2 (ME, CVode)": lambda: simulate_fmu(
                str(fmus["sfjm_plant_me_fmi2"]),
                fmi_type="ModelExchange",
                stop_time=T_END,
                output_interval=0.01,
                relative_tolerance=1e-8,
            ),
            "co-simulation plant+controller (Python master, 1 ms)": lambda: _cosim(fmus, es),
        }
        print(f"baseline sampled_closed_loop (Python/CasADi, 20 s, 20000 steps): {base * 1e3:.1f} ms")
        print(f"{'run':55s} {'wall [ms]':>10s} {'ratio':>8s}")
        for name, fn in runs.items():
            t = median_time(fn, a.repeat)
            print(f"{name:55s} {t * 1e3:10.1f} {t / base:8.2f}")


if __name__ == "__main__":
    main()
