"""The public API (``import sfjm_sym as sj``): the calls of the README, explicit tuning, missing extras, limits."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import fields

import numpy as np
import pytest

import sfjm_sym as sj
from sfjm_sym.core.limits import MAX_SAMPLES_PER_RUN, MAX_SEGMENTS_PER_SIGNAL, MAX_T_END


@pytest.fixture(scope="module")
def impl_gains():
    return sj.design(sj.preset("classic"), scheme="implementable")


def test_readme_snippet(tmp_path, impl_gains):
    p = sj.preset("classic")
    sc = sj.load_scenario("case2-consistent")
    g = impl_gains
    assert g.save(tmp_path / "g.json").is_file() and g.check() == []
    r = sj.simulate(sc, p, scheme="implementable", gains=g, t_end=0.5)
    assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(0.5) and r["theta_l"].shape == r.t.shape
    e = r["theta_l"] - r["theta_l_ref"]
    assert r.metrics["theta_l_rms"] == pytest.approx(float(np.sqrt(np.mean(e**2))), rel=1e-12)
    out = r.to_csv(tmp_path / "run.csv")
    head = out.read_text().splitlines()[0].split(",")
    assert head[0] == "t" and head[1:] == r.names
    back = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(back[:, head.index("theta_l")], r["theta_l"], rtol=1e-9, atol=1e-12)
    assert not [c for c in sj.verify(p) if c.status == "fails"]
    assert sj.diagnose(p)["normal_rank"] == 4


def test_gains_object_file_and_fresh_design_are_the_same_run(tmp_path, impl_gains):
    """gains= a Gains, the file it saves, or nothing (designed on the fly): one run, bit for bit."""
    f = impl_gains.save(tmp_path / "g.json")
    assert sj.Gains.load(f).payload == impl_gains.payload
    runs = [sj.simulate("case1-printed", "classic", gains=g, t_end=0.3) for g in (impl_gains, f, None)]
    for r in runs[1:]:
        np.testing.assert_array_equal(r["u"], runs[0]["u"])


def test_gains_for_another_plant_is_refused(impl_gains):
    with pytest.raises(sj.SfjmError, match="designed for"):
        sj.simulate("case1-printed", "printed", gains=impl_gains, t_end=0.1)


def test_a_name_never_selects_numbers():
    """Params(..., name="printed") with other numbers gets the default tuning, not printed's; renaming a preset
    keeps its numbers and its tuning."""
    classic = sj.preset("classic")
    data = {f.name: getattr(classic, f.name) for f in fields(classic)}
    named = sj.Params(**{**data, "name": "printed", "tuning_base": None})
    assert sj.tuning_for(named) == sj.tuning_for(classic) != sj.tuning_for(sj.preset("printed"))
    renamed = sj.preset("printed").replace(name="my-printed")
    assert sj.tuning_for(renamed) == sj.tuning_for(sj.preset("printed"))
    a = sj.simulate("case1-printed", sj.preset("printed"), t_end=0.3)
    b = sj.simulate("case1-printed", renamed, t_end=0.3)
    np.testing.assert_array_equal(a["u"], b["u"])


def test_tuning_passed_explicitly(tmp_path):
    t = tmp_path / "t.toml"
    t.write_text("[controller]\nomega = 12.0\n")
    tn = sj.resolve_tuning("classic", t)
    assert tn.controller.omega == 12.0 and tn.controller.zero_dynamics is None
    assert tn.controller.k_a == sj.tuning_for(sj.preset("classic")).controller.k_a  # the rest from the default
    by_file = sj.simulate("case1-printed", "classic", tuning=t, t_end=0.3)
    by_object = sj.simulate("case1-printed", "classic", tuning=tn, t_end=0.3)
    default = sj.simulate("case1-printed", "classic", t_end=0.3)
    np.testing.assert_array_equal(by_file["u"], by_object["u"])
    assert np.max(np.abs(by_file["u"] - default["u"])) > 1e-6


def test_physical_arm_without_a_tuning_gets_one_clear_line():
    """Table 1 physics under another name gets the default (classic) tuning, whose surface is not robust on
    that plant: one line naming the failed condition and how to choose a tuning, before any design."""
    arm = sj.PhysicalParams(
        **{f.name: getattr(sj.model.params.TABLE1_PHYSICAL, f.name) for f in fields(sj.PhysicalParams)}
    ).normalized("myarm")
    with pytest.raises(sj.SfjmError) as exc:
        sj.simulate("case1-printed", arm, t_end=0.1)
    msg = str(exc.value)
    assert "\n" not in msg and "tuning" in msg
    ok = sj.simulate("case1-printed", arm.replace(tuning_base="table1"), t_end=0.1)
    assert np.isfinite(ok.metrics["theta_l_rms"])


def test_unknown_signal_names_the_logged_ones():
    r = sj.simulate("case1-printed", "classic", "lqr", t_end=0.01)
    with pytest.raises(KeyError, match="theta_l_ref"):
        r["nosuch"]


def _case1(**changes):
    return {**sj.load_scenario("case1-printed").to_dict(), **changes}


_MANY = [{"t0": 0.001 * i, "t1": 0.001 * (i + 1), "terms": [{"kind": "constant", "value": 1.0}]} for i in range(10_000)]


@pytest.mark.parametrize(
    "call,needle",
    [
        (lambda: sj.load_scenario(_case1(t_end=1e5)), "MAX_T_END"),
        (lambda: sj.simulate("case1-printed", "classic", "lqr", dt=1e-7, t_end=1.0), "MAX_SAMPLES_PER_RUN"),
        (lambda: sj.load_scenario(_case1(signals={"d_l": _MANY})), "MAX_SEGMENTS_PER_SIGNAL"),
    ],
    ids=["t_end", "samples", "segments"],
)
def test_unbounded_work_is_refused_with_the_limit_named(call, needle):
    assert MAX_T_END * 1e3 <= MAX_SAMPLES_PER_RUN and MAX_SEGMENTS_PER_SIGNAL < 10_000
    with pytest.raises(sj.SfjmError, match=needle) as exc:
        call()
    assert "\n" not in str(exc.value)


_BLOCKED = """
import sys
for m in {mods!r}:
    sys.modules[m] = None
from sfjm_sym.cli import main
sys.exit(main({argv!r}))
"""


@pytest.mark.parametrize(
    "mods,argv,extra",
    [
        (["cvxpy"], ["simulate", "case2-consistent", "--no-compile"], "design"),
        (["cvxpy", "clarabel"], ["design"], "design"),
        (["fmpy"], ["fmu", "--out", "{tmp}"], "fmu"),
        (["matplotlib"], ["simulate", "case1-printed", "--scheme", "lqr", "--no-compile", "--out", "{tmp}"], "plot"),
    ],
    ids=["simulate-design", "design", "fmu", "plot"],
)
def test_missing_extra_is_one_line_naming_it(tmp_path, mods, argv, extra):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    r = subprocess.run([sys.executable, "-c", _BLOCKED.format(mods=mods, argv=argv)], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().splitlines() == [r.stderr.strip()] and f"sfjm-sym[{extra}]" in r.stderr
    assert "Traceback" not in r.stderr


def test_missing_extra_in_the_library(monkeypatch):
    monkeypatch.setitem(sys.modules, "cvxpy", None)
    with pytest.raises(sj.MissingExtraError, match=r"sfjm-sym\[design\]"):
        sj.design("classic")
