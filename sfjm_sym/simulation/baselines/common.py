"""Pieces shared by the baselines: the linearized plant, input clipping, anti-windup, the LQR-I and Kalman gains,
the bandwidth parameterization, and the start of an estimator from the first measurement."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import casadi as cs
import numpy as np
from scipy.linalg import solve_continuous_are

from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.simulation.observer_schemes import _y0

__all__ = [
    "MeasuredStart",
    "binomial_gains",
    "clip_input",
    "conditional_integration",
    "kalman_gain",
    "linearized_plant",
    "lqri_gain",
    "lqri_law",
]


def linearized_plant(params: Params, model: SFJMModel | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(A − c_g e4 e2ᵀ, B): the Jacobian of eq (1) at x = 0, from the model expressions."""
    model = model or default_model()
    J = cs.Function(
        "sfjm_linearize",
        [model.x, model.u, model.p],
        [cs.jacobian(model.f_nominal, model.x), cs.jacobian(model.f_nominal, model.u)],
    )
    A, B = J(np.zeros(4), 0.0, params.vector())
    return np.array(A.full()), np.array(B.full())


def clip_input(u: Any, u_max: float | None) -> Any:
    """u clipped to ±``u_max`` (no limit: u itself).

    Parameters
    ----------
    u : SX
        The command.
    u_max : float or None
        The actuator limit, V.

    Returns
    -------
    SX
        The applied input.

    Examples
    --------
    >>> float(clip_input(cs.DM(15.0), 12.0))
    12.0
    """
    return u if u_max is None else cs.fmin(u_max, cs.fmax(-u_max, u))


def conditional_integration(dz: Any, du_dz: Any, u_cmd: Any, u: Any) -> Any:
    """Anti-windup by conditional integration: ż = 0 while the integrator drives u further into the limit.

    Parameters
    ----------
    dz : SX
        The integrator's derivative without a limit.
    du_dz : SX
        ∂u/∂z, the sign with which the integrator enters u.
    u_cmd, u : SX
        The command and the applied (clipped) input.

    Returns
    -------
    SX
        ż with the integration stopped where ``sign(u_cmd − u) · ∂u/∂z · ż > 0``.

    Examples
    --------
    >>> float(conditional_integration(cs.DM(1.0), cs.DM(1.0), cs.DM(15.0), cs.DM(12.0)))
    0.0
    """
    return cs.if_else(cs.sign(u_cmd - u) * du_dz * dz > 0, 0, dz)


def lqri_gain(params: Params, q: Sequence[float], r: float = 1.0) -> np.ndarray:
    """K (1×5) of the LQR on [e_θm, e_θl, e_wm, e_wl, ∫e_θl] for the plant linearized at 0 (scipy CARE).

    Parameters
    ----------
    params : Params
        The plant.
    q : 5 floats
        State weights of [e_θm, e_θl, e_wm, e_wl, ∫e_θl].
    r : float
        Input weight.

    Returns
    -------
    ndarray (1, 5)
        K = R⁻¹ Bᵀ P; u = −K [e; ∫e_θl].

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> lqri_gain(preset("classic"), (10, 100, 0.1, 0.1, 50)).shape
    (1, 5)
    """
    A, B = linearized_plant(params)
    Aa = np.block([[A, np.zeros((4, 1))], [np.array([[0, 1, 0, 0, 0]])]])
    Ba = np.vstack([B, [[0.0]]])
    P = solve_continuous_are(Aa, Ba, np.diag(np.asarray(q, dtype=float)), np.array([[r]]))
    return (Ba.T @ P) / r


def kalman_gain(A: np.ndarray, C: np.ndarray, Q: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Steady-state Kalman gain L = P Cᵀ R⁻¹, P the stabilizing solution of A P + P Aᵀ − P Cᵀ R⁻¹ C P + Q = 0.

    Parameters
    ----------
    A, C : ndarray
        The model ẋ = A x + w, y = C x + v.
    Q, R : ndarray
        Process and measurement noise intensities.

    Returns
    -------
    ndarray
        L (n × m): A − L C is Hurwitz.

    Examples
    --------
    >>> L = kalman_gain(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[1.0, 0.0]]), np.eye(2), np.eye(1))
    >>> bool(np.all(np.linalg.eigvals(np.array([[0.0, 1.0], [0.0, 0.0]]) - L @ np.array([[1.0, 0.0]])).real < 0))
    True
    """
    P = solve_continuous_are(A.T, C.T, Q, R)
    return P @ C.T @ np.linalg.inv(R)


def binomial_gains(omega: float, n: int) -> np.ndarray:
    """Coefficients c_1..c_n of (s + ω)ⁿ = sⁿ + c_1 sⁿ⁻¹ + … + c_n: c_i = C(n, i) ωⁱ (bandwidth parameterization).

    Parameters
    ----------
    omega : float
        Bandwidth, rad/s.
    n : int
        Order.

    Returns
    -------
    ndarray (n,)
        c_1 … c_n.

    Examples
    --------
    >>> binomial_gains(2.0, 3).tolist()
    [6.0, 12.0, 8.0]
    """
    return np.array([math.comb(n, i) * omega**i for i in range(1, n + 1)], dtype=float)


def lqri_law(K: Any, e: Any, zi: Any, u_max: float | None, feedforward: Any = None) -> tuple[Any, Any]:
    """(applied u, d∫e_θl/dt) of the LQR-I u = −K_x e − K_i ∫e_θl (− ``feedforward``), clipped to ±``u_max``.

    Parameters
    ----------
    K : DM (1, 5)
        The gain of :func:`lqri_gain`.
    e : SX (4,)
        The state error (measured or estimated state − reference).
    zi : SX
        The integrator ∫e_θl.
    u_max : float or None
        The actuator limit, V (the integrator then stops in the direction of the limit,
        :func:`conditional_integration`).
    feedforward : SX, optional
        Subtracted from the command (a disturbance compensation).

    Returns
    -------
    (SX, SX)
        The applied input and the integrator's derivative.

    Examples
    --------
    >>> u, dz = lqri_law(cs.DM([[1.0, 2.0, 0.0, 0.0, 3.0]]), cs.DM([0.0, 10.0, 0.0, 0.0]), cs.DM(0.0), 12.0)
    >>> float(u), float(dz)
    (-12.0, 0.0)
    """
    u_cmd = -(K[:, :4] @ e) - K[:, 4] * zi
    if feedforward is not None:
        u_cmd = u_cmd - feedforward
    u = clip_input(u_cmd, u_max)
    dzi = e[1] if u_max is None else conditional_integration(e[1], -K[:, 4], u_cmd, u)
    return u, dzi


class MeasuredStart:
    """Mixin: a scheme whose state starts from the first measurement, ``initial_state(y0)``."""

    nz: int

    def initial_state(self, y0: Any) -> np.ndarray:
        """z(0): the state estimate x̂ = y0, every other entry 0."""
        return np.concatenate([np.asarray(y0, dtype=float), np.zeros(self.nz - 4)])

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at y(0)."""
        return self.initial_state(_y0(scenario))

    def z0_from(self, y0: np.ndarray, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at the first measured sample ``y0``."""
        return self.initial_state(y0)
