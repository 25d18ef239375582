"""What the +0.5 invariant zero (E7) leaves to any observer of the unknown inputs built from y and u.

The unknown-input system of the implementable observer (:mod:`sfjm_sym.observers.implementable`)
has an invariant zero in the right half plane: no stable observer reconstructs all four unknown
inputs asymptotically (docs/observer.md, section "The +0.5 invariant zero").  :func:`zero_limit`
quantifies it: the zero direction, the H∞ lower bound of the error transfer and the slowest error
pole of ever cheaper Kalman designs.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg as sla

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import Params
from sfjm_sym.observers.implementable import impl_matrices
from sfjm_sym.structure.diagnose import invariant_zeros, unknown_input_system

__all__ = ["zero_limit"]


def zero_limit(params: Params, q_grid: tuple[float, ...] = (1e2, 1e4, 1e6, 1e8)) -> dict[str, Any]:
    """Quantify what the +0.5 invariant zero (E7) leaves to any observer built from y and u.

    Returns
    -------
    dict
        ``zero`` (the invariant zero), ``direction_w`` (w0 over (v, d_l, u_s, d_s), normalized to
        unit 2-norm: the poorly estimated combination), ``direction_x``; ``interpolation``: for
        every stable observer the error transfer T from ẇ to e = X − X̂ satisfies
        T(z) G w̃0 = X0 with X0 = [x0; w0] the zero direction and w̃0 = z w0 (independent of L),
        hence ‖T‖∞ ≥ ‖X0‖/‖z w0‖ and ‖T_w‖∞ ≥ ‖w0‖/‖z w0‖ = 1/z for the w-part;
        ``cheap_limit_slowest_pole``: slowest error pole of the Kalman design with weights q·I
        for q in ``q_grid`` (tends to the mirror image −z).
    """
    zs = invariant_zeros(unknown_input_system(params, virtual=True))
    rhp = [z for z in zs if z["re"] > 0]
    if not rhp:
        raise SfjmError(f"params={params.name}: no right-half-plane invariant zero found")
    z = rhp[0]
    zval = complex(z["re"], z["im"])
    names = ["v", "d_l", "u_s", "d_s"]
    w0 = np.array([z["w0"][n] for n in names])
    x0 = np.array(z["x0"])
    nrm = np.linalg.norm(np.concatenate([x0, w0]))
    m = impl_matrices(params)
    X0 = np.concatenate([x0, w0])
    poles = {}
    for q in q_grid:
        Qn = sla.block_diag(np.zeros((4, 4)), q * np.eye(4)) + 1e-9 * np.eye(8)
        S = sla.solve_continuous_are(m.A.T, m.C.T, Qn, np.eye(4))
        Lk = S @ m.C.T
        poles[f"{q:g}"] = float(np.max(np.linalg.eigvals(m.A - Lk @ m.C).real))
    # interpolation check with an arbitrary stabilizing gain: (zI − A + LC) X0 = G (z w0)
    Gw = np.vstack([np.zeros((4, 4)), np.eye(4)])
    resid = float(np.linalg.norm((zval * np.eye(8) - m.A) @ X0 - Gw @ (zval * w0)))
    return {
        "zero": [zval.real, zval.imag],
        "direction_w": dict(zip(names, (w0 / np.linalg.norm(w0)).tolist())),
        "direction_x": (x0 / nrm).tolist(),
        "interpolation_residual": resid,
        "C_X0_norm": float(np.linalg.norm(m.C @ X0)),
        "hinf_lower_bound_w": float(1.0 / abs(zval)),
        "hinf_lower_bound_full": float(np.linalg.norm(X0) / np.linalg.norm(zval * w0)),
        "cheap_limit_slowest_pole": poles,
        "mirror_pole": -zval.real,
    }
