"""`sfjm tune-surface` / :func:`sfjm_sym.analysis.surface_search.search_surface`: the zero-dynamics search of
docs/tuning.md."""

import json
import subprocess
import sys

import numpy as np
import pytest

from sfjm_sym.analysis.surface_search import search_surface, with_surface, write_tuning_file
from sfjm_sym.control.sliding_mode import zero_dynamics_check, zero_dynamics_gains
from sfjm_sym.control.tuning import load_tuning, tuning_for
from sfjm_sym.core.errors import ParameterError
from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import load_scenario
from sfjm_sym.simulation.schemes import run_scheme
from sfjm_sym.simulation.simulate import metrics

P = preset("printed")


def _rms(scen, scheme, tuning=None):
    kw = {} if tuning is None else {"tuning": tuning}
    m = metrics(run_scheme(load_scenario(scen), scheme, P, **kw))
    return np.array([m["theta_m_rms"], m["theta_l_rms"]])


@pytest.mark.slow
def test_search_improves_on_its_start_and_its_tuning_file_reproduces_the_ratio(tmp_path):
    """From (s + 5)³ on printed (LQR-I keeps one angle on each Case 1 scenario, ratio 1.036) a 10-run search
    improves the worst ratio; the written tuning file, re-simulated independently, gives the same ratio."""
    from dataclasses import replace

    base = replace(tuning_for(P), controller=replace(tuning_for(P).controller, k_a=3.0))  # not the preset's
    res = search_surface(P, start=5.0, max_evals=10, base=base)
    assert res.evaluations == 10 and len(res.history) >= 2
    assert res.worst_ratio < res.start_ratio and res.start_ratio == pytest.approx(1.036, abs=2e-3)
    assert zero_dynamics_check(P, zero_dynamics_gains(P, res.coefficients))["max_real"] < 0
    f = write_tuning_file(tmp_path / "t.toml", res, P, base)
    tn = load_tuning(f, tuning_for(P), params=P)  # the whole searched tuning comes back, k_a = 3 included
    assert tn == with_surface(base, res.coefficients) and tn.controller.k_a == 3.0
    worst = 0.0
    for scen in ("case1-printed", "case1-corrected"):
        best = np.minimum(_rms(scen, "lqr"), _rms(scen, "smc"))
        own = _rms(scen, "implementable", tn)
        np.testing.assert_allclose(own, res.rms[scen], rtol=1e-12)
        worst = max(worst, float(np.max(own / best)))
    assert worst == pytest.approx(res.worst_ratio, rel=1e-12)


def test_budget_start_and_robustness_with_a_fake_objective(monkeypatch):
    """The budget counts distinct simulated cubics exactly; the start is simulated once; a non-robust cubic is
    never simulated; diverged candidates (inf) are skipped, and if every one diverges the search says so."""
    import math

    import sfjm_sym.analysis.surface_search as ss
    from sfjm_sym.core.errors import SfjmError

    calls = []
    monkeypatch.setattr(ss, "_references", lambda params, names, limits: {n: [1.0, 1.0] for n in names})

    def fake(params, c, reference, base=None):
        assert ss._robust(params, c), c
        calls.append(tuple(c))
        a2, a1, a0 = np.log(c)
        return (a2 - 3.0) ** 2 + (a1 - 5.0) ** 2 + (a0 - 6.0) ** 2 + (math.inf if a2 > 3.5 else 0.0), {}

    monkeypatch.setattr(ss, "evaluate_surface", fake)
    res = search_surface(P, start=6.0, max_evals=15)
    assert len(calls) == len(set(calls)) == 15 == res.evaluations
    assert calls[0] == (18.0, 108.0, 216.0) and calls.count((18.0, 108.0, 216.0)) == 1  # start once, exactly
    assert math.isfinite(res.worst_ratio) and res.worst_ratio < res.start_ratio
    monkeypatch.setattr(ss, "evaluate_surface", lambda params, c, reference, base=None: (math.inf, {}))
    with pytest.raises(SfjmError, match="every candidate surface diverged"):
        search_surface(P, start=6.0, max_evals=3)


def test_search_rejects_bad_input():
    with pytest.raises(ParameterError, match=r"start .* is not robust for this plant"):
        search_surface(P, start=(1.0, 1.0, 10.0))
    with pytest.raises(ParameterError, match=r"limits\['case2-consistent'\]=\(0.06,\) must be"):
        search_surface(P, limits={"case2-consistent": (0.06,)})
    with pytest.raises(ParameterError, match="max_evals=0 must be an integer >= 1"):
        search_surface(P, max_evals=0)
    with pytest.raises(ParameterError, match=r"limits\['case1-printed'\]=\(inf, 1.0\) must be"):
        search_surface(P, limits={"case1-printed": (float("inf"), 1.0)})
    with pytest.raises(ParameterError, match=r"\['case1-corrected'\] given both"):
        search_surface(P, ["case1-corrected"], limits={"case1-corrected": (0.2, 0.1)})
    from sfjm_sym.scenarios.scenario import ScenarioError

    with pytest.raises(ScenarioError, match="unknown scenario 'nosuch'"):
        search_surface(P, ["case1-corrected"], limits={"nosuch": (1.0, 2.0)})


def test_cli_start_and_limit_errors_are_one_line():
    for args, needle in (
        (["--start", "1,2"], "give omega (one number) or a2,a1,a0"),
        (["--start", "x"], "give omega (e.g. 12)"),
        (["--limit", "case2-consistent=0.06"], "SCENARIO=THETA_M_CAP,THETA_L_CAP"),
        (["--limit", "x=1,2"], "unknown scenario 'x'"),
        (["-o", "/nonexistent/dir/t.toml"], "does not exist"),
    ):
        r = subprocess.run(
            [sys.executable, "-m", "sfjm_sym", "tune-surface", *args, "--evals", "1"], capture_output=True, text=True
        )
        assert r.returncode == 2 and needle in r.stderr and "Traceback" not in r.stderr, r.stderr


@pytest.mark.slow
def test_cli_json_with_a_cap():
    """--limit holds a scenario to absolute caps: its reference is the cap, and it is part of the ratio."""
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "sfjm_sym",
            "tune-surface",
            "--params",
            "printed",
            "--evals",
            "1",
            "--scenario",
            "case1-corrected",
            "--limit",
            "case2-consistent=2.0,1.5",
            "--json",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["reference"]["case2-consistent"] == [2.0, 1.5] and d["evaluations"] == 1
    own = d["rms"]
    ratio = max(
        own["case2-consistent"][0] / 2.0,
        own["case2-consistent"][1] / 1.5,
        *(own["case1-corrected"][i] / d["reference"]["case1-corrected"][i] for i in range(2)),
    )
    assert d["worst_ratio"] == pytest.approx(ratio, rel=1e-12)
