"""The markdown report of a finished robustness campaign (``report.md``), rendered from its summary.

:func:`render_report` takes the dictionary of :func:`sfjm_sym.campaign.results.summarize` (the one
``summary.json`` holds) and writes it as sections a control researcher can read: what was run, the pass
probabilities with their intervals, the faults that break each scheme, the worst runs, the sensitivities
and the metrics' quantiles, with the figures linked.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from sfjm_sym.campaign.stats import SPEARMAN_METHOD

__all__ = ["render_report"]


def _fmt(x: Any, spec: str = ".3g") -> str:
    return "–" if x is None else format(x, spec)


def _cell(text: Any) -> str:
    """Text safe inside a markdown table cell (``|`` escaped, newlines flattened)."""
    return str(text).replace("|", "\\|").replace("\n", " ")


def _pvalue(p: float | None) -> str:
    """``p = 0.041``; below double precision's resolution of the test ``p < 1e-16``."""
    if p is None:
        return "p = –"
    return "p < 1e-16" if p < 1e-16 else f"p = {p:.2g}"


def _ptext(d: Mapping[str, Any]) -> str:
    if d["pass_probability"] is None:
        return "– (0 runs)"
    lo, hi = d["wilson"]
    return f"{d['pass_probability']:.2f} [{lo:.2f}, {hi:.2f}] ({d['passed']}/{d['n']})"


def render_report(summary: Mapping[str, Any]) -> str:
    """The markdown report of a campaign summary (as returned by :func:`summarize`).

    Parameters
    ----------
    summary : mapping
        The summary dict (with ``figures`` filled in by :func:`write_results` to link them).

    Returns
    -------
    str
        Markdown: what was run, pass probabilities with intervals, per fault kind, what breaks each
        scheme, worst runs, sensitivities, metric distributions and figures.

    Examples
    --------
    >>> t = {"run": [0, 1], "scheme": ["a", "a"], "status": ["ok", "ok"], "passed": [True, False],
    ...      "fault": ["none", "sensor-bias"], "m.u_tv": [1.0, 2.0]}
    >>> md = render_report(summarize(t, spec_name="demo", main_metric="u_tv", criteria={}, schemes=["a"]))
    >>> "| a | 2 | 1 | 0.50 [0.09, 0.91] |" in md
    True
    """
    s = summary
    conf = f"{s['confidence'] * 100:g} %"
    schemes = s["schemes"]
    L: list[str] = [f"# Robustness campaign `{s['campaign']}`", ""]
    L += [
        f"{s['runs']} runs, each simulated with every scheme ({', '.join(schemes)}): {s['rows']} rows of the "
        "per-run table. A run passes when every criterion below holds; lost runs (an angle left the workspace) "
        "and error runs count as not passed. Intervals are "
        f"{conf} Wilson score intervals of the pass probability.",
        "",
        "| criterion | rule |",
        "|---|---|",
        *(f"| {_cell(c)} | {_cell(rule)} |" for c, rule in s["criteria"].items()),
        "",
        "Fault kinds (runs): " + ", ".join(f"{k} ({n})" for k, n in s["fault_kinds"].items()) + ".",
        "",
    ]
    if s["quantities"]:
        L += ["| sampled quantity | min | max | runs where defined |", "|---|---|---|---|"]
        L += [
            f"| {q} | {_fmt(v['min'], '.4g')} | {_fmt(v['max'], '.4g')} | {v['defined']} |"
            for q, v in s["quantities"].items()
        ]
        L.append("")
    L += [
        "## Pass probability",
        "",
        f"| scheme | runs | passed | P(pass) [{conf} Wilson] | ok | lost | error |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, d in schemes.items():
        p = d["pass_probability"]
        ci = "–" if p is None else f"{p:.2f} [{d['wilson'][0]:.2f}, {d['wilson'][1]:.2f}]"
        st = d["status"]
        L.append(f"| {_cell(name)} | {d['n']} | {d['passed']} | {ci} | {st['ok']} | {st['lost']} | {st['error']} |")
    L += ["", "## By fault kind", "", "| fault kind | " + " | ".join(schemes) + " |", "|---|" + "---|" * len(schemes)]
    for kind in s["fault_kinds"]:
        cells = [_ptext(d["by_fault"][kind]) if kind in d["by_fault"] else "–" for d in schemes.values()]
        L.append(f"| {_cell(kind)} | " + " | ".join(cells) + " |")
    L += ["", "## What breaks each scheme", ""]
    for name, d in schemes.items():
        L.append(f"**{name}**: " + _breaks(d, s["main_metric"]))
        L.append("")
    L += ["## Worst runs", "", f"By `{s['main_metric']}` (lost and error runs first).", ""]
    for name, d in schemes.items():
        L += [f"**{name}**", "", f"| run | fault | status | {s['main_metric']} | reason |", "|---|---|---|---|---|"]
        for w in d["worst_runs"]:
            value, reason = _fmt(w["value"], ".4g"), _cell(w["reason"] or "–")
            L.append(f"| {w['run']} | {_cell(w['fault'])} | {w['status']} | {value} | {reason} |")
        L.append("")
    L += _sensitivity_section(s)
    L += [
        "## Metric distributions",
        "",
        "Finished runs (median / 90 % / 99 % / max); lost and error runs not included.",
        "",
    ]
    L += ["| metric | " + " | ".join(schemes) + " |", "|---|" + "---|" * len(schemes)]
    for m in s["metrics"]:
        cells = []
        for d in schemes.values():
            q = d["metrics"][m]
            cells.append(" / ".join(_fmt(q[k]) for k in ("median", "p90", "p99", "max")))
        L.append(f"| {m} | " + " | ".join(cells) + " |")
    L.append("")
    if s["figures"]:
        L += ["## Figures", ""]
        L += [f"![{Path(f).stem}]({f})" for f in s["figures"]]
        L.append("")
    return "\n".join(L)


def _breaks(d: Mapping[str, Any], metric: str) -> str:
    """One paragraph: breaking fault kinds, most failed criterion, the quantity range with the lowest pass rate."""
    parts = []
    if d["pass_probability"] is None:
        return "no runs."
    if d["breaking_faults"]:
        parts.append(
            "fault kinds whose whole interval lies below the overall pass probability "
            f"{d['pass_probability']:.2f}: "
            + ", ".join(f"{k} {_ptext(d['by_fault'][k])}" for k in d["breaking_faults"])
        )
    else:
        worst = min(d["by_fault"].items(), key=lambda kv: (kv[1]["pass_probability"] or 0.0, kv[0]))
        parts.append(
            f"no fault kind is significantly worse than the overall {d['pass_probability']:.2f} "
            f"(lowest: {worst[0]} {_ptext(worst[1])})"
        )
    failed = {c: n for c, n in d["criteria_failed"].items() if n}
    if failed:
        parts.append("criteria failed: " + ", ".join(f"{c} in {n} runs" for c, n in failed.items()))
    st = d["status"]
    if st["lost"] or st["error"]:
        parts.append(f"{st['lost']} lost and {st['error']} error runs")
    bb = d["by_bin"]
    if bb and bb["bins"]:
        low = min(bb["bins"], key=lambda b: b["pass_probability"] if b["pass_probability"] is not None else 2.0)
        e = d["sensitivity"]["spearman"][bb["quantity"]]
        weak = "" if e["pvalue"] is not None and e["pvalue"] < 0.05 else ", not significant at 5 %"
        parts.append(
            f"{metric} is most sensitive to {bb['quantity']} (Spearman ρ = {e['rho']:+.2f}, {_pvalue(e['pvalue'])}"
            f"{weak}); pass probability per "
            f"quantile bin (equal run counts): "
            + ", ".join(f"[{_fmt(b['low'], '.4g')}, {_fmt(b['high'], '.4g')}] {_ptext(b)}" for b in bb["bins"])
            + f"; lowest in [{_fmt(low['low'], '.4g')}, {_fmt(low['high'], '.4g')}]"
        )
    return "; ".join(parts) + "."


def _per_quantity(schemes: Mapping[str, Any], entries: Any, cell: Any) -> list[str]:
    """A markdown table quantity x scheme: ``entries(d)`` the scheme's quantity -> entry, ``cell(e)`` its text."""
    qs = list(dict.fromkeys(q for d in schemes.values() for q in entries(d)))
    if not qs:
        return []
    L = ["| quantity | " + " | ".join(schemes) + " |", "|---|" + "---|" * len(schemes)]
    for q in qs:
        cells = ["–" if q not in entries(d) else cell(entries(d)[q]) for d in schemes.values()]
        L.append(f"| {q} | " + " | ".join(cells) + " |")
    return [*L, ""]


def _sensitivity_section(s: Mapping[str, Any]) -> list[str]:
    schemes = s["schemes"]
    L = ["## Sensitivity", "", f"Of `{s['main_metric']}`: " + SPEARMAN_METHOD + " (ρ, p-value).", ""]
    L += _per_quantity(
        schemes, lambda d: d["sensitivity"]["spearman"], lambda e: f"{e['rho']:+.2f} ({_pvalue(e['pvalue'])})"
    )
    for name, d in schemes.items():
        for q, why in d["sensitivity"]["skipped"].items():
            L.append(f"- {name}: {q} skipped ({why})")
    with_sobol = {name: d for name, d in schemes.items() if "sobol" in d}
    if with_sobol:
        L += ["", "Sobol': " + next(iter(with_sobol.values()))["sobol"]["method"] + ".", ""]
        L += _per_quantity(
            with_sobol, lambda d: d["sobol"]["S1"], lambda e: f"{e['S1']:.2f} ± {_fmt(e['conf95'], '.2f')}"
        )
        for name, d in with_sobol.items():
            if d["sobol"]["failed_runs_left_out"]:
                L.append(f"- {name}: {d['sobol']['failed_runs_left_out']} lost/error runs left out of S1")
            for q, why in d["sobol"]["skipped"].items():
                L.append(f"- {name}: {q} skipped in S1 ({why})")
    L.append("")
    return L
