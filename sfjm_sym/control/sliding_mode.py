"""Sliding surface (48)-(49) and controller (51)-(53), (57) as CasADi expressions.

Everything the paper does not give (erratum E16: λ1, λ2, k_a, η, γ, ρ, initial
states) lives in :class:`ControllerConfig`, one documented, overridable place;
β1..β3 are as printed.

Reading used (errata E9, E15, E16):

* the surface weights are zero on the output integrals s3, z3 (their references
  are never defined, E9), so s = λ1 e1 + λ2 e2 only weighs
  e = x̂ − x_r through z = ϕx: s = λ11 e_wl + λ21 e_θm + λ22 e_θl + λ23 e_wm;
* λ are chosen so that the zero dynamics of s = 0 have a chosen characteristic polynomial
  s³ + a2 s² + a1 s + a0 at cos θ_l = 0, by default (s + ω)³, and stay Hurwitz for all
  cos θ_l ∈ [−1, 1] (needs a0 > a2 c_g and a1 a2 > a0; for (s + ω)³: ω² > 3 c_g,
  :func:`zero_dynamics_gains`);
* σ = β1 s + β2 ṡ + β3 ∫s (49) without the −β2λ2B_f f̂_q term (E15); ṡ is taken
  from the observer's right-hand side (never numerical differentiation);
* u of (51) cancels the *model* part of ṡ (observer rhs with zero output
  injection), so that σ = u_n + β2 λ · (output injection), the measurable
  counterpart of (55);
* u̇_n = −(k̂ + η) sw(σ) − k_a σ (52), k̂̇ = γ|σ| outside the deadzone |σ| ≤ ρ (57),
  sw ∈ {sign, sat(σ/ε), tanh(σ/ε)} (Remark 15);
* optional (erratum E21, off with ``surface_offset_rate = 0``, the printed (48)): the surface
  is shifted by φ(t) = s(0) e^{−c t}, s̃ = λ·e − φ, so that s̃(0) = 0 and the slow reaching
  phase that the printed β1..β3 impose on s (poles of β2 p² + β1 p + β3: −0.56 ± 0.90j) is
  replaced by the decay e^{−c t} (a time-varying, "global" sliding surface).

The functions also take CasADi symbols for the surface (``zero_dynamics`` coefficients, hence λ, and the offset
rate c) and the gains, with the same arithmetic: the FMUs' tunable parameters (docs/fmu.md); the checks of a
numeric design are then the FMU's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, fields
from typing import Any, Literal

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import ParameterError
from sfjm_sym.core.validation import finite_number, finite_numbers, is_number
from sfjm_sym.model.params import Params

__all__ = [
    "DEFAULT_OMEGA",
    "NC",
    "ControllerConfig",
    "SlidingModeLaw",
    "controller_state0",
    "controller_state_derivative",
    "robustness_ratios",
    "sliding_mode_law",
    "surface_row",
    "surface_weights",
    "zero_dynamics_check",
    "zero_dynamics_coefficients",
    "zero_dynamics_gains",
]

NC = 4  #: controller states [∫s̃, u_n, k̂_ξ, φ]
DEFAULT_OMEGA = 5.0  #: ω of (s + ω)³ when a :class:`ControllerConfig` gives neither ω nor zero_dynamics

Switching = Literal["sign", "sat", "tanh"]


@dataclass(frozen=True)
class ControllerConfig:
    """Parameters of the sliding-mode controller (48)-(53), (57).

    Parameters
    ----------
    beta1, beta2, beta3 : float
        As printed in Sec. IV (0.5, 0.45, 0.5).
    omega : float or None
        Zero dynamics of s = 0 placed at (s + ω)³ (E16; must satisfy ω² > 3 c_g).
    zero_dynamics : 3 floats or None
        Coefficients (a2, a1, a0) of the nominal (cos θ_l = 0) zero-dynamics polynomial
        s³ + a2 s² + a1 s + a0 of s = 0, instead of (s + ω)³ (E16; Hurwitz for all
        cos θ_l ∈ [−1, 1] iff a0 > a2 c_g and a1 a2 > a0, :func:`zero_dynamics_gains`).
        Give ``omega`` or ``zero_dynamics``, not both; neither means (s + 5)³ (:data:`DEFAULT_OMEGA`).
    k_a, eta, gamma, rho : float
        Gains of (52), (53) and the deadzone of (57) (not given by the paper, E16).
    switching : {"sign", "sat", "tanh"}
        Switching function of (52) (Remark 15); ``eps`` is the boundary layer of sat/tanh.
    u_max : float or None
        Actuator limit |u| ≤ u_max (a scenario's ``[actuator]``; off for the paper reproduction): the law
        outputs the clipped u, and every integrating state sees the applied u.
    anti_windup : bool
        With ``u_max``: conditional integration, i.e. ∫s̃, u_n (52) and k̂_ξ (53) stop integrating in the
        direction that drives u further into the limit (they integrate freely otherwise).
    k_xi0, u_n0 : float
        Initial adaptive gain and initial u_n.
    surface_offset_rate : float
        c ≥ 0 of the surface offset φ(t) = s(0) e^{−c t} (E21); 0 keeps the printed surface (48).
    """

    beta1: float = 0.5
    beta2: float = 0.45
    beta3: float = 0.5
    omega: float | None = None
    k_a: float = 5.0
    eta: float = 0.5
    gamma: float = 1.0
    rho: float = 0.05
    switching: Switching = "tanh"
    eps: float = 0.05
    u_max: float | None = None
    k_xi0: float = 0.0
    u_n0: float = 0.0
    surface_offset_rate: float = 0.0
    zero_dynamics: tuple[float, float, float] | None = None
    anti_windup: bool = True

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "switching":
                if v not in ("sign", "sat", "tanh"):
                    raise ParameterError(f"switching={v!r}; valid: 'sign', 'sat', 'tanh'")
                continue
            if f.name == "anti_windup":
                if not isinstance(v, bool):
                    raise ParameterError(f"anti_windup={v!r}; valid: true, false")
                continue
            if f.name == "zero_dynamics":
                if v is not None:
                    object.__setattr__(self, f.name, _coefficients(v))
                continue
            if f.name in ("u_max", "omega") and v is None:
                continue
            v = finite_number(
                v,
                f"controller parameter {f.name}",
                positive=f.name in ("beta1", "beta2", "beta3", "omega", "eps", "u_max"),
                nonnegative=f.name in ("k_a", "eta", "gamma", "rho", "k_xi0", "surface_offset_rate"),
                error=ParameterError,
            )
            object.__setattr__(self, f.name, v)  # a float: 3 and 3.0 are the same controller (and gains hash)

        if self.omega is not None and self.zero_dynamics is not None:
            raise ParameterError(
                f"give omega={self.omega!r} ((s + omega)^3) or zero_dynamics={list(self.zero_dynamics)!r} "
                "(s^3 + a2 s^2 + a1 s + a0), not both"
            )

    def as_dict(self) -> dict[str, Any]:
        """All fields as a dict."""
        return asdict(self)


def _coefficients(v: Any) -> tuple[float, float, float]:
    """(a2, a1, a0) as three finite floats > 0 (from any sequence or 1-D array), or a clear error."""
    a2, a1, a0 = finite_numbers(
        v,
        "zero_dynamics",
        3,
        positive=True,
        expected="3 numbers (a2, a1, a0) of s^3 + a2 s^2 + a1 s + a0, all finite numbers > 0 "
        "(a Hurwitz cubic has positive coefficients)",
        error=ParameterError,
    )
    return (a2, a1, a0)


def _symbolic(v: Any) -> bool:
    """True for a CasADi symbol or expression, or a sequence holding one (the FMUs' tunable parameters)."""
    if isinstance(v, (cs.SX, cs.MX)):
        return True
    return isinstance(v, (tuple, list)) and any(isinstance(e, (cs.SX, cs.MX)) for e in v)


def zero_dynamics_coefficients(design: float | Sequence[float]) -> tuple[float, float, float]:
    """(a2, a1, a0) of s³ + a2 s² + a1 s + a0: of (s + ω)³ for a number ω, else the given triple
    (CasADi symbols as they are: a tunable surface)."""
    if _symbolic(design):
        sym: Any = design
        n = sym.numel() if isinstance(sym, (cs.SX, cs.MX)) else len(sym)
        if n != 3:
            raise ParameterError(
                f"zero_dynamics: give 3 coefficients (a2, a1, a0) of s^3 + a2 s^2 + a1 s + a0; got {n}"
            )
        return (sym[0], sym[1], sym[2])
    if is_number(design):
        w = finite_number(design, "omega", positive=True, error=ParameterError)
        return (3 * w, 3 * w**2, w**3)
    return _coefficients(design)


def robustness_ratios(params: Params, coefficients: Sequence[float]) -> tuple[float, float]:
    """(a0 / (a2 c_g), a1 a2 / a0): the zero dynamics s³ + a2 s² + (a1 + κ) s + a0 + a2 κ are Hurwitz for every
    κ = c_g cos θ_l ∈ [−c_g, c_g] iff both exceed 1 (Routh-Hurwitz, :func:`zero_dynamics_gains`)."""
    a2, a1, a0 = coefficients
    return a0 / (a2 * params.c_g), a1 * a2 / a0


def zero_dynamics_gains(params: Params, design: float | Sequence[float]) -> Any:
    """Surface weights λ_x on e = x̂ − x_r (state order θ_m, θ_l, w_m, w_l), λ on w_m = 1.

    With s = λ_θm e_θm + λ_θl e_θl + e_wm + λ_wl e_wl = 0 and the link equation
    ė_wl = a41 (e_θm − e_θl) − c_g cos θ_l e_θl (linearized), the zero dynamics
    in (e_θm, e_θl, e_wl) have the characteristic polynomial

        s³ + λ_θm s² + (a41 (1 + λ_wl) + κ) s + λ_θm (a41 + κ) + λ_θl a41,   κ = c_g cos θ_l,

    set equal to s³ + a2 s² + a1 s + a0 at κ = 0: λ_θm = a2, λ_wl = (a1 − a41)/a41,
    λ_θl = (a0 − a2 a41)/a41.  At any κ the polynomial is s³ + a2 s² + (a1 + κ) s + a0 + a2 κ,
    which by Routh-Hurwitz is stable for every κ ∈ [−c_g, c_g] iff a2 > 0, a0 > a2 c_g and
    a1 a2 > a0.  This is stability for every frozen κ of the linearization; it does not by itself
    prove stability of the time-varying, nonlinear zero dynamics (θ_l moves).

    Parameters
    ----------
    params : Params
        Plant parameters (a41, c_g).
    design : float or 3 floats
        ω of (s + ω)³ (then the conditions read ω² > 3 c_g), or (a2, a1, a0).

    Returns
    -------
    ndarray (4,) or SX (4, 1)
        λ; an SX column when ``design`` holds CasADi symbols (the tunable surface of an FMU: the same arithmetic,
        not checked here: the FMU checks the Routh-Hurwitz conditions on the values set).

    Raises
    ------
    ParameterError
        If some cos θ_l ∈ [−1, 1] makes the zero dynamics unstable.

    Examples
    --------
    >>> from sfjm_sym.model.params import preset
    >>> zero_dynamics_gains(preset("classic"), (52.2, 363.0, 1755.0)).round(4).tolist()
    [52.2, 37.8, 1.0, 17.6154]
    """
    a2, a1, a0 = zero_dynamics_coefficients(design)
    a41 = params.a41
    if _symbolic(design):
        return cs.vertcat(a2, (a0 - a2 * a41) / a41, 1.0, (a1 - a41) / a41)
    cg3 = 3 * params.c_g
    if is_number(design) and float(design) ** 2 <= cg3:
        raise ParameterError(
            f"omega={design:g}: the zero dynamics are unstable for some cos(theta_l) in [-1, 1] unless "
            f"omega^2 > 3 c_g = {cg3:.4g}, i.e. omega > {np.sqrt(cg3):.4g}"
        )
    r_gravity, r_damping = robustness_ratios(params, (a2, a1, a0))
    failed = [
        msg
        for ok, msg in (
            (r_gravity > 1, f"a0 = {a0:.6g} <= a2 c_g = {a2 * params.c_g:.6g}"),
            (r_damping > 1, f"a1 a2 = {a1 * a2:.6g} <= a0 = {a0:.6g}"),
        )
        if not ok
    ]
    if failed:
        raise ParameterError(
            f"zero_dynamics=({a2:g}, {a1:g}, {a0:g}): s^3 + a2 s^2 + (a1 + k) s + a0 + a2 k is unstable for some "
            f"k = c_g cos(theta_l) in [-{params.c_g:g}, {params.c_g:g}] ({'; '.join(failed)}); "
            f"it needs a0 > a2 c_g and a1 a2 > a0 (e.g. a tuning file with [controller] omega = "
            f"{1.5 * np.sqrt(cg3):.3g}, i.e. (s + omega)^3 with omega^2 > 3 c_g)"
        )
    return np.array([a2, (a0 - a2 * a41) / a41, 1.0, (a1 - a41) / a41])


def surface_weights(params: Params, cfg: ControllerConfig) -> Any:
    """λ of (48) for ``cfg``: :func:`zero_dynamics_gains` of ``cfg.zero_dynamics``, else of (s + ω)³
    (an SX column when ``cfg.zero_dynamics`` holds CasADi symbols)."""
    if cfg.zero_dynamics is not None:
        return zero_dynamics_gains(params, cfg.zero_dynamics)
    return zero_dynamics_gains(params, DEFAULT_OMEGA if cfg.omega is None else cfg.omega)


def surface_row(lam_x: Any) -> Any:
    """λ as a 1×4 row for ``λ @ e``: a DM of the numbers, or the SX row of symbolic weights.

    Parameters
    ----------
    lam_x : array_like (4,) or SX (4, 1)
        Surface weights (:func:`surface_weights`).

    Returns
    -------
    DM or SX (1, 4)
        The row.

    Examples
    --------
    >>> surface_row([1.0, 2.0, 1.0, 3.0]).shape
    (1, 4)
    """
    if isinstance(lam_x, (cs.SX, cs.MX)):
        return cs.reshape(lam_x, 1, lam_x.numel())
    return cs.DM(np.asarray(lam_x, dtype=float)).T


def zero_dynamics_check(params: Params, lam_x: np.ndarray, n: int = 201) -> dict[str, float]:
    """Largest real part of the zero dynamics of s = 0 over cos θ_l ∈ [−1, 1] (n samples).

    Built from the matrices independently of :func:`zero_dynamics_gains`: e_wm is
    eliminated from s = 0 and the link row uses a41 and c_g cos θ_l.
    """
    l_thm, l_thl, l_wm, l_wl = (float(v) for v in lam_x)
    worst, at = -np.inf, 0.0
    for c in np.linspace(-1, 1, n):
        kappa = params.c_g * c
        # states (e_thm, e_thl, e_wl); e_wm = -(l_thm e_thm + l_thl e_thl + l_wl e_wl)/l_wm
        M = np.array(
            [
                [-l_thm / l_wm, -l_thl / l_wm, -l_wl / l_wm],
                [0.0, 0.0, 1.0],
                [params.a41, -params.a41 - kappa, 0.0],
            ]
        )
        r = float(np.max(np.linalg.eigvals(M).real))
        if r > worst:
            worst, at = r, float(c)
    return {"max_real": worst, "at_cos_theta_l": at}


@dataclass(frozen=True)
class SlidingModeLaw:
    """The control law as SX expressions of its inputs (see :func:`sliding_mode_law`)."""

    u: cs.SX  # the applied input: (51), clipped to ±u_max if the config has a limit
    sigma: cs.SX
    s: cs.SX  # s̃ = λ·e − φ (= λ·e, the printed (48), when the offset is off)
    dstate: cs.SX  # d/dt [∫s̃, u_n, k̂, φ]
    windup: tuple[Any, Any] | None = None  # (sign of u_cmd − u: +1 above, −1 below, 0 inside; λ·β2·B) or None


def _switch(sigma: cs.SX, cfg: ControllerConfig) -> cs.SX:
    if cfg.switching == "sign":
        return cs.sign(sigma)
    if cfg.switching == "sat":
        return cs.fmin(1, cs.fmax(-1, sigma / cfg.eps))
    return cs.tanh(sigma / cfg.eps)


def sliding_mode_law(
    lam_x: np.ndarray,
    cfg: ControllerConfig,
    *,
    e: cs.SX,
    edot_model0: cs.SX,
    edot_u: cs.SX,
    injection: cs.SX,
    cstate: cs.SX,
) -> SlidingModeLaw:
    """Controller (51)-(53), (57) for tracking error e = x̂ − x_r.

    Parameters
    ----------
    lam_x : array (4,) or SX (4, 1)
        Surface weights on e (from :func:`zero_dynamics_gains`; symbols for a tunable surface).
    e : SX (4,)
        x̂ − x_r.
    edot_model0 : SX (4,)
        d/dt e from the observer's model part at u = 0 (dx̂/dt without output injection, minus ẋ_r).
    edot_u : SX (4,)
        ∂(dx̂/dt)/∂u (the input direction of the observer model).
    injection : SX (4,)
        Output-injection part of dx̂/dt (measurable; the H2 C_q e_q term of (50), (55)).
    cstate : SX (4,)
        Controller states [∫s̃, u_n, k̂_ξ, φ] (φ: surface offset of E21, identically 0 when it is off).
    """
    lam = surface_row(lam_x)
    I_s, u_n, phi = cstate[0], cstate[1], cstate[3]
    c = cfg.surface_offset_rate
    s = lam @ e - phi  # (48), shifted by φ (E21)
    gain = cfg.beta2 * (lam @ edot_u)
    u = (u_n - cfg.beta1 * s - cfg.beta3 * I_s - cfg.beta2 * (lam @ edot_model0 + c * phi)) / gain  # (51)
    windup = None
    if cfg.u_max is not None:
        u_cmd = u
        u = cs.fmin(cfg.u_max, cs.fmax(-cfg.u_max, u_cmd))
        windup = (cs.sign(u_cmd - u), gain) if cfg.anti_windup else None
    sdot = lam @ (edot_model0 + edot_u * u + injection) + c * phi  # dφ/dt = −c φ
    sigma = cfg.beta1 * s + cfg.beta2 * sdot + cfg.beta3 * I_s  # (49) without the f_q term (E15)
    dstate = controller_state_derivative(s, sigma, cstate, cfg, windup)
    return SlidingModeLaw(u=u, sigma=sigma, s=s, dstate=dstate, windup=windup)


def controller_state_derivative(
    s: cs.SX, sigma: cs.SX, cstate: cs.SX, cfg: ControllerConfig, windup: tuple[Any, Any] | None = None
) -> cs.SX:
    """d/dt [∫s̃, u_n, k̂_ξ, φ] = [s̃, −(k̂+η) sw(σ) − k_a σ (52), γ|σ| outside |σ| ≤ ρ (53), (57), −c φ (E21)].

    With ``windup = (d, g)`` (the law's saturation side d ∈ {−1, 0, 1} and input gain g = β2 λ·B of (51),
    :attr:`SlidingModeLaw.windup`): conditional integration.  Since u = (u_n − β3 ∫s̃ − ...)/g, ∫s̃ stops
    when d·(−β3/g)·s̃ > 0, u_n when d·u̇_n/g > 0, and k̂_ξ stops while u is at the limit (d ≠ 0).
    """
    k_hat = cstate[2]
    dI = s
    du_n = -(k_hat + cfg.eta) * _switch(sigma, cfg) - cfg.k_a * sigma  # (52)
    dk = cs.if_else(cs.fabs(sigma) > cfg.rho, cfg.gamma * cs.fabs(sigma), 0)  # (53), (57)
    if windup is not None:
        d, g = windup
        dI = cs.if_else(d * (-cfg.beta3 / g) * dI > 0, 0, dI)
        du_n = cs.if_else(d * du_n / g > 0, 0, du_n)
        dk = cs.if_else(d != 0, 0, dk)
    return cs.vertcat(dI, du_n, dk, -cfg.surface_offset_rate * cstate[3])


def controller_state0(lam_x: np.ndarray, cfg: ControllerConfig, e0: Any) -> Any:
    """Initial controller state [∫s̃, u_n, k̂_ξ, φ](0) for the initial tracking error e0 = x̂(0) − x_r(0).

    ∫s̃ = 0, u_n(0) and k̂_ξ(0) from ``cfg`` (E16); φ(0) = λ·e0 when the surface offset is on
    (so that s̃(0) = 0, E21), else 0.  ``e0`` may be numeric (returns an array) or SX (returns SX); with SX
    symbols in ``lam_x`` or ``cfg.surface_offset_rate`` (a tunable surface) the rule "on" is ``c > 0`` in the graph.
    """
    c = cfg.surface_offset_rate
    if _symbolic(c) or isinstance(lam_x, (cs.SX, cs.MX)):
        phi0 = surface_row(lam_x) @ e0
        if _symbolic(c):
            phi0 = cs.if_else(c > 0, phi0, 0)
        elif not c > 0:
            phi0 = 0
        return cs.vertcat(0, cfg.u_n0, cfg.k_xi0, phi0)
    lam = np.asarray(lam_x, dtype=float)
    if isinstance(e0, (cs.SX, cs.MX)):
        phi0 = cs.DM(lam).T @ e0 if c > 0 else 0
        return cs.vertcat(0, cfg.u_n0, cfg.k_xi0, phi0)
    phi0_num = float(lam @ np.asarray(e0, dtype=float)) if cfg.surface_offset_rate > 0 else 0.0
    return np.array([0.0, cfg.u_n0, cfg.k_xi0, phi0_num])
