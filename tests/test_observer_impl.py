"""Implementable observer: LMI (Riccati) design, +0.5-zero limit, CasADi rhs, Case 2 open-loop run."""

import numpy as np
import pytest
import scipy.linalg as sla

from sfjm_sym.control.tuning import tuning_for
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import preset
from sfjm_sym.observers.implementable import impl_matrices, implementable_observer_function
from sfjm_sym.observers.open_loop import open_loop_run
from sfjm_sym.observers.zero_limit import zero_limit
from sfjm_sym.synthesis.implementable import decay_lmi_normalized_max_eig, design_implementable


@pytest.mark.parametrize("name", ["printed", "classic"])
@pytest.mark.parametrize("alpha", [0.02, 0.05, 0.3])
def test_design_rechecked(name, alpha):
    p = preset(name)
    d = design_implementable(p, alpha)
    m = impl_matrices(p)
    assert decay_lmi_normalized_max_eig(m, d.X, d.L, alpha, 0.0) <= -d.margin
    assert np.min(np.linalg.eigvalsh(d.X)) > 0
    assert np.max(np.linalg.eigvals(m.A - d.L @ m.C).real) < -alpha
    # the LMI optimum is the Kalman gain of the shifted pair (A + αI, C): scipy ARE reference
    S = sla.solve_continuous_are((m.A + alpha * np.eye(8)).T, m.C.T, np.diag(tuning_for(p).observer_weights), np.eye(4))
    Lk = S @ m.C.T
    assert np.linalg.norm(d.L - Lk) / np.linalg.norm(Lk) < 1e-3


def test_design_errors():
    with pytest.raises(SfjmError, match="decay"):
        design_implementable(preset("classic"), 0.0)
    with pytest.raises(SfjmError, match="weights"):
        design_implementable(preset("classic"), 0.1, weights=(1.0, 2.0))


def test_zero_limit_quantified():
    p = preset("classic")
    z = zero_limit(p)
    assert z["zero"] == pytest.approx([0.5, 0.0], abs=1e-9)
    w = z["direction_w"]
    # poorly estimated combination: mostly v, then d_l (v "confused with d_l")
    assert abs(w["v"]) > abs(w["d_l"]) > 10 * abs(w["u_s"])
    assert w["d_l"] / w["v"] == pytest.approx(-(3 * p.a41 + 0.5) / (3 * p.a31 + 0.25 + 0.5 * p.a33), rel=1e-6)
    assert z["interpolation_residual"] < 1e-12 and z["C_X0_norm"] < 1e-12
    poles = list(z["cheap_limit_slowest_pole"].values())
    assert all(a > b for a, b in zip(poles, poles[1:]))  # faster with cheaper measurements ...
    assert poles[-1] == pytest.approx(-0.5, abs=1e-3)  # ... but never beyond the mirror image -0.5
    assert z["hinf_lower_bound_w"] == pytest.approx(2.0)


def test_interpolation_independent_of_gain():
    """T(0.5) (0.5 w0) = X0 for any stabilizing L: the +0.5 zero fixes the error in that direction."""
    p = preset("classic")
    m = impl_matrices(p)
    z = zero_limit(p, q_grid=())
    from sfjm_sym.structure.diagnose import invariant_zeros, unknown_input_system

    zz = next(q for q in invariant_zeros(unknown_input_system(p, virtual=True)) if q["re"] > 0)
    w0 = np.array([zz["w0"][k] for k in ("v", "d_l", "u_s", "d_s")])
    X0 = np.concatenate([zz["x0"], w0])
    Gw = np.vstack([np.zeros((4, 4)), np.eye(4)])
    for alpha in (0.02, 0.3):
        L = design_implementable(p, alpha).L
        T = np.linalg.solve(0.5 * np.eye(8) - (m.A - L @ m.C), Gw)
        np.testing.assert_allclose(T @ (0.5 * w0), X0, atol=1e-8)
    assert z["mirror_pole"] == -0.5


def test_casadi_rhs_matches_numpy():
    p = preset("classic")
    d = design_implementable(p, 0.05)
    f = implementable_observer_function(d)
    assert f.name() == "sfjm_impl_observer_rhs"
    assert f.name_in() == ["t", "xhat", "y", "u", "p"]
    m = impl_matrices(p)
    rng = np.random.default_rng(2)
    for _ in range(5):
        X, y, u = rng.normal(size=8), rng.normal(size=4), rng.normal(size=1)
        g = np.zeros(8)
        g[3] = -p.c_g * np.sin(X[1])
        ref = m.A @ X + m.B @ u + g + d.L @ (y - m.C @ X)
        np.testing.assert_allclose(np.array(f(0.0, X, y, u, p.vector())[0]).ravel(), ref, rtol=1e-10, atol=1e-8)
    with pytest.raises(SfjmError, match=r"gain L has shape \(4, 4\); expected \(8, 4\)"):
        implementable_observer_function(np.zeros((4, 4)))


@pytest.fixture(scope="module")
def run_classic():
    p = preset("classic")
    # the observer-design reference weights of docs/observer.md (the closed-loop tuning of
    # sfjm_sym/tuning.py trades slow-window v accuracy for faster u_s, d_s: see docs/tuning.md)
    return open_loop_run(p, design_implementable(p, 0.05, weights=(1, 1, 1, 1, 1e3, 1e4, 1e5, 1e6)).L, dt=1e-3)


def test_open_loop_case2_per_signal(run_classic):
    r = run_classic
    rms = r["rms"]
    print("Case 2 open loop, classic, RMS error:", {k: round(v, 4) for k, v in rms.items()})
    print("outside zero direction:", {k: round(v, 4) for k, v in r["rms_outside_zero_direction"].items()})
    assert all(np.isfinite(v) for v in rms.values())
    # the states and the sensor signals are estimated (they have small weight in the zero direction)
    for k in ("theta_m", "theta_l", "w_m"):
        assert rms[k] < 0.15
    assert rms["u_s"] < 0.1 < r["signal_rms"]["u_s"]
    assert rms["d_s"] < 0.1 * r["signal_rms"]["d_s"]


def test_open_loop_converges_where_theory_says(run_classic):
    r = run_classic
    # on [11, 13) d_m = 2, u_f = 0, u_s = 1 (constants), d_l = 0.6 sin t, d_s = t (slow): the observer converges
    win = r["windows"]["[11,13)"]
    for k in ("theta_m", "theta_l", "w_m", "w_l", "u_s", "d_s"):
        assert win[k] < 0.05, k
    assert win["v"] < 0.1 * 2.0 + 0.3
    # where v moves fast (b·u_f = 13 sin πt on [14, 20)) the error is along the zero direction w0:
    # removing that projection leaves a much smaller v error (the v/d_l confusion is the +0.5 zero)
    assert r["rms_outside_zero_direction"]["v"] < 0.2 * r["rms"]["v"]
