"""Example 5: change the plant (a stiffer spring), redesign both observers and re-run Case 2.

Run: ``python examples/05_change_parameters_and_redesign.py``.
"""

from sfjm_sym import preset
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.schemes import make_scheme
from sfjm_sym.simulation.simulate import closed_loop, metrics, simulate
from sfjm_sym.structure.diagnose import diagnose


def main() -> None:
    p = preset("classic").replace(a41=25.0, name="stiffer")  # validated copy; k/J_l = 25
    d = diagnose(p)
    print("invariant zeros:", [z["re"] for z in d["invariant_zeros"]], "(the +0.5 zero does not depend on a41)")
    sc = load_scenario("case2-consistent")  # its motor reference is re-derived for a41 = 25 (inverse dynamics)
    for scheme in ("implementable", "lqr"):
        m = metrics(simulate(closed_loop(sc, p, make_scheme(scheme, p)), compiled=True))  # designs redone for p
        print(f"{scheme:>13}: theta_m RMS {m['theta_m_rms']:.4f}, theta_l RMS {m['theta_l_rms']:.4f} rad")


if __name__ == "__main__":
    main()
