"""Statistics of a robustness campaign on plain arrays: Wilson intervals, rank correlations, RBD-FAST, bins.

These functions know nothing of the per-run table; :mod:`sfjm_sym.campaign.results` selects the
columns and calls them.  Conventions shared by all of them:

- a *failed* run (status ``lost`` or ``error``) has no trustworthy metric value, but it is worse than
  every run that finished; where only the order of the values matters (ranks, the worst runs) it is
  ranked above every finite value (:func:`rank_worst_last`);
- ``NaN`` in a finished run means *not applicable* (e.g. an after-fault metric of a fault-free run,
  the onset of a fault kind that has none) and the run is left out of that statistic.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.stats import norm, spearmanr

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.extras import MissingExtraError

__all__ = [
    "SOBOL_METHOD",
    "SPEARMAN_METHOD",
    "Proportion",
    "ResultsError",
    "Spearman",
    "proportion",
    "quantile_bins",
    "rank_worst_last",
    "rbd_fast_s1",
    "spearman_each",
    "wilson_interval",
]

#: how :func:`spearman_each` is described in the summary and the report
SPEARMAN_METHOD = (
    "Spearman rank correlation (scipy.stats.spearmanr) of the metric with each sampled quantity over the "
    "scheme's runs where both are defined; lost and error runs rank as worse than every finished run"
)
#: how :func:`rbd_fast_s1` is described in the summary and the report
SOBOL_METHOD = (
    "first-order Sobol' index S1 estimated by RBD-FAST (SALib.analyze.rbd_fast, M = {m} harmonics, bias-"
    "corrected) from the campaign's random samples (not a Saltelli design), one quantity at a time over the "
    "finished runs where it and the metric are finite; ±: SALib's bootstrap 95 % half-width"
)

#: fewest (x, y) pairs a rank correlation is computed from
MIN_PAIRS = 3


class ResultsError(SfjmError):
    """A campaign's results cannot be analysed as asked (bad table, unknown scheme or metric, bad count)."""


def _count(value: Any, what: str) -> int:
    """``value`` as a non-negative int (bool refused), else :class:`ResultsError` naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ResultsError(f"{what} must be an integer, got {value!r}")
    if value < 0:
        raise ResultsError(f"{what} must be >= 0, got {value}")
    return int(value)


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion ``successes / n``.

    With ``z`` the two-sided normal quantile of ``confidence`` and ``p = successes / n``, the bounds are
    ``(p + z²/2n ± z √(p(1−p)/n + z²/4n²)) / (1 + z²/n)``; the lower bound is exactly 0 when
    ``successes = 0`` and the upper exactly 1 when ``successes = n``.  Unlike the normal (Wald) interval it
    stays inside [0, 1] and keeps its coverage near 0 and 1, where a robust controller's failure rate sits.

    Parameters
    ----------
    successes : int
        Number of successes (passed runs), ``0 <= successes <= n``.
    n : int
        Number of trials (runs), ``n >= 1``.
    confidence : float
        Confidence level in (0, 1) (default 0.95).

    Returns
    -------
    tuple of float
        ``(low, high)``.

    Raises
    ------
    ResultsError
        ``n = 0`` (no runs: no interval), counts that are not integers or out of range, a confidence
        outside (0, 1).

    Examples
    --------
    >>> lo, hi = wilson_interval(3, 10)
    >>> round(lo, 4), round(hi, 4)
    (0.1078, 0.6032)
    >>> wilson_interval(0, 10)[0], wilson_interval(10, 10)[1]
    (0.0, 1.0)
    """
    k = _count(successes, "successes")
    n = _count(n, "n")
    if n == 0:
        raise ResultsError("a Wilson interval needs n >= 1 trials, got n = 0 (no runs of this group)")
    if k > n:
        raise ResultsError(f"successes must be <= n, got successes = {k} > n = {n}")
    if isinstance(confidence, bool) or not isinstance(confidence, (int, float)) or not 0.0 < confidence < 1.0:
        raise ResultsError(f"confidence must be a number in (0, 1), got {confidence!r}")
    z = float(norm.ppf(0.5 + confidence / 2.0))
    p = k / n
    z2n = z * z / n
    centre = (p + z2n / 2.0) / (1.0 + z2n)
    half = z * math.sqrt(p * (1.0 - p) / n + z2n / (4.0 * n)) / (1.0 + z2n)
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return lo, hi


@dataclass(frozen=True)
class Proportion:
    """A pass count with its probability and Wilson interval.

    Parameters
    ----------
    n : int
        Runs in the group.
    passed : int
        Runs that passed.
    probability : float or None
        ``passed / n`` (None when ``n = 0``).
    interval : tuple of float, or None
        Wilson interval at ``confidence`` (None when ``n = 0``).
    confidence : float
        Confidence level of ``interval``.
    """

    n: int
    passed: int
    probability: float | None
    interval: tuple[float, float] | None
    confidence: float

    def as_dict(self) -> dict[str, Any]:
        """JSON form: ``n``, ``passed``, ``pass_probability``, ``wilson`` ([low, high] or None).

        Returns
        -------
        dict
            The fields under their summary names.

        Examples
        --------
        >>> proportion([True, False]).as_dict()["pass_probability"]
        0.5
        """
        return {
            "n": self.n,
            "passed": self.passed,
            "pass_probability": self.probability,
            "wilson": None if self.interval is None else list(self.interval),
        }


def proportion(passed: ArrayLike, confidence: float = 0.95) -> Proportion:
    """The pass probability of a group of runs with its Wilson interval.

    Parameters
    ----------
    passed : array_like of bool
        One entry per run (lost and error runs are entries that did not pass).
    confidence : float
        Confidence level of the interval (default 0.95).

    Returns
    -------
    Proportion
        Counts, probability and interval (both None for an empty group).

    Examples
    --------
    >>> p = proportion([True, True, False])
    >>> p.n, p.passed, round(p.probability, 3)
    (3, 2, 0.667)
    """
    a = np.asarray(passed, dtype=bool).ravel()
    n, k = int(a.size), int(np.count_nonzero(a))
    if n == 0:
        return Proportion(0, 0, None, None, confidence)
    return Proportion(n, k, k / n, wilson_interval(k, n, confidence), confidence)


def rank_worst_last(values: ArrayLike, failed: ArrayLike) -> NDArray[np.float64]:
    """The metric with every failed run replaced by a value above all finite ones (rank-equivalent to +∞).

    Parameters
    ----------
    values : array_like of float
        Metric per run (larger is worse; NaN allowed).
    failed : array_like of bool
        True for lost or error runs.

    Returns
    -------
    numpy.ndarray
        A float copy of ``values``; failed runs get ``max(finite values) + 1`` (1 if none is finite);
        NaN of runs that finished stays NaN (not applicable).

    Examples
    --------
    >>> rank_worst_last([0.1, float("nan"), 0.3], [False, True, False]).tolist()
    [0.1, 1.3, 0.3]
    """
    v = np.array(values, dtype=float).ravel()
    f = np.asarray(failed, dtype=bool).ravel()
    finite = v[np.isfinite(v) & ~f]
    v[f] = (float(finite.max()) if finite.size else 0.0) + 1.0
    return v


def _pairs(
    y: ArrayLike, columns: Mapping[str, ArrayLike], need: int, what: str
) -> Iterator[tuple[str, NDArray[np.float64], NDArray[np.float64], str | None]]:
    """Per column: its name, the (x, y) pairs where both are finite, and why they cannot be used (or None).

    Unusable: the column is NaN everywhere, fewer than ``need`` pairs, x or y constant over the pairs.
    """
    yv = np.asarray(y, dtype=float).ravel()
    for name, col in columns.items():
        x = np.asarray(col, dtype=float).ravel()
        if x.shape != yv.shape:
            raise ResultsError(f"column {name!r} has {x.size} values, the metric {yv.size}")
        ok = np.isfinite(x) & np.isfinite(yv)
        xs, ys = x[ok], yv[ok]
        n = xs.size
        why = None
        if not np.any(np.isfinite(x)):
            why = "no value in any run (all NaN)"
        elif n < need:
            why = f"only {n} run(s) where it and the metric are defined ({what} needs {need})"
        elif np.ptp(xs) == 0.0:
            why = f"constant ({xs[0]:.6g}) over the {n} runs where it and the metric are defined"
        elif np.ptp(ys) == 0.0:
            why = f"the metric is constant over the {n} runs where this quantity is defined"
        yield name, xs, ys, why


@dataclass(frozen=True)
class Spearman:
    """Spearman rank correlation of a metric with one sampled quantity.

    Parameters
    ----------
    rho : float
        Rank correlation coefficient in [-1, 1].
    pvalue : float
        Two-sided p-value of scipy.stats.spearmanr (no correlation as the null hypothesis).
    n : int
        Number of (quantity, metric) pairs used.
    """

    rho: float
    pvalue: float
    n: int


def spearman_each(y: ArrayLike, columns: Mapping[str, ArrayLike]) -> tuple[dict[str, Spearman], dict[str, str]]:
    """Spearman rank correlation of ``y`` with each column (scipy.stats.spearmanr), pairs with NaN left out.

    Parameters
    ----------
    y : array_like of float
        The metric per run (failed runs already ranked by :func:`rank_worst_last`; NaN = not applicable).
    columns : mapping of str to array_like of float
        Sampled quantity per run, same length as ``y`` (NaN where the quantity does not apply to the run).

    Returns
    -------
    correlations : dict of str to Spearman
        One entry per column that could be correlated.
    skipped : dict of str to str
        The other columns with the reason (all NaN, constant, fewer than 3 pairs).

    Examples
    --------
    >>> res, skipped = spearman_each([1.0, 2.0, 3.0, 4.0], {"a": [1, 2, 3, 5], "c": [7, 7, 7, 7]})
    >>> res["a"].rho, skipped["c"]
    (1.0, 'constant (7) over the 4 runs where it and the metric are defined')
    """
    out: dict[str, Spearman] = {}
    skipped: dict[str, str] = {}
    for name, xs, ys, why in _pairs(y, columns, MIN_PAIRS, "a rank correlation"):
        if why:
            skipped[name] = why
        else:
            res = spearmanr(xs, ys)
            out[name] = Spearman(float(res.statistic), float(res.pvalue), xs.size)
    return out, skipped


def rbd_fast_s1(
    y: ArrayLike,
    columns: Mapping[str, ArrayLike],
    *,
    harmonics: int = 10,
    resamples: int = 100,
    seed: int = 0,
) -> tuple[dict[str, tuple[float, float, int]], dict[str, str]]:
    """First-order Sobol' index S1 of ``y`` to each column, estimated by RBD-FAST from the given samples.

    SALib's ``sobol.analyze`` needs a Saltelli design, which the independent random samples of a
    campaign are not; RBD-FAST (``SALib.analyze.rbd_fast``, Tarantola et al. 2006 with the bias
    correction of Tissot & Prieur 2012) estimates S1 = Var(E[Y | X_i]) / Var(Y) from any sample by
    ordering the runs along X_i and reading the first ``harmonics`` Fourier harmonics of Y.  Each S1
    uses the runs where X_i and Y are finite (RBD-FAST treats the factors one at a time, so this is the
    same estimator on that subset); the confidence half-width is SALib's bootstrap (95 %).

    Parameters
    ----------
    y : array_like of float
        Output per run; must be finite to enter (failed runs are NaN and left out: a variance needs values).
    columns : mapping of str to array_like of float
        Sampled quantity per run (NaN where not applicable).
    harmonics : int
        RBD-FAST's interference parameter M (default 10).
    resamples : int
        Bootstrap resamples of the confidence half-width (default 100).
    seed : int
        Seed of the bootstrap (the result is deterministic).

    Returns
    -------
    indices : dict of str to (float, float, int)
        ``(S1, half-width of its 95 % interval, runs used)`` per column.
    skipped : dict of str to str
        Columns without an index and why (constant, too few runs: RBD-FAST needs more than 4 M).

    Raises
    ------
    MissingExtraError
        SALib is not installed.

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> x1, x2 = rng.uniform(size=2000), rng.uniform(size=2000)
    >>> s1, _ = rbd_fast_s1(x1, {"x1": x1, "x2": x2})
    >>> s1["x1"][0] > 0.95, abs(s1["x2"][0]) < 0.05
    (True, True)
    """
    try:
        from SALib.analyze import rbd_fast
    except ImportError:
        raise MissingExtraError(
            "SALib is not installed (needed for Sobol' indices): pip install 'sfjm-sym[sensitivity]'"
            " (or 'sfjm-sym[all]')"
        ) from None
    out: dict[str, tuple[float, float, int]] = {}
    skipped: dict[str, str] = {}
    for name, xs, ys, why in _pairs(y, columns, 4 * harmonics + 1, f"RBD-FAST with M = {harmonics}"):
        if why:
            skipped[name] = why
            continue
        problem = {"num_vars": 1, "names": [name], "bounds": [[float(xs.min()), float(xs.max())]]}
        si = rbd_fast.analyze(
            problem, xs[:, None], ys, M=harmonics, num_resamples=resamples, seed=seed, print_to_console=False
        )
        out[name] = (float(si["S1"][0]), float(si["S1_conf"][0]), xs.size)
    return out, skipped


def quantile_bins(
    x: ArrayLike, bins: int = 4, of: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Edges of ``bins`` equal-count bins of the finite values of ``of`` (default ``x``) and the bin of each ``x``.

    Parameters
    ----------
    x : array_like of float
        Values to put in bins (NaN: no bin; values outside the edges go to the first or last bin).
    bins : int
        Number of quantile bins asked (fewer when the values have fewer distinct quantiles; default 4).
    of : array_like of float, optional
        The values whose quantiles are the edges (e.g. one value per run when ``x`` has a row per run and
        scheme); default ``x``.

    Returns
    -------
    edges : numpy.ndarray
        Increasing bin edges (``len(edges) - 1`` bins, the last one closed; empty without a finite value).
    which : numpy.ndarray
        Bin index per value of ``x``, -1 for NaN.

    Examples
    --------
    >>> edges, which = quantile_bins([0.0, 1.0, 2.0, 3.0, float("nan")], bins=2)
    >>> edges.tolist(), which.tolist()
    ([0.0, 1.5, 3.0], [0, 0, 1, 1, -1])
    """
    nb = _count(bins, "bins")
    if nb < 1:
        raise ResultsError(f"bins must be >= 1, got {bins}")
    v = np.asarray(x, dtype=float).ravel()
    ref = v if of is None else np.asarray(of, dtype=float).ravel()
    ref = ref[np.isfinite(ref)]
    ok = np.isfinite(v)
    which = np.full(v.shape, -1, dtype=np.int64)
    if not ref.size:
        return np.zeros(0), which
    edges = np.unique(np.quantile(ref, np.linspace(0.0, 1.0, nb + 1)))
    if edges.size == 1:
        edges = np.array([edges[0], edges[0]])
    which[ok] = np.clip(np.searchsorted(edges, v[ok], side="right") - 1, 0, edges.size - 2)
    return edges, which
