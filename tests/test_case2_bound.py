"""Case 2's non-causal optimum (sfjm_sym.analysis.best_possible, signals="known" / "v"): a lower bound
below every achieved run, equal for "known" and "v" (E6), ~0 where the optimum is known to be 0, equal
to the linear steady-state optimum for a small link disturbance, and d_l that limits the printed plant
(docs/observer.md, "Case 2 on the printed plant: the bound")."""

import tomllib
from pathlib import Path

import numpy as np
import pytest

import sfjm_sym as sj
from sfjm_sym.analysis.best_possible import best_possible, exo_grid
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import load_scenario

_DATA = Path(sj.__file__).parent / "scenarios" / "data" / "case2-consistent.toml"
WEIGHTS = (0.25, 0.5, 0.75)


def _case2_with(signals: tuple[str, ...], name: str):
    """case2-consistent with only the listed exogenous signals (the others 0)."""
    d = tomllib.loads(_DATA.read_text())
    d["name"] = name
    d["signals"] = {k: v for k, v in d["signals"].items() if k in signals}
    return load_scenario(d)


@pytest.fixture(scope="module")
def bounds():
    sc = load_scenario("case2-consistent")
    return {
        (pn, w): best_possible(sc, preset(pn), w, signals="known") for pn in ("printed", "classic") for w in WEIGHTS
    }


@pytest.mark.parametrize("pname", ["printed", "classic"])
def test_bound_is_below_the_achieved_runs(bounds, pname):
    """No run of either observer scheme beats the optimum, at any weight; printed's optimum is large
    (θ_m 0.83, θ_l 0.33 rad at w = 0.5: the plant, not the observer, limits), classic's small."""
    sc = load_scenario("case2-consistent")
    for scheme in ("implementable", "paper"):
        m = sj.simulate(sc, pname, scheme, compiled=True).metrics
        for w in WEIGHTS:
            b = bounds[pname, w]
            assert b.status == "Solve_Succeeded"
            assert w * m["theta_m_rms"] ** 2 + (1 - w) * m["theta_l_rms"] ** 2 >= b.cost(), (scheme, w)
    b = bounds[pname, 0.5]
    if pname == "printed":
        assert b.theta_m_rms > 0.75 and b.theta_l_rms > 0.3
    else:
        assert b.theta_m_rms < 0.07 and b.theta_l_rms < 0.07


def test_only_v_known_gives_the_same_bound(bounds):
    """E6: eq (2) sees d_m, u_f only through v = d_m + b·u_f, so knowing v alone is as good as knowing both."""
    sc = load_scenario("case2-consistent")
    p = preset("printed")
    w_v = exo_grid(sc, p, np.linspace(0, 20, 2001), "v")
    assert np.max(np.abs(w_v[:, 0])) == 0.0 and np.max(np.abs(w_v[:, 1])) > 10  # u_f → 0, b·u_f in d_m
    bv = best_possible(sc, p, 0.5, signals="v")
    bk = bounds["printed", 0.5]
    assert bv.theta_m_rms == pytest.approx(bk.theta_m_rms, rel=1e-6)
    assert bv.theta_l_rms == pytest.approx(bk.theta_l_rms, rel=1e-6)


def test_bound_is_zero_when_the_faults_can_be_cancelled():
    """Matched faults only (d_m, u_f) and zero references from rest: u = −v/b tracks exactly, so the
    optimum with the signals known is ~0 with u ≈ −v/b; the Case 1 mode (signals ignored) sees nothing to
    cancel and returns u ≈ 0."""
    d = tomllib.loads(_DATA.read_text())
    d.update(name="matched-only", x0=[0.0, 0.0, 0.0, 0.0])
    d["signals"] = {k: v for k, v in d["signals"].items() if k in ("d_m", "u_f")}
    d["references"] = {"kind": "explicit", "theta_mr": [], "theta_lr": [], "w_mr": [], "w_lr": []}
    sc = load_scenario(d)
    p = preset("printed")
    b = best_possible(sc, p, 0.5, signals="known")
    assert b.status == "Solve_Succeeded"
    assert b.theta_m_rms < 1e-3 and b.theta_l_rms < 1e-3
    v = exo_grid(sc, p, b.t[:-1], "v")[:, 1]
    assert np.sqrt(np.mean((b.u + v / p.b) ** 2)) < 0.05 * np.sqrt(np.mean((v / p.b) ** 2))
    assert best_possible(sc, p, 0.5).u_max < 1e-6  # nominal mode: nothing to do, u = 0


@pytest.mark.parametrize("pname", ["printed", "classic"])
def test_bound_matches_the_linear_optimum_for_a_small_link_disturbance(pname):
    """d_l = D sin(ωt), zero references, small D (linear): with E_m free (u is unbounded), the link row
    (−ω² + a41 + c_g) E_l − a41 E_m = D makes the optimum of w|E_m|² + (1 − w)|E_l|² equal to D²/S,
    S = a41²/w + α²/(1 − w), α = a41 + c_g − ω²; RMS² = amplitude²/2.  Checked over 40 s to 3 % (cost) and
    5 % (each angle: the start from rest and the lightly damped printed link, resonance √(a41 + c_g) = 2.3 rad/s)."""
    D, om, w, T = 0.01, 2.0, 0.5, 40.0
    d = {
        "name": "dl-sine",
        "t_end": T,
        "signals": {"d_l": [{"t0": 0.0, "t1": float("inf"), "terms": [{"kind": "sin", "amplitude": D, "omega": om}]}]},
        "references": {"kind": "explicit", "theta_mr": [], "theta_lr": [], "w_mr": [], "w_lr": []},
    }
    p = preset(pname)
    b = best_possible(load_scenario(d), p, w, signals="known", dt=0.01)
    a, alpha = p.a41, p.a41 + p.c_g - om**2
    S = a**2 / w + alpha**2 / (1 - w)
    m_amp, l_amp = a * D / (w * S), alpha * D / ((1 - w) * S)
    assert b.theta_m_rms == pytest.approx(m_amp / np.sqrt(2), rel=0.05)  # start-up transient (x0 = 0)
    assert b.theta_l_rms == pytest.approx(abs(l_amp) / np.sqrt(2), rel=0.05)
    assert b.cost() == pytest.approx(D**2 / S / 2, rel=0.03)


def test_link_disturbance_is_what_limits_the_printed_plant():
    """Printed, w = 0.5: without d_l the optimum drops from 0.83 / 0.33 rad to < 0.06 rad on both angles
    (d_m, u_f, Δk alone cost little); d_l alone gives most of it.  An input bound of 12 V hardly matters."""
    p = preset("printed")
    no_dl = best_possible(_case2_with(("u_f", "d_m", "dk"), "no_dl"), p, 0.5, signals="known")
    assert no_dl.theta_m_rms < 0.06 and no_dl.theta_l_rms < 0.06
    dl = best_possible(_case2_with(("d_l",), "dl_only"), p, 0.5, signals="known")
    assert dl.theta_m_rms > 0.75 and dl.theta_l_rms > 0.3
    full = best_possible(load_scenario("case2-consistent"), p, 0.5, signals="known")
    limited = best_possible(load_scenario("case2-consistent"), p, 0.5, signals="known", u_max=12.0)
    assert limited.u_max <= 12.0 + 1e-6 and limited.cost() == pytest.approx(full.cost(), rel=0.02)


def test_bad_signal_mode():
    with pytest.raises(SfjmError, match="signals='all' must be one of none, known, v"):
        best_possible(load_scenario("case2-consistent"), preset("classic"), 0.5, signals="all")
    with pytest.raises(SfjmError, match="signals='none' must be 'known' or 'v'"):
        exo_grid(load_scenario("case2-consistent"), preset("classic"), np.zeros(1), "none")
