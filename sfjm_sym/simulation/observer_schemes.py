"""The two schemes of the paper's controller in closed loop: ``implementable`` and ``paper``.

Both use the same sliding-mode law (:mod:`sfjm_sym.control.sliding_mode`, eqs (48)-(53), (57));
they differ in the observer that feeds it:

* ``implementable``: :mod:`sfjm_sym.observers.implementable` (measured y and u only);
* ``paper``: the composite observer (22)-(25), (47) of :mod:`sfjm_sym.observers.paper`,
  whose injections are fed from the true plant state (oracle inputs, E12).

The controller needs ė = dx̂/dt − ẋ_r; it is taken from the observer's right-hand
side, split into its model part (affine in u) and its output injection, so that
(51) cancels the model part and σ = u_n + β2 λ·(injection) (55).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import casadi as cs
import numpy as np

from sfjm_sym.control.sliding_mode import (
    NC,
    ControllerConfig,
    controller_state0,
    controller_state_derivative,
    sliding_mode_law,
    surface_row,
    surface_weights,
)
from sfjm_sym.core.layout import W, X, Z
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.observers.implementable import implementable_observer_function
from sfjm_sym.observers.paper import PaperObserverGains, paper_observer
from sfjm_sym.scenarios.scenario import Scenario
from sfjm_sym.simulation.simulate import SchemeTerms
from sfjm_sym.structure.augmented import augmented_system

__all__ = ["IMPLEMENTABLE_ESTIMATES", "ImplementableScheme", "PaperScheme", "reference_start"]

#: the implementable observer's state x̂ (the first 8 entries of Z), named as the truths it estimates
#: the estimates of the implementable observer, in its state order (Z without the ``_hat`` suffix)
IMPLEMENTABLE_ESTIMATES: tuple[str, ...] = tuple(n.removesuffix("_hat") for n in Z.names[:8])


def _y0(scenario: Scenario) -> np.ndarray:
    """Measured output at t = 0 (used to initialise observers: implementable, no oracle)."""
    w0 = scenario.exo_values(np.array([0.0]))[0]
    m = default_model()
    return np.array(m.output_function(0.0, scenario.x0, 0.0, w0, np.ones(m.np_)).full()).ravel()


def reference_start(scenario: Scenario, params: Params) -> np.ndarray:
    """The reference x_r(0) of ``scenario`` on the plant ``params`` (the observers start from y(0) − x_r(0)).

    Parameters
    ----------
    scenario : Scenario
        Its references.
    params : Params
        The plant (references by inverse dynamics depend on it).

    Returns
    -------
    ndarray
        x_r(0), in the order of :data:`sfjm_sym.core.layout.X`.
    """
    return np.asarray(scenario.reference_values(np.array([0.0]), params, order=1))[0][0]


@dataclass
class ImplementableScheme:
    """Implementable observer (:mod:`sfjm_sym.observers.implementable`) + sliding-mode controller.

    State ``z = [x̂ (4); v̂; d̂_l; û_s; d̂_s; ∫s̃; u_n; k̂_ξ; φ]``; x̂(0) = y(0), unknown inputs 0.
    """

    params: Params
    L: np.ndarray
    config: ControllerConfig = field(default_factory=ControllerConfig)
    name: str = "implementable"
    nz: int = 8 + NC  # observer (x̂, 4 unknown inputs) + controller states

    def initial_state(self, y0: Any, x_r0: Any) -> Any:
        """z(0) from the first measurement y0 and reference x_r0 (numbers, or SX for ``sfjm_ctrl_init``).

        x̂(0) = y(0); v̂, d̂_l, û_s, d̂_s = 0; [∫s̃, u_n, k̂_ξ, φ](0) of :func:`controller_state0` (E16, E21).
        """
        c0 = controller_state0(surface_weights(self.params, self.config), self.config, y0 - x_r0)
        if isinstance(y0, (cs.SX, cs.MX)):
            return cs.vertcat(y0, cs.DM.zeros(4), c0)
        return np.concatenate([np.asarray(y0, dtype=float), np.zeros(4), c0])

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at y(0) and x_r(0) of ``scenario``."""
        return self.initial_state(_y0(scenario), reference_start(scenario, params))

    def z0_from(self, y0: np.ndarray, scenario: Scenario, params: Params) -> np.ndarray:
        """:meth:`initial_state` at the first *measured* sample ``y0`` (noisy, quantized) and x_r(0)."""
        return self.initial_state(np.asarray(y0, dtype=float), reference_start(scenario, params))

    def _parts(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...]):
        model = default_model()
        obs = implementable_observer_function(self.L)
        p = cs.DM(self.params.vector())
        xh, cst = z[:8], z[8:]
        w_full = model.exo_from_virtual(xh[4:8])
        yhat = model.output_expr(xh[:4], w_full)
        a0 = obs(t, xh, yhat, 0, p)[0][:4]
        b = obs(t, xh, yhat, 1, p)[0][:4] - a0
        inj = obs(t, xh, y, 0, p)[0][:4] - a0
        lam = surface_weights(self.params, self.config)
        law = sliding_mode_law(
            lam, self.config, e=xh[:4] - refs[0], edot_model0=a0 - refs[1], edot_u=b, injection=inj, cstate=cst
        )
        return obs, p, xh, cst, law

    def control(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...]) -> cs.SX:
        """u of (51) (with the optional actuator limit) from the scheme state and the sample (y, x_r, ẋ_r)."""
        return self._parts(t, z, y, refs)[4].u

    def state_derivative(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], u: cs.SX) -> cs.SX:
        """dz/dt for a given applied input u (observer rhs; (52), (53)/(57) with σ evaluated at u)."""
        return self._dz(t, y, self._parts(t, z, y, refs), u)

    def _dz(self, t: cs.SX, y: cs.SX, parts: tuple, u: cs.SX) -> cs.SX:
        obs, p, xh, cst, law = parts
        dxh = obs(t, xh, y, u, p)[0]
        if u is law.u:  # the law's own input: σ and the controller-state derivative as computed by the law
            return cs.vertcat(dxh, law.dstate)
        lam = surface_row(surface_weights(self.params, self.config))
        # σ at the applied u (equal to law.sigma when u = law.u, e.g. when an actuator limit clips u)
        sigma = law.sigma + self.config.beta2 * (lam @ (dxh[:4] - obs(t, xh, y, law.u, p)[0][:4]))
        return cs.vertcat(dxh, controller_state_derivative(law.s, sigma, cst, self.config, law.windup))

    def terms(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], oracle: dict[str, cs.SX]) -> SchemeTerms:
        """Observer rhs and the law (51)-(53), (57) on x̂ (continuous time)."""
        parts = self._parts(t, z, y, refs)
        xh, cst, law = parts[2], parts[3], parts[4]
        return SchemeTerms(
            u=law.u,
            dz=self._dz(t, y, parts, law.u),
            estimates={n: xh[i] for i, n in enumerate(IMPLEMENTABLE_ESTIMATES)},
            extras={"sigma": law.sigma, "s": law.s, "k_xi_hat": cst[2], "phi": cst[3]},
        )


@dataclass
class PaperScheme:
    """The paper's composite observer (22)-(25), (47) with oracle inputs (E12) + the same controller.

    State ``z = [ẑ_p (2); g (2); ẑ_q (6); s3; z3 (3); ∫s̃; u_n; k̂_ξ; φ; f̄_q (3)]`` (21): the observer
    state of :mod:`sfjm_sym.observers.paper`, the output integrals s3, z3 (ṡ3 = s1, ż3 = s2, E9), the
    controller states and the low-pass filtered injection f̄_q.  The oracle inputs are the true
    z_q = [z2; z3] and d_p = [d_l; d_s].  Simulation only.

    The logged fault estimates are the *equivalent injection* f̄_q, f̄̇_q = (f̂_q − f̄_q)/T_f
    (``estimate_filter`` = T_f), not the instantaneous f̂_q of (47): inside the boundary layer of
    (47) the injection has the gain (f* + τ)/α_c·B_fᵀP_aB_f, whose Jacobian eigenvalue is −1.0e5 s⁻¹
    with the salvage P_a (classic, α_c = 1), so fixed-step RK4 at dt = 1 ms (|λ|dt ≈ 100 > 2.8)
    cannot enter the layer and f̂_q chatters between the layer's edges (‖f̂_q‖ ≈ f* + τ = 12.5).
    A sample of f̂_q at the grid points then read û_s ≈ ±12.2 with u_s = 0 or 1 (RMS error 11.1),
    while the step average that the observer state integrates is the right one (at dt = 1e-5 f̂_q
    itself gives an û_s RMS error of 0.0014).  The filter state is integrated with the same RK4
    stages, so it sees that step average: at dt = 1 ms, T_f = 0.03 s gives an û_s RMS error of 0.11
    on case2-consistent / classic (T_f = 0.01: 0.23, the chattering ripple passes; 0.1: 0.25, lag).
    The loop (u, x̂, d̂_p) does not use f̄_q, so the tracking is unchanged.
    """

    params: Params
    gains: PaperObserverGains
    config: ControllerConfig = field(default_factory=ControllerConfig)
    name: str = "paper"
    nz: int = 14 + NC + 3  # observer xo (10), s3, z3 (3) + controller states + filtered f̂_q (3)
    estimate_filter: float = 0.03  #: T_f [s] of the equivalent-injection filter f̄_q (logged estimates only)

    def z0(self, scenario: Scenario, params: Params) -> np.ndarray:
        """ẑ(0) = ϕ y(0), s3 = z3 = 0 (so ŝ_p, ŝ_q start exact), g = 0, controller states as implementable's."""
        y0 = _y0(scenario)
        z = np.array(augmented_system().th.phi.full()) @ y0
        xo = np.concatenate([[z[0], 0.0], [0.0, 0.0], z[1:], np.zeros(3)])
        lam = surface_weights(params, self.config)
        c0 = controller_state0(lam, self.config, y0 - reference_start(scenario, params))
        return np.concatenate([xo, np.zeros(4), c0, np.zeros(3)])

    def terms(self, t: cs.SX, z: cs.SX, y: cs.SX, refs: tuple[cs.SX, ...], oracle: dict[str, cs.SX]) -> SchemeTerms:
        """Observer (22)-(25), (47) with oracle injections, and the law (51)-(53), (57)."""
        po = paper_observer(self.gains)
        aug, obs = po.aug, po.function
        phi, psi = cs.DM(aug.th.phi), cs.DM(aug.th.psi)
        p = cs.DM(self.params.vector())
        xo, s3, z3, cst, f_bar = z[:10], z[10], z[10 + 1 : 14], z[14 : 14 + NC], z[14 + NC :]
        s = psi @ y
        zx = phi @ oracle["x"]
        oracle_z_q = cs.vertcat(zx[1:], z3)
        oracle_d_p = cs.vertcat(oracle["w"][W.index("d_l")], oracle["w"][W.index("d_s")])

        def rhs(u: Any) -> cs.SX:
            return obs(t, xo, s3, z3, u, p, oracle_z_q, oracle_d_p)[0]

        H1, H2 = cs.DM(self.gains.H1), cs.DM(self.gains.H2)
        inj_z = cs.vertcat(H1[0] * (s3 - xo[1]), H2[:3, :] @ (z3 - xo[7:10]))  # H1(s_p − ŝ_p), H2(s_q − ŝ_q)
        to_x = lambda r: aug.x_of_xi(cs.vertcat(r[0:2], r[4:10]))  # noqa: E731  (dx̂/dt = ϕ⁻¹ [dẑ1; dẑ2])
        inj = aug.x_of_xi(cs.vertcat(inj_z[0], 0, inj_z[1:], cs.SX.zeros(3)))
        a0 = to_x(rhs(0)) - inj
        b = to_x(rhs(1)) - to_x(rhs(0))
        x_hat = obs(t, xo, s3, z3, 0, p, oracle_z_q, oracle_d_p)[3]
        lam = surface_weights(self.params, self.config)
        law = sliding_mode_law(
            lam, self.config, e=x_hat - refs[0], edot_model0=a0 - refs[1], edot_u=b, injection=inj, cstate=cst
        )
        out = obs(t, xo, s3, z3, law.u, p, oracle_z_q, oracle_d_p)
        f_q_hat, d_p_hat = out[1], out[2]
        # logged estimates: the equivalent injection f̄_q (see the class docstring); B_f f̄_q's w_m row
        # is v̂ = d̂_m + b·û_f (E6), its third column û_s
        Bf_fq = cs.substitute(po.blocks["B_f"], aug.model.p, p) @ f_bar
        est = {n: x_hat[i] for i, n in enumerate(X.names)}
        est.update({"v": Bf_fq[2], "u_s": f_bar[2], "d_l": d_p_hat[0], "d_s": d_p_hat[1]})
        return SchemeTerms(
            u=law.u,
            dz=cs.vertcat(out[0], s[0], s[1:], law.dstate, (f_q_hat - f_bar) / self.estimate_filter),
            estimates=est,
            extras={"sigma": law.sigma, "s": law.s, "k_xi_hat": cst[2], "phi": cst[3]},
        )
