"""Example 4: Case 2 (Figs 6-15): states and estimates, faults and disturbances with estimates, u.

Run: ``python examples/04_case2_figures.py``; PNGs go to ``$SFJM_EXAMPLE_OUT`` (default ./out/example04).
"""

import os
from pathlib import Path

from sfjm_sym import preset
from sfjm_sym.report.figures import plot_case
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.schemes import make_scheme
from sfjm_sym.simulation.simulate import closed_loop, metrics, simulate


def main() -> None:
    out = Path(os.environ.get("SFJM_EXAMPLE_OUT", "out")) / "example04"
    p = preset("classic")
    sc = load_scenario("case2-consistent")
    runs = [simulate(closed_loop(sc, p, make_scheme(s, p)), compiled=True) for s in ("implementable", "paper", "lqr")]
    for tr in runs:
        m = metrics(tr)
        est = ", ".join(f"{k} {v:.3g}" for k, v in m["estimation_rms"].items())
        print(
            f"{tr.scheme:>13}: theta_m {m['theta_m_rms']:.4f}, theta_l {m['theta_l_rms']:.4f} rad; "
            f"estimation RMS: {est}"
        )
    for f in plot_case(runs, out, case=2):
        print("wrote", f)


if __name__ == "__main__":
    main()
