"""Scenarios as data (sfjm_sym.scenarios.scenario): built-ins vs the paper, E17/E18, loading and errors."""

from __future__ import annotations

import math
from pathlib import Path

import casadi as cs
import numpy as np
import pytest

from sfjm_sym.model.params import preset
from sfjm_sym.model.plant import EXO_NAMES, default_model
from sfjm_sym.scenarios.scenario import (
    REFERENCE_NAMES,
    ExplicitReferences,
    InverseDynamicsReferences,
    Scenario,
    ScenarioError,
    builtin_names,
    list_scenarios,
    load_scenario,
    scenario_from_dict,
)
from sfjm_sym.scenarios.signals import Constant, Segment, Signal, Sin

BUILTINS = ("case1-printed", "case1-corrected", "case2-printed", "case2-consistent")
PI = math.pi


# ---------------------------------------------------------------------------- the paper, written out
def pw(t: float, pieces) -> float:
    """Piecewise by [t0, t1) pieces (the last closed at 20), 0 elsewhere."""
    for t0, t1, f in pieces:
        if t0 <= t < t1 or (t1 == 20.0 and t == 20.0):
            return f(t)
    return 0.0


PAPER_CASE2 = {
    "u_f": [
        (0, 2, lambda t: 0.0),
        (2, 3, lambda t: 0.6 * math.sin(PI * t)),
        (3, 14, lambda t: 0.0),
        (14, 20, lambda t: 0.6 * math.sin(PI * t)),
    ],
    "u_s": [(0, 4, lambda t: 0.0), (4, 10, lambda t: 2 * math.cos(3 * t)), (10, 20, lambda t: 1.0)],
    "d_m": [
        (0, 8, lambda t: 2 * math.sin(3 * t) + math.exp(0.1 * t)),
        (8, 10, lambda t: math.exp(0.1 * t)),
        (10, 20, lambda t: 2.0),
    ],
    "d_l": [
        (0, 8, lambda t: 5 * math.sin(2 * t)),
        (8, 13, lambda t: 0.6 * math.sin(t)),
        (13, 15, lambda t: 0.002 * t),
        (15, 20, lambda t: 0.0),
    ],
    "d_s": [(0, 9, lambda t: 3 * math.sin(PI * t)), (9, 14, lambda t: t), (14, 20, lambda t: 1.0)],
    "dk": [(0, 20, lambda t: 0.25 * math.exp(-t))],
    "dJ_m": [],
    "dJ_l": [],
}
PAPER_CASE2_REFS = {
    "theta_mr": [(0, 6, lambda t: 0.5 * math.sin(t)), (6, 13, lambda t: 0.5), (13, 20, lambda t: 0.5 * math.cos(t))],
    "theta_lr": [(0, 8, lambda t: 0.6 * math.sin(t)), (8, 20, lambda t: 0.8)],
    "w_mr": [(0, 6, lambda t: 0.5 * math.cos(t)), (6, 13, lambda t: 0.0), (13, 20, lambda t: -0.5 * math.sin(t))],
    "w_lr": [(0, 8, lambda t: 0.6 * math.cos(t)), (8, 20, lambda t: 0.0)],
}
PAPER_CASE1_REFS = {
    "theta_mr": [(0, 20, lambda t: 0.5 * math.sin(0.5 * PI * t))],
    "theta_lr": [(0, 8, lambda t: 0.6 * math.sin(0.5 * PI * t)), (8, 20, lambda t: 0.4 * math.sin(0.5 * PI * t))],
    "w_mr": [(0, 20, lambda t: -0.25 * PI * math.sin(0.5 * PI * t))],
    "w_lr": [(0, 8, lambda t: 0.3 * PI * math.cos(0.5 * PI * t)), (8, 20, lambda t: 0.2 * PI * math.cos(0.5 * PI * t))],
}
TIMES = np.unique(np.concatenate([np.linspace(0.0, 20.0, 401), np.arange(0, 21), [0.123, 7.999, 12.5, 19.99]]))


@pytest.fixture(scope="module")
def sc():
    return {n: load_scenario(n) for n in BUILTINS}


# ---------------------------------------------------------------------------- built-ins
def test_builtins_listed_and_named_after_their_files(sc):
    assert set(BUILTINS) <= set(builtin_names())
    infos = {i.name: i for i in list_scenarios()}
    for n in BUILTINS:
        assert sc[n].name == n
        assert Path(infos[n].path).name == f"{n}.toml"
        assert infos[n].summary and infos[n].summary == sc[n].summary
        assert sc[n].t_end == 20.0
        # loading the file by path gives the same scenario
        assert load_scenario(Path(infos[n].path)) == sc[n]


def test_descriptions_cite_their_errata(sc):
    assert "E18" in sc["case1-printed"].description
    assert "E18" in sc["case1-corrected"].description
    for e in ("E5", "E17", "E18", "E19"):
        assert e in sc["case2-printed"].description
        assert e in sc["case2-consistent"].description


def test_case2_printed_matches_the_paper_formulas(sc):
    s = sc["case2-printed"]
    assert s.x0 == (0.0, 0.01, 0.01, 0.01)
    w = s.exo_values(TIMES)
    assert w.shape == (TIMES.size, 8)
    for j, name in enumerate(EXO_NAMES):
        want = [pw(t, PAPER_CASE2[name]) for t in TIMES]
        np.testing.assert_allclose(w[:, j], want, atol=1e-14, err_msg=name)
    r = s.reference_values(TIMES)[0]
    for j, name in enumerate(REFERENCE_NAMES):
        want = [pw(t, PAPER_CASE2_REFS[name]) for t in TIMES]
        np.testing.assert_allclose(r[:, j], want, atol=1e-14, err_msg=name)
    # spot values written out by hand
    at = s.exo_values([2.5, 5.0, 9.5, 13.5])
    assert at[0, 0] == pytest.approx(0.6)  # u_f(2.5) = 0.6 sin(2.5 pi)
    assert at[1, 3] == pytest.approx(2 * math.cos(15.0))  # u_s(5)
    assert at[2, 1] == pytest.approx(math.exp(0.95))  # d_m(9.5)
    assert at[3, 2] == pytest.approx(0.027)  # d_l(13.5) = 0.002 * 13.5
    assert at[2, 4] == pytest.approx(9.5)  # d_s(9.5) = t
    # E5: dk(0) = 0.25 is +139 % of k = 0.18
    assert s.exo_values([0.0])[0, 5] / preset("printed").k == pytest.approx(1.3889, abs=1e-4)


def test_case1_references_match_the_paper(sc):
    for n in ("case1-printed", "case1-corrected"):
        s = sc[n]
        assert all(sig.is_zero for sig in s.exo_signals().values())
        r = s.reference_values(TIMES)[0]
        for j, name in enumerate(REFERENCE_NAMES):
            if n == "case1-corrected" and name == "w_mr":
                want = [0.25 * PI * math.cos(0.5 * PI * t) for t in TIMES]
            else:
                want = [pw(t, PAPER_CASE1_REFS[name]) for t in TIMES]
            np.testing.assert_allclose(r[:, j], want, atol=1e-14, err_msg=f"{n} {name}")


def test_e18_case1_corrected_w_mr_is_the_derivative_and_printed_is_not(sc):
    t = np.linspace(0.05, 19.95, 300)
    h = 1e-6
    for n, consistent in (("case1-corrected", True), ("case1-printed", False)):
        ref = sc[n].references
        fd = (ref.theta_mr.eval(t + h) - ref.theta_mr.eval(t - h)) / (2 * h)
        err = np.max(np.abs(ref.w_mr.eval(t) - fd))
        rule = np.max(np.abs(ref.w_mr.eval(t) - ref.theta_mr.derivative().eval(t)))
        if consistent:
            assert err < 1e-8 and rule < 1e-14
        else:
            assert err > 1.0 and rule > 1.0  # ~ 0.25 pi sqrt(2) = 1.11
    # w_lr = d/dt theta_lr in both (inside the segments)
    ref = sc["case1-printed"].references
    np.testing.assert_allclose(ref.w_lr.eval(t), ref.theta_lr.derivative().eval(t), atol=1e-14)


@pytest.mark.parametrize("pname", ["printed", "classic"])
def test_case2_consistent_satisfies_link_inverse_dynamics(sc, pname):
    s = sc["case2-consistent"]
    p = preset(pname)
    assert s.needs_params
    t = np.unique(np.concatenate([np.linspace(0.0, 20.0, 2001), [8.0, 9.5, 11.0]]))
    r = s.reference_values(t, p)
    th_m, th_l = r[0][:, 0], r[0][:, 1]
    ddth_l = r[2][:, 1]
    # theta_mr = theta_lr + (theta_lr'' + c_g sin theta_lr) / a41
    resid = th_m - (th_l + (ddth_l + p.c_g * np.sin(th_l)) / p.a41)
    assert np.max(np.abs(resid)) < 1e-9
    # the plant's own link equation (eq (2), w = 0) at x = x_r reproduces w_lr' exactly
    f = default_model().rhs_function
    for k in range(0, t.size, 37):
        xdot = np.array(f(t[k], r[0][k], 0.0, np.zeros(8), p.vector()).full()).ravel()
        assert xdot[3] == pytest.approx(r[1][k, 3], abs=1e-9)
    # the link part keeps the printed values away from the blend window [8, 11)
    outside = (t < 8.0) | (t >= 11.0)
    np.testing.assert_allclose(th_l[outside], [pw(x, PAPER_CASE2_REFS["theta_lr"]) for x in t[outside]], atol=1e-14)
    # each returned derivative is the derivative of the previous one (finite differences)
    h = 1e-5
    tin = np.array([1.0, 5.0, 8.5, 9.7, 10.6, 15.0])
    rp, rm = s.reference_values(tin + h, p), s.reference_values(tin - h, p)
    rc = s.reference_values(tin, p)
    for k in range(3):
        fd = (rp[k] - rm[k]) / (2 * h)
        np.testing.assert_allclose(fd, rc[k + 1], rtol=1e-5, atol=1e-4)
    # w_mr = theta_mr', w_lr = theta_lr'
    np.testing.assert_allclose(rc[1][:, 0], rc[0][:, 2], atol=1e-14)
    np.testing.assert_allclose(rc[1][:, 1], rc[0][:, 3], atol=1e-14)


def test_case2_consistent_is_smooth_at_the_old_switch_times(sc):
    p = preset("printed")
    eps = 1e-9
    for name, bound in (("case2-consistent", 1e-6), ("case2-printed", None)):
        s = sc[name]
        jumps = []
        for tb in (6.0, 8.0, 11.0, 13.0):
            left = s.reference_values([tb - eps], p)
            right = s.reference_values([tb], p)
            # theta_mr and w_mr and their first two derivatives: C^2 of theta_mr (and more)
            jumps.append(max(abs(left[k][0, j] - right[k][0, j]) for k in range(3) for j in range(4)))
        if bound is not None:
            assert max(jumps) < bound, jumps
        else:
            assert jumps[0] > 0.3 and jumps[3] > 0.3  # printed theta_mr jumps at 6 and 13 (E19)
    # theta_lr is C^6 at the blend ends
    th_l = sc["case2-consistent"].references.theta_lr
    for k in range(7):
        assert abs(th_l.jumps(k)[8.0]) < 1e-7 and abs(th_l.jumps(k)[11.0]) < 1e-7


def test_references_need_params_only_for_inverse_dynamics(sc):
    t = cs.SX.sym("t")
    with pytest.raises(ScenarioError, match="a41, c_g"):
        sc["case2-consistent"].reference_expr(t)
    r = sc["case2-printed"].reference_expr(t)
    assert len(r) == 4 and all(x.shape == (4, 1) for x in r)
    assert len(sc["case2-printed"].reference_expr(t, order=1)) == 2
    # symbolic p: the Function (t, p) agrees with numeric Params
    fun = sc["case2-consistent"].reference_function()
    assert fun.name_in() == ["t", "p"]
    cl = preset("classic")
    got = [np.array(v.full()).ravel() for v in fun(9.3, cl.vector())]
    want = sc["case2-consistent"].reference_values([9.3], cl)
    for k in range(4):
        np.testing.assert_allclose(got[k], want[k][0], rtol=1e-13, atol=1e-13)


def test_exo_expr_order_and_function(sc):
    s = sc["case2-printed"]
    t = cs.SX.sym("t")
    e = s.exo_expr(t)
    assert e.shape == (8, 1)
    f = s.exo_function()
    for tv in (0.0, 2.5, 9.5, 13.5, 14.2, 20.0):
        np.testing.assert_allclose(np.array(f(tv).full()).ravel(), s.exo_values([tv])[0], atol=1e-14)
    assert s.exo_values([20.0])[0, 0] == pytest.approx(0.6 * math.sin(20 * PI), abs=1e-14)  # last piece held


def test_breakpoints(sc):
    assert sc["case1-printed"].breakpoints() == (8.0,)
    assert sc["case2-printed"].breakpoints() == (2.0, 3.0, 4.0, 6.0, 8.0, 9.0, 10.0, 13.0, 14.0, 15.0)
    bp = sc["case2-consistent"].breakpoints(include_ends=True)
    assert bp[0] == 0.0 and bp[-1] == 20.0 and 11.0 in bp and 6.0 not in bp


def test_dict_round_trip(sc):
    for n in BUILTINS:
        again = scenario_from_dict(sc[n].to_dict(), "<roundtrip>")
        assert again == sc[n]
    assert Scenario.from_dict(sc["case1-printed"].to_dict()) == sc["case1-printed"]
    assert load_scenario(sc["case2-printed"].to_dict()) == sc["case2-printed"]


def test_scenario_from_objects():
    s = Scenario(
        name="step",
        t_end=5,
        x0=[0, 0, 0, 0],
        d_m=Signal((Segment(1.0, 2.0, (Constant(1.0),)),)),
        references=InverseDynamicsReferences(Signal((Segment(0.0, math.inf, (Sin(0.1, 1.0),)),))),
    )
    assert s.breakpoints() == (1.0, 2.0)
    assert s.exo_values([1.5])[0].tolist() == [0.0, 1.0] + [0.0] * 6
    assert isinstance(Scenario(name="x").references, ExplicitReferences)
    with pytest.raises(ScenarioError, match="x0"):
        Scenario(name="x", x0=(0.0, 0.0))
    with pytest.raises(ScenarioError, match="t_end"):
        Scenario(name="x", t_end=-1.0)


# ---------------------------------------------------------------------------- malformed files
GOOD = """
name = "t"
t_end = 10.0
x0 = [0.0, 0.0, 0.0, 0.0]

[[signals.d_m]]
t0 = 0.0
t1 = 1.0
terms = [{ kind = "constant", value = 1.0 }]

[[signals.d_m]]
t0 = 1.0
t1 = 5.0
terms = [{ kind = "sin", amplitude = 1.0, omega = 2.0 }]

[references]
kind = "explicit"
theta_mr = []
theta_lr = []
w_mr = []
w_lr = []
"""


def _write(tmp_path, text: str) -> Path:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


def test_good_file_loads(tmp_path):
    s = load_scenario(_write(tmp_path, GOOD))
    assert s.name == "t" and s.breakpoints() == (1.0, 5.0)
    assert s.source.endswith("bad.toml")


# The full table of malformed signal data is tests/test_signals.py::test_malformed_signal_data_names_the_key;
# here: what reaches the file layer (the file path in the message, nested keys through a file, top-level keys).
@pytest.mark.parametrize(
    "old, new, key, hint",
    [
        (
            'kind = "sin"',
            'kind = "sinus"',
            "signals.d_m[1].terms[0].kind",
            "valid kinds: constant, sin, cos, exp, polynomial",
        ),
        ("t0 = 1.0", "t0 = 0.5", "signals.d_m[1].t0", "overlaps"),
        ("t_end = 10.0", "t_end = nan", "t_end", "finite number > 0"),
        ("t_end = 10.0", "", "t_end", "missing"),
        ("t_end = 10.0", 't_end = "20 s"', "t_end", "finite number > 0"),
        ("x0 = [0.0, 0.0, 0.0, 0.0]", "x0 = [0.0, 0.0]", "x0", "4 finite numbers"),
        ("x0 = [0.0, 0.0, 0.0, 0.0]", "x0 = [0.0, 0.0, nan, 0.0]", "x0[2]", "finite"),
        ("x0 = [0.0, 0.0, 0.0, 0.0]", "horizon = 3", "horizon", "valid keys: name, description, t_end"),
        ("[[signals.d_m]]\nt0 = 0.0", "[[signals.d_x]]\nt0 = 0.0", "signals.d_x", "valid: u_f, d_m, d_l"),
        ('kind = "explicit"', 'kind = "implicit"', "references.kind", "explicit, inverse-dynamics"),
        ("w_lr = []\n", "\n", "references.w_lr", "missing"),
        ('kind = "explicit"', 'kind = "inverse-dynamics"', "references.theta_mr", "valid keys: kind, theta_lr"),
        ("theta_lr = []", 'theta_lr = "0.6 sin(t)"', "references.theta_lr", "list of segments"),
        ('name = "t"', "name = 3", "name", "non-empty string"),
    ],
)
def test_malformed_file_names_file_and_key(tmp_path, old, new, key, hint):
    assert old in GOOD
    path = _write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(ScenarioError) as exc:
        load_scenario(path)
    msg = str(exc.value)
    assert str(path) in msg
    assert f": {key}" in msg
    assert hint in msg


def test_invalid_toml_unknown_name_and_missing_file(tmp_path):
    path = _write(tmp_path, 'name = "t"\nt_end = = 3\n')
    with pytest.raises(ScenarioError, match="not valid TOML") as exc:
        load_scenario(path)
    assert str(path) in str(exc.value)
    with pytest.raises(ScenarioError, match="case2-consistent"):  # lists the built-ins
        load_scenario("case3")
    with pytest.raises(ScenarioError, match="does not exist"):
        load_scenario(str(tmp_path / "nope.toml"))
    with pytest.raises(ScenarioError, match="expected a table"):
        scenario_from_dict([1, 2])  # type: ignore[arg-type]
    with pytest.raises(ScenarioError):
        load_scenario(3)  # type: ignore[arg-type]


def test_docs_example_parses():
    import re
    import tomllib

    doc = Path(__file__).resolve().parents[1] / "docs" / "scenarios.md"
    block = re.findall(r"```toml\n(.*?)```", doc.read_text(), re.S)[0]
    s = scenario_from_dict(tomllib.loads(block), str(doc))
    assert s.summary == "Step in d_m with a smooth link reference."
    assert s.needs_params and s.breakpoints() == (2.0, 5.0)
    for k in range(5):  # blend = 4: theta_lr is C^4 at t = 0 and t = 2
        assert all(abs(j) < 1e-9 for j in s.references.theta_lr.jumps(k).values())
