"""Closed-loop simulation: fixed-step RK4 vs a variable-step reference, divergence errors, baselines."""

import numpy as np
import pytest

from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.baselines import ConventionalSMC, LQRIntegral
from sfjm_sym.simulation.simulate import SimulationError, closed_loop, metrics, simulate, simulate_reference


def _away_from_switches(t, brk, margin):
    ok = np.ones_like(t, dtype=bool)
    for b in brk:
        ok &= np.abs(t - b) > margin
    return ok


@pytest.mark.parametrize(
    "scen,scheme",
    [
        ("case1-corrected", "lqr"),
        ("case2-consistent", "lqr"),
        ("case2-printed", "smc"),
        ("case2-consistent", "implementable"),
        ("case1-corrected", "implementable"),
    ],
)
def test_rk4_matches_variable_step_reference(scen, scheme):
    from sfjm_sym.simulation.schemes import make_scheme

    p = preset("classic")
    sc = load_scenario(scen)
    cl = closed_loop(sc, p, make_scheme(scheme, p))
    tr = simulate(cl, dt=1e-3, t_end=6.0)
    t_eval = tr.t[::50]
    ref = simulate_reference(cl, t_eval)
    got = np.column_stack([tr.data[n][::50] for n in ("theta_m", "theta_l", "w_m", "w_l")])
    # the fixed-step run crosses a switch inside one step; the reference restarts exactly there,
    # so compare before the first switch tightly and everywhere loosely
    brk = [b for b in sc.breakpoints() if b < 6.0]
    first = min(brk) if brk else 6.0
    before = t_eval < first
    assert np.max(np.abs(got[before] - ref[before, :4])) <= 1e-5
    assert np.max(np.abs(got - ref[:, :4])) <= 1e-2


def test_lqr_baseline_matches_prototype_case2_printed_classic():
    p = preset("classic")
    m = metrics(simulate(closed_loop(load_scenario("case2-printed"), p, LQRIntegral(p))))
    # prototype (issue 4): LQR-I theta_m / theta_l RMS 2.0 / 1.6 rad
    assert m["theta_m_rms"] == pytest.approx(2.0, abs=0.15)
    assert m["theta_l_rms"] == pytest.approx(1.6, abs=0.15)


def test_divergence_is_reported_with_time_and_signal():
    p = preset("classic")
    cl = closed_loop(load_scenario("case2-printed"), p, ConventionalSMC(p))
    with pytest.raises(SimulationError, match=r"simulation stopped at t = [0-9.]+ s: \w+ is .* beyond the bound 5"):
        simulate(cl, bound=5.0)


def test_trajectory_csv(tmp_path):
    p = preset("printed")
    tr = simulate(closed_loop(load_scenario("case1-corrected"), p, LQRIntegral(p)), t_end=0.5)
    f = tmp_path / "t.csv"
    tr.to_csv(f)
    arr = np.genfromtxt(f, delimiter=",", names=True)
    assert len(arr) == len(tr.t) and np.allclose(arr["theta_l"], tr.data["theta_l"], atol=1e-9)


def test_compiled_equals_virtual_machine(tmp_path, monkeypatch):
    monkeypatch.setenv("SFJM_CACHE", str(tmp_path))
    p = preset("classic")
    cl = closed_loop(load_scenario("case2-printed"), p, LQRIntegral(p))
    a = simulate(cl, t_end=3.0)
    b = simulate(cl, t_end=3.0, compiled=True)
    for n in ("theta_m", "theta_l", "u"):
        np.testing.assert_allclose(b.data[n], a.data[n], rtol=0, atol=1e-12)
    assert list(tmp_path.glob("*.so"))
