"""Example 3: Case 1 (Figs 2-5), the implementable scheme against LQR-I and SMC.

Run: ``python examples/03_case1_figures.py``; PNGs go to ``$SFJM_EXAMPLE_OUT`` (default ./out/example03).
"""

import os
from pathlib import Path

from sfjm_sym import preset
from sfjm_sym.report.figures import plot_case
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.schemes import make_scheme
from sfjm_sym.simulation.simulate import closed_loop, metrics, simulate


def main() -> None:
    out = Path(os.environ.get("SFJM_EXAMPLE_OUT", "out")) / "example03"
    p = preset("classic")
    sc = load_scenario("case1-corrected")
    runs = [simulate(closed_loop(sc, p, make_scheme(s, p)), compiled=True) for s in ("implementable", "lqr", "smc")]
    for tr in runs:
        m = metrics(tr)
        print(f"{tr.scheme:>13}: theta_m RMS {m['theta_m_rms']:.4f}, theta_l RMS {m['theta_l_rms']:.4f} rad")
    for f in plot_case(runs, out, case=1):
        print("wrote", f)


if __name__ == "__main__":
    main()
