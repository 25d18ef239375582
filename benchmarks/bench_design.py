"""Design-time benchmark for ``sfjm design`` (not a test; prints, asserts nothing about wall time).

For each scheme: median of N runs of the full cvxpy compile + Clarabel solve (+ numpy re-check),
and the ratio against a baseline measured in the same run: ``scipy.linalg.solve_continuous_are``
of the same state dimension (8 states, the observer Riccati equation of the implementable scheme).

Run:  .venv/bin/python benchmarks/bench_design.py [--repeat 7] [--params classic]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from sfjm_sym.control.tuning import tuning_for
from sfjm_sym.model.params import load_params
from sfjm_sym.observers.implementable import impl_matrices
from sfjm_sym.synthesis.implementable import design_implementable
from sfjm_sym.synthesis.lmi import lmi31_certificate, salvage_design

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--params", default="classic")
    a = ap.parse_args()
    if a.repeat < 5:
        raise SystemExit("--repeat must be >= 5")
    p = load_params(a.params)
    m = impl_matrices(p)
    base = median_time(
        lambda: sla.solve_continuous_are(m.A.T, m.C.T, np.diag(tuning_for(p).observer_weights), np.eye(4)), a.repeat
    )
    rows = [
        ("paper (salvage, alpha=1)", median_time(lambda: salvage_design(p, 1.0), a.repeat)),
        ("implementable (alpha=0.05)", median_time(lambda: design_implementable(p, 0.05), a.repeat)),
        ("paper LMI (31) certificate (2 SDPs)", median_time(lambda: lmi31_certificate(p), a.repeat)),
    ]
    print(f"params={p.name}, median of {a.repeat}; baseline scipy solve_continuous_are (n=8): {base * 1e3:.3f} ms")
    for name, t in rows:
        print(
            f"  {name:38s} {t * 1e3:8.1f} ms   {t / base:8.0f}x baseline   target <= 50 ms: "
            f"{'met' if t <= 0.05 else 'NOT met'}"
        )


if __name__ == "__main__":
    main()
