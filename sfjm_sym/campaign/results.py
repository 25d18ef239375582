"""Results of a finished robustness campaign: pass probabilities, worst runs, sensitivities, summary and report.

The input is the campaign's per-run table (a ``pyarrow.Table``, or a mapping of column name to
values with the same columns), one row per (run, scheme):

==================  ===========  ==========================================================
column              type         meaning
==================  ===========  ==========================================================
``run``             int          run index (its random draws are ``SeedSequence(seed).spawn``'s)
``scheme``          str          controller scheme
``status``          str          ``ok``, ``lost`` (left the workspace) or ``error``
``passed``          bool         all pass criteria hold
``reason``          str          why it did not pass (empty if it did); optional
``fault``           str          fault kind of the run (``none`` without one)
``c.<criterion>``   bool         one pass criterion
``m.<metric>``      float        a metric (NaN: lost/error run, or not applicable)
``q.<quantity>``    float        a sampled quantity (NaN where it does not apply)
==================  ===========  ==========================================================

Lost and error runs count as runs that did not pass (the denominator of every pass probability is
all runs of the group); in rankings they are worse than any run that finished.
:func:`write_results` writes ``summary.json``, ``report.md`` and ``figures/*.png``.  The table is
checked by :mod:`sfjm_sym.campaign.runs`, the statistics are :mod:`sfjm_sym.campaign.stats`, the
figures :mod:`sfjm_sym.campaign.plots` and the markdown :mod:`sfjm_sym.campaign.markdown`.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from sfjm_sym.campaign import plots
from sfjm_sym.campaign.markdown import render_report
from sfjm_sym.campaign.runs import STATUSES, Runs, Table, checked_runs
from sfjm_sym.campaign.stats import (
    SOBOL_METHOD,
    SPEARMAN_METHOD,
    Proportion,
    ResultsError,
    proportion,
    quantile_bins,
    rank_worst_last,
    rbd_fast_s1,
    spearman_each,
    wilson_interval,
)

if TYPE_CHECKING:
    pass

__all__ = [
    "ResultsError",
    "Runs",
    "pass_by_bin",
    "pass_by_fault",
    "render_report",
    "sensitivity",
    "sobol_indices",
    "status_counts",
    "summarize",
    "wilson_interval",
    "worst_runs",
    "write_results",
]

#: confidence level of every interval
CONFIDENCE = 0.95
#: worst runs listed per scheme in the summary
WORST = 5
#: quantile bins of the most sensitive quantity
BINS = 4


def _k(k: Any) -> int:
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 0:
        raise ResultsError(f"k must be an integer >= 0, got {k!r}")
    return int(k)


def _worst_order(r: Runs, scheme: str, metric: str) -> np.ndarray:
    """Row indices of ``scheme``, worst first: lost/error, then by descending metric (NaN last), then run."""
    idx = np.flatnonzero(r.rows(scheme))
    v = r.metric_values(metric)[idx]
    nan = ~np.isfinite(v)
    key = np.where(nan, 0.0, -v)
    return idx[np.lexsort((r.run[idx], key, nan, ~r.failed[idx]))]


def worst_runs(table: Table, scheme: str, metric: str, k: int) -> list[int]:
    """Run indices of the ``k`` worst runs of ``scheme`` by ``metric``.

    Lost and error runs come first, then the finished runs by descending metric; finished runs whose
    metric is NaN (not applicable) come last; ties are broken by ascending run index.

    Parameters
    ----------
    table : pyarrow.Table or mapping
        The per-run table.
    scheme : str
        A scheme of the table.
    metric : str
        A metric of the table (``theta_l_rms`` or ``m.theta_l_rms``); larger is worse.
    k : int
        How many (fewer if the scheme has fewer runs).

    Returns
    -------
    list of int
        The run indices, worst first.

    Raises
    ------
    ResultsError
        Unknown scheme or metric, ``k`` not an integer ≥ 0, or a malformed table.

    Examples
    --------
    >>> t = {"run": [0, 1, 2, 3], "scheme": ["a"] * 4, "status": ["ok", "lost", "ok", "ok"],
    ...      "passed": [True, False, False, True], "fault": ["none"] * 4,
    ...      "m.theta_l_rms": [0.1, float("nan"), 0.5, 0.1]}
    >>> worst_runs(t, "a", "theta_l_rms", 3)
    [1, 2, 0]
    """
    r = checked_runs(table)
    order = _worst_order(r, scheme, metric)[: _k(k)]
    return [int(x) for x in r.run[order]]


def _ranked(r: Runs, scheme: str, metric: str) -> tuple[np.ndarray, np.ndarray]:
    rows = r.rows(scheme)
    return rows, rank_worst_last(r.metric_values(metric)[rows], r.failed[rows])


def sensitivity(table: Table, scheme: str, metric: str, *, notes: list[str] | None = None) -> dict[str, float]:
    """Spearman rank correlation of ``metric`` with each sampled quantity ``q.*``, over the runs of ``scheme``.

    Each correlation uses the runs where the quantity is defined (not NaN) and the metric is defined
    or the run failed: a lost or error run ranks above every finished run (worse), so a quantity that
    makes runs fail correlates positively.  Quantities that are all NaN, constant, or defined on fewer
    than 3 runs are skipped with a note.

    Parameters
    ----------
    table : pyarrow.Table or mapping
        The per-run table.
    scheme : str
        A scheme of the table.
    metric : str
        A metric (larger is worse).
    notes : list of str, optional
        Receives one ``"q.<name>: skipped, <reason>"`` line per skipped quantity.

    Returns
    -------
    dict of str to float
        Quantity name (without ``q.``) -> Spearman's ρ in [-1, 1].

    Examples
    --------
    >>> t = {"run": [0, 1, 2, 3], "scheme": ["a"] * 4, "status": ["ok"] * 4, "passed": [True] * 4,
    ...      "fault": ["none"] * 4, "m.u_tv": [1.0, 2.0, 3.0, 4.0], "q.a41": [18.0, 19.0, 20.0, 21.0],
    ...      "q.k": [0.2, 0.2, 0.2, 0.2]}
    >>> notes = []
    >>> sensitivity(t, "a", "u_tv", notes=notes), notes
    ({'a41': 1.0}, ['q.k: skipped, constant (0.2) over the 4 runs where it and the metric are defined'])
    """
    res, skipped = _spearman(checked_runs(table), scheme, metric)
    if notes is not None:
        notes.extend(f"q.{q}: skipped, {why}" for q, why in skipped.items())
    return {q: s.rho for q, s in res.items()}


def _spearman(r: Runs, scheme: str, metric: str) -> tuple[dict[str, Any], dict[str, str]]:
    rows, y = _ranked(r, scheme, metric)
    return spearman_each(y, {q: v[rows] for q, v in r.quantity.items()})


def sobol_indices(
    table: Table, scheme: str, metric: str, *, harmonics: int = 10, notes: list[str] | None = None
) -> dict[str, float]:
    """First-order Sobol' index S1 of ``metric`` to each sampled quantity, estimated by RBD-FAST (SALib).

    SALib's ``sobol.analyze`` needs a Saltelli design and the campaign's runs are independent random
    samples, so this uses RBD-FAST (``SALib.analyze.rbd_fast``), which accepts given samples: S1 =
    Var(E[metric | q]) / Var(metric), estimated one quantity at a time from the runs of ``scheme`` that
    finished with a finite metric and a defined quantity (a variance needs values: lost and error runs
    are left out, see :func:`sfjm_sym.campaign.stats.rbd_fast_s1`).

    Parameters
    ----------
    table : pyarrow.Table or mapping
        The per-run table.
    scheme : str
        A scheme of the table.
    metric : str
        A metric.
    harmonics : int
        RBD-FAST's number of harmonics M (default 10; needs more than 4 M runs).
    notes : list of str, optional
        Receives one line per skipped quantity and one on the excluded failed runs.

    Returns
    -------
    dict of str to float
        Quantity name -> S1 (about 0 to 1; small negative values are estimation noise).

    Raises
    ------
    MissingExtraError
        SALib is not installed (``pip install 'sfjm-sym[sensitivity]'``).

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> q = rng.uniform(size=500)
    >>> t = {"run": np.arange(500), "scheme": ["a"] * 500, "status": ["ok"] * 500, "passed": [True] * 500,
    ...      "fault": ["none"] * 500, "m.u_tv": q**2, "q.a41": q, "q.k": rng.uniform(size=500)}
    >>> s = sobol_indices(t, "a", "u_tv")
    >>> s["a41"] > 0.9, abs(s["k"]) < 0.1
    (True, True)
    """
    res, skipped, nfail = _sobol(checked_runs(table), scheme, metric, harmonics)
    if notes is not None:
        if nfail:
            notes.append(f"{nfail} lost/error run(s) left out (a variance-based index needs finite values)")
        notes.extend(f"q.{q}: skipped, {why}" for q, why in skipped.items())
    return {q: s1 for q, (s1, _, _) in res.items()}


def _sobol(r: Runs, scheme: str, metric: str, harmonics: int) -> tuple[dict[str, Any], dict[str, str], int]:
    rows = r.rows(scheme)
    y = np.where(r.failed[rows], np.nan, r.metric_values(metric)[rows])
    res, skipped = rbd_fast_s1(y, {q: v[rows] for q, v in r.quantity.items()}, harmonics=harmonics)
    return res, skipped, int(np.count_nonzero(r.failed[rows]))


def status_counts(table: Table, scheme: str) -> dict[str, int]:
    """Number of runs of ``scheme`` per status (``ok``, ``lost``, ``error``; zeros included).

    Parameters
    ----------
    table : pyarrow.Table or mapping
        The per-run table.
    scheme : str
        A scheme of the table.

    Returns
    -------
    dict of str to int
        Status -> count.

    Examples
    --------
    >>> status_counts({"run": [0, 1], "scheme": ["a", "a"], "status": ["ok", "lost"], "passed": [True, False],
    ...                "fault": ["none", "none"]}, "a")
    {'ok': 1, 'lost': 1, 'error': 0}
    """
    r = checked_runs(table)
    st = r.status[r.rows(scheme)]
    return {s: int(np.count_nonzero(st == s)) for s in STATUSES}


def pass_by_fault(table: Table, scheme: str, confidence: float = CONFIDENCE) -> dict[str, Proportion]:
    """Pass probability of ``scheme`` per fault kind, with Wilson intervals.

    Parameters
    ----------
    table : pyarrow.Table or mapping
        The per-run table.
    scheme : str
        A scheme of the table.
    confidence : float
        Confidence level of the intervals.

    Returns
    -------
    dict of str to Proportion
        Fault kind -> pass count, probability and interval, kinds in order of first appearance.

    Examples
    --------
    >>> t = {"run": [0, 1, 2], "scheme": ["a"] * 3, "status": ["ok"] * 3, "passed": [True, False, True],
    ...      "fault": ["none", "sensor-stuck", "none"]}
    >>> {k: p.passed for k, p in pass_by_fault(t, "a").items()}
    {'none': 2, 'sensor-stuck': 0}
    """
    r = checked_runs(table)
    rows = r.rows(scheme)
    kinds = dict.fromkeys(r.fault[rows].tolist())
    return {kind: proportion(r.passed[rows & (r.fault == kind)], confidence) for kind in kinds}


def pass_by_bin(
    table: Table, scheme: str, quantity: str, bins: int = BINS, confidence: float = CONFIDENCE
) -> list[dict[str, Any]]:
    """Pass probability of ``scheme`` in each quantile bin of one sampled quantity.

    The bins are quantiles of the quantity over all runs of the campaign (one value per run), so every
    scheme gets the same bins; runs where the quantity is NaN (not applicable) are in no bin.

    Parameters
    ----------
    table : pyarrow.Table or mapping
        The per-run table.
    scheme : str
        A scheme of the table.
    quantity : str
        A sampled quantity (``a41`` or ``q.a41``).
    bins : int
        Number of equal-count bins (fewer when the quantity has fewer distinct values).
    confidence : float
        Confidence level of the intervals.

    Returns
    -------
    list of dict
        Per bin: ``low``, ``high`` (the last bin includes ``high``) and the :class:`Proportion` ``pass``.

    Raises
    ------
    ResultsError
        The table has no such quantity.

    Examples
    --------
    >>> t = {"run": [0, 1, 2, 3], "scheme": ["a"] * 4, "status": ["ok"] * 4, "passed": [True, True, False, False],
    ...      "fault": ["none"] * 4, "q.a41": [1.0, 2.0, 3.0, 4.0]}
    >>> [(b["low"], b["high"], b["pass"].passed) for b in pass_by_bin(t, "a", "a41", bins=2)]
    [(1.0, 2.5, 2), (2.5, 4.0, 0)]
    """
    r = checked_runs(table)
    rows = r.rows(scheme)
    name = quantity.removeprefix("q.")
    if name not in r.quantity:
        raise ResultsError(f"no quantity {quantity!r} in the table; quantities: {', '.join(r.quantities) or 'none'}")
    edges, which = quantile_bins(r.quantity[name][rows], bins, of=r.quantity[name][r.first])
    passed = r.passed[rows]
    return [
        {"low": float(edges[b]), "high": float(edges[b + 1]), "pass": proportion(passed[which == b], confidence)}
        for b in range(max(edges.size - 1, 0))
    ]


def _clean(obj: Any) -> Any:
    """JSON-safe copy: numpy scalars to Python, NaN and ±inf to None, tuples to lists."""
    if isinstance(obj, Proportion):
        return _clean(obj.as_dict())
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [_clean(v) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    return obj


_RULE = re.compile(r"^\s*(?:m\.)?([A-Za-z_][\w.]*)\s*(<=|<|>=|>)\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)")


def _thresholds(criteria: Mapping[str, str], metric: str) -> list[tuple[float, str]]:
    """(value, rule) of every criterion rule of the form ``<metric> <op> <number> ...``."""
    out = []
    for rule in criteria.values():
        m = _RULE.match(rule)
        if m and m.group(1) == metric.removeprefix("m."):
            out.append((float(m.group(3)), rule))
    return out


def _quantiles(values: np.ndarray, failed: np.ndarray) -> dict[str, Any]:
    v = values[~failed & np.isfinite(values)]
    q = np.quantile(v, [0.5, 0.9, 0.99]) if v.size else [math.nan] * 3
    return {
        "finite": int(v.size),
        "failed": int(np.count_nonzero(failed)),
        "median": q[0],
        "p90": q[1],
        "p99": q[2],
        "max": v.max() if v.size else math.nan,
    }


def _scheme_summary(
    r: Runs, scheme: str, main_metric: str, criteria: Mapping[str, str], sobol: bool, worst: int
) -> dict[str, Any]:
    rows = r.rows(scheme)
    overall = proportion(r.passed[rows], CONFIDENCE)
    by_fault = pass_by_fault(r, scheme)
    breaking = [
        kind
        for kind, p in sorted(by_fault.items(), key=lambda kv: (kv[1].probability or 0.0, kv[0]))
        if p.interval is not None and overall.probability is not None and p.interval[1] < overall.probability
    ]
    order = _worst_order(r, scheme, main_metric)[:worst]
    mv = r.metric_values(main_metric)
    worst_list = [
        {
            "run": int(r.run[i]),
            "status": r.status[i],
            "fault": r.fault[i],
            "value": mv[i],
            "reason": r.reason[i],
        }
        for i in order
    ]
    spear, skipped = _spearman(r, scheme, main_metric)
    top = max(spear, key=lambda q: (abs(spear[q].rho), q), default=None)
    out: dict[str, Any] = {
        **overall.as_dict(),
        "status": status_counts(r, scheme),
        "criteria_failed": {c: int(np.count_nonzero(~r.criteria[c][rows])) for c in criteria},
        "by_fault": by_fault,
        "breaking_faults": breaking,
        "worst_runs": worst_list,
        "sensitivity": {
            "metric": main_metric,
            "method": SPEARMAN_METHOD,
            "spearman": {q: {"rho": s.rho, "pvalue": s.pvalue, "n": s.n} for q, s in spear.items()},
            "skipped": skipped,
        },
        "most_sensitive": top,
        "by_bin": None
        if top is None
        else {
            "quantity": top,
            "bins": [{"low": b["low"], "high": b["high"], **b["pass"].as_dict()} for b in pass_by_bin(r, scheme, top)],
        },
        "metrics": {m: _quantiles(r.metric[m][rows], r.failed[rows]) for m in r.metrics},
    }
    if sobol:
        res, sk, nfail = _sobol(r, scheme, main_metric, 10)
        out["sobol"] = {
            "metric": main_metric,
            "method": SOBOL_METHOD.format(m=10),
            "S1": {q: {"S1": s1, "conf95": c, "n": n} for q, (s1, c, n) in res.items()},
            "skipped": sk,
            "failed_runs_left_out": nfail,
        }
    return out


def summarize(
    table: Table,
    *,
    spec_name: str,
    main_metric: str,
    criteria: Mapping[str, str],
    schemes: Sequence[str],
    sobol: bool = False,
    worst: int = WORST,
) -> dict[str, Any]:
    """The summary of a campaign as a JSON-serializable dict (no NaN: null), without writing anything.

    Parameters
    ----------
    table : pyarrow.Table or mapping
        The per-run table.
    spec_name : str
        Campaign name (titles, report).
    main_metric : str
        The metric the worst runs and the sensitivities are about.
    criteria : mapping of str to str
        Criterion name (its column ``c.<name>``) -> human-readable rule.
    schemes : sequence of str
        The schemes to summarize, in report order (each must have runs in the table).
    sobol : bool
        Also estimate first-order Sobol' indices by RBD-FAST (needs SALib).
    worst : int
        Worst runs listed per scheme.

    Returns
    -------
    dict
        See :func:`write_results` for the keys.

    Raises
    ------
    ResultsError
        Unknown scheme, metric or criterion column, or a malformed table.

    Examples
    --------
    >>> t = {"run": [0, 1], "scheme": ["a", "a"], "status": ["ok", "ok"], "passed": [True, False],
    ...      "fault": ["none", "actuator-bias"], "c.tracking": [True, False], "m.theta_l_rms": [0.05, 0.3]}
    >>> s = summarize(t, spec_name="demo", main_metric="theta_l_rms", criteria={"tracking": "theta_l_rms <= 0.1 rad"},
    ...               schemes=["a"])
    >>> s["schemes"]["a"]["pass_probability"], s["schemes"]["a"]["worst_runs"][0]["run"]
    (0.5, 1)
    """
    r = checked_runs(table)
    if isinstance(schemes, str) or not schemes:
        raise ResultsError(f"schemes must be a non-empty list of scheme names, got {schemes!r}")
    for s in schemes:
        r.rows(s)
    r.metric_values(main_metric)
    main = main_metric.removeprefix("m.")
    missing = [c for c in criteria if c not in r.criteria]
    if missing:
        raise ResultsError(
            f"criterion {missing[0]!r} has no column 'c.{missing[0]}'; criterion columns: "
            f"{', '.join('c.' + c for c in r.criteria) or 'none'}"
        )
    rules = {c: criteria.get(c, f"c.{c}") for c in [*criteria, *(c for c in r.criteria if c not in criteria)]}
    worst = _k(worst)
    first = r.first
    kinds, counts = np.unique(r.fault[first].astype(str), return_counts=True)
    summary = {
        "campaign": spec_name,
        "runs": int(first.size),
        "rows": r.n,
        "confidence": CONFIDENCE,
        "main_metric": main,
        "criteria": rules,
        "fault_kinds": {str(k): int(c) for k, c in zip(kinds, counts)},
        "quantities": {
            q: {
                "min": np.nanmin(v[first]) if np.any(np.isfinite(v[first])) else None,
                "max": np.nanmax(v[first]) if np.any(np.isfinite(v[first])) else None,
                "defined": int(np.count_nonzero(np.isfinite(v[first]))),
            }
            for q, v in r.quantity.items()
        },
        "metrics": list(r.metrics),
        "schemes": {s: _scheme_summary(r, s, main, rules, sobol, worst) for s in schemes},
        "figures": [],
    }
    return _clean(summary)


def _file_part(name: str) -> str:
    """``name`` with every character other than letters, digits, ``.``, ``_`` and ``-`` replaced by ``_``."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", name)


def write_results(
    out: Path,
    table: Table,
    *,
    spec_name: str,
    main_metric: str,
    criteria: Mapping[str, str],
    schemes: Sequence[str],
    sobol: bool = False,
) -> dict[str, Any]:
    """Write ``summary.json``, ``report.md`` and ``figures/*.png`` of a finished campaign under ``out``.

    Figures: ``figures/ecdf_<metric>.png`` and ``figures/hist_<metric>.png`` for every metric (schemes
    overlaid, pass thresholds of the criteria drawn), ``figures/pass_probability.png`` (per scheme, overall
    and per fault kind, Wilson error bars) and ``figures/pass_by_<quantity>.png`` (per quantile bin of each
    scheme's most sensitive quantity).

    Parameters
    ----------
    out : Path
        Output folder (created).
    table : pyarrow.Table or mapping
        The per-run table.
    spec_name : str
        Campaign name.
    main_metric : str
        The metric of the worst runs and the sensitivities.
    criteria : mapping of str to str
        Criterion name (column ``c.<name>``) -> human-readable rule (``"theta_l_rms_after_fault <= 0.1 rad"``;
        a rule ``<metric> <op> <number>`` is also drawn on that metric's figures).
    schemes : sequence of str
        Schemes in report order.
    sobol : bool
        Also estimate first-order Sobol' indices of the main metric by RBD-FAST (needs SALib).

    Returns
    -------
    dict
        The summary (also ``summary.json``; JSON-serializable, null for undefined numbers):
        ``campaign``, ``runs``, ``rows``, ``confidence``, ``main_metric``, ``criteria`` (name -> rule),
        ``fault_kinds`` (kind -> runs), ``quantities`` (name -> ``min``, ``max``, ``defined``),
        ``metrics``, ``figures`` (paths relative to ``out``) and ``schemes``: per scheme ``n``,
        ``passed``, ``pass_probability``, ``wilson`` ([low, high]), ``status`` (ok/lost/error counts),
        ``criteria_failed``, ``by_fault`` (kind -> n, passed, pass_probability, wilson),
        ``breaking_faults``, ``worst_runs`` (run, status, fault, value, reason), ``sensitivity``
        (metric, method, ``spearman`` q -> rho/pvalue/n, ``skipped``), ``most_sensitive``, ``by_bin``
        (quantity, bins with low/high/n/passed/pass_probability/wilson), ``metrics`` (name -> finite,
        failed, median, p90, p99, max) and, with ``sobol``, ``sobol`` (metric, method, ``S1`` q ->
        S1/conf95/n, skipped, failed_runs_left_out).

    Examples
    --------
    >>> import tempfile
    >>> t = {"run": [0, 1, 2], "scheme": ["a"] * 3, "status": ["ok", "ok", "lost"], "passed": [True, False, False],
    ...      "fault": ["none", "sensor-bias", "sensor-bias"], "m.theta_l_rms": [0.05, 0.3, float("nan")]}
    >>> out = Path(tempfile.mkdtemp())
    >>> s = write_results(out, t, spec_name="demo", main_metric="theta_l_rms", criteria={}, schemes=["a"])
    >>> sorted(p.name for p in (out / "figures").iterdir())
    ['ecdf_theta_l_rms.png', 'hist_theta_l_rms.png', 'pass_probability.png']
    """
    r = checked_runs(table)
    summary = summarize(
        r, spec_name=spec_name, main_metric=main_metric, criteria=criteria, schemes=schemes, sobol=sobol
    )
    out = Path(out)
    fig_dir = out / "figures"
    figures: list[Path] = []
    masks = {s: r.rows(s) for s in schemes}
    for m in r.metrics:
        data = {s: (r.metric[m][rows], r.failed[rows]) for s, rows in masks.items()}
        marks = _thresholds(summary["criteria"], m)
        figures.append(plots.plot_ecdf(fig_dir / f"ecdf_{_file_part(m)}.png", data, m, spec_name, marks))
        figures.append(plots.plot_histogram(fig_dir / f"hist_{_file_part(m)}.png", data, m, spec_name, marks))
    kinds = list(summary["fault_kinds"])
    props: dict[str, list[Proportion]] = {}
    for s, rows in masks.items():
        per_kind = pass_by_fault(r, s)
        props[s] = [proportion(r.passed[rows], CONFIDENCE), *(per_kind.get(k, proportion([])) for k in kinds)]
    figures.append(plots.plot_pass_probability(fig_dir / "pass_probability.png", ["all", *kinds], props, spec_name))
    for q in dict.fromkeys(d["most_sensitive"] for d in summary["schemes"].values() if d["most_sensitive"]):
        per_bin = {s: pass_by_bin(r, s, q) for s in schemes}
        first = next(iter(per_bin.values()))
        labels = [f"[{b['low']:.3g}, {b['high']:.3g}]" for b in first]
        bin_props = {s: [b["pass"] for b in bins] for s, bins in per_bin.items()}
        path = fig_dir / f"pass_by_{_file_part(q)}.png"
        figures.append(plots.plot_pass_probability(path, labels, bin_props, spec_name, what=f"{q} (quantile bins)"))
    summary["figures"] = [p.relative_to(out).as_posix() for p in figures]
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")
    (out / "report.md").write_text(render_report(summary))
    return summary
