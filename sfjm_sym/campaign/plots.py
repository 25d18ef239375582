"""Figures of a robustness campaign (matplotlib, Agg backend): metric ECDFs and histograms, pass probabilities.

Every figure overlays the schemes, labels its axes with units (from the signal table,
:mod:`sfjm_sym.core.layout`), names the campaign in its title and puts the legend outside the axes so
that it covers no curve, as the Sec. IV figures do (:mod:`sfjm_sym.report.figures`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from sfjm_sym.campaign.stats import Proportion
from sfjm_sym.core.layout import X, find

__all__ = ["metric_label", "plot_ecdf", "plot_histogram", "plot_pass_probability"]

#: most points drawn per ECDF curve
ECDF_POINTS = 4000

#: metric name suffix -> label template ({s}: symbol, {e}: " error" for a state, whose metrics are
#: of the tracking error) and unit suffix; longest suffix first
_SUFFIXES = (
    ("_rms_after_fault", "{s} RMS{e} after the fault onset", ""),
    ("_max_abs", "max |{s}{e}|", ""),
    ("_rms", "{s} RMS{e}", ""),
    ("_max", "max |{s}{e}|", ""),
    ("_tv", "{s} total variation per second", "/s"),
)

#: metrics whose name is not <signal><suffix>
_SPECIAL = {"sat_fraction": "share of samples at the actuator limit [1]"}


def metric_label(metric: str) -> str:
    """Axis label of a campaign metric with its unit, e.g. ``"θ_l RMS error after the fault onset [rad]"``.

    The metrics of a state (``theta_l_rms``, ``theta_l_max``) are of its tracking error, as in
    :func:`sfjm_sym.simulation.simulate.metrics`; those of ``u`` are of the input itself.

    Parameters
    ----------
    metric : str
        A metric name (``theta_l_rms``, ``u_tv``, ...), with or without the ``m.`` column prefix.

    Returns
    -------
    str
        ``"<symbol> <statistic> [<unit>]"`` for ``<signal>_<statistic>`` names of the signal table;
        the name itself for a metric the table does not describe.

    Examples
    --------
    >>> metric_label("m.theta_l_rms_after_fault")
    'θ_l RMS error after the fault onset [rad]'
    >>> metric_label("u_tv"), metric_label("u_max_abs"), metric_label("theta_m_max")
    ('u total variation per second [V/s]', 'max |u| [V]', 'max |θ_m error| [rad]')
    >>> metric_label("sat_fraction"), metric_label("mystery")
    ('share of samples at the actuator limit [1]', 'mystery')
    """
    name = metric.removeprefix("m.")
    if name in _SPECIAL:
        return _SPECIAL[name]
    for suffix, template, per in _SUFFIXES:
        if name.endswith(suffix):
            base = name[: -len(suffix)]
            sig = find(base)
            if sig is not None:
                e = " error" if base in X.names else ""
                return f"{template.format(s=sig.symbol, e=e)} [{sig.unit}{per}]"
    return name


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _finish(plt: Any, fig: Any, ax: Any, title: str, path: Path) -> Path:
    """Title, legend outside the axes, grid, PNG at 110 dpi."""
    ax.set_title(title, fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _split(values: ArrayLike, failed: ArrayLike) -> tuple[np.ndarray, int, int]:
    """Finite values of the finished runs, number of failed runs, number of runs where the metric applies."""
    v = np.asarray(values, dtype=float).ravel()
    f = np.asarray(failed, dtype=bool).ravel()
    finite = v[~f & np.isfinite(v)]
    return np.sort(finite), int(np.count_nonzero(f)), int(finite.size + np.count_nonzero(f))


def _log_scale(all_values: list[np.ndarray]) -> bool:
    """Log axis when every value is positive and they span more than two decades."""
    v = np.concatenate(all_values) if all_values else np.zeros(0)
    return bool(v.size and v.min() > 0 and v.max() / v.min() > 100.0)


def _thresholds(ax: Any, thresholds: Sequence[tuple[float, str]]) -> None:
    for value, text in thresholds:
        ax.axvline(value, color="k", ls="--", lw=1.0, label=f"criterion: {text}")


def plot_ecdf(
    path: Path,
    data: Mapping[str, tuple[ArrayLike, ArrayLike]],
    metric: str,
    campaign: str,
    thresholds: Sequence[tuple[float, str]] = (),
) -> Path:
    """Empirical CDF of one metric, one curve per scheme.

    The curve of a scheme is P(metric ≤ x) over its runs where the metric applies (NaN of a finished run
    = not applicable, left out); a lost or error run counts as worse than every x, so the curve ends at
    the share of runs that finished.

    Parameters
    ----------
    path : Path
        The PNG to write.
    data : mapping of str to (array_like, array_like)
        Scheme -> (metric value per run, failed per run: True for lost or error).
    metric : str
        Metric name (for the axis label and its unit).
    campaign : str
        Campaign name for the title.
    thresholds : sequence of (float, str)
        Pass thresholds on this metric, drawn as dashed vertical lines with their rule.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> d = {"a": ([0.1, 0.2, float("nan")], [False, False, True])}
    >>> plot_ecdf(Path(tempfile.mkdtemp()) / "e.png", d, "theta_l_rms", "demo").stat().st_size > 0
    True
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.6, 3.6))
    finite_all = []
    for scheme, (values, failed) in data.items():
        v, nfail, n = _split(values, failed)
        finite_all.append(v)
        if n == 0:
            continue
        y = np.arange(1, v.size + 1) / n
        if v.size > ECDF_POINTS:  # thin a large campaign's curve: the drawn steps are within 1/ECDF_POINTS
            keep = np.unique(np.linspace(0, v.size - 1, ECDF_POINTS).astype(np.int64))
            v, y = v[keep], y[keep]
        tail = f", {nfail} lost/error" if nfail else ""
        if v.size:
            ax.step(np.r_[v[0], v], np.r_[0.0, y], where="post", lw=1.2, label=f"{scheme} ({n} runs{tail})")
        else:
            ax.plot([], [], label=f"{scheme} ({n} runs{tail}: none finished)")
    if _log_scale(finite_all):
        ax.set_xscale("log")
    _thresholds(ax, thresholds)
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel(metric_label(metric))
    ax.set_ylabel("share of runs with value ≤ x")
    return _finish(
        plt, fig, ax, f"{campaign}: ECDF of {metric.removeprefix('m.')} (lost/error runs count as worse)", path
    )


def plot_histogram(
    path: Path,
    data: Mapping[str, tuple[ArrayLike, ArrayLike]],
    metric: str,
    campaign: str,
    thresholds: Sequence[tuple[float, str]] = (),
    bins: int = 40,
) -> Path:
    """Histogram of one metric over the finished runs, the schemes overlaid on common bins.

    Parameters
    ----------
    path : Path
        The PNG to write.
    data : mapping of str to (array_like, array_like)
        Scheme -> (metric value per run, failed per run); failed runs are counted in the legend only.
    metric : str
        Metric name (axis label and unit).
    campaign : str
        Campaign name for the title.
    thresholds : sequence of (float, str)
        Pass thresholds on this metric (dashed vertical lines).
    bins : int
        Number of bins (logarithmic when the values span more than two decades).

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> d = {"a": ([0.1, 0.2, 0.4], [False, False, False]), "b": ([0.3, 0.5, 0.0], [False, False, True])}
    >>> plot_histogram(Path(tempfile.mkdtemp()) / "h.png", d, "u_tv", "demo").stat().st_size > 0
    True
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8.6, 3.6))
    split = {s: _split(v, f) for s, (v, f) in data.items()}
    finite_all = [v for v, _, _ in split.values()]
    log = _log_scale(finite_all)
    allv = np.concatenate(finite_all) if finite_all else np.zeros(0)
    if allv.size:
        lo, hi = float(allv.min()), float(allv.max())
        if hi == lo:
            lo, hi = lo - 0.5 * (abs(lo) or 1.0), hi + 0.5 * (abs(hi) or 1.0)
        edges = np.geomspace(lo, hi, bins + 1) if log else np.linspace(lo, hi, bins + 1)
        for scheme, (v, nfail, _) in split.items():
            tail = f"; {nfail} lost/error not shown" if nfail else ""
            ax.hist(v, bins=edges, histtype="step", lw=1.3, label=f"{scheme} ({v.size} runs{tail})")
    if log:
        ax.set_xscale("log")
    _thresholds(ax, thresholds)
    ax.set_xlabel(metric_label(metric))
    ax.set_ylabel("runs per bin")
    return _finish(plt, fig, ax, f"{campaign}: histogram of {metric.removeprefix('m.')}", path)


def plot_pass_probability(
    path: Path,
    groups: Sequence[str],
    data: Mapping[str, Sequence[Proportion]],
    campaign: str,
    what: str = "fault kind",
) -> Path:
    """Bar chart of pass probabilities per group and scheme, the Wilson intervals as error bars.

    Parameters
    ----------
    path : Path
        The PNG to write.
    groups : sequence of str
        Group labels on the x axis (e.g. ``"all"`` and the fault kinds).
    data : mapping of str to sequence of Proportion
        Scheme -> one :class:`~sfjm_sym.campaign.stats.Proportion` per group (empty groups get no bar).
    campaign : str
        Campaign name for the title.
    what : str
        What the groups are, for the axis label.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> from sfjm_sym.campaign.stats import proportion
    >>> d = {"a": [proportion([1, 1, 0]), proportion([0, 0])]}
    >>> plot_pass_probability(Path(tempfile.mkdtemp()) / "p.png", ["all", "bias"], d, "demo").stat().st_size > 0
    True
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(groups) + 3.0), 3.8))
    ns = max(len(data), 1)
    width = 0.8 / ns
    x = np.arange(len(groups))
    for j, (scheme, props) in enumerate(data.items()):
        pos, h, err_lo, err_hi = [], [], [], []
        for i, p in enumerate(props):
            if p.probability is None or p.interval is None:
                continue
            pos.append(x[i] - 0.4 + width * (j + 0.5))
            h.append(p.probability)
            err_lo.append(p.probability - p.interval[0])
            err_hi.append(p.interval[1] - p.probability)
        bars = ax.bar(pos, h, width=width * 0.95, yerr=[err_lo, err_hi], capsize=3, label=scheme)
        ax.bar_label(bars, fmt="%.2f", fontsize=6, padding=1)
    ax.set_xticks(x)
    ax.set_xticklabels(groups, rotation=30, ha="right", fontsize=8)
    ax.set_ylim(0.0, 1.05)
    ax.set_xlabel(what)
    ax.set_ylabel("pass probability [1]")
    conf = next((p.confidence for ps in data.values() for p in ps), 0.95)
    return _finish(plt, fig, ax, f"{campaign}: pass probability by {what}, {conf * 100:g} % Wilson intervals", path)
