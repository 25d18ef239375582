"""Example 2: the LMI of Theorem 2 (infeasible, with certificate), the salvage design, the implementable observer.

Run: ``python examples/02_design_observers.py``.
"""

import numpy as np

from sfjm_sym import preset
from sfjm_sym.observers.zero_limit import zero_limit
from sfjm_sym.synthesis.implementable import design_implementable
from sfjm_sym.synthesis.lmi import lmi31_certificate, salvage_design


def main() -> None:
    for name in ("printed", "classic"):
        p = preset(name)
        cert = lmi31_certificate(p)  # max t s.t. LMI (31) <= -t I: t* < 0 means infeasible (E13)
        print(f"[{name}] LMI (31) corrected: t* = {cert.t_star:.4f} (forcing block: {cert.forcing_block})")
        d = salvage_design(p)  # (31) without the e_w block, decay rate alpha
        print(
            f"[{name}] salvage: |H1| = {np.linalg.norm(d.H1, 2):.1f}, |H2| = {np.linalg.norm(d.H2, 2):.1f}, "
            f"A_e max Re = {np.max(np.linalg.eigvals(d.A_e()).real):.3f}"
        )
        imp = design_implementable(p)  # measured y and u only
        print(
            f"[{name}] implementable: |L| = {np.linalg.norm(imp.L, 2):.1f}, slowest pole "
            f"{np.max(np.linalg.eigvals(imp.error_matrix()).real):.3f}"
        )
        z = zero_limit(p)
        print(f"[{name}] +0.5 zero: poorly estimated direction {z['direction_w']}")


if __name__ == "__main__":
    main()
