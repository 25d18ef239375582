"""The numbers printed in Sec. IV of the paper, typed once as data to compare against.

Nothing in the model is computed from these: they are the paper's claims, and
``sfjm verify`` checks each against the expressions of :mod:`sfjm_sym.model.plant`
and :mod:`sfjm_sym.structure.transform`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PRINTED"]

_P = np.array([[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]], dtype=float)

PRINTED: dict[str, np.ndarray] = {
    "A": np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-48.6, 48.6, -1.25, 0], [1.95, -1.95, 0, 0]]),
    "B": np.array([[0], [0], [21.6], [0]]),
    "E_m": np.array([[0], [0], [1], [0]], dtype=float),
    "E_l": np.array([[0], [0], [0], [1]], dtype=float),
    "C": np.eye(4),
    "M": np.eye(4),
    "D_N": np.array([[0], [0], [0], [1]], dtype=float),
    "D_s": np.array([[1], [-2], [0.5], [0]]),
    "B_a": np.array([[0, 0], [0, 0], [1, 21.6], [0, 0]]),
    "phi": _P,
    "psi": _P.copy(),
    "phi_M": _P.copy(),
    "phi_B": np.array([[0], [0], [0], [21.6]]),
    "psi_D_s": np.array([[0], [1], [-2], [0.5]]),
    "phi_A_phi_inv": np.array([[0, 1.95, -1.95, 0], [0, 0, 0, 1.0], [1.0, 0, 0, 0], [0, -48.6, 48.6, -1.25]]),
    "phi_E_l": np.array([[1], [0], [0], [0]], dtype=float),
    "psi_D_N": np.array([[1], [0], [0], [0]], dtype=float),
    "psi_C_phi_inv": np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [2, 2, 0, 1]], dtype=float),
}

#: Table 1 as printed (SI units as intended; G's printed value and unit are wrong, E1).
TABLE1_AS_PRINTED: dict[str, float] = {
    "J_m": 3.7e-3,
    "J_l": 9.3e-3,
    "m": 2.1e-1,
    "b_link": 3.1e-1,
    "k": 1.8e-1,
    "G": 4.6e-2,
    "k_tau": 8e-2,
}
