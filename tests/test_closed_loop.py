"""Closed loop of the two schemes against the baselines (issue 4 acceptance), compiled simulation."""

import numpy as np
import pytest

from sfjm_sym.analysis.best_possible import inconsistency_bound
from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.schemes import make_scheme
from sfjm_sym.simulation.simulate import closed_loop, metrics, simulate

CLASSIC = preset("classic")


@pytest.fixture(scope="module")
def runs():
    out = {}
    for scen in ("case1-printed", "case1-corrected", "case2-printed", "case2-consistent"):
        for scheme in ("implementable", "lqr", "smc"):
            tr = simulate(closed_loop(load_scenario(scen), CLASSIC, make_scheme(scheme, CLASSIC)), compiled=True)
            out[scen, scheme] = (tr, metrics(tr))
    return out


def test_implementable_meets_case2_consistent_target(runs):
    m = runs["case2-consistent", "implementable"][1]
    assert m["theta_l_rms"] <= 0.12 and m["theta_m_rms"] <= 0.06, m


@pytest.mark.parametrize("scen", ["case1-printed", "case1-corrected", "case2-printed", "case2-consistent"])
def test_implementable_beats_both_baselines(runs, scen):
    """classic: both angles better than LQR-I and SMC on all four scenarios (Case 1 thanks to E21's offset)."""
    mi = runs[scen, "implementable"][1]
    for base in ("lqr", "smc"):
        mb = runs[scen, base][1]
        assert mi["theta_l_rms"] < mb["theta_l_rms"] and mi["theta_m_rms"] < mb["theta_m_rms"], (scen, base)


def test_case1_corrected_inconsistent_references_bound(runs):
    """E17: every controller obeys the inconsistency bound on case1-corrected (no one tracks both angles)."""
    for scheme in ("implementable", "lqr", "smc"):
        b = inconsistency_bound(runs["case1-corrected", scheme][0], CLASSIC, (10.0, 20.0))
        assert b["lhs"] >= 0.95 * b["rms_delta"], (scheme, b)
        assert runs["case1-corrected", scheme][1]["theta_l_rms"] > 0.03  # neither angle error can vanish


def test_surface_offset_removes_the_slow_reaching_phase(runs):
    """E21: with the printed surface (48) (no offset) the case1-corrected start-up error is larger and
    LQR-I wins on θ_l (0.057 vs 0.048); the offset φ = s(0)e^{−ct} removes the reaching phase set by the printed β."""
    from dataclasses import replace

    from sfjm_sym.control.tuning import tuning_for

    tn = tuning_for(CLASSIC)
    off = replace(tn, controller=replace(tn.controller, surface_offset_rate=0.0))
    tr = simulate(
        closed_loop(load_scenario("case1-corrected"), CLASSIC, make_scheme("implementable", CLASSIC, tuning=off)),
        compiled=True,
    )
    d = tr.data
    on_tr = runs["case1-corrected", "implementable"][0]
    start = lambda tr_: float(np.sqrt(np.mean((tr_.data["theta_l"] - tr_.data["theta_l_ref"])[tr_.t < 2] ** 2)))  # noqa: E731
    assert start(on_tr) < 0.85 * start(tr)
    assert abs(on_tr.data["s"][0]) < 1e-9 < abs(d["s"][0])  # s̃(0) = 0 only with the offset
    assert metrics(tr)["theta_l_rms"] > runs["case1-corrected", "lqr"][1]["theta_l_rms"]


def test_implementable_estimates_sensor_fault(runs):
    est = runs["case2-consistent", "implementable"][1]["estimation_rms"]
    assert est["u_s"] < 0.055  # prototype (issue 3): 0.052 (on par)
    assert est["d_s"] < 0.33  # prototype: 0.33


def test_paper_scheme_runs_with_oracle_and_tracks():
    tr = simulate(closed_loop(load_scenario("case2-consistent"), CLASSIC, make_scheme("paper", CLASSIC)), compiled=True)
    m = metrics(tr)
    assert np.isfinite(m["theta_l_rms"]) and m["theta_l_rms"] < 0.151  # prototype: 0.097 / 0.151


def _printed_lost(scen, tuning=None):
    """(baseline, angle) pairs in which the implementable scheme does not beat a baseline on printed."""
    p = preset("printed")
    m = {
        s: metrics(simulate(closed_loop(load_scenario(scen), p, make_scheme(s, p, **kw)), compiled=True))
        for s, kw in (("implementable", {"tuning": tuning}), ("lqr", {}), ("smc", {}))
    }
    return [(b, a) for b in ("lqr", "smc") for a in ("theta_m_rms", "theta_l_rms") if m["implementable"][a] >= m[b][a]]


@pytest.mark.parametrize("scen", ["case1-printed", "case1-corrected", "case2-printed", "case2-consistent"])
def test_printed_preset_vs_baselines(scen):
    """printed (a41 = 1.95): both angles better than LQR-I and SMC on all four scenarios."""
    assert _printed_lost(scen) == []


@pytest.mark.parametrize("scen,angle", [("case1-printed", "theta_m_rms"), ("case1-corrected", "theta_l_rms")])
def test_printed_cubic_surface_is_what_beats_lqr_on_case1(scen, angle):
    """printed: with the (s + ω)³ surface at the old ω = 5, LQR-I keeps one angle on each Case 1 scenario;
    the complex-pole zero dynamics (s + 18)(s² + 3.6 s + 9.25) of the printed tuning is what removes it."""
    from dataclasses import replace

    from sfjm_sym.control.tuning import tuning_for

    tn = tuning_for(preset("printed"))
    assert np.iscomplex(np.roots([1.0, *tn.controller.zero_dynamics])).sum() == 2
    triple = replace(tn, controller=replace(tn.controller, zero_dynamics=None, omega=5.0))
    assert _printed_lost(scen, triple) == [("lqr", angle)]


def test_best_possible_is_a_lower_bound_and_realizable(runs):
    """E17: the non-causal optimum is below every scheme's weighted cost, converges in dt, and its input,
    replayed through scipy's integrator, gives the same errors."""
    from scipy.integrate import solve_ivp

    from sfjm_sym.analysis.best_possible import best_possible
    from sfjm_sym.core.errors import SfjmError
    from sfjm_sym.model.plant import default_model

    sc = load_scenario("case1-corrected")
    for w in (0.25, 0.5, 0.75):
        b = best_possible(sc, CLASSIC, w)
        assert b.status == "Solve_Succeeded"
        for scheme in ("implementable", "lqr", "smc"):
            m = runs["case1-corrected", scheme][1]
            assert (
                w * m["theta_m_rms"] ** 2 + (1 - w) * m["theta_l_rms"] ** 2
                >= w * b.theta_m_rms**2 + (1 - w) * b.theta_l_rms**2
            ), (w, scheme)
    fine = best_possible(sc, CLASSIC, 0.5, dt=0.005)
    coarse = best_possible(sc, CLASSIC, 0.5, dt=0.01)
    assert fine.theta_l_rms == pytest.approx(coarse.theta_l_rms, rel=0.02)
    assert fine.theta_m_rms == pytest.approx(coarse.theta_m_rms, rel=0.02)
    # replay the optimal input (held over each interval) through eq (1) with an adaptive integrator
    model = default_model()
    f = model.rhs_function
    x, xs = np.zeros(4), [np.zeros(4)]
    for k in range(len(coarse.u)):
        sol = solve_ivp(
            lambda tt, xx, uk=coarse.u[k]: np.array(f(tt, xx, uk, np.zeros(model.nw), CLASSIC.vector()).full()).ravel(),
            (coarse.t[k], coarse.t[k + 1]),
            x,
            rtol=1e-9,
            atol=1e-11,
        )
        x = sol.y[:, -1]
        xs.append(x)
    X = np.array(xs)
    ref = np.asarray(sc.reference_values(coarse.t, CLASSIC, order=1))[0]
    assert np.sqrt(np.mean((X[:, 1] - ref[:, 1]) ** 2)) == pytest.approx(coarse.theta_l_rms, rel=0.02)
    assert np.sqrt(np.mean((X[:, 0] - ref[:, 0]) ** 2)) == pytest.approx(coarse.theta_m_rms, rel=0.02)
    bounded = best_possible(sc, CLASSIC, 0.5, u_max=3.0)
    assert (
        bounded.u_max <= 3.0 + 1e-6
        and bounded.theta_l_rms**2 + bounded.theta_m_rms**2 >= coarse.theta_l_rms**2 + coarse.theta_m_rms**2 - 1e-9
    )
    with pytest.raises(SfjmError, match=r"weight=1.5 must be a number in \(0, 1\)"):
        best_possible(sc, CLASSIC, 1.5)
    with pytest.raises(SfjmError, match=r"u_max=-1\.0 must be > 0"):
        best_possible(sc, CLASSIC, 0.5, u_max=-1.0)
    with pytest.raises(SfjmError, match="dt='x' must be a finite number"):
        best_possible(sc, CLASSIC, 0.5, dt="x")  # type: ignore[arg-type]


def test_table1_default_tuning_runs_and_beats_baselines_on_case2():
    """table1 (c_g = 34.3) has its own (s + 12)³ surface: classic's zero dynamics would be rejected there
    (a0 = 1755 < a2 c_g = 1792), so the default tuning used to stop with an error instead of running."""
    from sfjm_sym.control.sliding_mode import zero_dynamics_check, zero_dynamics_gains
    from sfjm_sym.control.tuning import TUNINGS
    from sfjm_sym.core.errors import ParameterError

    p = preset("table1")
    with pytest.raises(ParameterError, match=r"a0 = 1755 <= a2 c_g = 1792.29") as exc:
        zero_dynamics_gains(p, TUNINGS["classic"].controller.zero_dynamics)
    import re

    suggested = float(re.search(r"omega = ([0-9.eE+-]+),", str(exc.value)).group(1))  # the message's hint is valid
    assert zero_dynamics_check(p, zero_dynamics_gains(p, suggested))["max_real"] < 0
    m = {
        s: metrics(simulate(closed_loop(load_scenario("case2-consistent"), p, make_scheme(s, p)), compiled=True))
        for s in ("implementable", "lqr", "smc")
    }
    for base in ("lqr", "smc"):
        for a in ("theta_m_rms", "theta_l_rms"):
            assert m["implementable"][a] < m[base][a], (base, a, m["implementable"][a], m[base][a])
    assert m["implementable"]["theta_l_rms"] < 0.1  # measured 0.058 (LQR-I 5.8)
