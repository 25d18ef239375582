"""The model of eqs (1)-(4): Jacobian-derived matrices against hand-derived references."""

import casadi as cs
import numpy as np
import pytest

from sfjm_sym.core.errors import ShapeError
from sfjm_sym.model.delta_f import delta_f_corrected, delta_f_printed, param_vector, physical_symbols
from sfjm_sym.model.params import TABLE1_PHYSICAL, preset
from sfjm_sym.model.plant import EXO_NAMES, SFJMModel, default_model
from sfjm_sym.model.printed import PRINTED


def plant_numpy(x, u, w, ph):
    """Eq (2) written independently from the physical parameters (TABLE1_PHYSICAL-like object)."""
    u_f, d_m, d_l, _u_s, _d_s, dk, dJm, dJl = w
    Jm, Jl = ph.J_m + dJm, ph.J_l + dJl
    k = ph.k + dk
    return np.array(
        [
            x[2],
            x[3],
            k / Jm * (x[1] - x[0]) - ph.G / Jm * x[2] + ph.k_tau / Jm * (u + u_f) + d_m,
            -k / Jl * (x[1] - x[0]) - ph.m * ph.g * ph.q / Jl * np.sin(x[1]) + d_l,
        ]
    )


def test_printed_matrices_from_jacobians():
    lf = default_model().linear_form(preset("printed"))
    for name in ("A", "B", "E_m", "E_l", "C", "M", "D_s", "D_N", "B_a"):
        np.testing.assert_array_equal(getattr(lf, name), PRINTED[name], err_msg=name)


def test_table1_matrices_equal_physics():
    ph = TABLE1_PHYSICAL
    lf = default_model().linear_form(preset("table1"))
    A = np.array(
        [
            [0, 0, 1, 0],
            [0, 0, 0, 1],
            [-ph.k / ph.J_m, ph.k / ph.J_m, -ph.G / ph.J_m, 0],
            [ph.k / ph.J_l, -ph.k / ph.J_l, 0, 0],
        ]
    )
    np.testing.assert_allclose(lf.A, A, rtol=1e-15, atol=0)
    np.testing.assert_allclose(lf.B.ravel(), [0, 0, ph.k_tau / ph.J_m, 0], rtol=1e-15)
    np.testing.assert_array_equal(lf.B_a[:, 0], [0, 0, 1, 0])
    np.testing.assert_allclose(lf.B_a[:, 1], lf.B.ravel(), rtol=0)


def test_plant_matches_independent_physics():
    m = default_model()
    f = m.rhs_function
    rng = np.random.default_rng(3)
    ph = TABLE1_PHYSICAL
    p = preset("table1").vector()
    for _ in range(50):
        x = rng.normal(size=4)
        u = rng.normal()
        w = rng.normal(size=8) * 0.3
        w[5] = rng.uniform(-0.1, 0.3)  # Δk
        w[6] = rng.uniform(-1e-3, 1e-3)  # ΔJ_m
        w[7] = rng.uniform(-2e-3, 2e-3)  # ΔJ_l
        got = np.array(f(0.0, x, u, w, p).full()).ravel()
        np.testing.assert_allclose(got, plant_numpy(x, u, w, ph), rtol=1e-12, atol=1e-12)


def test_output_equation():
    m = default_model()
    w = np.zeros(8)
    w[EXO_NAMES.index("u_s")] = 0.7
    w[EXO_NAMES.index("d_s")] = -0.3
    x = np.array([0.1, 0.2, 0.3, 0.4])
    y = np.array(m.output_function(0, x, 0, w, preset("printed").vector()).full()).ravel()
    np.testing.assert_allclose(y, x + 0.7 * np.array([1, -2, 0.5, 0]) + -0.3 * np.array([0, 0, 0, 1]))


def test_delta_f_is_remainder_and_gravity_split():
    m = default_model()
    fun = cs.Function("chk", [m.x, m.u, m.w, m.p], [m.f, m.delta_f, m.delta_f_unknown, m.gravity])
    lf = m.linear_form(preset("classic"))
    rng = np.random.default_rng(0)
    for _ in range(20):
        x, u, w = rng.normal(size=4), rng.normal(), rng.uniform(-0.1, 0.1, size=8)
        f, df, dfu, g = (np.array(v.full()).ravel() for v in fun(x, u, w, preset("classic").vector()))
        lin = lf.A @ x + lf.B.ravel() * (u + w[0]) + lf.E_m.ravel() * w[1] + lf.E_l.ravel() * w[2]
        np.testing.assert_allclose(f, lin + df, atol=1e-12)
        np.testing.assert_allclose(df, dfu + g, atol=1e-12)
        np.testing.assert_allclose(g, [0, 0, 0, -3.33 * np.sin(x[1])], atol=1e-15)
    w0 = np.zeros(8)
    _, _, dfu0, _ = fun(rng.normal(size=4), 0.3, w0, preset("classic").vector())
    np.testing.assert_allclose(
        np.array(dfu0.full()).ravel(), 0, atol=1e-13
    )  # no uncertainty: observer knows all of delta f


def _delta_f_numeric(expr, m, s, ph, x, u, w):
    fun = cs.Function("d", [m.x, m.u, m.w, s.all()], [expr])
    return np.array(fun(x, u, w, [ph.J_m, ph.J_l, ph.m, ph.q, ph.k, ph.G, ph.k_tau, ph.g]).full()).ravel()


def test_delta_f_corrected_reproduces_eq2_printed_does_not():
    m = default_model()
    s = physical_symbols()
    rem = cs.substitute(m.delta_f, m.p, param_vector(s))
    ph = TABLE1_PHYSICAL
    x, u = np.array([0.2, -0.4, 1.1, 0.3]), 0.8
    w = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.05, 4e-4, -1e-3])
    r = _delta_f_numeric(rem, m, s, ph, x, u, w)
    # independent: eq (2) minus the nominal linear part, in numpy
    lin_w = w.copy()
    lin_w[5:] = 0
    nominal_lin = plant_numpy(x, u, lin_w, ph) - np.array([0, 0, 0, -ph.m * ph.g * ph.q / ph.J_l * np.sin(x[1])])
    np.testing.assert_allclose(r, plant_numpy(x, u, w, ph) - nominal_lin, rtol=1e-10, atol=1e-10)
    corrected = _delta_f_numeric(delta_f_corrected(m.x, m.u, m.w, s), m, s, ph, x, u, w)
    printed = _delta_f_numeric(delta_f_printed(m.x, m.u, m.w, s), m, s, ph, x, u, w)
    np.testing.assert_allclose(corrected, r, rtol=1e-10, atol=1e-10)
    assert abs(printed[2] - r[2]) > 1.0  # E4: extra 1/J_m, missing term, sign of k_tau
    assert abs(printed[3] - r[3]) > 1e-3  # E4: sign in delta f_l


def test_lipschitz_bound_remark4():
    m = default_model()
    for name in ("printed", "table1"):
        p = preset(name)
        lip = m.lipschitz_gravity(p)
        assert lip["gamma"] == pytest.approx(p.c_g, rel=1e-12)
        rng = np.random.default_rng(1)
        g = cs.Function("g", [m.x, m.p], [m.gravity])
        for _ in range(200):
            xa, xb = rng.normal(size=4) * 3, rng.normal(size=4) * 3
            dg = np.array((g(xa, p.vector()) - g(xb, p.vector())).full()).ravel()
            dx = xa - xb
            assert dg @ lip["R"] @ dg <= dx @ lip["Q"] @ dx + 1e-12


def test_bad_output_directions():
    with pytest.raises(ShapeError, match="D_s must have 4 entries"):
        SFJMModel(D_s=[1, 2, 3])
    with pytest.raises(ShapeError, match="D_N must be finite"):
        SFJMModel(D_N=[0, 0, float("nan"), 1])
