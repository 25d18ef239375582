"""`sfjm reproduce`, the main job, end to end (slow: about a minute), and its held-out frequency check."""

import json
import math
import re

import numpy as np
import pytest

from sfjm_sym.analysis.held_out import case1_at
from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import ScenarioError, load_scenario


def test_case1_at_half_pi_is_case1_corrected():
    """The held-out generator at the paper's frequency gives case1-corrected's references (x_r and ẋ_r)."""
    t = np.linspace(0.0, 20.0, 2001)
    p = preset("classic")
    a = np.asarray(case1_at(0.5 * math.pi).reference_values(t, p, order=1))
    b = np.asarray(load_scenario("case1-corrected").reference_values(t, p, order=1))
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)
    with pytest.raises(ScenarioError, match=r"omega=-1.0 must be a finite number > 0"):
        case1_at(-1.0)


def test_held_out_verdicts_loss_tie_win_and_divergence():
    """Angle by angle against the better baseline: worse by > 0.1 % is lost, within 0.1 % a tie, a diverged
    baseline is left out, a diverged own run has no comparison."""
    from sfjm_sym.analysis.held_out import held_out_verdicts

    def row(scheme, m, l, omega=1.0, status="ok"):
        return {"preset": "p", "omega": omega, "scheme": scheme, "status": status, "theta_m_rms": m, "theta_l_rms": l}

    rows = [
        row("implementable", 0.20, 0.10005),
        row("lqr", 0.15, 0.10),
        row("smc", 0.30, 0.12),
        row("lqr", 0.01, 0.01, status="diverged"),  # never the "best"
        row("implementable", 0.1, 0.1, omega=2.0, status="diverged"),
        row("lqr", 0.2, 0.2, omega=2.0),
    ]
    v1, v2 = held_out_verdicts(rows)
    assert v1["lost"] == ["theta_m_rms"] and v1["best"]["theta_m_rms"] == (0.15, "lqr")
    assert set(v1["ties"]) == {"theta_l_rms"} and v1["ties"]["theta_l_rms"] == pytest.approx(5e-4)
    assert v2["status"] == "diverged" and v2["best"] == {} and v2["lost"] == []
    rows[0]["theta_l_rms"] = 0.09  # a clear win: neither lost nor tied
    assert held_out_verdicts(rows)[0]["ties"] == {}


@pytest.mark.slow
def test_reproduce_end_to_end(tmp_path, capsys):
    """Exit 0; every stage's data, figures and report; the report's verdicts are the issue's acceptance
    (implementable beats both baselines on both angles on every scenario and preset, the rig scenarios included)
    and it reports the held-out check."""
    from sfjm_sym.analysis.held_out import HELD_OUT_SCHEMES
    from sfjm_sym.report.reproduce import BASELINES, PRESET_ORDER, SCENARIOS, SCHEME_ORDER, reproduce

    assert set(BASELINES) < set(HELD_OUT_SCHEMES)
    assert reproduce(tmp_path) == 0
    report = (tmp_path / "report.md").read_text()
    for section in (
        "## verify",
        "## diagnose",
        "## design",
        "## embedded C",
        "## FMUs",
        "## closed-loop simulations",
        "## held-out reference frequencies",
    ):
        assert section in report, section
    assert not re.search(r"^\s*[{}\[\]]\s*$|^\s*\"\w+\":", report, re.M), "report.md holds a data dump"
    assert "< 0: infeasible" in report and "bit for bit" in report
    lines = report.splitlines()
    head = lines.index("| scenario | preset | " + " | ".join(f"vs {b}" for b in BASELINES) + " |")
    verdicts = [
        line.strip("|").split("|")[2:] for line in lines[head + 2 : head + 2 + len(SCENARIOS) * len(PRESET_ORDER)]
    ]
    cell = re.compile(
        r"beats on θ_m and θ_l|((ties|loses) θ_[ml] \([^)]*\)(; )?)+|(implementable|[a-z-]+) (lost|diverged)(, .*)?"
    )
    assert all(cell.fullmatch(c.strip()) for row in verdicts for c in row), verdicts
    assert len(verdicts) == len(SCENARIOS) * len(PRESET_ORDER) and all(len(r) == len(BASELINES) for r in verdicts)
    # the acceptance of the paper reproduction: against LQR-I and SMC the implementable scheme wins both angles
    # wherever the baseline stays in the workspace, and it is never lost itself
    for row in verdicts:
        for c in row[:2]:
            assert c.strip() == "beats on θ_m and θ_l" or c.strip() in ("lqr lost", "smc lost"), row
        assert not any("implementable lost" in c for c in row), row
        # the expert baselines (issue 13's acceptance) are never lost on any built-in scenario and preset
        assert not any(f"{b} lost" in c or f"{b} diverged" in c for c in row for b in BASELINES[2:]), row
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["stages"]["c"]["result"]["sil_max_abs_diff"] == {"angles": 0.0, "u": 0.0}
    fmu = summary["stages"]["fmu"]["result"]
    assert fmu["closed_loop_vs_python_max_abs"] <= 1e-12
    assert len(fmu["fmus"]) == 10 and all(v == 0 for v in fmu["validate_fmu"].values())
    assert all(len(f["platforms"]) == 5 for f in fmu["fmus"].values()) and fmu["ssp"]
    assert "| sfjm_plant_me_fmi2 | 2.0 | ME |" in report
    assert len(summary["stages"]["held_out"]["result"]["rows"]) == 3 * len(HELD_OUT_SCHEMES) * 2  # every baseline
    assert "Every scheme at the held-out frequencies" in report
    assert (tmp_path / "held_out" / "held_out.png").stat().st_size > 10_000
    figs = list((tmp_path / "figures").rglob("*.png"))
    n_case1 = sum(s.startswith("case1") for s in SCENARIOS)
    n_case2 = len(SCENARIOS) - n_case1
    assert {"case1-realistic", "case2-realistic"} <= set(SCENARIOS)  # the rig scenarios are part of the main job
    assert len(figs) == len(PRESET_ORDER) * (n_case1 * 5 + n_case2 * 11)  # Figs 2-5 + u per Case 1, 6-15 + v per Case 2
    n = (
        len(summary["stages"])
        - 2  # verify .. fmu (simulate and held_out are counted per run)
        + len(SCENARIOS) * len(SCHEME_ORDER) * len(PRESET_ORDER)
        + n_case1 * len(PRESET_ORDER)  # runs + Case 1 optima
        + len(summary["stages"]["held_out"]["result"]["rows"])
        + 1
    )  # held-out runs + the report
    assert f"[{n}/{n}] report" in capsys.readouterr().out  # progress reached the end


def test_reproduce_reports_divergence_and_other_failures_apart(tmp_path, monkeypatch):
    """A run that diverges (SimulationError) is 'diverged'; any other sfjm error (e.g. a design that cannot be
    made) is 'failed', not passed off as a divergence; the tables and the report list both with their errors."""
    import sfjm_sym.analysis.best_possible as consistency
    import sfjm_sym.simulation.schemes as schemes
    from sfjm_sym.core.errors import ParameterError
    from sfjm_sym.report import reproduce as rp
    from sfjm_sym.simulation.simulate import SimulationError

    def fake_run(sc, name, params, **kw):
        if name == "implementable":
            raise SimulationError("state theta_l beyond 1e3 at t = 1.234 s")
        raise ParameterError(f"no design for {name}")

    monkeypatch.setattr(schemes, "run_scheme", fake_run)
    monkeypatch.setattr(consistency, "best_possible", lambda *a, **k: None)
    monkeypatch.setattr(rp, "SCENARIOS", ("case2-consistent",))
    rows = rp._simulate(tmp_path, rp._Progress(total=99), ("implementable", "lqr"), compiled=True)
    assert rows["case2-consistent/implementable/classic"]["status"] == "diverged"
    assert rows["case2-consistent/lqr/classic"]["status"] == "failed"
    table = "\n".join(rp._table(rows, ("implementable", "lqr")))
    assert "| case2-consistent | classic | diverged | failed |" in table
    verdicts = "\n".join(rp._verdicts(rows))
    assert "implementable diverged, lqr failed" in verdicts
    report = rp._report(tmp_path, {"stages": {"simulate": {"result": rows}}}, ("implementable", "lqr"))
    assert "(failed): no design for lqr" in report and "(diverged): state theta_l beyond 1e3" in report


def test_report_sections_are_prose_and_tables():
    """The design, C and FMU sections are sentences and tables of the numbers, not data dumps."""
    from sfjm_sym.report import reproduce as rp

    design = {
        "classic": {
            "lmi31_t_star": -0.858,
            "paper_salvage": {"H1_norm": 251.4, "H2_norm": 980.9, "A_e_max_re": -3.88, "decay": 1.0},
            "implementable": {"L_norm": 1032.6, "slowest_pole": -0.299, "decay": 0.05},
            "zero_limit": {
                "zero": [0.5, 0.0],
                "poorly_estimated_direction": {"v": 0.93, "d_l": -0.37, "u_s": -0.006, "d_s": 0.006},
                "hinf_lower_bound_w": 2.0,
            },
        }
    }
    text = "\n".join(
        rp._design_lines(design)
        + rp._c_lines(
            {
                "dir": "c",
                "files": 27,
                "sil_max_abs_diff": {"angles": 0.0, "u": 0.0},
                "sil_rms": {"theta_m": 0.0525, "theta_l": 0.124},
            }
        )
        + rp._fmu_lines(
            {
                "validate_fmu": {"sfjm_plant": 0},
                "fmus": {
                    "sfjm_plant": {
                        "fmi": "2.0",
                        "interface": "CS",
                        "parameters": 37,
                        "tunable": 35,
                        "platforms": ["linux64", "win64"],
                        "bytes": 1234,
                    }
                },
                "closed_loop_vs_python_max_abs": 0.0,
            }
        )
    )
    assert "| classic | -0.858 < 0: infeasible | 251 / 981 |" in text
    assert "max |Δθ| = 0 rad" in text and "| sfjm_plant | 2.0 | CS | 37 (35) | linux64, win64 | 1234 | 0 |" in text
    assert "{" not in text and '":' not in text
