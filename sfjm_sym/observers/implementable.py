"""Scheme ``implementable``: an observer that uses measured y and u only (deployable).

Model (linear part of eq (3) + the known gravity term, virtual fault of Remark 3)::

    X = [x (4); v; d_l; u_s; d_s] ∈ R⁸,   v = d_m + b·u_f   (E6: only v is identifiable)
    Ẋ = A_X X + B_X u + M_g g(θ_l) ,      y = C_X X,      (unknown inputs modelled as ẇ = 0)
    g(θ_l) = −c_g sin θ_l  (row of ẇ_l; M_g = e4)

Observer::

    dX̂/dt = A_X X̂ + B_X u + M_g g(θ̂_l) + L (y − C_X X̂)

X̂ is, in this order, the first 8 entries of the controller state
(:data:`sfjm_sym.core.layout.Z`: ``theta_m_hat`` ... ``d_s_hat``).

The gain L comes from :func:`sfjm_sym.synthesis.implementable.design_implementable` (the LMI form
of a Riccati design) or a gains file; the +0.5 invariant zero (E7) that limits every such
observer is quantified by :func:`sfjm_sym.observers.zero_limit.zero_limit`, and the open-loop
behaviour on Case 2 by :func:`sfjm_sym.observers.open_loop.open_loop_run`.

The CasADi right-hand side :func:`implementable_observer_function` embeds the gains L
as **numeric constants** (or takes them as SX symbols, for the FMUs' tunable gain); ``p`` stays a symbolic input.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.validation import finite_array
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.structure.diagnose import unknown_input_system

__all__ = ["ImplMatrices", "impl_matrices", "implementable_observer_function"]


@dataclass(frozen=True)
class ImplMatrices:
    """A_X (8×8), B_X (8×1), C_X (4×8), G = I₈ (process-noise input), M_g (8×1), γ = c_g (Lipschitz)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    G: np.ndarray
    M_g: np.ndarray
    gamma: float


def impl_matrices(params: Params) -> ImplMatrices:
    """Matrices of the augmented model above, from the Jacobian-derived unknown-input system."""
    sys = unknown_input_system(params, virtual=True)
    lf = default_model().linear_form(params)
    A, C = sys.extended()
    B = np.vstack([lf.B, np.zeros((4, 1))])
    G = np.eye(8)
    M = np.zeros((8, 1))
    model = default_model()
    rows = [i for i in range(model.nx) if not model.gravity[i].is_zero()]  # where the known nonlinearity enters
    M[rows, 0] = 1.0
    return ImplMatrices(A, B, C, G, M, float(params.c_g))


def implementable_observer_function(params_or_gain: Any) -> cs.Function:
    """``sfjm_impl_observer_rhs(t, xhat, y, u, p) -> (xhat_dot, x_hat, w_hat)``.

    Parameters
    ----------
    params_or_gain : ImplDesign or array_like (8, 4) or SX (8, 4)
        The gain L, or a design with an attribute ``L`` (e.g. an
        :class:`~sfjm_sym.synthesis.implementable.ImplDesign`), embedded as numeric constants (or an SX matrix of
        symbols: a tunable gain, the same graph with its entries as free variables of the expressions).  ``p``
        (PARAM_NAMES order) is symbolic, so A_X, B_X and the gravity term −c_g sin θ̂_l follow the
        parameter vector passed at run time.

    Notes
    -----
    ``w_hat = [v̂, d̂_l, û_s, d̂_s]``; d_m and u_f are not separately identifiable (E6).
    """
    L = getattr(params_or_gain, "L", params_or_gain)
    if isinstance(L, cs.SX):  # a tunable gain (the FMUs): the same graph with L's entries as symbols
        if L.shape != (8, 4):
            raise ParameterError(f"implementable observer gain L is an SX of shape {L.shape}; valid: (8, 4)")
    else:
        L = finite_array(L, "implementable observer gain L", (8, 4), kind="matrix")
    model = default_model()
    t = cs.SX.sym("t")
    xh = cs.SX.sym("xhat", 8)
    y = cs.SX.sym("y", 4)
    u = cs.SX.sym("u", 1)
    p = model.p
    x, w4 = xh[:4], xh[4:]
    # plant expression with (u_f, d_m, d_l, u_s, d_s) = (0, v, d_l, u_s, d_s) and no uncertainty:
    w_full = model.exo_from_virtual(w4)
    xdot = model.rhs_expr(x, u, w_full, p)  # contains −c_g sin θ̂_l (the known gravity)
    yhat = model.output_expr(x, w_full)
    Ld = L if isinstance(L, cs.SX) else cs.DM(L)
    innov = Ld @ (y - yhat)
    rhs = cs.vertcat(xdot, cs.DM.zeros(4, 1)) + innov
    return cs.Function(
        "sfjm_impl_observer_rhs",
        [t, xh, y, u, p],
        [rhs, x, w4],
        ["t", "xhat", "y", "u", "p"],
        ["xhat_dot", "x_hat", "w_hat"],
        {"allow_free": True} if isinstance(L, cs.SX) else {},  # symbolic L: free in the graph, for SX calls only
    )
