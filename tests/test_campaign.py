"""Robustness campaigns without a cluster: the spec's checks, the draws, the sensor and actuator faults, and the
compiled kernel against the sampled loop of ``sfjm simulate`` (the replay of exported runs)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import casadi as cs
import numpy as np
import pytest
from helpers import small_spec

from sfjm_sym.campaign.kernel import Kernel
from sfjm_sym.campaign.replay import export_run, to_toml
from sfjm_sym.campaign.sampling import add_step, draw_run, run_scenario
from sfjm_sym.campaign.spec import CampaignSpecError, load_spec, spec_from_dict
from sfjm_sym.cli import main
from sfjm_sym.model.params import TABLE1_PHYSICAL, preset
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.scenarios.sensing import Measurement, ScenarioError
from sfjm_sym.scenarios.signals import Signal

BASE = load_spec("robustness-classic").data


# ------------------------------------------------------------------------------------------------ spec
def _bad(path: str, value: object) -> dict:
    """small_spec() with the value at the dotted ``path`` (list indices as numbers) replaced (copies on the way)."""
    import copy

    data = copy.deepcopy(small_spec())
    *head, last = path.split(".")
    node: object = data
    for k in head:
        node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})  # type: ignore[union-attr,index]
    node[int(last) if isinstance(node, list) else last] = value  # type: ignore[index]
    return data


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        ("runs", 0, "runs: expected an integer in [1, 10000000], got 0"),
        ("seed", -1, "seed: expected an integer"),
        ("schemes", ["implementable", "pid"], "unknown scheme 'pid'; valid: lqr, smc, implementable"),
        ("main_metric", "theta_rms", "main_metric: 'theta_rms'; valid: theta_m_rms"),
        ("colour", 1, "colour: unknown key; valid: name, description"),
        ("base.exogenous", "some", "base.exogenous: 'some'; valid: scenario, none"),
        ("base.scenario", "case9", "unknown scenario 'case9'"),
        ("parameters.a99", {"dist": "uniform", "low": 0, "high": 1}, "parameters.a99: unknown parameter"),
        (
            "parameters.physical.J_m",
            {"dist": "gauss", "sigma": 1},
            "parameters.physical.J_m.dist: 'gauss'; valid: uniform",
        ),
        ("parameters.physical.J_m", {"dist": "uniform", "low": 0.2, "high": -0.2}, "uniform needs low < high"),
        ("parameters.physical.J_m", {"dist": "normal", "mean": 0.0}, "parameters.physical.J_m.sigma: missing"),
        ("parameters.physical.J_m", {"dist": "normal", "mean": 0, "sigma": 1, "mode": "absolute"}, "spread relatively"),
        ("faults.1.kind", "gremlin", "faults[1].kind: 'gremlin'; valid: none, actuator-bias"),
        ("faults.1.channel", "theta_l", "faults[1].channel: only sensor faults have a channel"),
        ("faults.3.channel", "u", "faults[3].channel: 'u'; a sensor-bias fault needs one of theta_m"),
        ("faults.5.magnitude", 1.0, "faults[5].magnitude: a sensor-stuck fault has no magnitude"),
        ("faults.1.weight", 0, "faults[1].weight: expected a finite number > 0, got 0"),
        ("faults.1.onset", {"dist": "uniform", "low": 1.0}, "faults[1].onset.high: missing"),
        ("criteria.tracking", {"metric": "theta_l_rms", "max": 0.1, "min": 0.0}, "give exactly one of max, min"),
        ("criteria.tracking", {"metric": "speed", "max": 1.0}, "criteria.tracking.metric: 'speed'; valid"),
        ("measurement", {"noise": {"theta_m": -1.0}}, "measurement.noise.theta_m"),
    ],
)
def test_bad_spec_values_are_named(path: str, value: object, message: str) -> None:
    with pytest.raises(CampaignSpecError) as exc:
        spec_from_dict(_bad(path, value), "bad.toml")
    assert message in str(exc.value) and "\n" not in str(exc.value)


def test_a_campaign_needs_a_rig() -> None:
    data = small_spec(base={"scenario": "case2-consistent", "params": "classic"})
    with pytest.raises(CampaignSpecError, match="ideal sensor and an unlimited actuator"):
        spec_from_dict(data, "bad.toml")


def test_cli_bad_values_exit_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'name = "x"\nruns = 10\nseed = 1\nschemes = ["lqr"]\n[base]\nscenario = "case2-realistic"\nfoo = 1\n'
    )
    for argv in (
        ["campaign", str(bad)],
        ["campaign", "robustness-classic", "--runs", "0"],
        ["campaign", "robustness-classic", "--workers", "0", "--out", str(tmp_path / "o")],
        ["campaign", "robustness-classic", "--batch-size", "0", "--out", str(tmp_path / "o")],
        ["campaign", "no-such-campaign"],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("sfjm: error: ") and "\n" not in err
    assert "base.foo: unknown key" in main_err(["campaign", str(bad)], capsys)


def main_err(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    main(argv)
    return capsys.readouterr().err


# ----------------------------------------------------------------------------------------------- draws
def test_run_draws_are_the_spawned_children_by_index() -> None:
    """Run i draws from SeedSequence(seed).spawn(n)[i] (checked by hand for a one-parameter spec)."""
    data = small_spec(parameters={"a41": {"dist": "uniform", "low": -0.2, "high": 0.2}}, faults=[{"kind": "none"}])
    s = spec_from_dict(data)
    children = np.random.SeedSequence(s.seed).spawn(12)
    for i in (0, 5, 11):
        rng = np.random.default_rng(children[i])
        x = rng.uniform(-0.2, 0.2)
        rng.random()  # the fault choice
        assert draw_run(s, i).plant.a41 == 19.5 * (1 + x)
        assert draw_run(s, i).noise_seed == int(rng.integers(0, 2**63 - 1))


def test_physical_factors_map_like_eq3() -> None:
    """Relative physical spreads on table1 equal PhysicalParams(...).normalized() of the scaled physics."""
    phys = {n: {"dist": "uniform", "low": -0.2, "high": 0.2} for n in ("J_m", "J_l", "k", "G", "k_tau", "m", "q")}
    s = spec_from_dict(small_spec(base={**small_spec()["base"], "params": "table1"}, parameters={"physical": phys}))
    from dataclasses import replace

    for i in range(3):
        d = draw_run(s, i)
        f = {n[len("physical.") :]: v for n, v in d.quantities.items() if n.startswith("physical.")}
        ref = replace(TABLE1_PHYSICAL, **{n: getattr(TABLE1_PHYSICAL, n) * f[n] for n in f}).normalized()
        np.testing.assert_allclose(d.plant.vector(), ref.vector(), rtol=1e-14)


def test_fault_choice_follows_the_weights() -> None:
    s = spec_from_dict(small_spec(faults=[{"kind": "none", "weight": 3.0}, {**BASE["faults"][1], "weight": 1.0}]))
    kinds = [draw_run(s, i).fault.kind for i in range(2000)]
    share = kinds.count("none") / len(kinds)
    assert abs(share - 0.75) < 3 * math.sqrt(0.75 * 0.25 / 2000)


# -------------------------------------------------------------------------------- faults in the loop
def test_sensor_faults_by_hand() -> None:
    from sfjm_sym.simulation.sampled_loop import sensor_chain

    faults = [
        {"kind": "bias", "channel": "theta_m", "t0": 1.0, "t1": 2.0, "value": 0.5},
        {"kind": "drift", "channel": "theta_l", "t0": 1.0, "value": 0.1},
        {"kind": "stuck", "channel": "w_m", "t0": 1.0},
        {"kind": "dropout", "channel": "w_l", "t0": 1.0, "t1": 1.5},
    ]
    m = Measurement(faults=faults)
    y = cs.DM([1.0, 2.0, 3.0, 4.0])

    def at(t: float, hold: float = 7.0) -> list[float]:
        out = sensor_chain(m, y, cs.DM.zeros(4), cs.DM.zeros(2), 1e-3, t, cs.DM([hold]))
        return [float(v) for v in cs.evalf(out.y).full().ravel()]

    assert at(0.5) == [1.0, 2.0, 3.0, 4.0]
    assert at(1.25) == [1.5, 2.0 + 0.1 * 0.25, 7.0, 0.0]
    assert at(1.75) == [1.5, 2.0 + 0.1 * 0.75, 7.0, 4.0]
    assert at(2.5) == [1.0, 2.0 + 0.1 * 1.5, 7.0, 4.0]


def test_faults_in_the_sampled_loop() -> None:
    """Stuck holds the last reading before t0, dropout reads 0, loss scales the plant's input (not the voltage)."""
    import sfjm_sym as sj

    sc = load_scenario("case2-realistic").to_dict()
    sc["measurement"] = {
        "faults": [
            {"kind": "stuck", "channel": "theta_l", "t0": 0.3, "t1": 0.5},
            {"kind": "dropout", "channel": "w_m", "t0": 0.2, "t1": 0.25},
        ]
    }
    sc["actuator"] = {"u_max": 12.0, "faults": [{"kind": "loss", "t0": 0.1, "value": 0.25}]}
    r = sj.simulate(sc, "classic", "lqr", t_end=0.6)
    k0, k1 = 300, 500
    assert np.all(r["y_theta_l"][k0:k1] == r["theta_l"][k0 - 1]) and r["y_theta_l"][k1] == r["theta_l"][k1]
    assert np.all(r["y_w_m"][200:250] == 0.0) and np.all(r["y_w_m"][250:] == r["w_m"][250:])
    np.testing.assert_array_equal(r["u"], np.clip(r["u_cmd"], -12.0, 12.0))
    from sfjm_sym.embedded.sampled import plant_step_function

    step, scn = plant_step_function(preset("classic"), 1e-3), load_scenario(sc)
    x = np.column_stack([r[n] for n in ("theta_m", "theta_l", "w_m", "w_l")])
    for k in (50, 99, 100, 101, 400):  # x_{k+1} = RK4 step of eq (2) with u_k, times 0.75 from t = 0.1 on
        t = k * 1e-3
        w = scn.exo_values(np.array([t, t + 5e-4, t + 1e-3]))
        gain = 0.75 if t >= 0.1 else 1.0
        nxt = np.array(step(t, x[k], gain * r["u"][k], w[0], w[1], w[2])[0].full()).ravel()
        np.testing.assert_allclose(x[k + 1], nxt, rtol=0, atol=1e-12)
    with pytest.raises(ScenarioError, match=r"measurement\.faults\[0\]\.value: a .stuck. fault has no value"):
        Measurement(faults=[{"kind": "stuck", "channel": "theta_l", "t0": 0.3, "value": 1.0}])


def test_add_step_and_toml_round_trip() -> None:
    s = add_step(Signal.constant(1.0, 1.0, 3.0), 2.0, math.inf, -0.5)
    t = np.array([0.5, 1.5, 2.5, 3.5])
    np.testing.assert_array_equal(s.eval(t), [0.0, 1.0, 0.5, -0.5])
    spec = spec_from_dict(small_spec())
    for i in range(10):
        sc = run_scenario(spec, draw_run(spec, i))
        assert load_scenario({**__import__("tomllib").loads(to_toml(sc.to_dict()))}) == sc


# -------------------------------------------------------------------------------- kernel vs replay
@pytest.fixture(scope="module")
def replay_case() -> tuple:
    spec = spec_from_dict(small_spec())
    # one run of every fault kind (and none)
    runs: dict[str, int] = {}
    for i in range(200):
        runs.setdefault(draw_run(spec, i).fault.label, i)
    assert len(runs) == len(spec.faults)
    draws = [draw_run(spec, i) for i in sorted(runs.values())]
    kernels = {s: Kernel(spec, s) for s in spec.schemes}
    return spec, draws, {s: kernels[s].run(draws) for s in spec.schemes}


@pytest.mark.slow
def test_kernel_equals_the_replay_of_every_fault_kind(replay_case: tuple, tmp_path: Path) -> None:
    """Exported run files replayed through sj.simulate(plant=...) give the kernel's metrics to 1e-9."""
    import sfjm_sym as sj

    spec, draws, results = replay_case
    statuses = set()
    for scheme in spec.schemes:
        for d, r in zip(draws, results[scheme]):
            e = export_run(spec, d.run, scheme, tmp_path, {})
            res = sj.simulate(e["scenario"], spec.params, scheme, plant=e["plant"], compiled=True)
            m = res.metrics
            statuses.add(r["status"])
            assert m["status"] == r["status"], (scheme, d.fault.label)
            if r["status"] != "ok":
                assert r["reason"].startswith("lost: " + m["status_reason"].split(" at t")[0])
                continue
            for ours, theirs in (
                ("theta_m_rms", "theta_m_rms"),
                ("theta_l_rms", "theta_l_rms"),
                ("theta_m_max", "theta_m_max"),
                ("theta_l_max", "theta_l_max"),
                ("u_max_abs", "u_max"),
                ("u_rms", "u_rms"),
                ("u_tv", "u_tv"),
                ("sat_fraction", "sat_fraction"),
            ):
                assert abs(r[ours] - m[theirs]) <= 1e-9 * max(1.0, abs(m[theirs])), (scheme, d.fault.label, ours)
            after = res.t >= d.onset
            e_l = res["theta_l"] - res["theta_l_ref"]
            expect = math.sqrt(np.mean(e_l[after] ** 2)) if after.any() else math.nan
            assert (math.isnan(expect) and math.isnan(r["theta_l_rms_after_fault"])) or abs(
                r["theta_l_rms_after_fault"] - expect
            ) <= 1e-9
    assert "ok" in statuses


@pytest.mark.slow
def test_cli_replays_an_exported_run(replay_case: tuple, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec, draws, results = replay_case
    d = next(d for d in draws if d.fault.kind == "sensor-drift")
    r = results["implementable"][draws.index(d)]
    e = export_run(spec, d.run, "implementable", tmp_path, {})
    argv = e["command"].split()[1:]
    assert main(argv) == 0
    m = json.loads(capsys.readouterr().out)["metrics"]
    assert abs(m["theta_l_rms"] - r["theta_l_rms"]) <= 1e-9 and abs(m["u_tv"] - r["u_tv"]) <= 1e-9


def test_plant_other_than_design_needs_the_sampled_loop() -> None:
    import sfjm_sym as sj

    with pytest.raises(sj.SfjmError, match="needs the sampled loop"):
        sj.simulate("case2-consistent", "classic", "lqr", plant=preset("printed"), t_end=0.01)


def test_native_loop_equals_the_casadi_fold() -> None:
    """The C loop over CasADi's generated sample gives the CasADi fold's numbers bit for bit."""
    spec = spec_from_dict(small_spec())
    draws = [draw_run(spec, i) for i in range(4)]
    for scheme in ("implementable", "lqr"):
        a = Kernel(spec, scheme, compiled=False, t_end=0.3).run(draws)
        b = Kernel(spec, scheme, t_end=0.3).run(draws)
        for x, y in zip(a, b):
            assert x["status"] == y["status"] and x["reason"] == y["reason"]
            for k in x:
                if k not in ("status", "reason"):
                    assert x[k] == y[k] or (math.isnan(x[k]) and math.isnan(y[k])), (scheme, k)


def test_vector_lanes_equal_one_run_at_a_time() -> None:
    """The C loop stepping 4 or 2 runs in vector lanes gives the one-at-a-time loop's final states bit for bit
    (5 runs: a partial group of lanes too), on the implementable scheme's real sample."""
    from sfjm_sym.campaign.kernel import draw_noise
    from sfjm_sym.campaign.native import NativeFold

    spec = spec_from_dict(small_spec())
    k = Kernel(spec, "implementable", t_end=0.3)
    draws = [draw_run(spec, i) for i in range(5)]
    noise = np.stack([draw_noise(k.scenario.measurement, d.noise_seed, np.empty((k.n + 1, 4))) for d in draws])
    X0, C = k._starts(draws, noise[:, 0])
    finals = {}
    for lanes in (1, 2, 4):
        fold = NativeFold(k.step, lanes=lanes)
        finals[lanes] = fold(X0, noise, k._tab, C)
        assert fold.lanes == min(lanes, fold.max_lanes)
    assert np.all(np.isfinite(finals[1]))
    assert finals[2].tobytes() == finals[1].tobytes() and finals[4].tobytes() == finals[1].tobytes()


@pytest.mark.parametrize("module", ["spec", "sampling", "kernel", "engine", "replay", "native"])
def test_campaign_examples_run(module: str) -> None:
    import doctest
    import importlib

    res = doctest.testmod(importlib.import_module(f"sfjm_sym.campaign.{module}"))
    assert res.attempted > 0 and res.failed == 0


@pytest.mark.parametrize("module", ["distributed", "pyarrow"])
def test_missing_campaign_extra_is_named(module: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from sfjm_sym.api import run_campaign
    from sfjm_sym.core.extras import MissingExtraError

    monkeypatch.setitem(sys.modules, module, None)  # import raises ModuleNotFoundError(name=module)
    monkeypatch.setitem(sys.modules, f"{module}.parquet", None)
    with pytest.raises(MissingExtraError, match=r"pip install 'sfjm-sym\[campaign\]'"):
        run_campaign(small_spec(runs=8, schemes=["lqr"]), out=tmp_path / "o", workers=1, progress=False)
