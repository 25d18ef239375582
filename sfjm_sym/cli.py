"""The ``sfjm`` command line: each command is one call of :mod:`sfjm_sym.api` (or of a stage
module) plus printing.  Nothing in the library imports this module.

User errors (bad parameters, malformed files, bad options) print one line ``sfjm: error: ...`` on
stderr and exit with status 2; output piped into a program that closes early ends quietly.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from sfjm_sym import __version__
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.extras import as_missing_extra
from sfjm_sym.core.jsonutil import to_jsonable
from sfjm_sym.model.params import PRESETS, load_params

__all__ = ["DEFAULT_PARAMS", "build_parser", "main"]

#: the one default parameter set of every command
DEFAULT_PARAMS = "classic"

_DESCRIPTION = """\
sfjm: the observer-based sliding-mode fault-tolerant tracking controller of a single-link
flexible-joint manipulator (Chen & Guo, IEEE Access) as CasADi expressions, with its checks,
designs, simulations, embedded C and FMUs.

Every command runs on the parameter set "classic" unless --params names another: classic is the
benchmark plant (a41 = 19.5) the shipped tuning and the generated C are made for; "printed" is
the paper's Sec. IV matrix (a41 = 1.95, the soft spring), "table1" its Table 1 physics.
Run "sfjm COMMAND --help" for the options of a command."""

_PARAMS_HELP = (
    f"parameter preset ({', '.join(PRESETS)}) or a .toml/.json parameter file (default: {DEFAULT_PARAMS}; "
    "see `sfjm --help`)"
)
_TUNING_HELP = "TOML tuning file over the plant's default tuning (docs/tuning.md)"


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``sfjm: error: ...``, exit 2 (no usage block)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"sfjm: error: {self.prog}: {message}\n")


def _out(text: str = "") -> None:
    print(text)


# ------------------------------------------------------------------------------------------- verify
_TAGS = {"holds": "holds  ", "erratum-confirmed": "erratum", "fails": "FAILS  "}


def _print_checks(checks: list[Any], as_json: bool) -> None:
    if as_json:
        _out(json.dumps([c.as_dict() for c in checks], indent=2))
        return
    width = max(len(c.id) for c in checks)
    for c in checks:
        extra = f" [{c.erratum}: the paper is wrong here, as docs/errata.md records]" if c.erratum else ""
        _out(f"{_TAGS[c.status]} {c.id:<{width}}  {c.equation:<22} {c.claim}{extra}")
    counts = {s: sum(c.status == s for c in checks) for s in _TAGS}
    _out(
        f"{len(checks)} checks: {counts['holds']} hold, {counts['erratum-confirmed']} confirm an erratum "
        f"(expected), {counts['fails']} fail"
    )


def cmd_verify(ns: argparse.Namespace) -> int:
    """``sfjm verify``: exit 0 iff no check fails."""
    from sfjm_sym.api import verify

    checks = verify(load_params(ns.params))
    _print_checks(checks, ns.json)
    return 1 if any(c.status == "fails" for c in checks) else 0


# ----------------------------------------------------------------------------------------- diagnose
def _print_diagnosis(d: dict[str, Any]) -> None:
    zs = ", ".join(f"{z['re']:+.6g}{z['im']:+.3g}j" for z in d["invariant_zeros"]) or "none"
    _out(f"unknown inputs      : {', '.join(d['unknown_inputs'])} ({d['n_unknown_inputs']})")
    _out(f"normal rank         : {d['normal_rank']}")
    _out(f"invariant zeros     : {zs}")
    _out(f"minimum phase       : {d['minimum_phase']}")
    _out(f"identifiable        : {'; '.join(d['identifiable'])}")
    _out(f"not separately      : {', '.join(d['not_separately_identifiable']) or '-'}")
    v = d["virtual_fault"]
    _out(
        f"with {v['definition']}: normal rank {v['normal_rank']} of {v['n_unknown_inputs']}, "
        f"left invertible {v['left_invertible']}"
    )
    _out(f"rank B_a = {d['rank_B_a']}, rank B_f = {d['rank_B_f']} of {d['cols_B_f']} columns")
    for name, o in d["observability"].items():
        um = ", ".join(f"{m['re']:+.3g}" for m in o["unobservable_modes"])
        _out(f"observable {name:<44}: {o['observable']}" + (f" (unobservable modes {um})" if um else ""))


def cmd_diagnose(ns: argparse.Namespace) -> int:
    """``sfjm diagnose``."""
    from sfjm_sym.api import diagnose

    d = diagnose(load_params(ns.params))
    if ns.json:
        _out(json.dumps(to_jsonable(d), indent=2))
    else:
        _print_diagnosis(d)
    return 0


# ------------------------------------------------------------------------------------------- design
def _design_summary(scheme: str, params: str, payload: dict[str, Any]) -> list[str]:
    import numpy as np

    c = payload["certificate"]
    norms = ", ".join(f"|{k}| = {np.linalg.norm(np.asarray(v), 2):.4g}" for k, v in payload["gains"].items())
    return [
        f"scheme {scheme} params={params}: {c['status']} ({c['solver']['name']} {c['solver'].get('clarabel', '')})",
        f"  LMI max eig {c['lmi_max_eig']:.4g} <= -margin {-c['margin']:.3g}; P min eig {c['P_min_eig']:.4g}, "
        f"cond(P) {c['cond_P']:.3g}",
        f"  error dynamics max Re {c['error_max_re']:.4g} (decay {c['decay']:g}); {norms}",
        f"  model hash {payload['model_hash'][:16]}...",
    ]


def _check_gains(path: str, as_json: bool) -> int:
    from sfjm_sym.synthesis.gains import check_gains_file

    problems = check_gains_file(path)
    if as_json:
        _out(json.dumps({"file": path, "holds": not problems, "problems": problems}))
    else:
        _out(f"{path}: " + ("holds" if not problems else "DOES NOT HOLD"))
        for p in problems:
            _out(f"  - {p}")
    return 0 if not problems else 1


def cmd_design(ns: argparse.Namespace) -> int:
    """``sfjm design``: 0 designed (or a checked file holds), 1 a checked file does not hold, 3 infeasible."""
    if ns.check is not None:
        return _check_gains(ns.check, ns.json)
    from sfjm_sym.api import design
    from sfjm_sym.synthesis.lmi import InfeasibleDesign

    params = load_params(ns.params)
    if ns.output is not None and not Path(ns.output).resolve().parent.is_dir():
        raise SfjmError(f"-o {ns.output!r}: the folder {str(Path(ns.output).parent)!r} does not exist")
    try:
        g = design(params, ns.scheme, decay=ns.decay, tuning=ns.tuning)
    except InfeasibleDesign as exc:
        lmi31 = exc.certificate.get("lmi31_corrected")
        if ns.json:
            _out(
                json.dumps(
                    to_jsonable(
                        {
                            "scheme": ns.scheme,
                            "feasible": False,
                            "message": str(exc),
                            "certificate": exc.certificate,
                            "lmi31": lmi31,
                        }
                    )
                )
            )
        else:
            _out(f"INFEASIBLE: {exc}")
            if lmi31:
                _out(f"  LMI (31) corrected: t* = {lmi31['t_star']:.4f}")
        return 3
    if ns.output is not None:
        g.save(ns.output)
    lmi31 = g.payload["certificate"].get("lmi31_corrected")
    if ns.json:
        _out(
            json.dumps(
                to_jsonable(
                    {
                        "scheme": ns.scheme,
                        "feasible": True,
                        "out": ns.output,
                        "certificate": g.payload["certificate"],
                        "gains": g.payload["gains"],
                        "model_hash": g.payload["model_hash"],
                        "lmi31": lmi31,
                    }
                )
            )
        )
        return 0
    if lmi31:
        _out(
            f"LMI (31) corrected (E10, E13): infeasible, t* = {lmi31['t_star']:.4f} < 0 (E11: a diagonal entry "
            "of the e_w block is identically 0); using the salvage design"
        )
    for line in _design_summary(ns.scheme, params.name, g.payload):
        _out(line)
    if ns.output is not None:
        _out(f"  wrote {ns.output}")
    return 0


# ---------------------------------------------------------------------------------------- scenarios
def cmd_scenarios(ns: argparse.Namespace) -> int:
    """``sfjm scenarios``: list the built-in scenarios."""
    from sfjm_sym.scenarios.scenario import list_scenarios

    infos = list_scenarios()
    if ns.json:
        _out(json.dumps([{"name": i.name, "summary": i.summary, "path": str(i.path)} for i in infos], indent=2))
        return 0
    width = max(len(i.name) for i in infos)
    for i in infos:
        _out(f"{i.name:<{width}}  {i.summary}")
    return 0


# ----------------------------------------------------------------------------------------- simulate
def _file_part(name: str) -> str:
    """``name`` usable in a file name: a params file's stem, other characters than [A-Za-z0-9._-] as '_'."""
    if "/" in name or "\\" in name or name.endswith((".toml", ".json")):
        name = Path(name).stem
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in name) or "unnamed"


def _write_run(res: Any, out: Path, figures: bool) -> dict[str, Path]:
    """CSV, metrics JSON and figures of one run into ``out``; returns what was written."""
    out.mkdir(parents=True, exist_ok=True)
    stem = "_".join(_file_part(v) for v in (res.scenario, res.scheme, res.params))
    written = {"csv": res.to_csv(out / f"{stem}.csv"), "json": out / f"{stem}.json"}
    written["json"].write_text(json.dumps(res.summary(), indent=2))
    if figures:
        from sfjm_sym.report.figures import case_number, plot_case

        plot_case([res], out, case_number(res.scenario), prefix=f"{stem}_")
    return written


def cmd_simulate(ns: argparse.Namespace) -> int:
    """``sfjm simulate``."""
    from sfjm_sym.api import simulate

    params = load_params(ns.params)
    t0 = time.perf_counter()
    res = simulate(
        ns.scenario,
        params,
        ns.scheme,
        gains=ns.gains,
        tuning=ns.tuning,
        compiled=not ns.no_compile,
        plant=None if ns.plant_params is None else load_params(ns.plant_params),
    )
    wall = time.perf_counter() - t0
    written = _write_run(res, Path(ns.out), figures=True) if ns.out else {}
    if ns.json:
        _out(json.dumps({**res.summary(), "wall_s": wall, "files": {k: str(v) for k, v in written.items()}}, indent=2))
        return 0
    m = res.metrics
    _out(
        f"{res.scenario} / {res.scheme} / {res.params}: theta_m RMS {m['theta_m_rms']:.4g} rad, "
        f"theta_l RMS {m['theta_l_rms']:.4g} rad, max|u| {m['u_max']:.4g} V ({wall:.2f} s)"
    )
    for k, v in m["estimation_rms"].items():
        _out(f"  estimation RMS {k}: {v:.4g}")
    if written:
        _out(f"wrote {written['csv']} (signals), {written['json']} (metrics) and figures into {ns.out}")
    else:
        _out("(no files written; give --out DIR for the CSV, metrics JSON and figures)")
    return 0


# ----------------------------------------------------------------------------------------- campaign
def _print_campaign(s: dict[str, Any]) -> None:
    eng = s["engine"]
    _out(
        f"campaign {s['campaign']}: {s['runs']} runs x {len(s['schemes'])} schemes on {eng['workers']} worker(s), "
        f"{eng['wall_s']:.1f} s ({eng['runs_per_s']:.1f} runs/s); wrote {s['out']} (runs.parquet, summary.json, "
        "report.md, figures/, worst/)"
    )
    for name, r in s["schemes"].items():
        lo, hi = r["wilson"]
        line = (
            f"  {name:<14} pass {r['passed']}/{r['n']} = {r['pass_probability']:.3f} (95 % Wilson [{lo:.3f}, {hi:.3f}])"
        )
        breaking = r.get("breaking_faults") or []
        if breaking:
            line += "; breaks it: " + ", ".join(breaking[:4])
        _out(line)
    if s["replay"]:
        _out(f"replay a worst run (all in {Path(s['out']) / 'worst' / 'index.json'}):")
        _out(f"  {s['replay'][0]['command']}")


def cmd_campaign(ns: argparse.Namespace) -> int:
    """``sfjm campaign``: a robustness campaign on Dask (:func:`sfjm_sym.api.run_campaign`)."""
    from sfjm_sym.api import run_campaign

    out = ns.out
    if out is None:
        from sfjm_sym.campaign.spec import load_spec

        out = str(Path("out") / "campaign" / _file_part(load_spec(ns.spec).name))
    s = run_campaign(
        ns.spec,
        runs=ns.runs,
        out=out,
        workers=ns.workers,
        scheduler=ns.scheduler,
        resume=ns.resume,
        batch_size=ns.batch_size,
        sobol=ns.sobol,
        progress=True,
    )
    if ns.json:
        engine = {k: v for k, v in s["engine"].items() if k != "tasks"}  # per-task times: in the API result only
        _out(json.dumps(to_jsonable({**s, "engine": engine}), indent=2, default=str))
    else:
        _print_campaign(s)
    return 0


# ------------------------------------------------------------------------------------- tune-surface
def _parse_start(text: str | None) -> Any:
    if text is None:
        return None
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise SfjmError(f"--start {text!r}: give omega (e.g. 12) or a2,a1,a0 (e.g. 52.2,363,1755)") from None
    if len(vals) not in (1, 3):
        raise SfjmError(f"--start {text!r}: give omega (one number) or a2,a1,a0 (three numbers)")
    return vals[0] if len(vals) == 1 else tuple(vals)


def _parse_limits(items: Sequence[str]) -> dict[str, tuple[float, float]]:
    out = {}
    for it in items:
        name, _, caps = it.partition("=")
        try:
            thm, thl = (float(v) for v in caps.split(","))
        except ValueError:
            raise SfjmError(
                f"--limit {it!r}: give SCENARIO=THETA_M_CAP,THETA_L_CAP (e.g. case2-consistent=0.06,0.12)"
            ) from None
        out[name] = (thm, thl)
    return out


def cmd_tune_surface(ns: argparse.Namespace) -> int:
    """``sfjm tune-surface``: search the zero-dynamics cubic (:mod:`sfjm_sym.analysis.surface_search`)."""
    from sfjm_sym.analysis.surface_search import search_surface, write_tuning_file
    from sfjm_sym.api import resolve_tuning

    params = load_params(ns.params)
    base = resolve_tuning(params, ns.tuning)
    if ns.output is not None and not Path(ns.output).resolve().parent.is_dir():  # before a search of minutes
        raise SfjmError(f"-o {ns.output!r}: the folder {str(Path(ns.output).parent)!r} does not exist")
    res = search_surface(
        params,
        ns.scenario or ("case1-printed", "case1-corrected"),
        start=_parse_start(ns.start),
        limits=_parse_limits(ns.limit),
        max_evals=ns.evals,
        base=base,
        progress=None if ns.json else (lambda line: print(line, flush=True)),
    )
    if ns.output:
        write_tuning_file(ns.output, res, params, base)
    out = {
        "params": params.name,
        "coefficients": list(res.coefficients),
        "worst_ratio": res.worst_ratio,
        "start_ratio": res.start_ratio,
        "rms": res.rms,
        "reference": res.reference,
        "evaluations": res.evaluations,
        "poles": [[float(z.real), float(z.imag)] for z in res.poles()],
        "tuning_file": ns.output,
    }
    if ns.json:
        _out(json.dumps(to_jsonable(out), indent=2))
        return 0
    a2, a1, a0 = res.coefficients
    _out(
        f"best zero dynamics s^3 + {a2:.6g} s^2 + {a1:.6g} s + {a0:.6g}: worst ratio {res.worst_ratio:.4f} "
        f"(start {res.start_ratio:.4f}, {res.evaluations} evaluations; < 1 beats the best baseline everywhere)"
    )
    for name, r in res.rms.items():
        ref = res.reference[name]
        _out(f"  {name}: theta_m / theta_l RMS {r[0]:.4g} / {r[1]:.4g} (reference {ref[0]:.4g} / {ref[1]:.4g})")
    if ns.output:
        _out(f"wrote {ns.output} (use it with --tuning)")
    return 0


# ------------------------------------------------------------------------------------ codegen, fmu
def cmd_codegen(ns: argparse.Namespace) -> int:
    """``sfjm codegen``: emit the embedded C or (``--check``) list the files that are out of date."""
    from sfjm_codegen.build import check_c, registry_for, write_c

    es = registry_for(ns.params, ns.tuning)
    if ns.check:
        target, problems = check_c(ns.out, es)
        if problems:
            again = "".join(
                f" {opt} {v}"
                for opt, v in (("--params", ns.params), ("--tuning", ns.tuning), ("--out", ns.out))
                if v is not None
            )
            print(
                f"sfjm codegen --check: {target} is out of date ({len(problems)} file(s)); run `sfjm codegen{again}`:",
                file=sys.stderr,
            )
            for p in problems:
                print(f"  {p}", file=sys.stderr)
            return 1
        _out(f"sfjm codegen --check: {target} is up to date")
        return 0
    files = write_c(ns.out, es)
    _out(f"sfjm codegen: wrote {len(files)} files to {files[0].parent if files else ns.out}")
    return 0


def _platforms(value: str) -> tuple[str, ...] | None:
    """``--platforms``: ``all`` (None), ``host`` (the host compiler only) or a comma-separated list."""
    from sfjm_codegen.fmu.platforms import ALL_PLATFORMS

    if value == "all":
        return None
    if value == "host":
        return ()
    names = tuple(v.strip() for v in value.split(","))
    bad = [v for v in names if v not in ALL_PLATFORMS]
    if bad or not names:
        raise SfjmError(
            f"--platforms {value!r}: unknown platform {bad[0] if bad else ''!r}; valid: all, host or a comma-separated "
            f"list of {', '.join(ALL_PLATFORMS)}"
        )
    return names


def cmd_fmu(ns: argparse.Namespace) -> int:
    """``sfjm fmu``: build the FMUs; 1 if the C build fails (compiler output on stderr)."""
    from sfjm_codegen.build import registry_for
    from sfjm_codegen.fmu.build import build_fmus
    from sfjm_codegen.fmu.emit import BuildError

    es = registry_for(ns.params, ns.tuning)
    t0 = time.perf_counter()
    try:
        built = build_fmus(ns.out, es, platforms=_platforms(ns.platforms))
    except BuildError as e:
        print(f"sfjm fmu: C build failed:\n{e}", file=sys.stderr)
        return 1
    for b in built:
        _out(
            f"built {b.archive} (FMI {b.fmi_version} {b.interface}, {b.n_variables} variables, "
            f"{b.archive.stat().st_size} bytes); sources in {b.sources}"
        )
    _out(f"sfjm fmu: {len(built)} FMUs in {time.perf_counter() - t0:.1f} s")
    return 0


# ---------------------------------------------------------------------------------------- reproduce
def cmd_reproduce(ns: argparse.Namespace) -> int:
    """``sfjm reproduce``: the main job (:mod:`sfjm_sym.report.reproduce`)."""
    from sfjm_sym.report.reproduce import reproduce

    return reproduce(Path(ns.out), compiled=not ns.no_compile)


# ------------------------------------------------------------------------------------------- parser
def _scheme_names() -> list[str]:
    from sfjm_sym.simulation.schemes import SCHEMES

    return SCHEMES()


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``sfjm`` (plain-text help; one-line errors)."""
    ap = _Parser(prog="sfjm", description=_DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"sfjm-sym {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)

    def command(name: str, help_: str) -> argparse.ArgumentParser:
        return sub.add_parser(name, help=help_, description=help_)

    p = command("verify", "check every printed matrix and structural claim of the paper")
    p.add_argument("--params", default=DEFAULT_PARAMS, help=_PARAMS_HELP)
    p.add_argument("--json", action="store_true", help="print a JSON list of checks")
    p.set_defaults(func=cmd_verify)

    p = command("diagnose", "solvability of the fault/disturbance estimation problem")
    p.add_argument("--params", default=DEFAULT_PARAMS, help=_PARAMS_HELP)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_diagnose)

    p = command("design", "observer design (LMI of Theorem 2, implementable observer)")
    p.add_argument("--scheme", choices=("implementable", "paper"), default="implementable")
    p.add_argument("--params", default=DEFAULT_PARAMS, help=_PARAMS_HELP)
    p.add_argument("--tuning", default=None, help=_TUNING_HELP)
    p.add_argument("--decay", type=float, default=None, help="decay rate alpha of the error dynamics (default: tuning)")
    p.add_argument("-o", "--output", default=None, help="write the gains file (JSON)")
    p.add_argument("--check", default=None, metavar="GAINS_JSON", help="re-verify a gains file (numpy only)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_design)

    p = command("simulate", "simulate a scenario in closed loop")
    p.add_argument("scenario", help="built-in scenario name (see `sfjm scenarios`) or a .toml file")
    p.add_argument("--scheme", default="implementable", choices=_scheme_names(), help="default: implementable")
    p.add_argument("--params", default=DEFAULT_PARAMS, help=_PARAMS_HELP)
    p.add_argument("--gains", default=None, help="gains file written by `sfjm design -o`")
    p.add_argument("--tuning", default=None, help=_TUNING_HELP)
    p.add_argument("--out", default=None, help="write CSV, metrics JSON and figures here")
    p.add_argument("--no-compile", action="store_true", help="evaluate in CasADi's VM instead of compiled C")
    p.add_argument(
        "--plant-params",
        default=None,
        help="simulate this plant (a .toml/.json parameter file or preset) with the controller designed for "
        "--params (e.g. a campaign's DIR/worst/*-plant.toml; sampled-loop scenarios only)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_simulate)

    p = command("campaign", "robustness campaign: many faulty, noisy, off-nominal runs on Dask (docs/campaign.md)")
    p.add_argument("spec", help="built-in campaign (robustness-classic, robustness-printed) or a .toml spec file")
    p.add_argument("--runs", type=int, default=None, help="number of runs (default: the spec's)")
    p.add_argument("--out", default=None, help="output folder (default: out/campaign/NAME)")
    grp = p.add_mutually_exclusive_group()
    grp.add_argument(
        "--workers", type=int, default=None, help="worker processes of the embedded cluster (default: cores)"
    )
    grp.add_argument("--scheduler", default=None, metavar="ADDRESS", help="an existing Dask scheduler, tcp://HOST:8786")
    p.add_argument("--resume", action="store_true", help="keep the complete batches in --out and run the rest")
    p.add_argument("--batch-size", type=int, default=None, help="runs per Dask task (default: docs/campaign.md's rule)")
    p.add_argument("--sobol", action="store_true", help="also Sobol' indices of the main metric (SALib)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=cmd_campaign)

    p = command("scenarios", "list the built-in scenarios (TOML data files)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_scenarios)

    build_help = "needs --out (generated/ holds the default build)"
    p = command("codegen", "emit the embedded C of the implementable controller and the plant")
    p.add_argument("--out", default=None, help="output folder (default in a source checkout: generated/c)")
    p.add_argument("--check", action="store_true", help="regenerate into a temporary folder and list differences")
    p.add_argument("--params", default=None, help=f"{_PARAMS_HELP}; {build_help}")
    p.add_argument("--tuning", default=None, help=f"{_TUNING_HELP}; {build_help}")
    p.set_defaults(func=cmd_codegen)

    p = command("fmu", "build the FMUs (plant, controller, closed loop, reference) and the SSP package")
    p.add_argument("--out", default=None, help="output folder (default in a source checkout: generated/fmu, build/fmu)")
    p.add_argument(
        "--platforms",
        default="all",
        help="binaries to build: all (default: linux64 with glibc 2.17, win64, darwin64, aarch64 darwin and linux, "
        "cross-compiled with zig), host (the host C compiler only) or a comma-separated list of FMI 3 platform "
        "tuples (x86_64-linux, x86_64-windows, x86_64-darwin, aarch64-darwin, aarch64-linux)",
    )
    p.add_argument("--params", default=None, help=f"{_PARAMS_HELP}; {build_help}")
    p.add_argument("--tuning", default=None, help=f"{_TUNING_HELP}; {build_help}")
    p.set_defaults(func=cmd_fmu)

    p = command("tune-surface", "search the sliding surface's zero dynamics against the baselines")
    p.add_argument("--params", default=DEFAULT_PARAMS, help=_PARAMS_HELP)
    p.add_argument("--tuning", default=None, help="TOML file with the rest of the tuning (docs/tuning.md)")
    p.add_argument(
        "--scenario",
        action="append",
        default=None,
        help="scenario compared with LQR-I and SMC (repeatable; default: case1-printed, case1-corrected)",
    )
    p.add_argument(
        "--limit",
        action="append",
        default=[],
        metavar="SCENARIO=THM,THL",
        help="hold a further SCENARIO to RMS caps instead of comparing it with the baselines (repeatable), "
        "e.g. case2-consistent=0.06,0.12",
    )
    p.add_argument("--start", default=None, help="omega of (s + omega)^3 or a2,a1,a0 (default: the tuning's surface)")
    p.add_argument("--evals", type=int, default=60, help="closed-loop evaluations (default 60; 0.5-2 s each)")
    p.add_argument("-o", "--output", default=None, help="write a tuning file (TOML): the whole tuning, best surface")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_tune_surface)

    p = command("reproduce", "the main job: reproduce the paper end to end")
    p.add_argument("--out", default="out/reproduce", help="output folder (default: out/reproduce)")
    p.add_argument("--no-compile", action="store_true", help="evaluate in CasADi's VM instead of compiled C")
    p.set_defaults(func=cmd_reproduce)
    return ap


def _quiet_broken_pipe() -> int:
    """The reader of stdout went away (``sfjm verify | head``): stop quietly."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())  # Python's flush at exit must not raise again
    return 1


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sfjm`` console script; returns the exit status."""
    try:
        ns = build_parser().parse_args(argv)
        return int(ns.func(ns))
    except BrokenPipeError:
        return _quiet_broken_pipe()
    except SfjmError as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"sfjm: error: {msg}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:
        err = as_missing_extra(exc)
        if err is None:
            raise
        print(f"sfjm: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
