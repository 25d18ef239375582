"""Command-line interface: ``sfjm verify | diagnose | design | reproduce``.

User errors (bad parameters, malformed files, failing rank conditions) print one
line ``sfjm: error: ...`` on stderr and exit with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.jsonutil import to_jsonable
from sfjm_sym.model.params import PRESETS, load_params

__all__ = ["build_parser", "main"]


def _print_checks(checks: list, as_json: bool) -> None:
    if as_json:
        print(json.dumps([c.as_dict() for c in checks], indent=2))
        return
    width = max(len(c.id) for c in checks)
    for c in checks:
        tag = {"holds": "ok  ", "erratum-confirmed": "ERR ", "fails": "FAIL"}[c.status]
        extra = f" [{c.erratum}]" if c.erratum else ""
        print(f"{tag} {c.id:<{width}}  {c.equation:<22} {c.claim}{extra}")
    counts = {s: sum(c.status == s for c in checks) for s in ("holds", "erratum-confirmed", "fails")}
    print(
        f"{len(checks)} checks: {counts['holds']} hold, {counts['erratum-confirmed']} errata confirmed, "
        f"{counts['fails']} fail"
    )


def cmd_verify(ns: argparse.Namespace) -> int:
    """`sfjm verify`: exit 0 iff no check fails."""
    from sfjm_sym.structure.verify import run_checks

    checks = run_checks(load_params(ns.params))
    _print_checks(checks, ns.json)
    return 1 if any(c.status == "fails" for c in checks) else 0


def _print_diagnosis(d: dict[str, Any]) -> None:
    zs = ", ".join(f"{z['re']:+.6g}{z['im']:+.3g}j" for z in d["invariant_zeros"]) or "none"
    print(f"unknown inputs      : {', '.join(d['unknown_inputs'])} ({d['n_unknown_inputs']})")
    print(f"normal rank         : {d['normal_rank']}")
    print(f"invariant zeros     : {zs}")
    print(f"minimum phase       : {d['minimum_phase']}")
    print(f"identifiable        : {'; '.join(d['identifiable'])}")
    print(f"not separately      : {', '.join(d['not_separately_identifiable']) or '-'}")
    v = d["virtual_fault"]
    print(
        f"with {v['definition']}: normal rank {v['normal_rank']} of {v['n_unknown_inputs']}, "
        f"left invertible {v['left_invertible']}"
    )
    print(f"rank B_a = {d['rank_B_a']}, rank B_f = {d['rank_B_f']} of {d['cols_B_f']} columns")
    for name, o in d["observability"].items():
        um = ", ".join(f"{m['re']:+.3g}" for m in o["unobservable_modes"])
        print(f"observable {name:<44}: {o['observable']}" + (f" (unobservable modes {um})" if um else ""))


def cmd_diagnose(ns: argparse.Namespace) -> int:
    """`sfjm diagnose`."""
    from sfjm_sym.structure.diagnose import diagnose

    d = diagnose(load_params(ns.params))
    if ns.json:
        print(json.dumps(to_jsonable(d), indent=2))
    else:
        _print_diagnosis(d)
    return 0


def cmd_design(ns: argparse.Namespace) -> int:
    """`sfjm design` (observer gains, Theorem 2 / implementable observer)."""
    try:
        from sfjm_sym.design.payload import cmd_design as run
    except ImportError as exc:
        raise SfjmError(f"sfjm design needs the 'design' extra (cvxpy, clarabel): {exc}") from None
    params = load_params(ns.params)
    return run(ns.scheme, params, ns.decay, ns.output, ns.check, ns.json)


def cmd_scenarios(ns: argparse.Namespace) -> int:
    """`sfjm scenarios`: list the built-in scenarios."""
    from sfjm_sym.scenarios.scenario import list_scenarios

    infos = list_scenarios()
    if ns.json:
        print(json.dumps([{"name": i.name, "summary": i.summary, "path": str(i.path)} for i in infos], indent=2))
        return 0
    width = max(len(i.name) for i in infos)
    for i in infos:
        print(f"{i.name:<{width}}  {i.summary}")
    return 0


def _file_part(name: str) -> str:
    """``name`` usable inside a file name: a params file's stem, other characters than [A-Za-z0-9._-] as '_'."""
    if "/" in name or "\\" in name or name.endswith((".toml", ".json")):
        name = Path(name).stem
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in name) or "unnamed"


def run_one(
    scenario: str,
    scheme: str,
    params: Any,
    out: Path | None,
    gains: str | None = None,
    compiled: bool = True,
    figures: bool = True,
    tuning: str | None = None,
) -> dict[str, Any]:
    """Simulate one scenario with one scheme; write CSV, metrics JSON and figures into ``out``."""
    from sfjm_sym.scenarios.scenario import load_scenario
    from sfjm_sym.simulation.schemes import run_scheme
    from sfjm_sym.simulation.simulate import metrics

    sc = load_scenario(scenario)
    t0 = time.perf_counter()
    kw: dict[str, Any] = {"gains": gains}
    if tuning is not None:
        from sfjm_sym.control.tuning import load_tuning, tuning_for

        kw["tuning"] = load_tuning(tuning, base=tuning_for(params), params=params)
    tr = run_scheme(sc, scheme, params, compiled=compiled, **kw)
    result = {
        "scenario": sc.name,
        "scheme": scheme,
        "params": params.name,
        "metrics": metrics(tr),
        "wall_s": time.perf_counter() - t0,
    }
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        stem = "_".join(_file_part(v) for v in (sc.name, scheme, params.name))
        tr.to_csv(out / f"{stem}.csv")
        (out / f"{stem}.json").write_text(json.dumps(result, indent=2))
        if figures:
            from sfjm_sym.report.figures import case_number, plot_case

            plot_case([tr], out, case_number(sc.name), prefix=f"{stem}_")
    result["trajectory"] = tr
    return result


def cmd_simulate(ns: argparse.Namespace) -> int:
    """`sfjm simulate`."""
    res = run_one(
        ns.scenario,
        ns.scheme,
        load_params(ns.params),
        Path(ns.out) if ns.out else None,
        ns.gains,
        compiled=not ns.no_compile,
        tuning=ns.tuning,
    )
    res.pop("trajectory")
    if ns.json:
        print(json.dumps(to_jsonable(res), indent=2))
    else:
        m = res["metrics"]
        print(
            f"{res['scenario']} / {res['scheme']} / {res['params']}: theta_m RMS {m['theta_m_rms']:.4g} rad, "
            f"theta_l RMS {m['theta_l_rms']:.4g} rad, max|u| {m['u_max']:.4g} V ({res['wall_s']:.2f} s)"
        )
        for k, v in m["estimation_rms"].items():
            print(f"  estimation RMS {k}: {v:.4g}")
    return 0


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
    """`sfjm tune-surface`: search the zero-dynamics cubic against the baselines (:mod:`sfjm_sym.analysis.surface_search`)."""
    from sfjm_sym.analysis.surface_search import search_surface, write_tuning_file
    from sfjm_sym.control.tuning import load_tuning, tuning_for

    params = load_params(ns.params)
    base = tuning_for(params) if ns.tuning is None else load_tuning(ns.tuning, base=tuning_for(params), params=params)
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
        print(json.dumps(to_jsonable(out), indent=2))
    else:
        a2, a1, a0 = res.coefficients
        print(
            f"best zero dynamics s^3 + {a2:.6g} s^2 + {a1:.6g} s + {a0:.6g}: worst ratio {res.worst_ratio:.4f} "
            f"(start {res.start_ratio:.4f}, {res.evaluations} evaluations; < 1 beats the best baseline everywhere)"
        )
        for name, r in res.rms.items():
            print(
                f"  {name}: theta_m / theta_l RMS {r[0]:.4g} / {r[1]:.4g} (reference {res.reference[name][0]:.4g} / "
                f"{res.reference[name][1]:.4g})"
            )
        if ns.output:
            print(f"wrote {ns.output} (use it with --tuning)")
    return 0


def cmd_reproduce(ns: argparse.Namespace) -> int:
    """`sfjm reproduce`: the main job (see :mod:`sfjm_sym.report.reproduce`)."""
    from sfjm_sym.report.reproduce import reproduce

    return reproduce(Path(ns.out), compiled=not ns.no_compile)


def cmd_codegen(ns: argparse.Namespace) -> int:
    """`sfjm codegen`: emit the embedded C (``generated/c``) or check that it is up to date."""
    from sfjm_codegen.cli import cmd_codegen as run

    return run(ns.out, ns.check, ns.params, ns.tuning)


def cmd_fmu(ns: argparse.Namespace) -> int:
    """`sfjm fmu`: build the FMUs (``generated/fmu``)."""
    from sfjm_codegen.fmu.cli import cmd_fmu as run  # raises SfjmError itself when fmpy is missing

    return run(ns.out, ns.params, ns.tuning)


def _add_build_options(p: argparse.ArgumentParser, params_help: str) -> None:
    """--params / --tuning of `sfjm codegen` and `sfjm fmu` (a non-default build needs --out)."""
    p.add_argument(
        "--params",
        default=None,
        help=params_help.replace("(default: printed)", "(default: the registry's, classic); needs --out"),
    )
    p.add_argument(
        "--tuning", default=None, help="TOML file overriding sfjm_sym.control.tuning (docs/tuning.md); needs --out"
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``sfjm``."""
    ap = argparse.ArgumentParser(prog="sfjm", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    params_help = f"parameter preset ({', '.join(PRESETS)}) or a .toml/.json parameter file (default: printed)"

    p = sub.add_parser("verify", help="check every printed matrix and structural claim of the paper")
    p.add_argument("--params", default="printed", help=params_help)
    p.add_argument("--json", action="store_true", help="print a JSON list of checks")
    p.set_defaults(func=cmd_verify)

    p = sub.add_parser("diagnose", help="solvability of the fault/disturbance estimation problem")
    p.add_argument("--params", default="printed", help=params_help)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_diagnose)

    p = sub.add_parser("design", help="observer design (LMI of Theorem 2, implementable observer)")
    p.add_argument("--scheme", choices=("paper", "implementable"), default="implementable")
    p.add_argument("--params", default="printed", help=params_help)
    p.add_argument("--decay", type=float, default=None, help="decay rate alpha of the error dynamics")
    p.add_argument("-o", "--output", default=None, help="write the gains file (JSON)")
    p.add_argument("--check", default=None, metavar="GAINS_JSON", help="re-verify a gains file (numpy only)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_design)

    p = sub.add_parser("simulate", help="simulate a scenario in closed loop")
    p.add_argument("scenario", help="built-in scenario name (see `sfjm scenarios`) or a .toml file")
    p.add_argument("--scheme", default="implementable", help="implementable, paper, lqr or smc")
    p.add_argument("--params", default="classic", help=params_help.replace("printed)", "classic)"))
    p.add_argument("--gains", default=None, help="gains file written by `sfjm design -o`")
    p.add_argument("--out", default=None, help="write CSV, metrics JSON and figures here")
    p.add_argument("--tuning", default=None, help="TOML file overriding sfjm_sym.control.tuning (docs/tuning.md)")
    p.add_argument("--no-compile", action="store_true", help="evaluate in CasADi's VM instead of compiled C")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("scenarios", help="list the built-in scenarios (TOML data files)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser("codegen", help="emit the embedded C of the implementable controller and the plant")
    p.add_argument("--out", default=None, help="output folder (default: generated/c)")
    p.add_argument("--check", action="store_true", help="regenerate into a temporary folder and list differences")
    _add_build_options(p, params_help)
    p.set_defaults(func=cmd_codegen)

    p = sub.add_parser("fmu", help="build the FMUs (plant, controller, closed loop)")
    p.add_argument("--out", default=None, help="output folder (default: generated/fmu)")
    _add_build_options(p, params_help)
    p.set_defaults(func=cmd_fmu)

    p = sub.add_parser("tune-surface", help="search the sliding surface's zero dynamics against the baselines")
    p.add_argument("--params", default="classic", help=params_help.replace("printed)", "classic)"))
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
    p.add_argument(
        "--evals", type=int, default=60, help="closed-loop evaluations (default 60; each about 0.5-2 s per scenario)"
    )
    p.add_argument(
        "-o", "--output", default=None, help="write a tuning file (TOML): the whole tuning with the best surface"
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_tune_surface)

    p = sub.add_parser("reproduce", help="the main job: reproduce the paper end to end")
    p.add_argument("--out", default="out/reproduce", help="output folder (default: out/reproduce)")
    p.add_argument("--no-compile", action="store_true", help="evaluate in CasADi's VM instead of compiled C")
    p.set_defaults(func=cmd_reproduce)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sfjm`` console script."""
    ns = build_parser().parse_args(argv)
    try:
        return int(ns.func(ns))
    except SfjmError as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"sfjm: error: {msg}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
