"""`sfjm reproduce`: the main job — verify, diagnose, design, simulate, figures, report.

Every stage writes data (JSON/CSV) and, where a person would rather look, a
PNG; ``report.md`` ties them together with the metrics tables and says what
matches the paper and what cannot, citing docs/errata.md.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sfjm_sym.analysis.held_out import HELD_OUT_FREQUENCIES, HELD_OUT_SCHEMES
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.jsonutil import to_jsonable
from sfjm_sym.model.params import PRESETS, preset
from sfjm_sym.simulation.simulate import SimulationError

__all__ = ["PRESET_ORDER", "SCENARIOS", "SCHEME_ORDER", "reproduce"]

SCENARIOS = (
    "case1-printed",
    "case1-corrected",
    "case1-realistic",
    "case2-printed",
    "case2-consistent",
    "case2-realistic",
)
SCHEME_ORDER = ("implementable", "paper", "lqr", "smc", "observer-lqr", "lqg", "adrc")
#: the baselines the implementable scheme is compared with, metric by metric (docs/baselines.md)
BASELINES = ("lqr", "smc", "observer-lqr", "lqg", "adrc")
#: relative RMS difference below which a comparison is a tie
TIE_REL = 1e-3
PRESET_ORDER = ("printed", "classic")
BEST_WEIGHTS = (0.25, 0.5, 0.75)  #: weights on θ_m of the non-causal optimum reported for Case 1 (E17)


@dataclass
class _Progress:
    total: int
    done: int = 0
    t0: float = field(default_factory=time.perf_counter)

    def step(self, what: str) -> None:
        self.done += 1
        print(f"[{self.done}/{self.total}] {what} ({time.perf_counter() - self.t0:.1f} s)", flush=True)


def _verify(out: Path) -> dict[str, Any]:
    from sfjm_sym.structure.verify import run_checks

    rows: dict[str, dict[str, Any]] = {}
    for name in PRESETS:
        checks = run_checks(PRESETS[name])
        (out / f"verify-{name}.json").write_text(json.dumps([c.as_dict() for c in checks], indent=2))
        rows[name] = {s: sum(c.status == s for c in checks) for s in ("holds", "erratum-confirmed", "fails")}
        rows[name]["errata"] = sorted({c.erratum for c in checks if c.erratum})
    return rows


def _diagnose(out: Path) -> dict[str, Any]:
    from sfjm_sym.structure.diagnose import diagnose

    rows = {}
    for name in PRESET_ORDER:
        d = to_jsonable(diagnose(PRESETS[name]))
        (out / f"diagnose-{name}.json").write_text(json.dumps(d, indent=2))
        rows[name] = {
            "normal_rank": d["normal_rank"],
            "n_unknown_inputs": d["n_unknown_inputs"],
            "invariant_zeros": [z["re"] for z in d["invariant_zeros"]],
            "minimum_phase": d["minimum_phase"],
        }
    return rows


def _design(out: Path) -> dict[str, Any]:
    """LMI (31) certificate, salvage and implementable designs per preset; gains files written."""
    from sfjm_sym.control.tuning import tuning_for
    from sfjm_sym.observers.zero_limit import zero_limit
    from sfjm_sym.synthesis.gains import write_gains
    from sfjm_sym.synthesis.payload import design_payload

    rows: dict[str, Any] = {}
    for name in PRESET_ORDER:
        params = preset(name)
        tn = tuning_for(params)
        sal, pp = design_payload("paper", params, tn.paper_decay)
        imp, ip = design_payload("implementable", params, tn.observer_decay)
        write_gains(pp, out / f"gains-paper-{name}.json")
        write_gains(ip, out / f"gains-implementable-{name}.json")
        zl = zero_limit(params)
        rows[name] = {
            "lmi31_t_star": pp["certificate"]["lmi31_corrected"]["t_star"],
            "paper_salvage": {
                "H1_norm": float(np.linalg.norm(sal.H1, 2)),
                "H2_norm": float(np.linalg.norm(sal.H2, 2)),
                "A_e_max_re": float(np.max(np.linalg.eigvals(sal.A_e()).real)),
                "decay": sal.decay,
            },
            "implementable": {
                "L_norm": float(np.linalg.norm(imp.L, 2)),
                "slowest_pole": float(np.max(np.linalg.eigvals(imp.error_matrix()).real)),
                "decay": imp.decay,
            },
            "zero_limit": {
                "zero": zl["zero"],
                "poorly_estimated_direction": zl["direction_w"],
                "hinf_lower_bound_w": zl["hinf_lower_bound_w"],
            },
        }
    return rows


def _sampled_reference(ideal_sensor: bool = False) -> np.ndarray:
    """The Python closed loop of the embedded registry (controller step + plant step), SIL columns: with the
    scenario's sensor chain (as the C harness fed its noise file), or with an ideal sensor (the closed-loop FMU)."""
    from sfjm_sym.embedded.registry import embedded_set
    from sfjm_sym.embedded.sil_reference import sampled_closed_loop

    es = embedded_set()
    r = sampled_closed_loop(es.scenario, es.params, es.scheme, es.dt, es.scenario.t_end, ideal_sensor=ideal_sensor)
    return np.column_stack([r.t, r.x, r.u, r.z, r.x_ref])


def _c(out: Path) -> dict[str, Any]:
    """Emit the embedded C, build and run its SIL harness, compare with the Python closed loop."""
    import shutil
    import subprocess

    from sfjm_codegen.build import write_c

    cdir = out / "c"
    write_c(cdir)
    res: dict[str, Any] = {"dir": str(cdir), "files": len(list(cdir.iterdir()))}
    if not (shutil.which("make") and (shutil.which("cc") or shutil.which("gcc"))):
        res["sil"] = "not run: make or a C compiler is missing"
        return res
    from sfjm_sym.embedded.registry import embedded_set
    from sfjm_sym.embedded.sil_reference import write_sil_noise

    build = cdir / "build"
    build.mkdir(parents=True, exist_ok=True)
    es = embedded_set()
    noise = write_sil_noise(build / "noise.csv", es.scenario, round(es.scenario.t_end / es.dt)).resolve()
    args = f"SIL_ARGS={es.scenario.t_end:g} --noise {noise}"  # the same seeded noise as the Python run
    r = subprocess.run(
        ["make", "-s", "-C", str(cdir), f"BUILD={build.resolve()}", args, "sil"], capture_output=True, text=True
    )
    if r.returncode != 0:
        raise SfjmError(f"building the C SIL harness failed: {r.stderr.strip().splitlines()[-1:]}")
    c = np.loadtxt(build / "sil.csv", delimiter=",", skiprows=1, ndmin=2)
    col = {n: i for i, n in enumerate((build / "sil.csv").read_text().split("\n", 1)[0].split(","))}
    ref = _sampled_reference()
    res["sil_max_abs_diff"] = {
        "angles": float(np.abs(c[:, 1:3] - ref[:, 1:3]).max()),
        "u": float(np.abs(c[:, 5] - ref[:, 5]).max()),
    }
    res["sil_rms"] = {
        n: float(np.sqrt(np.mean((c[:, col[n]] - c[:, col[n + "_ref"]]) ** 2))) for n in ("theta_m", "theta_l")
    }
    return res


def _fmu(out: Path) -> dict[str, Any]:
    """Build the FMUs, validate them with fmpy and co-simulate the closed-loop FMU against Python."""
    from sfjm_codegen.fmu.build import build_fmus

    fdir = out / "fmu"
    built = build_fmus(fdir)
    import zipfile

    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu

    res: dict[str, Any] = {"dir": str(fdir), "validate_fmu": {}, "fmus": {}}
    for b in built:
        with zipfile.ZipFile(b.archive) as z:
            platforms = sorted(
                {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") > 1}
            )
        res["validate_fmu"][b.identifier] = len(validate_fmu(str(b.archive)))
        res["fmus"][b.identifier] = {
            "fmi": b.fmi_version,
            "interface": b.interface,
            "parameters": b.n_parameters,
            "tunable": b.n_tunable,
            "platforms": platforms,
            "bytes": b.archive.stat().st_size,
        }
    ssp = fdir / "sfjm_closed_loop.ssp"
    res["ssp"] = str(ssp) if ssp.is_file() else None
    cl = fdir / "sfjm_closed_loop.fmu"
    if cl.exists():
        sim = simulate_fmu(
            str(cl), fmi_type="CoSimulation", stop_time=20.0, output_interval=1e-3, output=["theta_m", "theta_l"]
        )
        ref = _sampled_reference(ideal_sensor=True)  # the closed-loop FMU's sensor is ideal (docs/fmu.md)
        n = min(len(sim), len(ref))
        res["closed_loop_vs_python_max_abs"] = float(
            max(np.abs(sim["theta_m"][:n] - ref[:n, 1]).max(), np.abs(sim["theta_l"][:n] - ref[:n, 2]).max())
        )
    return res


def _simulate(out: Path, progress: _Progress, schemes: tuple[str, ...], compiled: bool) -> dict[str, Any]:
    from sfjm_sym.report.figures import case_number, plot_case
    from sfjm_sym.scenarios.scenario import load_scenario
    from sfjm_sym.simulation.schemes import run_scheme
    from sfjm_sym.simulation.simulate import metrics

    sim_dir = out / "simulations"
    fig_dir = out / "figures"
    sim_dir.mkdir(parents=True, exist_ok=True)
    rows: dict[str, Any] = {}
    for pname in PRESET_ORDER:
        params = preset(pname)
        for scen in SCENARIOS:
            sc = load_scenario(scen)
            trajs = []
            for sname in schemes:
                key = f"{scen}/{sname}/{pname}"
                t0 = time.perf_counter()
                try:
                    tr = run_scheme(sc, sname, params, compiled=compiled)
                except (
                    SfjmError
                ) as exc:  # divergence is a result; any other error (e.g. a design) is reported as failed
                    status = "diverged" if isinstance(exc, SimulationError) else "failed"
                    rows[key] = {"status": status, "error": str(exc), "wall_s": time.perf_counter() - t0}
                    progress.step(f"simulate {key}: {status}")
                    continue
                m = metrics(tr)
                rows[key] = {"status": m["status"], "metrics": m, "wall_s": time.perf_counter() - t0}
                if m["status"] != "ok":  # lost: reported with its reason, never as an RMS that hides it
                    rows[key]["error"] = m["status_reason"]
                if case_number(scen) == 1:
                    from sfjm_sym.analysis.best_possible import inconsistency_bound

                    rows[key]["e17_bound_10_20s"] = inconsistency_bound(tr, params, (10.0, 20.0))
                tr.to_csv(sim_dir / f"{scen}_{sname}_{pname}.csv")
                trajs.append(tr)  # a lost run is drawn clipped to the bounded runs' range, labelled with its time
                progress.step(f"simulate {key}: theta_l RMS {m['theta_l_rms']:.3g} rad")
            if case_number(scen) == 1:
                from sfjm_sym.analysis.best_possible import best_possible

                rows[f"{scen}/best-possible/{pname}"] = {
                    "status": "ok",
                    "best_possible": [best_possible(sc, params, w).summary() for w in BEST_WEIGHTS],
                }
                progress.step(f"best possible {scen}/{pname} (non-causal optimum, E17)")
            if trajs:
                plot_case(trajs, fig_dir / f"{scen}_{pname}", case_number(scen))
    (out / "metrics.json").write_text(json.dumps(to_jsonable(rows), indent=2))
    return rows


def _held_out(out: Path, progress: _Progress, compiled: bool) -> dict[str, Any]:
    """Case 1 at held-out reference frequencies (the surface was tuned at 0.5π rad/s): CSV, PNG, rows."""
    from sfjm_sym.analysis.held_out import held_out_runs, write_held_out

    rows = held_out_runs(PRESET_ORDER, HELD_OUT_SCHEMES, compiled=compiled, progress=progress.step)
    files = write_held_out(rows, out / "held_out")
    return {"rows": rows, "files": [str(f.relative_to(out)) for f in files]}


def _held_out_lines(res: dict[str, Any]) -> list[str]:
    """Report section: implementable vs the better baseline per preset and frequency (:func:`held_out_verdicts`)."""
    import math

    from sfjm_sym.analysis.held_out import TIE, held_out_verdicts

    lines = [
        "## held-out reference frequencies (`held_out/held_out.csv`, [held_out.png](held_out/held_out.png))",
        "",
        "The sliding surface's zero dynamics were tuned on Case 1 at 0.5π rad/s (docs/tuning.md), so the "
        "verdicts above are in-sample. Case 1 (corrected) with every reference at other frequencies "
        "(`sfjm_sym.analysis.held_out.case1_at`; 0.5π is case1-corrected itself), RMS θ_m / θ_l [rad]; within "
        f"{100 * TIE:g} % counts as a tie:",
        "",
        "| preset | frequency | implementable | best baseline θ_m; θ_l | implementable loses (or ties) |",
        "|---|---|---|---|---|",
    ]
    for v in held_out_verdicts(res["rows"]):
        freq = f"{v['omega'] / math.pi:.1f}π" + (" (in-sample)" if math.isclose(v["omega"], 0.5 * math.pi) else "")
        if not v["best"]:
            lines.append(f"| {v['preset']} | {freq} | {v['status']} | – | – |")
            continue
        own, best = v["own"], v["best"]
        verdict = [a.replace("_rms", "") for a in v["lost"]]
        verdict += [f"{a.replace('_rms', '')} (tie, {100 * rel:+.2f} %)" for a, rel in v["ties"].items()]
        lines.append(
            f"| {v['preset']} | {freq} | {own['theta_m_rms']:.4g} / {own['theta_l_rms']:.4g} | "
            f"{best['theta_m_rms'][0]:.4g} ({best['theta_m_rms'][1]}); "
            f"{best['theta_l_rms'][0]:.4g} ({best['theta_l_rms'][1]}) | {', '.join(verdict) or '–'} |"
        )
    return lines + ["", *_held_out_table(res["rows"]), ""]


def _held_out_table(rows: list[dict[str, Any]]) -> list[str]:
    """Every scheme's held-out RMS θ_m / θ_l (or its status when lost or diverged), per preset and frequency."""
    import math

    schemes = list(dict.fromkeys(r["scheme"] for r in rows))
    keys = list(dict.fromkeys((r["preset"], r["omega"]) for r in rows))
    cell = {(r["preset"], r["omega"], r["scheme"]): r for r in rows}
    lines = [
        "Every scheme at the held-out frequencies, RMS θ_m / θ_l [rad]:",
        "",
        "| preset | frequency | " + " | ".join(schemes) + " |",
        "|---|---|" + "---|" * len(schemes),
    ]
    for pname, omega in keys:
        vals = [_rms_cell(cell.get((pname, omega, s))) for s in schemes]
        lines.append(f"| {pname} | {omega / math.pi:.1f}π | " + " | ".join(vals) + " |")
    return lines


def _rms_cell(r: dict[str, Any] | None) -> str:
    """``θ_m / θ_l`` RMS of a run row (its ``metrics``, or the row itself), its status if not ok, – if absent."""
    if r is None:
        return "–"
    if r["status"] != "ok":
        return str(r["status"])
    m = r.get("metrics", r)
    return f"{m['theta_m_rms']:.3g} / {m['theta_l_rms']:.3g}"


def _table(rows: dict[str, Any], schemes: tuple[str, ...]) -> list[str]:
    lines = [
        "| scenario | preset | " + " | ".join(f"{s} θ_m / θ_l RMS [rad]" for s in schemes) + " |",
        "|---|---|" + "---|" * len(schemes),
    ]
    for pname in PRESET_ORDER:
        for scen in SCENARIOS:
            cells = [_rms_cell(rows.get(f"{scen}/{s}/{pname}")) for s in schemes]
            lines.append(f"| {scen} | {pname} | " + " | ".join(cells) + " |")
    return lines


def _verdict(me: dict[str, Any] | None, mb: dict[str, Any] | None, base: str) -> str:
    """One comparison cell: beats / ties / loses per angle (with the numbers), or who was lost."""
    if me is None or mb is None:
        return "–"
    if me["status"] != "ok" or mb["status"] != "ok":
        who = [f"implementable {me['status']}"] if me["status"] != "ok" else []
        who += [f"{base} {mb['status']}"] if mb["status"] != "ok" else []
        return ", ".join(who)
    parts = []
    for a, sym in (("theta_m", "θ_m"), ("theta_l", "θ_l")):
        x, y = me["metrics"][a + "_rms"], mb["metrics"][a + "_rms"]
        if abs(x - y) <= TIE_REL * max(x, y):
            parts.append(f"ties {sym} ({x:.3g})")
        elif x > y:
            parts.append(f"loses {sym} ({x:.3g} vs {y:.3g})")
    return "beats on θ_m and θ_l" if not parts else "; ".join(parts)


def _verdicts(rows: dict[str, Any], baselines: tuple[str, ...] = BASELINES) -> list[str]:
    """Implementable vs every baseline, per scenario and preset, metric by metric (ties within 0.1 %)."""
    present = [b for b in baselines if any(k.split("/")[1] == b for k in rows)]
    lines = [
        "| scenario | preset | " + " | ".join(f"vs {b}" for b in present) + " |",
        "|---|---|" + "---|" * len(present),
    ]
    for pname in PRESET_ORDER:
        for scen in SCENARIOS:
            me = rows.get(f"{scen}/implementable/{pname}")
            cells = [_verdict(me, rows.get(f"{scen}/{b}/{pname}"), b) for b in present]
            lines.append(f"| {scen} | {pname} | " + " | ".join(cells) + " |")
    return lines


def _effort(rows: dict[str, Any], schemes: tuple[str, ...]) -> list[str]:
    """max |u| [V], u_rms [V] and u_tv [V/s] (the chattering index) of every run."""
    lines = [
        "| scenario | preset | " + " | ".join(f"{s}: max\\|u\\| / u_rms / u_tv" for s in schemes) + " |",
        "|---|---|" + "---|" * len(schemes),
    ]
    for pname in PRESET_ORDER:
        for scen in SCENARIOS:
            cells = []
            for s in schemes:
                r = rows.get(f"{scen}/{s}/{pname}")
                if r is None or "metrics" not in r:
                    cells.append("–" if r is None else r["status"])
                    continue
                m = r["metrics"]
                cells.append(
                    f"{m['u_max']:.3g} / {m['u_rms']:.3g} / {m['u_tv']:.3g}"
                    + ("" if r["status"] == "ok" else " (lost)")
                )
            lines.append(f"| {scen} | {pname} | " + " | ".join(cells) + " |")
    return lines


def _estimation(rows: dict[str, Any], schemes: tuple[str, ...]) -> list[str]:
    """RMS estimation error of the fault/disturbance estimates of every scheme that has them (Case 2)."""
    names = ("v", "d_l", "u_s", "d_s")
    lines = [
        "| scenario | preset | scheme | " + " | ".join(f"{n} error RMS" for n in names) + " |",
        "|---|---|---|" + "---|" * len(names),
    ]
    for pname in PRESET_ORDER:
        for scen in SCENARIOS:
            for s in schemes:
                r = rows.get(f"{scen}/{s}/{pname}")
                est = r["metrics"]["estimation_rms"] if r is not None and "metrics" in r else {}
                if scen.startswith("case2") and any(n in est for n in names):
                    vals = " | ".join(f"{est[n]:.3g}" if n in est else "–" for n in names)
                    lines.append(f"| {scen} | {pname} | {s} | {vals} |")
    return lines


#: what each preset is and where its numbers come from (report.md's first table)
PRESET_NOTES: dict[str, str] = {
    "printed": "the paper's Sec. IV matrices as printed (a41 = k/J_l = 1.95: a soft spring, a41 < c_g)",
    "classic": "the printed motor row with the stiff spring of the classic SFJM benchmark (a41 = 19.5); the tuned "
    "preset, the embedded C and the FMUs",
    "table1": "Table 1's physical parameters with errata E1 (G) and E3 (q = b/2) normalized (a41 = 19.35, c_g = 34.3)",
}


def _design_lines(rows: dict[str, Any]) -> list[str]:
    """The design section as sentences and a table (no data dumps)."""
    out = [
        "## design (`gains-*.json`)",
        "",
        "LMI (31) of Theorem 2, made dimension-consistent (E10), is solved as max t such that LMI ≤ −t·I: a "
        "negative optimum t* certifies that no P, P_w exist (E11, E13). The paper scheme then runs on the salvage "
        "design (31 without its e_w block, docs/observer.md); the implementable observer is the Riccati-LMI design "
        "of measured signals. The +0.5 invariant zero (E7) bounds what any observer can estimate along its "
        "direction (H∞ lower bound from w to the estimate error).",
        "",
        "| preset | LMI (31): t* | salvage ‖H1‖ / ‖H2‖ | salvage max Re eig A_e | implementable ‖L‖ | "
        "slowest error pole | zero | poorly estimated direction (v, d_l, u_s, d_s) | H∞ bound |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, r in rows.items():
        ps, im, zl = r["paper_salvage"], r["implementable"], r["zero_limit"]
        feas = "infeasible" if r["lmi31_t_star"] < 0 else "feasible"
        d = zl["poorly_estimated_direction"]
        out.append(
            f"| {name} | {r['lmi31_t_star']:.3f} < 0: {feas} | {ps['H1_norm']:.3g} / {ps['H2_norm']:.3g} | "
            f"{ps['A_e_max_re']:.3g} (decay {ps['decay']:g}) | {im['L_norm']:.4g} | {im['slowest_pole']:.3g} "
            f"(decay {im['decay']:g}) | {zl['zero'][0]:+g} | "
            + ", ".join(f"{d[k]:+.3f}" for k in ("v", "d_l", "u_s", "d_s"))
            + f" | {zl['hinf_lower_bound_w']:g} |"
        )
    return [*out, ""]


def _c_lines(r: dict[str, Any]) -> list[str]:
    """The embedded-C section as sentences."""
    out = ["## embedded C (`c/`)", "", f"{r['files']} files generated into `{r['dir']}`."]
    if "sil_max_abs_diff" in r:
        d, rms = r["sil_max_abs_diff"], r["sil_rms"]
        out.append(
            f"The software-in-the-loop harness (double, the registry's scenario with its seeded noise file) against "
            f"the Python sampled closed loop: max |Δθ| = {d['angles']:.3g} rad, max |Δu| = {d['u']:.3g} V "
            f"(0 is bit for bit); its tracking RMS θ_m / θ_l = {rms['theta_m']:.4g} / {rms['theta_l']:.4g} rad."
        )
    else:
        out.append(f"The SIL harness was {r.get('sil', 'not run')}.")
    return [*out, ""]


def _fmu_lines(r: dict[str, Any]) -> list[str]:
    """The FMU section as sentences and a table."""
    out = [
        "## FMUs (`fmu/`)",
        "",
        "| FMU | FMI | interface | parameters (tunable) | binaries | size [bytes] | fmpy validate_fmu problems |",
        "|---|---|---|---|---|---|---|",
    ]
    for k, v in r["validate_fmu"].items():
        f = r.get("fmus", {}).get(k)
        if f is None:
            out.append(f"| {k} | | | | | | {v} |")
        else:
            out.append(
                f"| {k} | {f['fmi']} | {f['interface']} | {f['parameters']} ({f['tunable']}) | "
                f"{', '.join(f['platforms'])} | {f['bytes']} | {v} |"
            )
    if r.get("ssp"):
        out += [
            "",
            "`sfjm_closed_loop.ssp` (SSP 1.0: plant, controller and reference FMUs, docs/ssp.md) is next to them.",
        ]
    if "closed_loop_vs_python_max_abs" in r:
        out += [
            "",
            f"The closed-loop FMU co-simulated by fmpy against the Python sampled loop (ideal sensor): max |Δθ| = "
            f"{r['closed_loop_vs_python_max_abs']:.3g} rad (rounding: the FMU's gains are parameters, the Python "
            "loop's constants).",
        ]
    return [*out, ""]


def _report(out: Path, summary: dict[str, Any], schemes: tuple[str, ...]) -> str:
    st = summary["stages"]
    lines = [
        "# sfjm reproduce — report",
        "",
        "Chen & Guo, *Sliding Mode Fault Tolerant Tracking Control for a Single-Link Flexible Joint "
        "Manipulator System* (IEEE Access). Errata ids refer to `docs/errata.md`.",
        "",
        "| preset | what it is |",
        "|---|---|",
        *(f"| {n} | {PRESET_NOTES[n]} |" for n in PRESETS if n in PRESET_NOTES),
        "",
        "Scenarios: `case1-*` and `case2-*` are Sec. IV's Case 1 and Case 2 (docs/scenarios.md); `*-realistic` "
        "measure them with noise, 4096-count encoders and one sample of delay through a 12-V driver (not in the "
        "paper).",
        "",
    ]
    if "verify" in st:
        lines += [
            "## verify (`verify-*.json`)",
            "",
            "| preset | hold | errata confirmed | fail | errata |",
            "|---|---|---|---|---|",
        ]
        for n, r in st["verify"]["result"].items():
            lines.append(f"| {n} | {r['holds']} | {r['erratum-confirmed']} | {r['fails']} | {', '.join(r['errata'])} |")
        lines.append("")
    if "diagnose" in st:
        lines += ["## diagnose (`diagnose-*.json`)", ""]
        for n, r in st["diagnose"]["result"].items():
            lines.append(
                f"- {n}: normal rank {r['normal_rank']} of {r['n_unknown_inputs']} unknown inputs, invariant "
                f"zeros {r['invariant_zeros']}, minimum phase {r['minimum_phase']} (E6, E7)"
            )
        lines.append("")
    if "design" in st:
        lines += _design_lines(st["design"]["result"])
    if "c" in st:
        lines += _c_lines(st["c"]["result"])
    if "fmu" in st:
        lines += _fmu_lines(st["fmu"]["result"])
    if "simulate" in st:
        rows = st["simulate"]["result"]
        lines += ["## closed-loop simulations (`simulations/*.csv`, `metrics.json`, `figures/`)", ""]
        lines += _table(rows, schemes) + [""]
        lines += [
            "Implementable scheme against every baseline (RMS over 20 s on the true state; a tie is within 0.1 %; "
            "a lost run left the 2π workspace, docs/baselines.md):",
            "",
            *_verdicts(rows),
            "",
            "Control effort and chattering (max |u| [V], u_rms [V], u_tv = Σ|Δu|/T [V/s]):",
            "",
            *_effort(rows, schemes),
            "",
            "Fault and disturbance estimation, Case 2 (RMS error of each estimate a scheme produces; v = d_m + b·u_f, "
            "the identifiable combination, E6):",
            "",
            *_estimation(rows, schemes),
            "",
        ]
        b17 = {k: v["e17_bound_10_20s"] for k, v in rows.items() if "e17_bound_10_20s" in v}
        if b17:
            lines += [
                "Case 1 references are inconsistent (E17): along any trajectory a41·rms(e_m) + (a41 + c_g)·"
                "rms(e_l) + rms(ë_l) ≥ rms(δ) (`sfjm_sym.analysis.best_possible`), so no controller makes both angle "
                "errors small; on t ∈ [10, 20] s:",
                "",
                "| run | left side | rms(δ) |",
                "|---|---|---|",
            ]
            lines += [f"| {k} | {v['lhs']:.3f} | {v['rms_delta']:.3f} |" for k, v in sorted(b17.items())] + [""]
        best = {k: v["best_possible"] for k, v in rows.items() if "best_possible" in v}
        if best:
            lines += [
                "The best any controller could do on Case 1: the optimum of w·∫e_m² + (1 − w)·∫e_l² over the "
                "whole horizon with the whole reference known in advance (non-causal, nominal plant, "
                "`sfjm_sym.analysis.best_possible.best_possible`). A scheme is beaten on both angles only by a point "
                "below and left of it; the gap to these points is what causal feedback leaves:",
                "",
                "| scenario / preset | " + " | ".join(f"w = {w:g}: θ_m / θ_l (max abs u)" for w in BEST_WEIGHTS) + " |",
                "|---|" + "---|" * len(BEST_WEIGHTS),
            ]
            for k, pts in sorted(best.items()):
                scen, _, pname = k.split("/")
                lines.append(
                    f"| {scen} / {pname} | "
                    + " | ".join(f"{b['theta_m_rms']:.3g} / {b['theta_l_rms']:.3g} ({b['u_max']:.3g} V)" for b in pts)
                    + " |"
                )
            lines.append("")
        if "held_out" in st:
            lines += _held_out_lines(st["held_out"]["result"])
        elif not all(s in schemes for s in HELD_OUT_SCHEMES):
            lines += [
                f"The held-out frequency check was skipped: it needs the schemes {', '.join(HELD_OUT_SCHEMES)}.",
                "",
            ]
        div = [k for k, r in rows.items() if r["status"] != "ok"]
        if div:
            lines += [
                "Runs that were lost (left the workspace; drawn clipped in the figures, labelled with the time), "
                "diverged (stopped with the time and signal named) or failed (e.g. a design error):",
                "",
            ]
            lines += [f"- `{k}` ({rows[k]['status']}): {rows[k]['error']}" for k in div] + [""]
        lines += ["Figures (Figs 2-5 for Case 1, 6-15 for Case 2; first curve = first scheme):", ""]
        for pname in PRESET_ORDER:
            for scen in SCENARIOS:
                d = Path("figures") / f"{scen}_{pname}"
                if (out / d).exists():
                    figs = sorted(p.name for p in (out / d).glob("*.png"))
                    lines.append(f"- {scen} / {pname}: " + ", ".join(f"[{f}]({d / f})" for f in figs))
        lines.append("")
    lines += [
        "## what matches the paper and what cannot",
        "",
        "- Printed matrices of Sec. IV are reproduced except ψCϕ⁻¹ (E8); Table 1 is inconsistent with A (E1, E2).",
        "- The paper's estimation problem cannot be solved as posed: d_m and u_f are not separately "
        "identifiable (E6) and the remaining problem has an invariant zero at +0.5 (E7); Figs 10 and 14 "
        "therefore show the virtual fault v = d_m + b·u_f and its estimate.",
        "- The printed references of Case 2 are not dynamically consistent (E17); `case2-consistent` "
        "derives θ_mr from the link's inverse dynamics.",
        "- LMI (31) of Theorem 2 is infeasible once its dimensions are made consistent (E10, E11, E13): see the "
        "design section (t*); the printed gains do not satisfy it (eigenvalue ≈ +1429) although A_e is Hurwitz.",
        "- The paper scheme needs unmeasured signals (E12): it runs here only with oracle inputs, as a reference; "
        "the implementable scheme uses y and u only and is what the C code and the FMUs contain.",
        "- The paper's figures are not available as data (only captions), so no curve can be compared "
        "number by number; the tables above are this project's own results.",
        "",
    ]
    text = "\n".join(lines) + "\n"
    (out / "report.md").write_text(text)
    return text


def reproduce(out: Path, *, schemes: tuple[str, ...] | None = None, compiled: bool = True) -> int:
    """Run every stage; write ``summary.json``, ``report.md``; return the exit code."""
    from sfjm_sym.simulation.schemes import SCHEMES

    out.mkdir(parents=True, exist_ok=True)
    available = SCHEMES()
    schemes = tuple(s for s in (schemes or SCHEME_ORDER) if s in available)
    stages: list[tuple[str, Callable[[], Any]]] = [
        ("verify", lambda: _verify(out)),
        ("diagnose", lambda: _diagnose(out)),
    ]
    stages.append(("design", lambda: _design(out)))
    stages.append(("c", lambda: _c(out)))
    stages.append(("fmu", lambda: _fmu(out)))
    n_case1 = sum(s.startswith("case1") for s in SCENARIOS)
    n_sims = (len(SCENARIOS) * len(schemes) + n_case1) * len(PRESET_ORDER)  # + the best-possible optima
    held = all(s in schemes for s in HELD_OUT_SCHEMES)
    n_held = len(HELD_OUT_FREQUENCIES) * len(HELD_OUT_SCHEMES) * len(PRESET_ORDER) if held else 0
    progress = _Progress(total=len(stages) + n_sims + n_held + 1)
    summary: dict[str, Any] = {"stages": {}}
    for name, fn in stages:
        t0 = time.perf_counter()
        summary["stages"][name] = {"result": to_jsonable(fn()), "wall_s": time.perf_counter() - t0}
        progress.step(name)
    t0 = time.perf_counter()
    summary["stages"]["simulate"] = {
        "result": to_jsonable(_simulate(out, progress, schemes, compiled)),
        "wall_s": time.perf_counter() - t0,
    }
    if held:
        t0 = time.perf_counter()
        summary["stages"]["held_out"] = {
            "result": to_jsonable(_held_out(out, progress, compiled)),
            "wall_s": time.perf_counter() - t0,
        }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    _report(out, summary, schemes)
    progress.step("report")
    print()
    print("\n".join(_table(summary["stages"]["simulate"]["result"], schemes)))
    print(f"\nwrote {out}/report.md (figures in {out}/figures, data in {out}/simulations)")
    fails = any(r["fails"] for r in summary["stages"]["verify"]["result"].values())
    return 1 if fails else 0
