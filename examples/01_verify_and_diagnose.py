"""Example 1: check the paper's printed matrices and the solvability of its estimation problem.

Run: ``python examples/01_verify_and_diagnose.py [preset]``.
"""

import sys

from sfjm_sym import preset
from sfjm_sym.model.plant import default_model
from sfjm_sym.structure.diagnose import diagnose
from sfjm_sym.structure.transform import theorem1
from sfjm_sym.structure.verify import run_checks


def main(name: str = "printed") -> int:
    params = preset(name)
    lf = default_model().linear_form(params)  # A, B, ... are Jacobians of eq (2)
    print("A =\n", lf.A)
    th = theorem1(lf.E_l, lf.C, lf.D_s, lf.D_N)  # Theorem 1 for these E_l, C
    print("phi =\n", th.phi.full())
    checks = run_checks(params, include_design=False)
    errata = sorted({c.erratum for c in checks if c.erratum})
    print(f"{len(checks)} checks, errata confirmed: {', '.join(errata)}")
    d = diagnose(params)
    print("invariant zeros:", [(z["re"], z["im"]) for z in d["invariant_zeros"]], "minimum phase:", d["minimum_phase"])
    return 1 if any(c.status == "fails" for c in checks) else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
