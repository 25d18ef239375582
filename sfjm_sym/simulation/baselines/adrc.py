"""Linear ADRC of the link: a model-based extended-state observer and the link chain's law in the bandwidth
parameterization (:class:`ADRC`, scheme ``adrc``; docs/baselines.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, cast

import casadi as cs
import numpy as np

from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.simulation.baselines.common import MeasuredStart, binomial_gains, clip_input
from sfjm_sym.simulation.baselines.knobs import fill_knobs
from sfjm_sym.simulation.baselines.model_eso import ESO_ESTIMATES, ModelESO
from sfjm_sym.simulation.simulate import SchemeTerms

__all__ = ["ADRC", "FlatChain", "flat_chain"]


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


@dataclass
class ADRC(ModelESO, MeasuredStart):
    """Linear ADRC of the link: a model-based extended-state observer (ESO) + the link chain's law.

    The nominal chain is ξ⁽⁴⁾ = f₀(x) + b₀ u (ξ = T(x) of :func:`flat_chain`).  The ESO is the
    implementable observer (:class:`~sfjm_sym.simulation.baselines.model_eso.ModelESO`) with gain ``L``,
    designed by the factory at the ESO bandwidth ``omega_o``: the Riccati design of
    :func:`~sfjm_sym.synthesis.implementable.design_implementable` with decay rate ω_o (every error pole
    left of −ω_o), the tuning's weights and, with ``noise``, its noise model.  It estimates the state,
    the matched total disturbance v (Remark 3), the link disturbance d_l and the sensor biases u_s, d_s.
    With ẋ = f(x, u) + e₃ v + e₄ d_l the chain obeys ξ̇₄ = f₀(x) + b₀ u + ∂T₄/∂x (e₃ v + e₄ d_l) and
    θ̈_l = ξ₃ + d_l.  Law: the known drift and the estimated total disturbance are cancelled, the
    unmatched d_l is compensated by shifting the chain's target (ξ₃ → ξ_r3 − d̂_l, the GESO rule for
    mismatched disturbances), and the chain's error gets the bandwidth gains (all four closed-loop poles
    of the nominal chain at −ω_c)::

        u = (ξ̇_r4 + Σ_j k_j (ξ_r,j − ξ̂_j − δ_j3 d̂_l) − f₀(x̂) − ∂T₄/∂x(x̂) (e₃ v̂ + e₄ d̂_l)) / b₀,
        ξ̂ = T(x̂),  ξ_r = T(x_r),  ξ̇_r4 = ∂T₄/∂x(x_r) ẋ_r,  k_j = C(4, j−1) ω_c⁵⁻ʲ

    ``omega_o``, ``omega_c`` (rad/s): None takes :data:`~sfjm_sym.simulation.baselines.knobs.BASELINE_KNOBS`.
    With ``u_max`` the command is clipped and the ESO gets the applied u (no integrator outside the ESO: no
    windup).  ẑ(0) = [y(0); 0; 0; 0; 0].
    """

    params: Params
    L: np.ndarray | None = None
    omega_o: float | None = None
    omega_c: float | None = None
    name: str = "adrc"
    nz: int = 8
    u_max: float | None = None
    noise: tuple[float, ...] | None = None
    estimate_names: ClassVar[tuple[str, ...]] = ESO_ESTIMATES

    def __post_init__(self) -> None:
        fill_knobs(self, "adrc")
        self._init_observer("ADRC")
        self._chain = flat_chain(self.params)

    @property
    def b0(self) -> float:
        """The nominal input gain b₀ = a41 b of the link chain."""
        return self._chain.b0

    def controller_gains(self) -> np.ndarray:
        """k_1..k_4 on ξ_r − ξ̂ (the chain's closed loop is (s + ω_c)⁴)."""
        return binomial_gains(float(cast(float, self.omega_c)), 4)[::-1]

    def terms(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], oracle: dict[str, cs.SX]) -> SchemeTerms:
        """The ESO and the law above."""
        xi_r, dxi4_r, _ = self._chain.function(refs[0])
        xi_h, dxi4_h, f0 = self._chain.function(z[:4])
        v_hat, dl_hat = z[4], z[5]
        k = cs.DM(self.controller_gains()).T
        v = dxi4_r @ refs[1] + k @ (xi_r - xi_h - cs.vertcat(0, 0, dl_hat, 0))
        total = dxi4_h[2] * v_hat + dxi4_h[3] * dl_hat
        u = clip_input((v - f0 - total) / self.b0, self.u_max)
        return SchemeTerms(
            u=u,
            dz=self.observer_rhs(t, z, y, u),
            estimates={n: z[i] for i, n in enumerate(self.estimate_names)},
            extras={"xi3_hat": xi_h[2], "xi4_hat": xi_h[3]},
        )
