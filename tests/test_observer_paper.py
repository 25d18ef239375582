"""The composite observer (22)-(25) and (47) as CasADi functions: consistency with (27)-(29)."""

import casadi as cs
import numpy as np
import pytest

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import preset
from sfjm_sym.observers.paper import PaperObserverGains, paper_observer
from sfjm_sym.structure.augmented import augmented_system
from sfjm_sym.synthesis.lmi import PRINTED_GAINS as G


@pytest.fixture(scope="module")
def obs():
    return paper_observer(
        PaperObserverGains(G["H1"], G["H2"], G["L"], G["P_a"], G["P_w"], f_star=15.0, d_star=10.0, alpha_c=0.05)
    )


def test_signature_names_oracle(obs):
    f = obs.function
    assert f.name() == "sfjm_paper_observer_rhs"
    assert f.name_in() == ["t", "xo", "s_p", "s_q", "u", "p", "oracle_z_q", "oracle_d_p"]
    assert f.size1_in(1) == 10 and f.size1_out(0) == 10
    assert isinstance(obs.expressions["zp_dot"], cs.SX)


def _numpy_observer(b, xo, sp, sq, u, zq_true, dp_true, p, gains, fs=15.0, ds=10.0, tau=7.0, wd=1.0, ac=0.05):
    """Independent numpy transcription of (22)-(25)/(47) with the E10 corrections."""
    H1, H2, L, Pa, Pw = gains
    zp, g, zq = xo[:2], xo[2:4], xo[4:]
    xh = np.array([zq[0], zq[1], zq[2], zp[0]])  # ϕ⁻¹ [z1; z2] for the Sec. IV permutation
    grav = np.array([0, 0, 0, -p[4] * np.sin(xh[1])])
    dph = g + L @ sp
    eq = zq_true - zq
    ew = dp_true - dph
    fq = b["B_f"].T @ Pa @ eq / (np.linalg.norm(b["B_f"].T @ Pa @ eq) + ac) * (fs + tau)
    de = Pw.T @ ew / (np.linalg.norm(Pw.T @ ew) + ac) * (ds + wd)
    zpd = b["A_p"] @ zp + b["A_2p"] @ zq + b["E_p"] @ dph + b["M2_bar"] @ grav + H1 @ (sp - b["C_p"] @ zp)
    LC = L @ b["C_p"]
    gd = (
        -LC @ b["E_p"] @ g
        - LC @ b["E_p"] @ L @ sp
        - LC @ b["A_p"] @ zp
        - LC @ (b["A_2p"] @ zq + b["M2_bar"] @ grav)
        + de
    )
    zqd = b["A_q"] @ zq + b["A_1q"] @ zp + b["B_f"] @ fq + H2 @ (sq - b["C_q"] @ zq) + b["B_q"] @ u + b["M1_bar"] @ grav
    return np.concatenate([zpd, gd, zqd]), fq, dph


def test_matches_numpy_transcription(obs):
    p = preset("classic").vector()
    b = augmented_system().numeric(p)
    rng = np.random.default_rng(3)
    for _ in range(5):
        xo, sp, sq, u = rng.normal(size=10), rng.normal(size=1), rng.normal(size=3), rng.normal(size=1)
        zq, dp = rng.normal(size=6), rng.normal(size=2)
        got = obs.function(0.0, xo, sp, sq, u, p, zq, dp)
        ref = _numpy_observer(b, xo, sp, sq, u, zq, dp, p, (G["H1"], G["H2"], G["L"], G["P_a"], G["P_w"]))
        np.testing.assert_allclose(np.array(got[0]).ravel(), ref[0], rtol=1e-12, atol=1e-10)
        np.testing.assert_allclose(np.array(got[1]).ravel(), ref[1], rtol=1e-12, atol=1e-10)
        np.testing.assert_allclose(np.array(got[2]).ravel(), ref[2], rtol=1e-12, atol=1e-12)


def test_error_dynamics_27_29(obs):
    """ż_p − dẑ_p/dt equals (27), and −ġ − L C_p ż_p equals (29) without ḋ_p (E10: M̄1 → M̄2)."""
    aug = augmented_system()
    m = aug.model
    p = preset("printed").vector()
    b = aug.numeric(p)
    plant = cs.Function("xi_dot", [aug.xi, m.u, m.w, m.p], [aug.f])
    H1, L = G["H1"], G["L"]
    rng = np.random.default_rng(11)
    for _ in range(5):
        xi = rng.normal(size=8)
        w = np.concatenate([rng.normal(size=5), np.zeros(3)])  # no Δk, ΔJ: Δf is gravity only
        u = rng.normal(size=1)
        xo = rng.normal(size=10)
        zp, zq = xi[:2], xi[2:]
        sp, sq = zp[1:2], zq[3:]
        dp = w[[2, 4]]
        xi_dot = np.array(plant(xi, u, w, p)).ravel()
        o = obs.function(0.0, xo, sp, sq, u, p, zq, dp)
        xo_dot = np.array(o[0]).ravel()
        dph = np.array(o[2]).ravel()
        delta = np.array(o[4]).ravel()
        ep, eq, ew = zp - xo[:2], zq - xo[4:], dp - dph
        x, xh = (
            np.array(aug.x_of_xi(cs.DM(xi))).ravel(),
            np.array(aug.x_of_xi(cs.DM(np.concatenate([xo[:2], xo[4:]])))).ravel(),
        )
        dft = np.array([0, 0, 0, -p[4] * (np.sin(x[1]) - np.sin(xh[1]))])
        rhs27 = (b["A_p"] - H1 @ b["C_p"]) @ ep + b["A_2p"] @ eq + b["E_p"] @ ew + b["M2_bar"] @ dft
        np.testing.assert_allclose(xi_dot[:2] - xo_dot[:2], rhs27, atol=1e-10)
        LC = L @ b["C_p"]
        rhs29 = -LC @ b["E_p"] @ ew - LC @ b["A_p"] @ ep - delta - LC @ b["A_2p"] @ eq - LC @ b["M2_bar"] @ dft
        np.testing.assert_allclose(-xo_dot[2:4] - LC @ xi_dot[:2], rhs29, atol=1e-10)


def test_discontinuous_variant_zero_at_zero():
    o = paper_observer(
        PaperObserverGains(G["H1"], G["H2"], G["L"], G["P_a"], G["P_w"], f_star=15.0, d_star=10.0, alpha_c=0.0)
    )
    p = preset("printed").vector()
    xo = np.zeros(10)
    r = o.function(0.0, xo, 0.0, np.zeros(3), 0.0, p, np.zeros(6), np.zeros(2))
    assert np.all(np.isfinite(np.array(r[1]))) and np.allclose(np.array(r[1]), 0)
    r = o.function(0.0, xo, 0.0, np.zeros(3), 0.0, p, np.ones(6), np.zeros(2))
    # |f̂_q|: unit direction times (f* + τ), in the P_a-weighted sense
    assert np.linalg.norm(np.array(r[1])) == pytest.approx(15.0 + 7.0)


def test_gain_shape_errors():
    with pytest.raises(SfjmError, match="L has shape"):
        PaperObserverGains(G["H1"], G["H2"], np.array([[1.2]]), G["P_a"], G["P_w"])
    with pytest.raises(SfjmError, match="P_w"):
        PaperObserverGains(G["H1"], G["H2"], G["L"], G["P_a"], -np.eye(2))


# ------------------------------------------------------------------ û_s of the paper scheme (issue 13)
def _paper_run(dt, t_end, estimate_filter=None):
    from dataclasses import replace

    from sfjm_sym.scenarios.scenario import load_scenario
    from sfjm_sym.simulation.schemes import make_scheme
    from sfjm_sym.simulation.simulate import closed_loop, simulate

    p = preset("classic")
    sch = make_scheme("paper", p)
    if estimate_filter is not None:
        sch = replace(sch, estimate_filter=estimate_filter)
    return sch, simulate(closed_loop(load_scenario("case2-consistent"), p, sch), dt=dt, t_end=t_end, compiled=True)


def test_boundary_layer_of_47_is_too_stiff_for_rk4_at_1ms():
    """The cause of the wrong û_s: inside the boundary layer of (47) (e_q → 0) the observer Jacobian has
    an eigenvalue near −(f* + τ)/α_c·λ_max(B_fᵀP_aB_f) ≈ −1e5 s⁻¹ with the salvage P_a, far outside
    RK4's stability interval at dt = 1 ms (|λ|dt ≤ 2.79), so f̂_q sampled on the grid chatters."""
    from sfjm_sym.simulation.schemes import make_scheme

    p = preset("classic")
    g = make_scheme("paper", p).gains
    po = paper_observer(g)
    f = po.function
    ins = f.sx_in()
    J = cs.Function("J", ins, [cs.jacobian(f(*ins)[0], ins[1])])
    zq = np.array([0.8, 0.8, 0.0, 0.1, 0.2, 0.3])
    xo = np.concatenate([[0.0, 0.0, 0.0, 0.0], zq - 1e-9])  # e_q = 1e-9: inside the layer
    Jk = np.array(J(0.0, xo, 0.0, zq[3:], 0.0, p.vector(), zq, np.array([0.3, 0.2])).full())
    lam = np.linalg.eigvals(Jk)
    Bf = augmented_system().numeric(p.vector())["B_f"]
    layer = (g.f_star + g.tau) / g.alpha_c * np.max(np.linalg.eigvalsh(Bf.T @ g.P_a @ Bf))
    assert np.min(lam.real) < -2.79 / 1e-3
    assert np.min(lam.real) == pytest.approx(-layer, rel=0.1)


def test_u_s_estimate_of_paper_scheme():
    """û_s = f̂_q[2] of (47) estimates u_s: resolved (dt = 2e-5) the instantaneous f̂_q (T_f = 2 ms) is right
    to 0.01 where u_s = 0 ([0.5, 3.9] s); at dt = 1 ms the same read-out is off by > 1 (the grid sample of a
    chattering injection, 11.8 before the filter), and the equivalent-injection filter (T_f = 30 ms, the
    default) brings the full-run RMS error from 11.1 to about 0.11 without changing the tracking."""
    _, fine = _paper_run(2e-5, 3.9, estimate_filter=0.002)
    k = fine.t >= 0.5
    assert np.max(np.abs(fine.data["u_s"][k])) == 0.0
    assert np.sqrt(np.mean(fine.data["u_s_hat"][k] ** 2)) < 0.01
    _, coarse = _paper_run(1e-3, 3.9, estimate_filter=0.002)
    k = coarse.t >= 0.5
    assert np.sqrt(np.mean(coarse.data["u_s_hat"][k] ** 2)) > 1.0
    from sfjm_sym.simulation.simulate import metrics

    _, run = _paper_run(1e-3, None)
    m = metrics(run)
    assert m["estimation_rms"]["u_s"] < 0.15  # was 11.1 with the instantaneous f̂_q
    assert m["estimation_rms"]["v"] < 2.2  # was 6.45; resolved (dt = 1e-5): 1.46
    assert m["theta_l_rms"] == pytest.approx(0.0863, abs=2e-4)  # the loop does not use the filter
