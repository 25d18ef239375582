"""The README's result tables are the metrics: each printed number equals the run to its last printed digit."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import sfjm_sym as sj

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()

#: README row label -> scheme name
SCHEMES = {
    "implementable": "implementable",
    "implementable (noise-aware observer)": "implementable",
    "paper (oracle)": "paper",
    "LQR-I baseline": "lqr",
    "SMC baseline (no observer)": "smc",
    "observer-LQR ablation": "observer-lqr",
    "LQG": "lqg",
    "ADRC": "adrc",
    "LQR-I": "lqr",
    "SMC": "smc",
}


def _table(header_start: str) -> list[list[str]]:
    """The rows of the README table whose header line starts with ``header_start``."""
    lines = README.splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith(header_start))
    rows = []
    for line in lines[i + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip("|").split("|")])
    return rows


def _close(printed: str, value: float, scale: float = 1.0) -> bool:
    """``printed`` (e.g. '0.105', '5.8', '0.6 %') equals ``value * scale`` to half a unit of its last digit."""
    text = printed.replace("%", "").strip()
    decimals = len(text.split(".")[1]) if "." in text else 0
    return abs(float(text) - value * scale) <= 0.5 * 10.0**-decimals + 1e-12


CASE2 = _table("| scheme | θ_m [rad] | θ_l [rad] | û_s | d̂_s |")
RIG = _table("| scheme | θ_m [rad] | θ_l [rad] | u_tv [V/s] | time at 12 V |")
#: every baseline on case2-consistent, both presets: θ_m, θ_l RMS, max |u| and u_tv per preset ("lost" cells)
VERDICT = _table("| scheme | classic θ_m [rad] | classic θ_l [rad] | classic max abs u [V] |")
#: the robustness campaigns: pass probability [Wilson interval] per built-in spec, lost runs, breaking faults
CAMPAIGN = _table("| scheme | robustness-classic | lost | breaks it (passed/runs) | robustness-printed |")
#: README wording of a fault kind -> the per-run table's ``fault`` value
FAULTS = {
    "actuator loss": "actuator-loss",
    "actuator bias": "actuator-bias",
    "w_m dropout": "sensor-dropout:w_m",
    "θ_l stuck": "sensor-stuck:theta_l",
    "θ_m drift": "sensor-drift:theta_m",
    "unmatched disturbance": "unmatched-disturbance",
}


@pytest.fixture(scope="module")
def runs():
    out = {}
    for scen in ("case2-consistent", "case2-realistic"):
        for s in set(SCHEMES.values()):
            out[scen, s] = sj.simulate(scen, "classic", s, compiled=True).metrics
    return out


def test_tables_are_found_campaign():
    assert len(CAMPAIGN) == 6


def test_tables_are_found():
    assert [r[0] for r in CASE2] == ["implementable", "paper (oracle)", "LQR-I baseline", "SMC baseline (no observer)"]
    assert len(RIG) == 4 and all(len(r) == 5 for r in CASE2 + RIG)
    assert {SCHEMES[r[0]] for r in VERDICT} == {"implementable", "observer-lqr", "lqg", "adrc", "lqr", "smc"}
    assert all(len(r) == 9 for r in VERDICT)
    assert not _close("0.105", 0.1056) and _close("0.105", 0.1054)  # the comparison can fail


@pytest.mark.parametrize("row", CASE2, ids=[r[0] for r in CASE2])
def test_case2_consistent_table_equals_the_metrics(runs, row):
    m = runs["case2-consistent", SCHEMES[row[0]]]
    assert _close(row[1], m["theta_m_rms"]) and _close(row[2], m["theta_l_rms"]), (row, m)
    for cell, est in zip(row[3:], ("u_s", "d_s"), strict=True):
        if re.fullmatch(r"[0-9.]+", cell):
            assert _close(cell, m["estimation_rms"][est]), (row, est, m["estimation_rms"])
        else:
            assert est not in m["estimation_rms"] or cell == "—", (row, est)


@pytest.mark.parametrize("row", RIG, ids=[r[0] for r in RIG])
def test_rig_table_equals_the_metrics(runs, row):
    m = runs["case2-realistic", SCHEMES[row[0]]]
    assert _close(row[1], m["theta_m_rms"]) and _close(row[2], m["theta_l_rms"]), (row, m)
    assert _close(row[3], m["u_tv"]), (row, m["u_tv"])
    assert _close(row[4], m["sat_fraction"], 100.0), (row, m["sat_fraction"])


@pytest.fixture(scope="module")
def both_presets():
    schemes = {SCHEMES[r[0]] for r in VERDICT}
    return {
        (s, p): sj.simulate("case2-consistent", p, s, compiled=True).metrics
        for s in schemes
        for p in ("classic", "printed")
    }


@pytest.mark.parametrize("row", VERDICT, ids=[r[0] for r in VERDICT])
def test_every_baseline_table_equals_the_metrics(both_presets, row):
    """θ_m, θ_l RMS, max |u|, u_tv per preset; a lost run is printed as "lost" (and only a lost run)."""
    for k, pname in enumerate(("classic", "printed")):
        m = both_presets[SCHEMES[row[0]], pname]
        cells = row[1 + 4 * k : 5 + 4 * k]
        if m["status"] != "ok":
            assert cells[:2] == ["lost", "lost"], (row, pname, m["status_reason"])
        else:
            assert _close(cells[0], m["theta_m_rms"]) and _close(cells[1], m["theta_l_rms"]), (row, pname, m)
        assert _close(cells[2], m["u_max"]) and _close(cells[3], m["u_tv"]), (row, pname, m["u_max"], m["u_tv"])


@pytest.fixture(scope="module")
def campaigns(tmp_path_factory):
    """Both built-in campaigns at the README's 200 runs (their spec's seed), on two workers."""
    out = tmp_path_factory.mktemp("campaigns")
    return {
        name: sj.run_campaign(name, runs=200, out=out / name, workers=2, progress=False, worst=1)
        for name in ("robustness-classic", "robustness-printed")
    }


def _probability_cell(cell: str, s: dict) -> None:
    """``0.83 [0.77, 0.88]``: the pass probability and its Wilson interval, each to its last printed digit."""
    m = re.fullmatch(r"([\d.]+) \[([\d.]+), ([\d.]+)\]", cell)
    assert m, cell
    for printed, value in zip(m.groups(), (s["pass_probability"], *s["wilson"])):
        assert _close(printed, value), (cell, s["pass_probability"], s["wilson"])


@pytest.mark.slow
@pytest.mark.parametrize("row", CAMPAIGN, ids=[r[0] for r in CAMPAIGN])
def test_campaign_table_equals_the_summaries(campaigns, row):
    """Pass probabilities with intervals on both presets; on classic the lost runs and every breaking fault."""
    classic = campaigns["robustness-classic"]["schemes"][SCHEMES[row[0]]]
    printed = campaigns["robustness-printed"]["schemes"][SCHEMES[row[0]]]
    _probability_cell(row[1], classic)
    _probability_cell(row[4], printed)
    assert int(row[2]) == classic["status"]["lost"], (row, classic["status"])
    listed = {}
    for part in row[3].split(", "):
        label, counts = part.rsplit(" ", 1)
        listed[FAULTS[label]] = tuple(int(c) for c in counts.split("/"))
    assert set(listed) == set(classic["breaking_faults"]), (row, classic["breaking_faults"])
    for fault, (passed, n) in listed.items():
        assert (passed, n) == (classic["by_fault"][fault]["passed"], classic["by_fault"][fault]["n"]), (row, fault)
