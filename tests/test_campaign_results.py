"""Statistics, figures and report of a finished campaign (sfjm_sym.campaign.results/stats/plots), on synthetic
per-run tables with known properties, against independent references: scipy's Wilson interval and Spearman
correlation, closed forms, the analytic first-order Sobol' indices of a linear model, hand-sorted runs."""

from __future__ import annotations

import doctest
import importlib
import json
import math
import sys

import numpy as np
import pytest
from ci_policy import require_module
from scipy.stats import binomtest, norm, spearmanr

from sfjm_sym.campaign import results
from sfjm_sym.campaign.plots import metric_label
from sfjm_sym.campaign.results import (
    ResultsError,
    pass_by_bin,
    pass_by_fault,
    sensitivity,
    sobol_indices,
    status_counts,
    summarize,
    wilson_interval,
    worst_runs,
    write_results,
)
from sfjm_sym.core.extras import MissingExtraError

pa = require_module("pyarrow", "the per-run table is a pyarrow.Table (extra 'campaign')")

FAULTS = ("none", "actuator-bias", "sensor-stuck", "sensor-drift")


def scipy_wilson(k, n, conf=0.95):
    ci = binomtest(k, n).proportion_ci(confidence_level=conf, method="wilson")
    return float(ci.low), float(ci.high)


def table(n=400, seed=0, schemes=("implementable", "lqr")):
    """Synthetic campaign: theta_l_rms = 0.02 exp(2 a41_rel) + noise (monotone in q.a41_rel), q.k_rel
    independent, q.fault.onset defined only for faulty runs, q.const constant; the lqr scheme loses every
    run with a41_rel > 0.9 and every sensor-stuck run fails the tracking criterion."""
    rng = np.random.default_rng(seed)
    a41 = rng.uniform(-1.0, 1.0, n)
    krel = rng.uniform(-1.0, 1.0, n)
    fault = np.array(FAULTS)[rng.integers(0, len(FAULTS), n)]
    onset = np.where(fault == "none", np.nan, rng.uniform(2.0, 15.0, n))
    cols = {k: [] for k in ("run", "scheme", "status", "passed", "reason", "fault", "c.tracking", "c.not_lost")}
    cols |= {"m.theta_l_rms": [], "m.u_tv": [], "m.theta_l_rms_after_fault": []}
    cols |= {"q.a41_rel": [], "q.k_rel": [], "q.fault.onset": [], "q.const": []}
    for j, s in enumerate(schemes):
        y = 0.02 * np.exp(2.0 * a41) * (1 + j) + 1e-4 * rng.standard_normal(n)
        lost = (a41 > 0.9) if s == "lqr" else np.zeros(n, bool)
        tracking = (y <= 0.1) & ~lost & ((fault != "sensor-stuck") | (s != "lqr"))
        for i in range(n):
            cols["run"].append(i)
            cols["scheme"].append(s)
            cols["status"].append("lost" if lost[i] else "ok")
            cols["c.tracking"].append(bool(tracking[i]))
            cols["c.not_lost"].append(not lost[i])
            cols["passed"].append(bool(tracking[i] and not lost[i]))
            cols["reason"].append("" if tracking[i] and not lost[i] else ("lost" if lost[i] else "tracking"))
            cols["fault"].append(str(fault[i]))
            cols["m.theta_l_rms"].append(math.nan if lost[i] else float(y[i]))
            cols["m.u_tv"].append(math.nan if lost[i] else float(5 + krel[i]))
            cols["m.theta_l_rms_after_fault"].append(math.nan if lost[i] or fault[i] == "none" else float(y[i]))
            cols["q.a41_rel"].append(float(a41[i]))
            cols["q.k_rel"].append(float(krel[i]))
            cols["q.fault.onset"].append(float(onset[i]))
            cols["q.const"].append(0.2)
    return pa.table(cols)


def one_scheme(passed, fault="none", **cols):
    """A table of one scheme "a" whose runs all finished: ``passed`` per run and extra columns."""
    n = len(passed)
    base = {"run": np.arange(n), "scheme": ["a"] * n, "status": ["ok"] * n, "passed": passed, "fault": [fault] * n}
    return pa.table(base | cols)


CRITERIA = {"tracking": "theta_l_rms <= 0.1 rad", "not_lost": "|theta| <= 2 pi rad"}


# --- Wilson interval --------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 2, 7, 20, 200, 10_000])
@pytest.mark.parametrize("conf", [0.8, 0.95, 0.99])
def test_wilson_equals_scipy(n, conf):
    for k in sorted({0, 1, n // 3, n // 2, n - 1, n} & set(range(n + 1))):
        assert wilson_interval(k, n, conf) == pytest.approx(scipy_wilson(k, n, conf), abs=1e-12), (k, n)


def test_wilson_hand_computed():
    # 5/10 at 95 %: p = 1/2, z² = 3.8415, centre 1/2, half = z √(1/40 + z²/400) / (1 + z²/10) = 0.26340
    assert wilson_interval(5, 10) == pytest.approx((0.2366, 0.7634), abs=5e-5)
    # closed forms at the edges: 0/n -> [0, z²/(n + z²)], n/n -> [n/(n + z²), 1]
    z2 = norm.ppf(0.975) ** 2
    assert wilson_interval(0, 10) == (0.0, pytest.approx(z2 / (10 + z2), abs=1e-15))
    assert wilson_interval(10, 10) == (pytest.approx(10 / (10 + z2), abs=1e-15), 1.0)


@pytest.mark.parametrize(
    "args,match",
    [
        ((0, 0), "n >= 1"),
        ((3, 2), "successes must be <= n"),
        ((-1, 5), "successes must be >= 0"),
        ((1.0, 5), "successes must be an integer"),
        ((True, 5), "successes must be an integer"),
        ((1, 5, 1.0), r"confidence must be a number in \(0, 1\)"),
        ((1, 5, 0.0), r"confidence must be a number in \(0, 1\)"),
    ],
)
def test_wilson_bad_input_is_one_clear_error(args, match):
    with pytest.raises(ResultsError, match=match):
        wilson_interval(*args)


# --- pass probabilities -----------------------------------------------------------------------------------


def test_pass_probability_counts_and_intervals_equal_scipy():
    t = table()
    passed = np.array(t.column("passed").to_pylist())
    scheme = np.array(t.column("scheme").to_pylist())
    fault = np.array(t.column("fault").to_pylist())
    s = summarize(t, spec_name="syn", main_metric="theta_l_rms", criteria=CRITERIA, schemes=["implementable", "lqr"])
    for name in ("implementable", "lqr"):
        d = s["schemes"][name]
        k, n = int(passed[scheme == name].sum()), int((scheme == name).sum())
        assert (d["n"], d["passed"]) == (n, k) and d["pass_probability"] == k / n
        assert d["wilson"] == pytest.approx(scipy_wilson(k, n), abs=1e-12)
        for kind in FAULTS:
            m = (scheme == name) & (fault == kind)
            kk, nn = int(passed[m].sum()), int(m.sum())
            assert d["by_fault"][kind]["n"] == nn and d["by_fault"][kind]["passed"] == kk
            assert d["by_fault"][kind]["wilson"] == pytest.approx(scipy_wilson(kk, nn), abs=1e-12)
    # lqr: every sensor-stuck run fails, so that kind lies wholly below the overall pass probability
    lqr = s["schemes"]["lqr"]
    assert lqr["by_fault"]["sensor-stuck"]["passed"] == 0
    assert lqr["breaking_faults"][0] == "sensor-stuck"
    assert s["schemes"]["implementable"]["breaking_faults"] == []
    lost = int(np.sum(np.array(t.column("status").to_pylist())[scheme == "lqr"] == "lost"))
    assert lqr["status"] == {"ok": 400 - lost, "lost": lost, "error": 0} == status_counts(t, "lqr")
    assert lqr["criteria_failed"]["not_lost"] == lost


def test_exact_probability_on_a_known_count():
    n = 200
    passed = [i < 170 for i in range(n)]
    t = one_scheme(passed, fault="x")
    p = pass_by_fault(t, "a")["x"]
    assert (p.n, p.passed, p.probability) == (200, 170, 0.85)
    assert p.interval == pytest.approx(scipy_wilson(170, 200), abs=1e-12)


def test_pass_by_bin_finds_the_breaking_range():
    n = 400
    q = np.random.default_rng(3).uniform(0.0, 1.0, n)
    passed = q < np.median(q)  # fails exactly on the upper half of the runs
    t = one_scheme(passed, **{"q.x": q})
    bins = pass_by_bin(t, "a", "q.x", bins=4)
    edges = np.quantile(q, [0, 0.25, 0.5, 0.75, 1.0])
    assert [b["low"] for b in bins] == pytest.approx(edges[:-1]) and bins[-1]["high"] == pytest.approx(q.max())
    assert [b["pass"].n for b in bins] == [100, 100, 100, 100]
    assert [b["pass"].passed for b in bins] == [100, 100, 0, 0]
    with pytest.raises(ResultsError, match=r"no quantity 'q.nope'.*quantities: x"):
        pass_by_bin(t, "a", "q.nope")


# --- worst runs -------------------------------------------------------------------------------------------


def test_worst_runs_order_ties_lost_and_nan():
    rows = [  # run, status, metric
        (0, "ok", 0.3),
        (1, "ok", 0.5),
        (2, "lost", math.nan),
        (3, "ok", 0.5),  # tie with run 1: run index decides
        (4, "error", math.nan),
        (5, "ok", math.nan),  # finished, metric not applicable: last
        (6, "lost", 2.0),  # lost with a value: still among the failed runs, ordered by it
        (7, "ok", 0.1),
        (8, "ok", 0.5),
    ]
    t = pa.table(
        {
            "run": [r[0] for r in rows],
            "scheme": ["a"] * len(rows),
            "status": [r[1] for r in rows],
            "passed": [False] * len(rows),
            "fault": ["none"] * len(rows),
            "m.theta_l_rms": [r[2] for r in rows],
        }
    )
    assert worst_runs(t, "a", "theta_l_rms", 100) == [6, 2, 4, 1, 3, 8, 0, 7, 5]
    assert worst_runs(t, "a", "m.theta_l_rms", 4) == [6, 2, 4, 1]
    assert worst_runs(t, "a", "theta_l_rms", 0) == []


def test_worst_runs_match_a_sort_by_hand():
    t = table(n=120)
    d = t.to_pylist()
    ref = sorted(
        (r for r in d if r["scheme"] == "lqr"),
        key=lambda r: (
            r["status"] == "ok",
            math.isnan(r["m.u_tv"]),
            -(0 if math.isnan(r["m.u_tv"]) else r["m.u_tv"]),
            r["run"],
        ),
    )
    assert worst_runs(t, "lqr", "u_tv", 10) == [r["run"] for r in ref[:10]]


@pytest.mark.parametrize(
    "scheme,metric,k,match",
    [
        ("nope", "u_tv", 3, "no run of scheme 'nope' in the table; schemes: implementable, lqr"),
        ("lqr", "nope", 3, "no metric 'nope' in the table; metrics: theta_l_rms, u_tv, theta_l_rms_after_fault"),
        ("lqr", "u_tv", -1, "k must be an integer >= 0"),
        ("lqr", "u_tv", 2.0, "k must be an integer >= 0"),
    ],
)
def test_worst_runs_bad_input(scheme, metric, k, match):
    with pytest.raises(ResultsError, match=match):
        worst_runs(table(n=20), scheme, metric, k)


# --- sensitivities ----------------------------------------------------------------------------------------


def test_spearman_sees_the_monotone_quantity_and_not_the_independent_one():
    t = table()
    notes: list[str] = []
    rho = sensitivity(t, "implementable", "theta_l_rms", notes=notes)
    assert rho["a41_rel"] > 0.99
    assert abs(rho["k_rel"]) < 0.15
    assert "const" not in rho and any(n.startswith("q.const: skipped, constant (0.2)") for n in notes)
    # an independent reference: scipy on the hand-filtered pairs (q.fault.onset is NaN on fault-free runs)
    d = [r for r in t.to_pylist() if r["scheme"] == "implementable" and not math.isnan(r["q.fault.onset"])]
    ref = spearmanr([r["q.fault.onset"] for r in d], [r["m.theta_l_rms"] for r in d]).statistic
    assert rho["fault.onset"] == pytest.approx(ref, abs=1e-14)


def test_spearman_ranks_lost_runs_as_worst():
    t = table()
    rho = sensitivity(t, "lqr", "theta_l_rms")
    d = [r for r in t.to_pylist() if r["scheme"] == "lqr"]
    y = [1e9 if r["status"] != "ok" else r["m.theta_l_rms"] for r in d]
    ref = spearmanr([r["q.a41_rel"] for r in d], y).statistic
    assert any(r["status"] == "lost" for r in d)
    assert rho["a41_rel"] == pytest.approx(ref, abs=1e-14)
    # leaving the lost runs out instead would be a different (wrong) number
    ok = [r for r in d if r["status"] == "ok"]
    assert ref != pytest.approx(spearmanr([r["q.a41_rel"] for r in ok], [r["m.theta_l_rms"] for r in ok]).statistic)


def test_all_nan_quantity_is_skipped_with_a_note():
    n = 10
    t = one_scheme(
        np.ones(n, bool),
        **{
            "m.u_tv": np.arange(n, dtype=float),
            "q.gone": pa.array([None] * n, type=pa.float64()),  # null in Parquet
            "q.nan": np.full(n, np.nan),
            "q.x": np.arange(n, dtype=float) ** 3,
        },
    )
    notes: list[str] = []
    assert sensitivity(t, "a", "u_tv", notes=notes) == {"x": pytest.approx(1.0)}
    assert notes == ["q.gone: skipped, no value in any run (all NaN)", "q.nan: skipped, no value in any run (all NaN)"]


def test_rbd_fast_s1_matches_the_analytic_sobol_indices():
    require_module("SALib", "Sobol' indices (extra 'sensitivity')")
    n = 4000
    rng = np.random.default_rng(7)
    x1, x2 = rng.uniform(size=n), rng.uniform(size=n)
    # Y = 2 x1 + x2, x uniform and independent: Var = 4/12 + 1/12, S1 = 4/5 and 1/5
    t = one_scheme(np.ones(n, bool), **{"m.u_tv": 2 * x1 + x2, "q.x1": x1, "q.x2": x2})
    s = sobol_indices(t, "a", "u_tv")
    assert s["x1"] == pytest.approx(0.8, abs=0.04)
    assert s["x2"] == pytest.approx(0.2, abs=0.04)


def test_sobol_without_salib_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "SALib", None)
    monkeypatch.setitem(sys.modules, "SALib.analyze", None)
    with pytest.raises(MissingExtraError, match=r"SALib is not installed .*pip install 'sfjm-sym\[sensitivity\]'"):
        sobol_indices(table(n=60), "lqr", "u_tv")


# --- table checks -----------------------------------------------------------------------------------------


def _minimal(**over):
    cols = {"run": [0, 1], "scheme": ["a", "a"], "status": ["ok", "ok"], "passed": [True, False], "fault": ["x", "x"]}
    cols.update(over)
    return pa.table(cols)


@pytest.mark.parametrize(
    "tbl,match",
    [
        (lambda: pa.table({"run": [0], "scheme": ["a"]}), "the per-run table has no column 'status'"),
        (lambda: _minimal(status=["ok", "crashed"]), "column 'status' has 'crashed'; valid: ok, lost, error"),
        (lambda: _minimal(run=[1, 1]), "1 duplicate \\(run, scheme\\) row"),
        (
            lambda: _minimal(status=["ok", "lost"], passed=[True, True]),
            "row 1 \\(run 1, scheme 'a'\\) has status 'lost' and passed true; a lost or error run cannot pass",
        ),
        (lambda: _minimal(passed=[True, None]), "column 'passed' must hold booleans without nulls, got None in row 1"),
        (lambda: _minimal(run=[0.0, 1.0]), "column 'run' must hold integers"),
        (lambda: _minimal(**{"m.u_tv": ["a", "b"]}), "column 'm.u_tv' must hold numbers"),
        (lambda: [1, 2], "must be a pyarrow.Table or a mapping of columns, got list"),
    ],
)
def test_malformed_tables_are_one_clear_error(tbl, match):
    with pytest.raises(ResultsError, match=match):
        status_counts(tbl(), "a")


def test_summary_checks_its_arguments():
    t = table(n=20)
    with pytest.raises(
        ResultsError, match=r"criterion 'smooth' has no column 'c.smooth'; criterion columns: c.tracking, c.not_lost"
    ):
        summarize(t, spec_name="s", main_metric="u_tv", criteria={"smooth": "u_tv <= 5"}, schemes=["lqr"])
    with pytest.raises(ResultsError, match="schemes must be a non-empty list"):
        summarize(t, spec_name="s", main_metric="u_tv", criteria={}, schemes="lqr")
    with pytest.raises(ResultsError, match=r"no metric 'm.speed'"):
        summarize(t, spec_name="s", main_metric="m.speed", criteria={}, schemes=["lqr"])


# --- files ------------------------------------------------------------------------------------------------


def _no_nan(text):
    def refuse(const):
        raise AssertionError(f"{const} in the JSON")

    return json.loads(text, parse_constant=refuse)


def test_write_results_files(tmp_path):
    t = table(n=300)
    s = write_results(
        tmp_path,
        t,
        spec_name="syn-campaign",
        main_metric="theta_l_rms",
        criteria=CRITERIA,
        schemes=["implementable", "lqr"],
        sobol=True,
    )
    loaded = _no_nan((tmp_path / "summary.json").read_text())
    assert loaded == s == _no_nan(json.dumps(s, allow_nan=False))
    assert set(s) >= {"campaign", "runs", "criteria", "fault_kinds", "quantities", "schemes", "figures"}
    d = s["schemes"]["lqr"]
    assert set(d) >= {
        "n",
        "passed",
        "pass_probability",
        "wilson",
        "status",
        "by_fault",
        "worst_runs",
        "sensitivity",
        "sobol",
        "breaking_faults",
        "by_bin",
    }
    # the lost runs come first among the worst runs, their metric is null (NaN in the table)
    assert d["worst_runs"][0]["status"] == "lost" and d["worst_runs"][0]["value"] is None
    assert d["most_sensitive"] == "a41_rel" and d["by_bin"]["quantity"] == "a41_rel"
    # the same bins for both schemes (quantiles over the runs), and lqr, lost above a41_rel = 0.9, fails the top one
    bins = {name: [(b["low"], b["high"]) for b in s["schemes"][name]["by_bin"]["bins"]] for name in s["schemes"]}
    assert bins["lqr"] == bins["implementable"] and len(bins["lqr"]) == 4
    assert d["by_bin"]["bins"][-1]["passed"] == 0 and d["by_bin"]["bins"][0]["passed"] > 0
    assert d["sobol"]["failed_runs_left_out"] == d["status"]["lost"] > 0
    assert s["schemes"]["implementable"]["sobol"]["S1"]["a41_rel"]["S1"] > 0.8
    # figures: written, PNG, linked from the report
    names = sorted(p.name for p in (tmp_path / "figures").iterdir())
    assert names == sorted(
        [f"{k}_{m}.png" for k in ("ecdf", "hist") for m in ("theta_l_rms", "u_tv", "theta_l_rms_after_fault")]
        + ["pass_probability.png", "pass_by_a41_rel.png"]
    )
    for f in s["figures"]:
        data = (tmp_path / f).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    md = (tmp_path / "report.md").read_text()
    for f in s["figures"]:
        assert f"]({f})" in md
    # the pass-probability table with its intervals, independently formatted from scipy's interval
    for name in ("implementable", "lqr"):
        dd = s["schemes"][name]
        lo, hi = scipy_wilson(dd["passed"], dd["n"])
        st = dd["status"]
        row = (
            f"| {name} | {dd['n']} | {dd['passed']} | {dd['passed'] / dd['n']:.2f} [{lo:.2f}, {hi:.2f}] | "
            f"{st['ok']} | {st['lost']} | {st['error']} |"
        )
        assert row in md
    assert "# Robustness campaign `syn-campaign`" in md and "| tracking | theta_l_rms <= 0.1 rad |" in md
    assert "| not_lost | \\|theta\\| <= 2 pi rad |" in md  # a rule's | does not split the table cell
    assert "sensor-stuck 0.00 [" in md  # lqr's breaking fault kind, with its interval
    assert "RBD-FAST" in md and "nan" not in md.lower()


def test_metric_labels_carry_units():
    assert metric_label("theta_l_rms") == "θ_l RMS error [rad]"
    assert metric_label("m.theta_l_rms_after_fault") == "θ_l RMS error after the fault onset [rad]"
    assert metric_label("u_max_abs") == "max |u| [V]"
    assert metric_label("u_rms") == "u RMS [V]"
    assert metric_label("u_tv") == "u total variation per second [V/s]"
    assert metric_label("w_l_max") == "max |w_l error| [rad/s]"


@pytest.mark.parametrize("mod", ["stats", "plots", "results"])
def test_docstring_examples_run(mod):
    m = importlib.import_module(f"sfjm_sym.campaign.{mod}")
    res = doctest.testmod(m, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 0 and res.failed == 0


def test_results_module_exports_are_documented():
    for name in results.__all__:
        assert getattr(results, name).__doc__, name


def test_report_says_when_the_largest_correlation_is_not_significant():
    rng = np.random.default_rng(11)
    n = 60
    y, q = rng.uniform(size=n), rng.uniform(size=n)
    t = one_scheme(y < 0.5, **{"m.u_tv": y, "q.x": q})
    s = summarize(t, spec_name="noise", main_metric="u_tv", criteria={}, schemes=["a"])
    p = spearmanr(q, y).pvalue
    assert s["schemes"]["a"]["sensitivity"]["spearman"]["x"]["pvalue"] == pytest.approx(p, rel=1e-12)
    md = results.render_report(s)
    assert p >= 0.05 and "u_tv is most sensitive to x (Spearman ρ = " in md and "not significant at 5 %" in md


def test_a_scheme_that_never_finishes(tmp_path):
    n = 30
    rng = np.random.default_rng(5)
    q = rng.uniform(size=n)
    cols = {
        "run": np.r_[np.arange(n), np.arange(n)],
        "scheme": ["good"] * n + ["bad"] * n,
        "status": ["ok"] * n + ["lost"] * (n - 1) + ["error"],
        "passed": np.r_[np.ones(n, bool), np.zeros(n, bool)],
        "reason": [""] * n + ["theta_l left the workspace"] * (n - 1) + ["integration failed"],
        "fault": ["none"] * (2 * n),
        "m.theta_l_rms": np.r_[q, np.full(n, np.nan)],
        "q.x": np.r_[q, q],
    }
    s = write_results(
        tmp_path, pa.table(cols), spec_name="edge", main_metric="theta_l_rms", criteria={}, schemes=["good", "bad"]
    )
    bad = _no_nan((tmp_path / "summary.json").read_text())["schemes"]["bad"]
    assert bad["status"] == {"ok": 0, "lost": n - 1, "error": 1}
    assert bad["pass_probability"] == 0.0 and bad["wilson"] == pytest.approx(scipy_wilson(0, n), abs=1e-12)
    assert bad["sensitivity"]["spearman"] == {} and bad["most_sensitive"] is None
    assert bad["metrics"]["theta_l_rms"] == {
        "finite": 0,
        "failed": n,
        "median": None,
        "p90": None,
        "p99": None,
        "max": None,
    }
    assert [w["run"] for w in bad["worst_runs"]] == [0, 1, 2, 3, 4]  # all failed, no value: by run index
    assert s["schemes"]["good"]["most_sensitive"] == "x"
    md = (tmp_path / "report.md").read_text()
    assert "| bad | 30 | 0 | 0.00 [0.00, 0.11] | 0 | 29 | 1 |" in md and "nan" not in md.lower()
    assert all((tmp_path / f).stat().st_size > 0 for f in s["figures"])
