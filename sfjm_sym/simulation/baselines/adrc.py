"""Linear ADRC of the link: an extended-state observer on the link's chain with output-bias states and a PD-type law
in the bandwidth parameterization (:class:`ADRC`, scheme ``adrc``; docs/baselines.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import casadi as cs
import numpy as np

from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.simulation.baselines.common import MeasuredStart, binomial_gains, clip_input
from sfjm_sym.simulation.baselines.knobs import fill_knobs
from sfjm_sym.simulation.simulate import SchemeTerms

__all__ = [
    "ADRC",
    "LESO_CHAIN_POLES",
    "LESO_EXTENDED_POLES",
    "FlatChain",
    "flat_chain",
    "leso_bias_design",
    "sensor_directions",
]


@dataclass(frozen=True)
class FlatChain:
    """The link angle's chain of the nominal plant (1): ξ = T(x) = (θ_l, θ̇_l, θ̈_l, θ_l⁽³⁾), ξ̇₄ = f₀(x) + b₀ u.

    Every entry is a Lie derivative of θ_l along eq (1) (gravity included), from the model expressions:
    ξ₃ = a41 (θ_m − θ_l) − c_g sin θ_l, ξ₄ = a41 (w_m − w_l) − c_g cos θ_l w_l, b₀ = a41 b.
    ``function(x) -> (ξ, ∂ξ₄/∂x, f₀)``.
    """

    function: cs.Function
    b0: float


def flat_chain(params: Params) -> FlatChain:
    """The link chain of :class:`FlatChain` for ``params`` (relative degree 4 is checked).

    Parameters
    ----------
    params : Params
        The plant.

    Returns
    -------
    FlatChain
        ``function(x) -> (xi (4), dxi4_dx (1×4), f0)`` and the input gain b₀.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> round(flat_chain(preset("classic")).b0, 6)  # a41 b = 19.5 · 21.6
    421.2
    """
    model = default_model()
    p = cs.DM(params.vector())
    x = model.x
    f = cs.substitute(model.f_nominal, cs.vertcat(model.u, model.p), cs.vertcat(0, p))
    g = cs.substitute(cs.jacobian(model.f_nominal, model.u), model.p, p)
    xi = [x[1]]
    for _ in range(3):
        if not cs.simplify(cs.jtimes(xi[-1], x, g)).is_zero():
            raise AssertionError("the link angle's relative degree is below 4")  # eq (1): u enters w_m only
        xi.append(cs.jtimes(xi[-1], x, f))
    b0 = cs.evalf(cs.substitute(cs.jtimes(xi[3], x, g), x, cs.DM.zeros(4)))
    fn = cs.Function("sfjm_flat_chain", [x], [cs.vertcat(*xi), cs.jacobian(xi[3], x), cs.jtimes(xi[3], x, f)])
    return FlatChain(fn, float(b0))


def sensor_directions(model: SFJMModel | None = None) -> np.ndarray:
    """[D_s D_N] (4×2): the output directions of the sensor fault u_s and the output disturbance d_s.

    Parameters
    ----------
    model : SFJMModel, optional
        The plant model (default: :func:`default_model`).

    Returns
    -------
    ndarray (4, 2)
        ∂y/∂(u_s, d_s) of eq (3).

    Examples
    --------
    >>> sensor_directions().tolist()
    [[1.0, 0.0], [-2.0, 0.0], [0.5, 0.0], [0.0, 1.0]]
    """
    m = default_model() if model is None else model
    D = cs.jacobian(m.y, cs.vertcat(m.exo("u_s"), m.exo("d_s")))
    return np.array(cs.evalf(D).full(), dtype=float)


#: the LESO's chain poles and extended-state poles, in units of −ω_o (:func:`leso_bias_design`)
LESO_CHAIN_POLES: tuple[float, ...] = (1.0, 1.2, 1.4, 1.6)
LESO_EXTENDED_POLES: tuple[float, ...] = (0.1, 0.12, 0.14)


def leso_bias_design(omega_o: float, H: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, C, L, poles) of the bias-extended LESO of :class:`ADRC`: state [ξ (4); f; u_s; d_s].

    A: the chain's integrators ξ̇ = (ξ₂, ξ₃, ξ₄, f) with constant f, u_s, d_s (input b₀ e₄ apart); C = [I₄ 0 H]
    (H = ∂T/∂x(0) D: the biases seen on the measured chain).  The poles are placed by a fixed rule,
    −ω_o · (:data:`LESO_CHAIN_POLES`, :data:`LESO_EXTENDED_POLES`): the chain's four at the LESO's bandwidth
    (spread by 20 % steps: with 4 outputs repeated poles make the placement ill-conditioned), the three
    extended states (total disturbance, u_s, d_s) a decade slower, so that the step of a sensor fault is
    not taken into f̂ and the biases are not taken from the chain's fast transients; L by
    :func:`scipy.signal.place_poles` (KNV0) on the dual.

    Parameters
    ----------
    omega_o : float
        Observer bandwidth, rad/s.
    H : ndarray (4, 2)
        The biases' directions on the measured chain.

    Returns
    -------
    A : ndarray (7, 7)
    C : ndarray (4, 7)
    L : ndarray (7, 4)
    poles : ndarray (7,)

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> A, C, L, poles = leso_bias_design(10.0, ADRC(preset("classic")).chain_bias_map())
    >>> np.allclose(np.sort(np.linalg.eigvals(A - L @ C).real), np.sort(poles), atol=1e-4)
    True
    """
    from scipy.signal import place_poles

    A = np.zeros((7, 7))
    A[:4, 1:5] = np.eye(4)
    C = np.hstack([np.eye(4), np.zeros((4, 1)), np.asarray(H, dtype=float)])
    poles = -omega_o * np.concatenate([LESO_CHAIN_POLES, LESO_EXTENDED_POLES])
    L = place_poles(A.T, C.T, poles, method="KNV0").gain_matrix.T
    return A, C, np.asarray(L, dtype=float), poles


@dataclass
class ADRC(MeasuredStart):
    """Linear ADRC of the link: a LESO on the link's chain with output-bias extended states + a PD-type law.

    The nominal chain is ξ⁽⁴⁾ = b₀ u + f (ξ = T(x) of :func:`flat_chain`), f the total disturbance
    (everything but b₀ u: the flexible joint's own dynamics, gravity, faults, disturbances).  Every state
    is measured, but the sensor fault u_s and the output disturbance d_s enter y = x + D β (β = (u_s, d_s),
    D = :func:`sensor_directions`), so the LESO's measurement model carries them as extended states
    (state ẑ = [ξ̂ (4); f̂; β̂ (2)])::

        dẑ/dt = A ẑ + B b₀ u + L (T(y − D β̂) − ẑ[:4]),   L = :func:`leso_bias_design`

    Law (all four poles of the nominal chain at −ω_c), references through the same chain:
    ξ_r = T(x_r), ξ̇_r4 = ∂T₄/∂x(x_r) ẋ_r, ::

        u = (ξ̇_r4 + Σ_j k_j (ξ_r,j − ξ̂_j) − f̂) / b₀,   k_j = C(4, j−1) ω_c⁵⁻ʲ

    ``omega_o``, ``omega_c`` (rad/s): None takes :data:`BASELINE_KNOBS`.  With ``u_max`` the command is
    clipped and the LESO gets the applied u (the LESO is the only integrator: no windup).  ``noise`` is
    accepted and not used (the bandwidth design has no noise model).  ẑ(0) = [T(y(0)); f₀(y(0)); 0; 0].
    """

    params: Params
    omega_o: float | None = None
    omega_c: float | None = None
    name: str = "adrc"
    nz: int = 7
    u_max: float | None = None
    noise: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        fill_knobs(self, "adrc")
        self._chain = flat_chain(self.params)
        self._D = sensor_directions()

    @property
    def b0(self) -> float:
        """The nominal input gain b₀ = a41 b of the link chain."""
        return self._chain.b0

    def chain_bias_map(self) -> np.ndarray:
        """H = ∂T/∂x(0) D (4×2): how u_s and d_s show on the measured chain T(y) near x = 0."""
        x = cs.SX.sym("x", 4)
        J = cs.evalf(cs.substitute(cs.jacobian(self._chain.function(x)[0], x), x, cs.DM.zeros(4)))
        return np.array(J.full()) @ self._D

    def observer_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, L) of the LESO: chain integrators, input b₀ e₄, C = [I₄ 0 H], gain L."""
        A, C, L, _ = leso_bias_design(float(cast(float, self.omega_o)), self.chain_bias_map())
        B = np.zeros((7, 1))
        B[3, 0] = self.b0
        return A, B, C, L

    def design_poles(self) -> np.ndarray:
        """The LESO's error poles by the rule of :func:`leso_bias_design`."""
        return leso_bias_design(float(cast(float, self.omega_o)), self.chain_bias_map())[3]

    def error_matrix(self) -> np.ndarray:
        """A − L C: the LESO's error dynamics at x = 0 (eigenvalues :meth:`design_poles`)."""
        A, _, C, l_ = self.observer_matrices()
        return A - l_ @ C

    def controller_gains(self) -> np.ndarray:
        """k_1..k_4 on ξ_r − ξ̂ (the chain's closed loop is (s + ω_c)⁴)."""
        return binomial_gains(float(cast(float, self.omega_c)), 4)[::-1]

    def observer_rhs(self, z: Any, y: Any, u: Any) -> Any:
        """dẑ/dt of the LESO at measurement y (innovation T(y − D β̂) − ξ̂) and applied input u."""
        A, B, _, l_ = (cs.DM(m) for m in self.observer_matrices())
        y_c = y - cs.DM(self._D) @ z[5:7]
        return A @ z + B * u + l_ @ (self._chain.function(y_c)[0] - z[:4])

    def initial_state(self, y0: Any) -> np.ndarray:
        """ẑ(0) = [T(y0); f₀(y0); 0; 0] (the chain and its drift at the first measurement, no bias)."""
        xi, _, f0 = self._chain.function(np.asarray(y0, dtype=float))
        return np.concatenate([np.array(xi.full()).ravel(), [float(f0)], [0.0, 0.0]])

    def terms(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], oracle: dict[str, cs.SX]) -> SchemeTerms:
        """The LESO and the law above."""
        xi_r, dxi4_dx, _ = self._chain.function(refs[0])
        k = cs.DM(self.controller_gains()).T
        v = dxi4_dx @ refs[1] + k @ (xi_r - z[:4])
        u = clip_input((v - z[4]) / self.b0, self.u_max)
        return SchemeTerms(
            u=u,
            dz=self.observer_rhs(z, y, u),
            estimates={"theta_l": z[0], "w_l": z[1], "u_s": z[5], "d_s": z[6]},
            extras={"xi3_hat": z[2], "xi4_hat": z[3], "f_hat": z[4]},
        )
