"""Sampled controller and plant steps (the functions emitted as C) vs the continuous closed loop."""

import numpy as np

from sfjm_sym.embedded.registry import embedded_set
from sfjm_sym.embedded.sampled import plant_step_function
from sfjm_sym.embedded.sil_reference import sampled_closed_loop
from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.schemes import make_scheme
from sfjm_sym.simulation.simulate import closed_loop, simulate


def test_sampled_close_to_continuous():
    p = preset("classic")
    sch = make_scheme("implementable", p)
    sc = load_scenario("case2-consistent")
    r = sampled_closed_loop(sc, p, sch, t_end=5.0)
    c = simulate(closed_loop(sc, p, sch), t_end=5.0)
    # ZOH on u over 1 ms vs continuous u: close, not equal
    assert np.max(np.abs(r.x[:, 1] - c.data["theta_l"][:-1])) < 5e-3
    assert np.max(np.abs(r.x[:, 1] - c.data["theta_l"][:-1])) > 0


def test_plant_step_matches_scipy_for_constant_signals():
    from scipy.integrate import solve_ivp

    from sfjm_sym.model.plant import default_model

    p = preset("table1")
    f = plant_step_function(p, 1e-3)
    m = default_model()
    x = np.array([0.1, -0.2, 0.3, 0.5])
    w = np.array([0.1, 0.2, -0.3, 0, 0, 0.01, 0, 0])
    xn = x.copy()
    for k in range(100):
        xn = np.array(f(k * 1e-3, xn, 0.4, w, w, w)[0].full()).ravel()
    ref = solve_ivp(
        lambda t, s: np.array(m.rhs_function(t, s, 0.4, w, p.vector()).full()).ravel(),
        (0, 0.1),
        x,
        rtol=1e-12,
        atol=1e-13,
    ).y[:, -1]
    np.testing.assert_allclose(xn, ref, atol=1e-10)


def test_registry_functions_and_signatures():
    es = embedded_set()
    names = set(es.functions)
    assert {"sfjm_ctrl_step", "sfjm_ctrl_init", "sfjm_plant_step", "sfjm_sil_exo", "sfjm_sil_ref"} <= names
    step = es.functions["sfjm_ctrl_step"]
    assert step.name_in() == ["t", "z", "y", "r"] and step.name_out() == ["u", "z_next"]
    assert step.size1_in(1) == es.nz and step.size1_in(3) == es.nr
    assert len(es.gains_hash()) == 64


def test_ctrl_init_equals_simulation_initial_state():
    """sfjm_ctrl_init(y(0), r(0)) is the z(0) of the continuous simulation, incl. φ(0) = λ·(y(0) − x_r(0)) (E21)."""
    es = embedded_set()
    sc = load_scenario("case1-corrected")  # starts off the surface: s(0) = λ·e(0) ≈ −20 on classic
    z_sim = es.scheme.z0(sc, es.params)
    y0 = np.asarray(sc.x0, dtype=float)  # Case 1: no sensor fault, y(0) = x(0)
    r0 = np.asarray(sc.reference_values(np.array([0.0]), es.params, order=1))[:, 0, :].ravel()
    z_c = np.array(es.functions["sfjm_ctrl_init"](y0, r0).full()).ravel()
    np.testing.assert_array_equal(z_c, z_sim)
    cfg = es.scheme.config
    a2, a1, a0 = cfg.zero_dynamics  # λ from the coefficients by hand (docs/tuning.md), λ on w_m = 1
    a41 = es.params.a41
    lam = np.array([a2, (a0 - a2 * a41) / a41, 1.0, (a1 - a41) / a41])
    assert cfg.surface_offset_rate > 0
    by_hand = np.r_[y0, np.zeros(4), 0.0, cfg.u_n0, cfg.k_xi0, lam @ (y0 - r0[:4])]  # [x̂; v̂..d̂_s; ∫s̃, u_n, k̂, φ]
    np.testing.assert_allclose(z_c, by_hand, rtol=1e-14, atol=0)
    assert abs(z_c[11]) > 1.0
