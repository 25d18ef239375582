"""The per-run table of a robustness campaign, checked: :class:`Runs` (columns as numpy arrays).

The table (``pyarrow.Table`` or a mapping of column name to values; docs/campaign.md) is checked once,
column by column, with a one-line :class:`~sfjm_sym.campaign.stats.ResultsError` naming the bad column or
row; the analyses of :mod:`sfjm_sym.campaign.results` then read plain arrays.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeAlias

import numpy as np

from sfjm_sym.campaign.stats import ResultsError

if TYPE_CHECKING:
    import pyarrow as pa

__all__ = ["STATUSES", "Runs", "Table", "checked_runs"]

#: the per-run table: a pyarrow.Table, a mapping of column name to values, or an already checked :class:`Runs`
Table: TypeAlias = "pa.Table | Mapping[str, Any] | Runs"

#: the values of the ``status`` column
STATUSES = ("ok", "lost", "error")


class Runs:
    """The per-run table as checked numpy columns.

    Parameters
    ----------
    table : pyarrow.Table or mapping of str to array_like
        The campaign's per-run table (columns as in the module docstring).

    Raises
    ------
    ResultsError
        A required column is missing, a value has the wrong type or is null where it may not be, or a
        (run, scheme) pair occurs twice.

    Examples
    --------
    >>> r = Runs({"run": [0, 1], "scheme": ["a", "a"], "status": ["ok", "lost"], "passed": [True, False],
    ...           "fault": ["none", "sensor-stuck"], "m.theta_l_rms": [0.05, float("nan")]})
    >>> r.schemes, r.metrics, r.n
    (('a',), ('theta_l_rms',), 2)
    """

    def __init__(self, table: pa.Table | Mapping[str, Any]) -> None:
        cols = _columns(table)
        for name in ("run", "scheme", "status", "passed", "fault"):
            if name not in cols:
                raise ResultsError(f"the per-run table has no column {name!r} (columns: {', '.join(cols) or 'none'})")
        self.n = len(cols["run"])
        for name, v in cols.items():
            if len(v) != self.n:
                raise ResultsError(f"column {name!r} has {len(v)} values, column 'run' {self.n}")
        self.run = _ints(cols["run"], "run")
        self.scheme = _strings(cols["scheme"], "scheme")
        self.status = _strings(cols["status"], "status")
        bad = sorted(set(self.status) - set(STATUSES))
        if bad:
            raise ResultsError(f"column 'status' has {bad[0]!r}; valid: {', '.join(STATUSES)}")
        self.passed = _bools(cols["passed"], "passed")
        self.fault = _strings(cols["fault"], "fault")
        self.reason = _strings(cols["reason"], "reason", null="") if "reason" in cols else np.full(self.n, "", object)
        self.criteria = {k[2:]: _bools(v, k) for k, v in cols.items() if k.startswith("c.")}
        self.metric = {k[2:]: _floats(v, k) for k, v in cols.items() if k.startswith("m.")}
        self.quantity = {k[2:]: _floats(v, k) for k, v in cols.items() if k.startswith("q.")}
        pairs = set(zip(self.run.tolist(), self.scheme.tolist()))
        if len(pairs) != self.n:
            raise ResultsError(f"the per-run table has {self.n - len(pairs)} duplicate (run, scheme) row(s)")
        self.failed = self.status != "ok"
        bad_pass = np.flatnonzero(self.failed & self.passed)
        if bad_pass.size:
            i = int(bad_pass[0])
            raise ResultsError(
                f"row {i} (run {self.run[i]}, scheme {self.scheme[i]!r}) has status {self.status[i]!r} and passed "
                "true; a lost or error run cannot pass"
            )
        #: row index of the first row of each run (its sampled quantities and fault, shared by the schemes)
        self.first = np.unique(self.run, return_index=True)[1]
        self.schemes = tuple(dict.fromkeys(self.scheme.tolist()))
        self.metrics = tuple(self.metric)
        self.quantities = tuple(self.quantity)

    def rows(self, scheme: str) -> np.ndarray:
        """Boolean mask of the rows of ``scheme``.

        Parameters
        ----------
        scheme : str
            A scheme of the table.

        Returns
        -------
        numpy.ndarray
            Mask over the rows.

        Raises
        ------
        ResultsError
            The table has no run of ``scheme``.

        Examples
        --------
        >>> Runs({"run": [0], "scheme": ["a"], "status": ["ok"], "passed": [True], "fault": ["none"]}).rows("a")
        array([ True])
        """
        if scheme not in self.schemes:
            raise ResultsError(
                f"no run of scheme {scheme!r} in the table; schemes: {', '.join(self.schemes) or 'none'}"
            )
        return self.scheme == scheme

    def metric_values(self, metric: str) -> np.ndarray:
        """The column of a metric, named with or without its ``m.`` prefix.

        Parameters
        ----------
        metric : str
            Metric name.

        Returns
        -------
        numpy.ndarray
            The float values of all rows.

        Raises
        ------
        ResultsError
            The table has no such metric.

        Examples
        --------
        >>> r = Runs({"run": [0], "scheme": ["a"], "status": ["ok"], "passed": [True], "fault": ["none"],
        ...           "m.u_tv": [4.0]})
        >>> r.metric_values("m.u_tv").tolist()
        [4.0]
        """
        name = metric.removeprefix("m.")
        if name not in self.metric:
            raise ResultsError(f"no metric {metric!r} in the table; metrics: {', '.join(self.metrics) or 'none'}")
        return self.metric[name]


def _columns(table: Any) -> dict[str, np.ndarray]:
    """Column name -> numpy array (object arrays for strings and booleans with nulls)."""
    if hasattr(table, "column_names") and hasattr(table, "column"):
        return {n: table.column(n).to_numpy(zero_copy_only=False) for n in table.column_names}
    if isinstance(table, Mapping):
        return {str(k): np.asarray(v) for k, v in table.items()}
    raise ResultsError(f"the per-run table must be a pyarrow.Table or a mapping of columns, got {type(table).__name__}")


def _ints(v: np.ndarray, name: str) -> np.ndarray:
    if v.dtype.kind in "iu":
        return v.astype(np.int64)
    raise ResultsError(f"column {name!r} must hold integers without nulls, got dtype {v.dtype}")


def _strings(v: np.ndarray, name: str, null: str | None = None) -> np.ndarray:
    """Object array of str; equal strings share one object (a million rows of a few schemes stay small)."""
    out = np.empty(len(v), dtype=object)
    shared: dict[str, str] = {}
    for i, s in enumerate(v.tolist()):
        if s is None and null is not None:
            s = null
        if not isinstance(s, str):
            raise ResultsError(f"column {name!r} must hold strings, got {s!r} in row {i}")
        out[i] = shared.setdefault(s, s)
    return out


def _bools(v: np.ndarray, name: str) -> np.ndarray:
    if v.dtype == bool:
        return v
    vals = v.tolist()
    bad = next((i for i, b in enumerate(vals) if not isinstance(b, (bool, np.bool_))), None)
    if bad is not None:
        raise ResultsError(f"column {name!r} must hold booleans without nulls, got {vals[bad]!r} in row {bad}")
    return np.asarray(vals, dtype=bool)


def _floats(v: np.ndarray, name: str) -> np.ndarray:
    if v.dtype.kind in "fiu":
        return v.astype(float)
    try:
        return np.array([math.nan if x is None else float(x) for x in v.tolist()], dtype=float)
    except (TypeError, ValueError):
        raise ResultsError(f"column {name!r} must hold numbers (NaN or null allowed), got dtype {v.dtype}") from None


def checked_runs(table: Table) -> Runs:
    """``table`` as :class:`Runs` (checked; a :class:`Runs` is returned as it is)."""
    return table if isinstance(table, Runs) else Runs(table)
