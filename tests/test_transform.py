"""Theorem 1 (eqs 5-16) for random structures, and its error messages."""

import casadi as cs
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from sfjm_sym.core.errors import RankConditionError, ShapeError
from sfjm_sym.structure.transform import theorem1

_counter = {"n": 0}


@st.composite
def structures(draw):
    n = draw(st.integers(2, 7))
    q = draw(st.integers(1, n - 1))
    p = draw(st.integers(q, 7))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    E_l = rng.normal(size=(n, q))
    C = rng.normal(size=(p, n))
    if draw(st.booleans()):  # sparse 0/1-like structures as in the paper
        E_l = np.round(E_l)
        C = np.round(C)
    r_s, r_N = draw(st.integers(0, 2)), draw(st.integers(0, 2))
    return n, q, p, E_l, C, rng, r_s, r_N


@settings(max_examples=250, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.filter_too_much])
@given(structures())
def _theorem1_random_structures(case):
    n, q, p, E_l, C, rng, r_s, r_N = case
    try:
        th0 = theorem1(E_l, C)
    except RankConditionError:
        assume(False)
    assume(np.linalg.cond(np.array(th0.E2)) < 1e6 and np.linalg.cond(np.array(th0.C22)) < 1e6)
    # output directions with the structure of (15)-(16)
    D_delta = rng.normal(size=(q, r_N))
    K = np.array((th0.C21 @ cs.inv(th0.C22)).full())
    D_N = np.vstack([K @ D_delta, D_delta])
    D_s = np.vstack([rng.normal(size=(p - q, r_s)), np.zeros((q, r_s))])
    th = theorem1(E_l, C, D_s, D_N)
    scale = max(1.0, np.abs(E_l).max(), np.abs(C).max()) * max(
        np.linalg.cond(np.array(th.E2)), np.linalg.cond(np.array(th.C22))
    )
    res = th.residuals()
    for key, r in res.items():
        assert r <= 1e-10 * scale, (key, r)
    # independent checks with numpy (not the DM code path)
    phi, phi_inv, psi = (np.array(m.full()) for m in (th.phi, th.phi_inv, th.psi))
    np.testing.assert_allclose(phi @ phi_inv, np.eye(n), atol=1e-10 * scale)
    np.testing.assert_allclose((phi @ E_l)[q:], 0, atol=1e-10 * scale)
    M = psi @ C @ np.linalg.inv(phi)
    np.testing.assert_allclose(M[:q, q:], 0, atol=1e-9 * scale)
    np.testing.assert_allclose(M[q:, :q], 0, atol=1e-9 * scale)
    np.testing.assert_allclose((psi @ D_N)[q:], 0, atol=1e-9 * scale)
    np.testing.assert_allclose((psi @ D_s)[:q], 0, atol=1e-12)
    assert abs(np.linalg.det(psi)) > 0
    _counter["n"] += 1


def test_theorem1_random_structures():
    """Theorem 1 on hypothesis-drawn (E_l, C) structures, checked in numpy; at least 200 of the 250 valid.

    The property runs here (not as its own test) so that the count does not depend on test order."""
    _counter["n"] = 0
    _theorem1_random_structures()
    assert _counter["n"] >= 200, _counter["n"]


def test_paper_instance_exact():
    E_l = np.eye(4)[:, [3]]
    th = theorem1(E_l, np.eye(4), np.array([[1], [-2], [0.5], [0]]), np.eye(4)[:, [3]])
    assert all(v == 0.0 for v in th.residuals().values())
    P = np.array([[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]])
    np.testing.assert_array_equal(np.array(th.phi.full()), P)
    np.testing.assert_array_equal(np.array(th.psi.full()), P)


def test_rank_condition_errors():
    with pytest.raises(RankConditionError, match=r"rank\(C E_l\) = rank\(E_l\) fails"):
        theorem1(np.eye(4)[:, [3]], np.eye(4)[:3])  # C kills the disturbance direction
    with pytest.raises(RankConditionError, match="E_2"):
        theorem1(np.eye(4)[:, [0]], np.eye(4))
    with pytest.raises(RankConditionError, match="C_22"):
        C = np.eye(4)[[3, 0, 1, 2]]  # output of w_l first: C_22 (last row of C_2) is 0
        theorem1(np.eye(4)[:, [3]], C)
    with pytest.raises(RankConditionError, match=r"\(16\): D_s"):
        theorem1(np.eye(4)[:, [3]], np.eye(4), D_s=np.ones((4, 1)))
    with pytest.raises(RankConditionError, match=r"\(15\): D_N"):
        theorem1(np.eye(4)[:, [3]], np.eye(4), D_N=np.ones((4, 1)))
    with pytest.raises(RankConditionError, match="full column rank"):
        theorem1(np.zeros((4, 1)), np.eye(4))


def test_shape_errors():
    with pytest.raises(ShapeError, match="n = 4 columns"):
        theorem1(np.eye(4)[:, [3]], np.eye(3))
    with pytest.raises(ShapeError, match="1 <= q < n"):
        theorem1(np.eye(2), np.eye(2))
    with pytest.raises(ShapeError, match="D_s has shape"):
        theorem1(np.eye(4)[:, [3]], np.eye(4), D_s=np.zeros((3, 1)))
    with pytest.raises(ShapeError, match="finite"):
        theorem1(np.array([[0], [0], [0], [np.nan]]), np.eye(4))
