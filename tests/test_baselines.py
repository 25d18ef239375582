"""The observer-based baselines (issue 13): ADRC, LQG and the observer-LQR ablation; lost-run status.

Independent checks: ADRC's closed loop linearized by CasADi against its designed poles (numpy determinants),
its ESO's decay by numpy eigenvalues, the chain's closed-loop poles, the Kalman gain from the Hamiltonian's
stable subspace (not scipy's Riccati solver), the flat chain by hand, observer convergence on a noise-free
run, every scheme on every built-in scenario, the CLI.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import casadi as cs
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sfjm_sym.control.tuning import tuning_for
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.layout import X
from sfjm_sym.model.params import preset
from sfjm_sym.model.plant import default_model
from sfjm_sym.scenarios.scenario import builtin_names, load_scenario
from sfjm_sym.simulation.baselines import LQG, baseline_knobs, flat_chain, lqg_model
from sfjm_sym.simulation.schemes import SCHEMES, make_scheme, run_scheme
from sfjm_sym.simulation.simulate import Trajectory, closed_loop, metrics

NEW = ("adrc", "lqg", "observer-lqr")
PRESETS = ("classic", "printed")


# ------------------------------------------------------------------------------------------ design rules
@pytest.mark.parametrize("pname", PRESETS)
def test_adrc_eso_is_the_implementable_observer_at_its_bandwidth(pname):
    """At the tuning's decay the ESO gain is the implementable scheme's L; at another ω_o every error pole of
    A − L C lies left of −ω_o (numpy eigenvalues), the Riccati design's certified decay."""
    p = preset(pname)
    decay = tuning_for(p).observer_decay
    same = make_scheme("adrc", p, knobs={"omega_o": decay, "omega_c": 5.0})
    assert np.array_equal(same.L, make_scheme("implementable", p).L)
    for omega_o in (0.01, 0.3, 2.0):
        a = make_scheme("adrc", p, knobs={"omega_o": omega_o, "omega_c": 5.0})
        assert np.linalg.eigvals(a.error_matrix()).real.max() < -omega_o
    sigma = (1e-3, 1e-3, 1e-2, 1e-2)  # the rig's noise: the ESO is designed for it, as the implementable observer
    noisy = make_scheme("adrc", p, noise=sigma, knobs={"omega_o": decay})
    assert np.array_equal(noisy.L, make_scheme("implementable", p, noise=sigma).L)
    assert not np.array_equal(noisy.L, same.L)


@pytest.mark.parametrize("pname", PRESETS)
def test_adrc_separation_on_the_linearized_loop(pname):
    """The closed loop (plant + ESO + law) linearized at 0 by CasADi has the characteristic polynomial
    (s + ω_c)⁴ · det(sI − E), E the ESO's error dynamics (its own Jacobian, gravity included): the law
    cancels the model's drift exactly, so the chain's poles are the design's and the ESO's are its own
    (the first LESO, with the drift left to its lumped f̂, had poles at ζ = 0.1 on printed instead)."""
    p = preset(pname)
    omega_c = 4.0
    a = make_scheme("adrc", p, knobs={"omega_o": 0.2, "omega_c": omega_c})
    cl = closed_loop(load_scenario("case1-corrected"), p, a)
    X = cs.SX.sym("X", cl.X0.size)
    A_cl = np.array(cs.Function("J", [X], [cs.jacobian(cl.rhs(0.0, X), X)])(np.zeros(cl.X0.size)).full())
    z = cs.SX.sym("z", 8)
    E = np.array(cs.Function("E", [z], [cs.jacobian(a.observer_rhs(0.0, z, cs.DM.zeros(4), 0.0), z)])(0).full())
    assert np.all(np.linalg.eigvals(E).real < 0)
    for s_ in (1.0 + 2.0j, -3.0 + 5.0j, 0.5j, 20.0):
        ratio = np.linalg.det(s_ * np.eye(12) - A_cl) / ((s_ + omega_c) ** 4 * np.linalg.det(s_ * np.eye(8) - E))
        assert abs(ratio - 1.0) < 1e-9, (s_, ratio)


@pytest.mark.parametrize("omega_c", [2.0, 10.0, 35.0])
def test_chain_closed_loop_poles_are_minus_omega_c(omega_c):
    k = make_scheme("adrc", preset("classic"), knobs={"omega_c": omega_c}).controller_gains()
    closed = np.eye(4, k=1)
    closed[3, :] = -k  # ξ⁽⁴⁾ = v = −k·ξ on the nominal chain
    assert np.allclose(np.poly(closed), np.poly(np.full(4, -omega_c)), rtol=1e-9)
    assert np.allclose(np.linalg.eigvals(closed), -omega_c, atol=1e-3 * omega_c)


@pytest.mark.parametrize("pname", PRESETS)
def test_flat_chain_is_the_link_angles_derivatives(pname):
    """ξ = (θ_l, w_l, a41(θ_m − θ_l) − c_g sin θ_l, a41(w_m − w_l) − c_g cos θ_l w_l), b0 = a41 b (by hand)."""
    p = preset(pname)
    ch = flat_chain(p)
    x = np.array([0.3, -0.4, 1.1, 0.7])
    xi, dxi4, f0 = (np.array(v.full()).ravel() for v in ch.function(x))
    a41, c_g = p.a41, p.c_g
    s, c = math.sin(x[1]), math.cos(x[1])
    xi3 = a41 * (x[0] - x[1]) - c_g * s
    xi4 = a41 * (x[2] - x[3]) - c_g * c * x[3]
    assert np.allclose(xi, [x[1], x[3], xi3, xi4], rtol=1e-12, atol=1e-12)
    assert ch.b0 == pytest.approx(a41 * p.b, rel=1e-12)
    # f0 = dξ4/dt along eq (1) at u = 0, by finite differences of ξ4 along the model's right-hand side
    m = default_model()
    rhs = cs.Function("f", [m.x], [cs.substitute(m.f_nominal, cs.vertcat(m.u, m.p), cs.vertcat(0, p.vector()))])
    h = 1e-6
    fd = (ch.function(x + h * np.array(rhs(x).full()).ravel())[0][3] - xi[3]) / h
    assert float(f0[0]) == pytest.approx(float(fd), rel=1e-4)
    assert np.allclose(dxi4, [0.0, c_g * s * x[3], a41, -a41 - c_g * c], rtol=1e-12)


def _care_by_hamiltonian(A, C, Q, R):
    """Stabilizing solution of A P + P Aᵀ − P Cᵀ R⁻¹ C P + Q = 0 from the stable eigenvectors of the Hamiltonian."""
    n = A.shape[0]
    H = np.block([[A.T, -C.T @ np.linalg.solve(R, C)], [-Q, -A]])
    w, V = np.linalg.eig(H)
    Vs = V[:, w.real < 0]
    assert Vs.shape[1] == n
    return np.real(Vs[n:] @ np.linalg.inv(Vs[:n]))


@pytest.mark.parametrize("pname", PRESETS)
@pytest.mark.parametrize("noise", [None, (1e-3, 1e-3, 1e-2, 1e-2)])
def test_kalman_gain_equals_an_independent_lqe(pname, noise):
    g = LQG(preset(pname), noise=noise)
    A, C = lqg_model(g.params)
    Q, R = g.process_noise(), g.measurement_noise()
    P = _care_by_hamiltonian(A, C, Q, R)
    L = P @ C.T @ np.linalg.inv(R)
    assert np.allclose(g.kalman(), L, rtol=1e-6, atol=1e-8 * np.abs(L).max())
    assert np.all(np.linalg.eigvals(A - L @ C).real < 0)
    s = np.array([3.16e-4, 3.16e-4, 3.16e-3, 3.16e-3])
    sigma = np.zeros(4) if noise is None else np.array(noise)
    assert np.allclose(np.diag(R), s**2 + sigma**2)  # noise-aware R, the documented default without noise


def test_noise_changes_the_kalman_gain_only():
    p = preset("classic")
    clean, noisy = make_scheme("lqg", p), make_scheme("lqg", p, noise=(1e-3, 1e-3, 1e-2, 1e-2))
    assert np.abs(noisy.kalman()).max() < np.abs(clean.kalman()).max()  # trusts the measurements less
    assert np.array_equal(noisy.gain(), clean.gain())


# --------------------------------------------------------------------------- observers converge (noise free)
def test_kalman_converges_on_a_noise_free_run():
    """Nominal plant (with gravity) and a constant matched disturbance d_m: x̂ → x and d̂ → d_m."""
    p = preset("classic")
    g = make_scheme("lqg", p)
    m = default_model()
    x, zo, u = cs.SX.sym("x", 4), cs.SX.sym("zo", 5), cs.SX.sym("u")
    d_m = 0.7
    w = m.exo_from_virtual(cs.vertcat(d_m, 0, 0, 0))
    xdot = m.rhs_expr(x, u, w, cs.DM(p.vector()))
    rhs = cs.Function("r", [x, zo, u], [cs.vertcat(xdot, g.observer_rhs(0, zo, m.output_expr(x, w), u))])

    def f(t, s):
        return np.array(rhs(s[:4], s[4:], 0.2 * math.sin(2 * t)).full()).ravel()

    s0 = np.concatenate([[0.0, 0.1, 0.0, 0.0], [0.05, 0.0, 0.2, 0.0, 0.0]])
    sol = solve_ivp(f, (0, 15.0), s0, rtol=1e-10, atol=1e-12, method="LSODA")
    err = sol.y[4:, -1] - np.concatenate([sol.y[:4, -1], [d_m]])
    assert np.abs(err).max() < 1e-5


# ----------------------------------------------------------------------------------- schemes and factories
def test_registered_with_their_knob_table():
    assert set(NEW) <= set(SCHEMES())
    for name in NEW:
        assert baseline_knobs(name, preset("table1")) == baseline_knobs(name, preset("classic"))  # classic's default
        s = make_scheme(name, preset("printed"))
        assert all(getattr(s, k) == v for k, v in baseline_knobs(name, preset("printed")).items())
        assert s.name == name


def test_knobs_override_and_bad_options():
    s = make_scheme("adrc", preset("classic"), knobs={"omega_c": 7.0})
    assert s.omega_c == 7.0 and s.omega_o == baseline_knobs("adrc", preset("classic"))["omega_o"]
    with pytest.raises(SfjmError, match="--tuning applies to the schemes"):
        make_scheme("lqg", preset("classic"), tuning=object())
    with pytest.raises(SfjmError, match="--gains applies to the schemes"):
        make_scheme("adrc", preset("classic"), gains="g.json")
    with pytest.raises(SfjmError, match="adrc knob omega_o"):
        make_scheme("adrc", preset("classic"), knobs={"omega_o": -1.0})


def test_observer_lqr_uses_the_implementable_observer():
    p = preset("classic")
    impl, abl = make_scheme("implementable", p), make_scheme("observer-lqr", p)
    assert np.array_equal(impl.L, abl.L)
    noisy = make_scheme("observer-lqr", p, noise=(1e-3, 1e-3, 1e-2, 1e-2))
    assert np.array_equal(noisy.L, make_scheme("implementable", p, noise=(1e-3, 1e-3, 1e-2, 1e-2)).L)
    m = metrics(run_scheme(load_scenario("case2-consistent"), "observer-lqr", p))
    assert {"v", "d_l", "u_s", "d_s", *X.names} <= set(m["estimation_rms"])
    assert m["estimation_rms"]["u_s"] < 0.2  # the sensor fault is estimated, as in the implementable scheme


#: runs a new baseline loses (docs/baselines.md, "Lost runs"): none since ADRC's model-based ESO (the first,
#: model-free LESO lost printed case2-consistent, case2-printed and case2-realistic)
LOST: set[tuple[str, str, str]] = set()


def _check_run(name, pname, scen):
    sc = load_scenario(scen)
    m = metrics(run_scheme(sc, name, preset(pname)))
    nums = [v for k, v in m.items() if isinstance(v, float)] + list(m["estimation_rms"].values())
    assert all(np.isfinite(nums)), m
    if (name, pname, scen) in LOST:  # a documented result, checked as such
        assert m["status"] == "lost" and "left the workspace" in m["status_reason"], m
        return
    assert m["theta_m_rms"] < 2 * np.pi and m["theta_l_rms"] < 2 * np.pi, m
    assert m["status"] == "ok", m["status_reason"]
    if sc.actuator.limited:
        assert m["u_max"] <= sc.actuator.u_max * (1 + 1e-12)


FAST = [("case2-consistent", "classic"), ("case1-realistic", "printed")]


@pytest.mark.parametrize("name", NEW)
@pytest.mark.parametrize("scen,pname", FAST)
def test_new_baselines_run_fast_subset(name, scen, pname):
    _check_run(name, pname, scen)


REST = [(scen, pname) for scen in builtin_names() for pname in PRESETS if (scen, pname) not in FAST]


@pytest.mark.slow
@pytest.mark.parametrize("name", NEW)
@pytest.mark.parametrize("scen,pname", REST)
def test_new_baselines_run_on_every_other_builtin_scenario(name, scen, pname):
    _check_run(name, pname, scen)


# ---------------------------------------------------------------------------------------------- lost runs
def _traj(theta_m, theta_l, t):
    d = {n: np.zeros_like(t) for n in X.names}
    d.update({n + "_ref": np.zeros_like(t) for n in X.names}, u=np.zeros_like(t))
    d["theta_m"], d["theta_l"] = theta_m, theta_l
    return Trajectory(t, d, "s", "c", "p")


def test_lost_status_on_a_constructed_diverging_run():
    t = np.linspace(0.0, 10.0, 10001)
    m = metrics(_traj(np.exp(0.5 * t) - 1.0, 0.1 * np.sin(t), t))
    t_exit = t[np.argmax(np.exp(0.5 * t) - 1.0 > 2 * np.pi)]  # first sample beyond 2π
    assert m["status"] == "lost" and "theta_m" in m["status_reason"]
    assert f"t = {t_exit:.4g} s" in m["status_reason"]
    ok = metrics(_traj(np.sin(t), -6.0 * np.cos(t), t))
    assert ok["status"] == "ok" and ok["status_reason"] is None
    tight = metrics(_traj(np.sin(t), np.zeros_like(t), t), workspace=0.5)
    assert tight["status"] == "lost" and "theta_m" in tight["status_reason"]


# ------------------------------------------------------------------------------------------------------ CLI
@pytest.mark.parametrize("pname", PRESETS)
@pytest.mark.parametrize("scheme", ["adrc", "lqg", "observer-lqr", "smc"])
def test_cli_simulate_json_has_status(scheme, pname):
    args = ["simulate", "case2-consistent", "--scheme", scheme, "--params", pname, "--json"]
    r = subprocess.run([sys.executable, "-m", "sfjm_sym", *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    m = json.loads(r.stdout)["metrics"]
    assert m["status"] in ("ok", "lost")
    # the conventional SMC loses the arm on Case 2 (RMS 25 rad): a real lost run
    if scheme == "smc" or (scheme, pname, "case2-consistent") in LOST:
        assert m["status"] == "lost" and "left the workspace" in m["status_reason"]
    else:
        assert m["status"] == "ok", m["status_reason"]


@pytest.mark.parametrize(
    ("scheme", "options", "message"),
    [
        ("adrc", {"knobs": {"foo": 1.0}}, "adrc: unknown knob 'foo'; valid: omega_c, omega_o"),
        ("lqr", {"knobs": {"q": 1.0}}, "lqr: unknown knob 'q'; valid: none"),
        ("lqg", {"knobs": {"q_x": float("nan")}}, "lqg knob q_x=nan"),
        ("lqg", {"noise": (1.0, 2.0)}, "lqg: noise=(1.0, 2.0) must be 4 finite standard deviations >= 0"),
        ("observer-lqr", {"noise": (1e-3, 1e-3, -1.0, 0.0)}, "must be 4 finite standard deviations >= 0"),
        ("lqg", {"u_max": -1.0}, "lqg: u_max=-1.0 must be a number > 0"),
        ("smc", {"u_max": float("nan")}, "smc: u_max=nan must be a number > 0"),
        ("implementable", {"u_max": 0.0}, "implementable: u_max=0.0 must be a number > 0"),
    ],
)
def test_bad_scheme_options_are_one_line_errors(scheme, options, message):
    """Knobs, noise and limits are checked once for every scheme (the old path: a TypeError from the class,
    scipy's 'Input must be 1- or 2-d', numpy broadcasting, or a silent constant -1 V from u_max = -1)."""
    from sfjm_sym.core.errors import ParameterError

    with pytest.raises(ParameterError) as e:
        make_scheme(scheme, preset("classic"), **options)
    assert message in str(e.value) and "\n" not in str(e.value)
