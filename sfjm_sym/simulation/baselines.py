"""Baseline controllers: LQR with integral action and a conventional SMC on measured y, and three
observer-based ones an expert would try first (docs/baselines.md).

* :class:`LQRIntegral`, :class:`ConventionalSMC`: no observer; both see the sensor fault u_s and output
  disturbance d_s in y, which is what the paper's scheme is meant to beat (Sec. IV compares with [5],
  [18], [24]);
* :class:`ADRC`: linear active disturbance rejection control of the link (LESO + PD-type law on the
  link's chain, bandwidths ω_o, ω_c);
* :class:`LQG`: the LQR-I on a steady-state Kalman filter with a matched disturbance state;
* :class:`ObserverLQR` (ablation): the implementable scheme's observer feeding an LQR-I instead of the
  sliding mode.

The knobs of the last three come from :func:`sfjm_sym.analysis.baseline_search.search_baseline` (the surface
search's budget and objective), stored per preset in :data:`BASELINE_KNOBS`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, cast

import casadi as cs
import numpy as np
from scipy.linalg import solve_continuous_are

from sfjm_sym.control.sliding_mode import zero_dynamics_gains
from sfjm_sym.control.tuning import tuning_for
from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.layout import X, Z
from sfjm_sym.core.validation import finite_number
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.observers.implementable import implementable_observer_function
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.simulation.observer_schemes import _y0
from sfjm_sym.simulation.simulate import SchemeTerms

__all__ = [
    "ADRC",
    "BASELINE_KNOBS",
    "LQG",
    "ConventionalSMC",
    "FlatChain",
    "LQRIntegral",
    "ObserverLQR",
    "baseline_knobs",
    "binomial_gains",
    "clip_input",
    "conditional_integration",
    "flat_chain",
    "kalman_gain",
    "leso_bias_design",
    "linearized_plant",
    "lqg_model",
    "lqri_gain",
    "sensor_directions",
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


@dataclass
class LQRIntegral:
    """u = −K_x (y − x_r) − K_i ∫(y_θl − θ_lr): LQR on the plant linearized at 0 plus an integrator.

    ``q`` weighs [e_θm, e_θl, e_wm, e_wl, ∫e_θl]; ``r`` weighs u.
    """

    params: Params
    q: tuple[float, ...] = (10.0, 100.0, 0.1, 0.1, 50.0)
    r: float = 1.0
    name: str = "lqr"
    nz: int = 1
    u_max: float | None = None  #: actuator limit: u clipped, the integrator stops in the direction of the limit

    def gain(self) -> np.ndarray:
        """K = R⁻¹ Bᵀ P of the continuous-time Riccati equation (:func:`lqri_gain`)."""
        return lqri_gain(self.params, self.q, self.r)

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """Integrator starts at 0."""
        return np.zeros(1)

    def terms(self, t, z, y, refs, oracle) -> SchemeTerms:
        """LQR-I law on measured y."""
        K = cs.DM(self.gain())
        e = y - refs[0]
        u = -(K[:, :4] @ e) - K[:, 4] * z[0]
        dz = e[1]
        if self.u_max is not None:
            u_cmd, u = u, clip_input(u, self.u_max)
            dz = conditional_integration(dz, -K[:, 4], u_cmd, u)  # du/d∫e = −K_i
        return SchemeTerms(u=u, dz=dz)


@dataclass
class ConventionalSMC:
    """s = λ·(y − x_r), u = (λ·ẋ_r − λ·f₀(y) − K tanh(s/ε)) / (λ·B): SMC on measured y, no observer.

    f₀ is the nominal eq (1) drift (with gravity); λ is the zero-dynamics design of
    :func:`sfjm_sym.control.sliding_mode.zero_dynamics_gains`.
    """

    params: Params
    omega: float | None = (
        None  #: None: max(5, 1.5·sqrt(3 c_g)) (5 on printed/classic; the zero dynamics need ω² > 3 c_g)
    )
    K: float = 20.0
    eps: float = 0.05
    name: str = "smc"
    nz: int = 0
    u_max: float | None = None  #: actuator limit: u clipped (no integrating state to wind up)

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """No state."""
        return np.zeros(0)

    def terms(self, t, z, y, refs, oracle) -> SchemeTerms:
        """Conventional SMC law."""
        model = default_model()
        omega = max(5.0, 1.5 * float(np.sqrt(3 * self.params.c_g))) if self.omega is None else self.omega
        lam = cs.DM(zero_dynamics_gains(self.params, omega)).T
        p = cs.DM(self.params.vector())
        f0 = cs.substitute(model.f_nominal, cs.vertcat(model.x, model.u, model.p), cs.vertcat(y, 0, p))
        Bv = cs.substitute(cs.jacobian(model.f_nominal, model.u), model.p, p)
        s = lam @ (y - refs[0])
        u = (lam @ refs[1] - lam @ f0 - self.K * cs.tanh(s / self.eps)) / (lam @ Bv)
        return SchemeTerms(u=clip_input(u, self.u_max), dz=cs.SX.zeros(0), extras={"s": s})


# ----------------------------------------------------------------------------- shared pieces of the new baselines
#: Knobs of the observer-based baselines per ``params.tuning_base`` (classic's for any other plant), as found by
#: :func:`sfjm_sym.analysis.baseline_search.search_baseline` with the surface search's 120-evaluation budget
#: (docs/baselines.md).
BASELINE_KNOBS: dict[str, dict[str, dict[str, float]]] = {
    "adrc": {
        "classic": {"omega_o": 125.6, "omega_c": 7.671},
        "printed": {"omega_o": 46.43, "omega_c": 5.027},
    },
    "lqg": {
        "classic": {"q_theta_m": 0.005679, "q_theta_l": 1.617e04, "q_int": 1.315e06, "q_x": 1.031e-19, "q_d": 0.007773},
        "printed": {"q_theta_m": 2.647, "q_theta_l": 109.0, "q_int": 62.81, "q_x": 3.621e-08, "q_d": 53.06},
    },
    "observer-lqr": {
        "classic": {"q_theta_m": 248.5, "q_theta_l": 0.5324, "q_int": 5.109},
        "printed": {"q_theta_m": 34.74, "q_theta_l": 486.2, "q_int": 0.4772},
    },
}

#: LQR weight of each speed error (w_m, w_l) of the estimator-based LQR-I schemes, as :class:`LQRIntegral`'s
SPEED_WEIGHT = 0.1


def baseline_knobs(scheme: str, params: Params) -> dict[str, float]:
    """The default knobs of ``scheme`` for ``params`` (:data:`BASELINE_KNOBS` at ``params.tuning_base``).

    Parameters
    ----------
    scheme : str
        ``adrc``, ``lqg`` or ``observer-lqr``.
    params : Params
        The plant; its ``tuning_base`` selects the row (classic's when it has none or another).

    Returns
    -------
    dict of str to float
        Knob name → value.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> sorted(baseline_knobs("adrc", preset("printed")))
    ['omega_c', 'omega_o']
    """
    table = BASELINE_KNOBS[scheme]
    return dict(table.get(params.tuning_base or "classic", table["classic"]))


def _fill_knobs(obj: Any, scheme: str) -> None:
    """Set every knob field of ``obj`` left at None to its default; check that all are finite and > 0."""
    defaults = baseline_knobs(scheme, obj.params)
    for k, v in defaults.items():
        val = v if getattr(obj, k) is None else getattr(obj, k)
        setattr(obj, k, finite_number(val, f"{scheme} knob {k}", positive=True, error=ParameterError))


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


# ----------------------------------------------------------------------------------------------------- ADRC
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
class ADRC:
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
        _fill_knobs(self, "adrc")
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

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at y(0)."""
        return self.initial_state(_y0(scenario))

    def z0_from(self, y0: np.ndarray, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at the first measured sample ``y0``."""
        return self.initial_state(y0)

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


# ------------------------------------------------------------------------- estimator + LQR-I (lqg, observer-lqr)
class _EstimatorLQRI:
    """u = −K_x (x̂ − x_r) − K_i ∫(x̂_θl − θ_lr) − v̂/b from an estimator whose state starts [x̂ (4); v̂; …].

    K of :func:`lqri_gain` with weights (q_theta_m, q_theta_l, SPEED_WEIGHT, SPEED_WEIGHT, q_int) and r;
    v̂ the estimate of the matched (motor-side) disturbance, compensated like a disturbance feed-forward.
    Scheme state z = [estimator state; ∫e_θl]; estimator state (0) = [y(0); 0 …], ∫ = 0.  With ``u_max``
    the command is clipped, the estimator gets the applied u and the integrator stops in the direction
    of the limit (:func:`conditional_integration`).
    """

    params: Params
    q_theta_m: float | None
    q_theta_l: float | None
    q_int: float | None
    r: float
    u_max: float | None
    nz: int
    estimate_names: ClassVar[tuple[str, ...]]

    @property
    def q(self) -> tuple[float, ...]:
        """The LQR weights of [e_θm, e_θl, e_wm, e_wl, ∫e_θl]."""
        return (
            float(cast(float, self.q_theta_m)),
            float(cast(float, self.q_theta_l)),
            SPEED_WEIGHT,
            SPEED_WEIGHT,
            float(cast(float, self.q_int)),
        )

    def gain(self) -> np.ndarray:
        """K (1×5) of :func:`lqri_gain`."""
        return lqri_gain(self.params, self.q, self.r)

    def observer_rhs(self, t: Any, zo: Any, y: Any, u: Any) -> Any:
        """Derivative of the estimator state at measurement y and applied input u."""
        raise NotImplementedError

    def initial_state(self, y0: Any) -> np.ndarray:
        """z(0): x̂ = y0, the other estimates and the integrator 0."""
        return np.concatenate([np.asarray(y0, dtype=float), np.zeros(self.nz - 4)])

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at y(0)."""
        return self.initial_state(_y0(scenario))

    def z0_from(self, y0: np.ndarray, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at the first measured sample ``y0``."""
        return self.initial_state(y0)

    def terms(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], oracle: dict[str, cs.SX]) -> SchemeTerms:
        """LQR-I on x̂ with the feed-forward −v̂/b; the estimator's right-hand side at the applied u."""
        K = cs.DM(self.gain())
        zo, zi = z[: self.nz - 1], z[self.nz - 1]
        e = zo[:4] - refs[0]
        u_cmd = -(K[:, :4] @ e) - K[:, 4] * zi - zo[4] / self.params.b
        u = clip_input(u_cmd, self.u_max)
        dzi = e[1] if self.u_max is None else conditional_integration(e[1], -K[:, 4], u_cmd, u)
        return SchemeTerms(
            u=u,
            dz=cs.vertcat(self.observer_rhs(t, zo, y, u), dzi),
            estimates={n: zo[i] for i, n in enumerate(self.estimate_names)},
        )


def lqg_model(params: Params) -> tuple[np.ndarray, np.ndarray]:
    """(A_a, C_a) of the Kalman filter of :class:`LQG`: the plant linearized at 0 with a matched disturbance state.

    x_a = [x; d], ẋ = A x + B u + E_m d, ḋ = 0 (d enters like d_m, i.e. like v of Remark 3), y = C x.

    Parameters
    ----------
    params : Params
        The plant.

    Returns
    -------
    (ndarray (5, 5), ndarray (4, 5))
        A_a and C_a.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> A, C = lqg_model(preset("classic"))
    >>> float(A[2, 4]), C.shape
    (1.0, (4, 5))
    """
    A, _ = linearized_plant(params)
    lf = default_model().linear_form(params)
    Aa = np.block([[A, lf.E_m], [np.zeros((1, 5))]])
    Ca = np.hstack([lf.C, np.zeros((4, 1))])
    return Aa, Ca


@dataclass
class LQG(_EstimatorLQRI):
    """LQR-I (:class:`_EstimatorLQRI`) on a steady-state Kalman filter of [x; d] from measured y.

    Filter: dx̂/dt = f(x̂, u, d̂) (eq (1) with the known gravity and d̂ in the d_m slot) + L_x (y − x̂),
    dd̂/dt = L_d (y − x̂); L = :func:`kalman_gain` of :func:`lqg_model` with process noise
    Q = diag(q_x, q_x, q_x, q_x, q_d) and measurement noise R = diag(s_i² + σ_i²), s the tuning's
    ``observer_noise_scale`` (the rig's σ/√10, the noise-free default) and σ the scenario's ``noise``
    (0 without one).  Knobs q_theta_m, q_theta_l, q_int (LQR) and q_x, q_d (Kalman); None: :data:`BASELINE_KNOBS`.
    """

    params: Params
    q_theta_m: float | None = None
    q_theta_l: float | None = None
    q_int: float | None = None
    q_x: float | None = None
    q_d: float | None = None
    r: float = 1.0
    name: str = "lqg"
    nz: int = 6
    u_max: float | None = None
    noise: tuple[float, ...] | None = None
    estimate_names: ClassVar[tuple[str, ...]] = (*X.names, "v")

    def __post_init__(self) -> None:
        _fill_knobs(self, "lqg")

    def measurement_noise(self) -> np.ndarray:
        """R = diag(s² + σ²) (4×4)."""
        s = np.asarray(tuning_for(self.params).observer_noise_scale, dtype=float)
        sigma = np.zeros(4) if self.noise is None else np.asarray(self.noise, dtype=float)
        return np.diag(s**2 + sigma**2)

    def process_noise(self) -> np.ndarray:
        """Q = diag(q_x·1₄, q_d) (5×5)."""
        return np.diag([*[float(cast(float, self.q_x))] * 4, float(cast(float, self.q_d))])

    def kalman(self) -> np.ndarray:
        """The steady-state gain L (5×4) of the filter."""
        A, C = lqg_model(self.params)
        return kalman_gain(A, C, self.process_noise(), self.measurement_noise())

    def observer_rhs(self, t: Any, zo: Any, y: Any, u: Any) -> Any:
        """The filter's right-hand side (model part with gravity + steady-state injection)."""
        model = default_model()
        w = model.exo_from_virtual(cs.vertcat(zo[4], 0, 0, 0))
        pred = cs.vertcat(model.rhs_expr(zo[:4], u, w, cs.DM(self.params.vector())), 0)
        return pred + cs.DM(self.kalman()) @ (y - model.output_expr(zo[:4], w))


@dataclass
class ObserverLQR(_EstimatorLQRI):
    """Ablation: the implementable observer (:func:`implementable_observer_function` with gain ``L``) + LQR-I.

    Estimates x̂, v̂, d̂_l, û_s, d̂_s exactly as the ``implementable`` scheme's observer (same L, designed
    with the same tuning and noise model by the factory), fed to the LQR-I of :class:`_EstimatorLQRI`
    instead of the sliding mode.  Knobs q_theta_m, q_theta_l, q_int; None: :data:`BASELINE_KNOBS`.
    """

    params: Params
    L: np.ndarray | None = None
    q_theta_m: float | None = None
    q_theta_l: float | None = None
    q_int: float | None = None
    r: float = 1.0
    name: str = "observer-lqr"
    nz: int = 9
    u_max: float | None = None
    noise: tuple[float, ...] | None = None
    estimate_names: ClassVar[tuple[str, ...]] = tuple(n.removesuffix("_hat") for n in Z.names[:8])

    def __post_init__(self) -> None:
        if self.L is None:
            raise ParameterError("ObserverLQR needs the implementable observer's gain L (8x4)")
        _fill_knobs(self, "observer-lqr")
        self._obs = implementable_observer_function(self.L)

    def observer_rhs(self, t: Any, zo: Any, y: Any, u: Any) -> Any:
        """The implementable observer's right-hand side."""
        return self._obs(t, zo, y, u, cs.DM(self.params.vector()))[0]
