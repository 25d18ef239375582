"""Piecewise signals (sfjm_sym.scenarios.signals): values, exact derivatives, breakpoints, data errors."""

from __future__ import annotations

import math
import subprocess

import casadi as cs
import numpy as np
import pytest
from ci_policy import require_tool
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.differentiate import derivative as scipy_derivative

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.scenarios.signals import (
    ZERO,
    Constant,
    Cos,
    Exp,
    Polynomial,
    ScenarioError,
    Segment,
    Signal,
    Sin,
    hermite_blend,
    signal_from_data,
)

T = cs.SX.sym("t")


def sx_eval(expr: cs.SX, times) -> np.ndarray:
    """Evaluate an SX expression of the module symbol T at many times."""
    f = cs.Function("f", [T], [expr])
    times = np.atleast_1d(np.asarray(times, dtype=float))
    return np.array(f.map(times.size)(times.reshape(1, -1)).full()).ravel()


def example_signal() -> Signal:
    return Signal(
        (
            Segment(0.0, 2.0, (Sin(2.0, 3.0, 0.5), Constant(1.0))),
            Segment(2.0, 5.0, (Exp(1.5, -0.3, 2.0), Polynomial((1.0, -2.0, 0.5), 3.0, 2.0))),
            Segment(6.0, math.inf, (Cos(0.7, 1.3, -0.2),)),
        ),
        "example",
    )


# ---------------------------------------------------------------------------- values
def test_terms_match_hand_computed_values():
    t = 1.2
    assert Constant(3.5).eval(np.array(t)) == 3.5
    assert Sin(2.0, 3.0, 0.5).eval(np.array(t)) == pytest.approx(2.0 * math.sin(3.6 + 0.5), abs=1e-15)
    assert Cos(-1.0, 2.0, 0.1).eval(np.array(t)) == pytest.approx(-math.cos(2.5), abs=1e-15)
    assert Exp(1.5, -0.3, 2.0).eval(np.array(t)) == pytest.approx(1.5 * math.exp(-0.3 * (1.2 - 2.0)), rel=1e-15)
    # s = (3 - 1)/2 = 1: 1 + 2 + 3
    assert Polynomial((1.0, 2.0, 3.0), 1.0, 2.0).eval(np.array(3.0)) == pytest.approx(6.0, abs=1e-15)
    # same values as SX expressions
    for term, tv, want in [
        (Sin(2.0, 3.0, 0.5), 1.2, 2.0 * math.sin(4.1)),
        (Cos(-1.0, 2.0, 0.1), 1.2, -math.cos(2.5)),
        (Exp(1.5, -0.3, 2.0), 1.2, 1.5 * math.exp(0.24)),
        (Polynomial((1.0, 2.0, 3.0), 1.0, 2.0), 3.0, 6.0),
        (Constant(3.5), 7.0, 3.5),
    ]:
        assert sx_eval(term.expr(T), tv)[0] == pytest.approx(want, abs=1e-14)


def test_piecewise_values_half_open_and_zero_outside():
    s = example_signal()
    times = np.array([-1.0, 0.0, 1.0, 2.0, 4.999, 5.0, 5.5, 6.0, 30.0])
    want = np.array(
        [
            0.0,
            2.0 * math.sin(0.5) + 1.0,
            2.0 * math.sin(3.5) + 1.0,
            1.5 + (1.0 - 2.0 * (-0.5) + 0.5 * 0.25),  # at t0 = 2 the second segment holds
            1.5 * math.exp(-0.3 * 2.999) + (1.0 - 2.0 * 0.9995 + 0.5 * 0.9995**2),
            0.0,  # [2, 5) ends; gap [5, 6) is 0
            0.0,
            0.7 * math.cos(1.3 * 6.0 - 0.2),
            0.7 * math.cos(1.3 * 30.0 - 0.2),
        ]
    )
    np.testing.assert_allclose(s.eval(times), want, atol=1e-14)
    np.testing.assert_allclose(sx_eval(s.expr(T), times), want, atol=1e-14)
    assert ZERO.eval(times).tolist() == [0.0] * times.size
    assert float(sx_eval(ZERO.expr(T), [1.0])[0]) == 0.0


def test_breakpoints_and_segment_lookup():
    s = example_signal()
    assert s.breakpoints() == (0.0, 2.0, 5.0, 6.0)
    assert s.segment_at(1.0) is s.segments[0]
    assert s.segment_at(5.5) is None
    assert s.derivative(2).breakpoints() == s.breakpoints()
    assert ZERO.breakpoints() == ()


def test_large_exponential_outside_its_segment_is_zero_not_nan():
    s = Signal((Segment(0.0, 1.0, (Exp(1.0, 1000.0),)),))
    assert s.eval(np.array([5.0]))[0] == 0.0
    assert sx_eval(s.expr(T), [5.0])[0] == 0.0


# ---------------------------------------------------------------------------- derivatives
def test_term_rule_derivatives_match_hand_formulas():
    assert Sin(2.0, 3.0, 0.5).derivative() == Cos(6.0, 3.0, 0.5)
    assert Cos(2.0, 3.0, 0.5).derivative() == Sin(-6.0, 3.0, 0.5)
    assert Exp(2.0, -0.5, 1.0).derivative() == Exp(-1.0, -0.5, 1.0)
    assert Polynomial((1.0, 2.0, 3.0), 0.0, 2.0).derivative() == Polynomial((1.0, 3.0), 0.0, 2.0)
    assert Constant(4.0).derivative() == Constant(0.0)


def test_derivatives_match_finite_differences_scipy_and_casadi_jacobian():
    s = example_signal()
    inside = np.array([0.3, 1.1, 1.9, 2.4, 3.3, 4.8, 6.5, 9.0])
    e = s.expr(T)
    for n in range(1, 5):
        exact = s.derivative(n).eval(inside)
        prev = s.derivative(n - 1)
        res = scipy_derivative(prev.eval, inside, initial_step=1e-2, maxiter=20)
        np.testing.assert_allclose(res.df, exact, rtol=1e-7, atol=1e-7)
        h = 1e-5
        fd = (prev.eval(inside + h) - prev.eval(inside - h)) / (2 * h)
        np.testing.assert_allclose(fd, exact, rtol=1e-6, atol=1e-6)
        # algorithmic differentiation of the SX expression agrees with the term rules
        e = cs.jacobian(e, T)
        np.testing.assert_allclose(sx_eval(e, inside), exact, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(sx_eval(s.derivative_expr(T, n), inside), exact, rtol=1e-14, atol=1e-13)


def test_polynomial_derivative_matches_numpy_polynomial():
    coeffs = (0.3, -1.0, 2.0, 0.5, -0.25, 0.1)
    t_ref, scale = 1.5, 0.8
    p = Polynomial(coeffs, t_ref, scale)
    ref = np.polynomial.Polynomial(coeffs)
    tt = np.linspace(0.0, 3.0, 7)
    s = (tt - t_ref) / scale
    for n in range(7):
        d = p
        for _ in range(n):
            d = d.derivative()
        np.testing.assert_allclose(d.eval(tt), ref.deriv(n)(s) / scale**n, rtol=1e-13, atol=1e-13)


def test_jet_and_jumps():
    s = Signal((Segment(0.0, 1.0, (Sin(1.0, 1.0),)), Segment(1.0, math.inf, (Constant(2.0),))))
    jet = sx_eval(s.jet_expr(T, 2)[2], [0.5])  # second derivative
    assert jet[0] == pytest.approx(-math.sin(0.5), abs=1e-15)
    jumps = s.jumps(0)
    assert jumps[0.0] == pytest.approx(0.0)
    assert jumps[1.0] == pytest.approx(2.0 - math.sin(1.0), abs=1e-15)
    assert s.jumps(1)[0.0] == pytest.approx(1.0)


# ---------------------------------------------------------------------------- blends
def test_hermite_blend_matches_both_ends_up_to_order():
    left = [0.6 * math.sin(8.0), 0.6 * math.cos(8.0), -0.6 * math.sin(8.0), -0.6 * math.cos(8.0)]
    right = [0.8, 0.0, 0.0, 0.0]
    p = hermite_blend(8.0, 11.0, left, right)
    assert len(p.coeffs) == 8
    d = p
    for k in range(4):
        assert d.eval(np.array(8.0)) == pytest.approx(left[k], abs=1e-12)
        assert d.eval(np.array(11.0)) == pytest.approx(right[k], abs=1e-12)
        d = d.derivative()


def test_blend_segment_from_data_is_smooth_and_matches_zero_outside():
    data = [
        {"t0": 0.0, "t1": 1.0, "blend": 3},  # from 0 (no left neighbour) to the sine
        {"t0": 1.0, "t1": 4.0, "terms": [{"kind": "sin", "amplitude": 1.0, "omega": 2.0}]},
        {"t0": 4.0, "t1": 6.0, "blend": 5},
        {"t0": 6.0, "t1": math.inf, "terms": [{"kind": "constant", "value": -0.5}]},
    ]
    s = signal_from_data(data, "<test>", "references.theta_lr")
    assert s.breakpoints() == (0.0, 1.0, 4.0, 6.0)
    for k in range(4):
        assert abs(s.jumps(k)[0.0]) < 1e-10
        assert abs(s.jumps(k)[1.0]) < 1e-9
    for k in range(6):
        assert abs(s.jumps(k)[4.0]) < 1e-8 * 10**k
        assert abs(s.jumps(k)[6.0]) < 1e-8 * 10**k
    assert abs(s.jumps(6)[6.0]) > 1e-3  # a C^5 blend: the 6th derivative jumps


# ---------------------------------------------------------------------------- C code
def test_signal_expression_generates_c_that_agrees(tmp_path):
    require_tool("gcc")
    s = example_signal()
    fun = cs.Function("sig_c", [T], [s.expr(T), s.derivative_expr(T, 1)])
    c_file = tmp_path / "sig_c.c"
    cg = cs.CodeGenerator("sig_c.c")
    cg.add(fun)
    cg.generate(str(tmp_path) + "/")
    so = tmp_path / "sig_c.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", str(c_file), "-o", str(so), "-lm"], check=True)
    ext = cs.external("sig_c", str(so))
    times = np.array([-1.0, 0.0, 1.0, 2.0, 3.3, 5.0, 5.5, 6.0, 9.0])
    for tv in times:
        v, dv = ext(tv)
        assert float(v) == pytest.approx(float(s.eval(np.array([tv]))[0]), abs=1e-13)
        assert float(dv) == pytest.approx(float(s.derivative(1).eval(np.array([tv]))[0]), abs=1e-13)


# ---------------------------------------------------------------------------- property
finite = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False, allow_infinity=False)
term_strategy = st.one_of(
    st.builds(Constant, finite),
    st.builds(Sin, finite, finite, finite),
    st.builds(Cos, finite, finite, finite),
    st.builds(Exp, finite, st.floats(-1.0, 1.0), finite),
    st.builds(
        Polynomial,
        st.lists(finite, min_size=1, max_size=6).map(tuple),
        finite,
        st.floats(0.5, 3.0),
    ),
)


@st.composite
def signals(draw) -> Signal:
    n = draw(st.integers(1, 4))
    cuts = sorted(draw(st.lists(st.floats(-5.0, 5.0), min_size=n + 1, max_size=n + 1, unique=True)))
    segs = []
    for i in range(n):
        if cuts[i + 1] - cuts[i] < 1e-3:
            continue
        segs.append(Segment(cuts[i], cuts[i + 1], tuple(draw(st.lists(term_strategy, max_size=4)))))
    return Signal(tuple(segs))


@settings(max_examples=60, deadline=None)
@given(signals(), st.lists(st.floats(-6.0, 6.0), min_size=1, max_size=8))
def test_property_expression_equals_numpy_evaluator(sig, times):
    times = np.array(times)
    for n in (0, 1, 2):
        d = sig.derivative(n)
        want = d.eval(times)
        got = sx_eval(d.expr(T), times)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-10)
    # term-rule derivative == AD derivative of the expression
    ad = sx_eval(cs.jacobian(sig.expr(T), T), times)
    np.testing.assert_allclose(ad, sig.derivative(1).eval(times), rtol=1e-11, atol=1e-9)


# ---------------------------------------------------------------------------- errors
def _seg(**terms):
    return {"t0": 0.0, "t1": 1.0, "terms": [dict(terms)]}


@pytest.mark.parametrize(
    "data, key, hint",
    [
        ([_seg(kind="square", amplitude=1.0)], "signals.d_m[0].terms[0].kind", "valid kinds"),
        ([_seg(amplitude=1.0)], "signals.d_m[0].terms[0].kind", "valid kinds"),
        ([_seg(kind="sin", omega=1.0)], "signals.d_m[0].terms[0].amplitude", "needs amplitude, omega"),
        ([_seg(kind="sin", amplitude="big", omega=1.0)], "signals.d_m[0].terms[0].amplitude", "expected a number"),
        ([_seg(kind="sin", amplitude=True, omega=1.0)], "signals.d_m[0].terms[0].amplitude", "expected a number"),
        ([_seg(kind="sin", amplitude=math.nan, omega=1.0)], "signals.d_m[0].terms[0].amplitude", "finite"),
        ([_seg(kind="exp", amplitude=1.0, rate=math.inf)], "signals.d_m[0].terms[0].rate", "finite"),
        ([_seg(kind="cos", amplitude=1.0, omega=1.0, freq=2.0)], "signals.d_m[0].terms[0].freq", "valid keys"),
        ([_seg(kind="polynomial", coeffs=[])], "signals.d_m[0].terms[0].coeffs", "non-empty list"),
        ([_seg(kind="polynomial", coeffs=[1.0], scale=0.0)], "signals.d_m[0].terms[0].scale", "> 0"),
        ([{"t0": 0.0, "terms": []}], "signals.d_m[0].t1", "missing"),
        ([{"t0": 1.0, "t1": 1.0, "terms": []}], "signals.d_m[0].t1", "must be > t0"),
        ([{"t0": 2.0, "t1": 1.0, "terms": []}], "signals.d_m[0].t1", "must be > t0"),
        ([{"t0": math.nan, "t1": 1.0, "terms": []}], "signals.d_m[0].t0", "finite"),
        ([{"t0": 0.0, "t1": math.nan, "terms": []}], "signals.d_m[0].t1", "or inf"),
        (
            [{"t0": 0.0, "t1": 2.0, "terms": []}, {"t0": 1.0, "t1": 3.0, "terms": []}],
            "signals.d_m[1].t0",
            "overlaps",
        ),
        ([{"t0": 0.0, "t1": 1.0}], "signals.d_m[0]", "exactly one of 'terms'"),
        ([{"t0": 0.0, "t1": 1.0, "terms": "sin"}], "signals.d_m[0].terms", "list of terms"),
        ([{"t0": 0.0, "t1": 1.0, "blend": 2.5}], "signals.d_m[0].blend", "integer"),
        ([{"t0": 0.0, "t1": math.inf, "blend": 2}], "signals.d_m[0].t1", "finite t1"),
        ([{"t0": 0.0, "t1": 1.0, "terms": [], "when": 1}], "signals.d_m[0].when", "valid keys"),
        ("sin(t)", "signals.d_m", "list of segments"),
        ([3.0], "signals.d_m[0]", "expected a table"),
    ],
)
def test_malformed_signal_data_names_the_key(data, key, hint):
    with pytest.raises(ScenarioError) as exc:
        signal_from_data(data, "file.toml", "signals.d_m")
    msg = str(exc.value)
    assert msg.startswith("file.toml: ")
    assert key in msg
    assert hint in msg
    assert isinstance(exc.value, SfjmError)


def test_constructor_validation():
    with pytest.raises(ScenarioError, match="t1 must be > t0"):
        Segment(1.0, 1.0, ())
    with pytest.raises(ScenarioError, match="overlaps"):
        Signal((Segment(0.0, 2.0), Segment(1.0, 3.0)))
    with pytest.raises(ScenarioError, match="finite"):
        Sin(math.nan, 1.0)
    with pytest.raises(ScenarioError, match="not a term"):
        Segment(0.0, 1.0, ("sin",))  # type: ignore[arg-type]
    with pytest.raises(ScenarioError, match="scale"):
        Polynomial((1.0,), 0.0, -1.0)
    assert Signal.constant(2.0).eval(np.array([-1.0, 0.0, 100.0])).tolist() == [0.0, 2.0, 2.0]
    assert signal_from_data(1.5, "", "x").eval(np.array([-1.0, 3.0])).tolist() == [0.0, 1.5]
