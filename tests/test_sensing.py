"""Real sensors and a real motor driver (scenario tables [measurement], [actuator]; simulation.sampled_loop)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import sfjm_sym as sj
from sfjm_sym.scenarios.sensing import Actuator, Measurement
from sfjm_sym.simulation.simulate import metrics


def _with(name: str, **tables) -> sj.Scenario:
    d = sj.load_scenario(name).to_dict()
    d.update(name=f"{name}-test", **tables)
    return sj.load_scenario(d)


SENSOR = {
    "seed": 7,
    "delay_samples": 1,
    "noise": {"theta_m": 1e-3, "theta_l": 1e-3, "w_m": 1e-2, "w_l": 1e-2},
    "quantization": {"theta_m": 1.534e-3, "theta_l": 1.534e-3},
}


def test_same_seed_same_run_other_seed_other_run():
    sc = _with("case2-consistent", measurement=SENSOR, t_end=2.0)
    other = _with("case2-consistent", measurement={**SENSOR, "seed": 8}, t_end=2.0)
    a, b = (sj.simulate(sc, "classic", t_end=2.0) for _ in range(2))
    c = sj.simulate(other, "classic", t_end=2.0)
    assert a.metrics == b.metrics
    np.testing.assert_array_equal(a["u"], b["u"])
    assert a.metrics["theta_l_rms"] != c.metrics["theta_l_rms"]


@pytest.mark.parametrize("sigma", [1e-3, 2.5e-2])
def test_noise_standard_deviation_within_5_percent(sigma):
    m = Measurement(seed=3, noise={"w_l": sigma, "theta_m": 2 * sigma})
    n = m.noise_samples(20_000)
    assert abs(n[:, 3].std() / sigma - 1) < 0.05 and abs(n[:, 0].std() / (2 * sigma) - 1) < 0.05
    assert abs(n[:, 3].mean()) < 4 * sigma / np.sqrt(20_000) and np.all(n[:, 1] == 0)


@pytest.mark.parametrize("delay", [0, 1, 3])
def test_measurement_chain_in_the_loop(delay):
    """The logged measurement (what the controller used) equals quantize(true angle + noise) `delay` samples
    earlier, on the quantization grid; velocities pass with their noise."""
    meas = {**SENSOR, "delay_samples": delay}
    sc = _with("case1-corrected", measurement=meas, t_end=0.5)
    r = sj.simulate(sc, "classic", "lqr", t_end=0.5)
    q = 1.534e-3
    noise = sc.measurement.noise_samples(len(r.t))
    for i, ch in enumerate(("theta_m", "theta_l")):
        y = r[f"y_{ch}"]
        np.testing.assert_allclose(y / q, np.round(y / q), atol=1e-9)  # on the grid
        expect = q * np.floor((r[ch] + noise[:, i]) / q + 0.5)
        np.testing.assert_array_equal(y[delay:], expect[: len(expect) - delay])
        assert np.all(y[:delay] == expect[0])  # the first measurement stands for the samples before it
    w = r["y_w_l"][delay:]
    np.testing.assert_allclose(w, (r["w_l"] + noise[:, 3])[: len(r.t) - delay], rtol=0, atol=1e-12)


def test_velocity_by_backward_difference():
    meas = {"seed": 1, "velocity": "difference", "quantization": {"theta_m": 1e-3, "theta_l": 1e-3}}
    r = sj.simulate(_with("case1-corrected", measurement=meas, t_end=0.2), "classic", "lqr", t_end=0.2)
    np.testing.assert_allclose(r["y_w_m"][1:], np.diff(r["y_theta_m"]) / 1e-3, atol=1e-9)
    assert r["y_w_m"][0] == 0.0


@pytest.mark.parametrize(
    "table,needle",
    [
        ({"measurement": {"noise": {"theta_m": -1e-3}}}, "measurement.noise.theta_m"),
        ({"measurement": {"quantization": {"theta_l": 0.0}}}, "measurement.quantization.theta_l"),
        ({"measurement": {"quantization": {"w_m": 1e-3}}}, "unknown channel"),
        ({"measurement": {"delay_samples": 1.5}}, "measurement.delay_samples"),
        ({"measurement": {"delay_samples": -1}}, "measurement.delay_samples"),
        ({"measurement": {"velocity": "guess"}}, "measurement.velocity"),
        ({"measurement": {"sigma": 1}}, "measurement.sigma: unknown key"),
        ({"actuator": {"u_max": 0}}, "actuator.u_max"),
        ({"actuator": {"u_min": -1}}, "actuator.u_min: unknown key"),
    ],
)
def test_bad_tables_are_one_line(table, needle):
    with pytest.raises(sj.SfjmError, match=needle) as exc:
        _with("case1-corrected", **table)
    assert "\n" not in str(exc.value)


def test_tables_round_trip():
    sc = sj.load_scenario("case2-realistic")
    assert sc.measurement == Measurement(**SENSOR) and sc.actuator == Actuator(12.0)
    assert sj.load_scenario(sc.to_dict()) == sc


def test_ideal_tables_keep_the_continuous_loop():
    """The paper's scenarios are untouched: an ideal sensor and no limit run the continuous closed loop (the
    API's run equals simulate(closed_loop(...)) bit for bit), and the sampled loop of the same scenario differs."""
    from sfjm_sym.simulation.sampled_loop import simulate_sampled
    from sfjm_sym.simulation.schemes import make_scheme
    from sfjm_sym.simulation.simulate import closed_loop, simulate

    sc, p = sj.load_scenario("case2-consistent"), sj.preset("classic")
    assert sc.measurement.ideal and not sc.actuator.limited
    api = sj.simulate(sc, p, "lqr", t_end=1.0)
    cont = simulate(closed_loop(sc, p, make_scheme("lqr", p)), t_end=1.0)
    np.testing.assert_array_equal(api["u"], cont.data["u"])
    samp = simulate_sampled(sc, p, make_scheme("lqr", p), t_end=1.0)
    assert 0 < np.max(np.abs(samp.data["u"] - cont.data["u"])) < 0.5  # a different (ZOH) but close loop


@pytest.mark.parametrize("dt", [0.0, -1e-3, float("nan"), True])
def test_bad_step_is_one_line(dt):
    with pytest.raises(sj.SfjmError, match="step dt=") as exc:
        sj.simulate("case2-realistic", "classic", "lqr", dt=dt, t_end=0.1)
    assert "\n" not in str(exc.value)


@pytest.fixture(scope="module")
def realistic():
    return {s: sj.simulate("case2-realistic", "classic", s, compiled=True) for s in ("implementable", "lqr", "smc")}


def test_case2_realistic_tracks_within_1_5x_of_noise_free(realistic):
    clean = sj.simulate("case2-consistent", "classic", compiled=True).metrics
    m = realistic["implementable"].metrics
    assert m["theta_m_rms"] <= 1.5 * clean["theta_m_rms"] and m["theta_l_rms"] <= 1.5 * clean["theta_l_rms"]
    for r in realistic.values():
        assert np.max(np.abs(r["u"])) <= 12.0
        assert {"u_rms", "u_tv", "sat_fraction"} <= set(r.metrics)
    # the effort and chattering metrics by hand
    u, t = realistic["lqr"]["u"], realistic["lqr"].t
    assert realistic["lqr"].metrics["u_tv"] == pytest.approx(np.abs(np.diff(u)).sum() / (t[-1] - t[0]), rel=1e-12)
    assert realistic["lqr"].metrics["sat_fraction"] == pytest.approx(np.mean(np.abs(u) >= 12.0 * (1 - 1e-12)))
    assert realistic["lqr"].metrics["sat_fraction"] > 0  # LQR-I hits the 12-V limit on Case 2


def test_anti_windup_reduces_the_overshoot_when_saturating():
    """A 0.5-V driver on Case 2 (u at the limit a third of the time): without conditional integration the
    integrators of the sliding-mode law wind up and the link is lost; with it the error stays below 0.5 rad."""
    sc = _with("case2-consistent", actuator={"u_max": 0.5})
    tn = sj.tuning_for(sj.preset("classic"))
    off = dataclasses.replace(tn, controller=dataclasses.replace(tn.controller, anti_windup=False))
    with_aw = sj.simulate(sc, "classic", tuning=tn, compiled=True)
    without = sj.simulate(sc, "classic", tuning=off, compiled=True)
    assert with_aw.metrics["sat_fraction"] > 0.2 and np.max(np.abs(with_aw["u"])) <= 0.5
    e_with = np.max(np.abs(with_aw["theta_l"] - with_aw["theta_l_ref"]))
    e_without = np.max(np.abs(without["theta_l"] - without["theta_l_ref"]))
    assert e_with < 0.5 < 10 * e_with < e_without


def test_noise_aware_design_is_the_kalman_form_of_the_weights():
    """R = I gives the noise-free design exactly; any R gives L = X^-1 C^T R^-1 with the certified X (numpy),
    a stable error matrix, and a gain that shrinks as the noise grows."""
    from sfjm_sym.observers.implementable import impl_matrices
    from sfjm_sym.synthesis.implementable import design_implementable

    p = sj.preset("classic")
    tn = sj.tuning_for(p)
    base = design_implementable(p, tn.observer_decay, weights=tn.observer_weights)
    same = design_implementable(p, tn.observer_decay, weights=tn.observer_weights, noise_weights=(1.0,) * 4)
    np.testing.assert_array_equal(same.L, base.L)
    C = impl_matrices(p).C
    norms = [np.linalg.norm(base.L, 2)]
    for r in ((2.0, 2.0, 2.0, 2.0), (11.0, 11.0, 11.0, 11.0), (101.0, 101.0, 11.0, 11.0)):
        d = design_implementable(p, tn.observer_decay, weights=tn.observer_weights, noise_weights=r)
        np.testing.assert_allclose(d.L, np.linalg.solve(d.X, C.T) @ np.diag(1 / np.asarray(r)), rtol=1e-9, atol=1e-9)
        assert np.max(np.linalg.eigvals(d.error_matrix()).real) < -tn.observer_decay
        norms.append(np.linalg.norm(d.L, 2))
    assert norms == sorted(norms, reverse=True)


def test_noise_aware_design_trades_tracking_for_less_chattering():
    """On case2-realistic the noise-aware observer (the default) chatters less than the R = I design, at a
    tracking cost that stays inside 1.5x of the noise-free run (docs/observer.md, 'Noise')."""
    from sfjm_sym.simulation.observer_schemes import ImplementableScheme
    from sfjm_sym.simulation.sampled_loop import simulate_sampled
    from sfjm_sym.simulation.schemes import make_scheme

    p, sc = sj.preset("classic"), sj.load_scenario("case2-realistic")
    aware = make_scheme("implementable", p, u_max=12.0, noise=sc.measurement.sigma)
    plain = make_scheme("implementable", p, u_max=12.0)
    assert isinstance(aware, ImplementableScheme) and np.linalg.norm(aware.L, 2) < 0.5 * np.linalg.norm(plain.L, 2)
    ma = metrics(simulate_sampled(sc, p, aware, compiled=True))
    mp = metrics(simulate_sampled(sc, p, plain, compiled=True))
    assert ma["u_tv"] < 0.9 * mp["u_tv"]
    assert mp["theta_l_rms"] < ma["theta_l_rms"] < 1.5 * 0.105
