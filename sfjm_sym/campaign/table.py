"""The per-run table of a campaign: one row per (run, scheme), the interface to :mod:`sfjm_sym.campaign.results`.

=====================  =========  ===============================================================
column                 type       meaning
=====================  =========  ===============================================================
``run``                int64      run index (its draws: ``SeedSequence(seed, spawn_key=(run,))``)
``scheme``             string     controller scheme
``status``             string     ``ok``, ``lost`` (an angle left |θ| ≤ 2π) or ``error`` (diverged,
                                  or the draw is not a valid plant or fault)
``passed``             bool       every criterion holds
``reason``             string     why not (empty if passed): the failed criteria with their values,
                                  or the lost/error message
``fault``              string     the fault library entry (``kind``, ``kind:channel`` for sensors, ``none``)
``c.not_lost``         bool       status is ok
``c.<criterion>``      bool       one criterion of the spec (False for a lost or error run; a NaN
                                  metric of a finished run, e.g. after-fault RMS without a fault, holds)
``m.<metric>``         float64    :data:`~sfjm_sym.campaign.spec.METRICS` (NaN for lost and error runs,
                                  ``theta_l_rms_after_fault`` NaN without a fault)
``q.<name>``           float64    the sampled quantities: ``q.physical.<X>`` factors, normalized
                                  parameters ``q.<a41>``…, ``q.fault.onset``, ``q.fault.duration``
                                  (NaN: permanent), ``q.fault.magnitude`` (NaN: none), NaN if not drawn
=====================  =========  ===============================================================
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from sfjm_sym.campaign.kernel import RunResult
from sfjm_sym.campaign.sampling import RunDraw, quantity_names
from sfjm_sym.campaign.spec import METRICS, CampaignSpec

__all__ = ["batch_columns", "column_names", "schema"]


def column_names(spec: CampaignSpec) -> list[str]:
    """The table's columns in order (module docstring).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.

    Returns
    -------
    list of str
        Column names.
    """
    return (
        ["run", "scheme", "status", "passed", "reason", "fault"]
        + [f"c.{c}" for c in spec.criteria_rules()]
        + [f"m.{m}" for m in METRICS]
        + [f"q.{q}" for q in quantity_names(spec)]
    )


def schema(spec: CampaignSpec) -> Any:
    """The ``pyarrow.Schema`` of the table.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.

    Returns
    -------
    pyarrow.Schema
        The column types of the module docstring.
    """
    import pyarrow as pa

    types = {"run": pa.int64(), "scheme": pa.string(), "status": pa.string(), "passed": pa.bool_()}
    types.update(reason=pa.string(), fault=pa.string())
    fields = []
    for c in column_names(spec):
        t = types.get(c) or (pa.bool_() if c.startswith("c.") else pa.float64())
        fields.append(pa.field(c, t))
    return pa.schema(fields)


def batch_columns(
    spec: CampaignSpec, draws: Sequence[RunDraw], results: Mapping[str, Sequence[RunResult]]
) -> dict[str, list[Any]]:
    """The rows of a batch, as columns (scheme-major within each run: run 0 of every scheme first).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign (criteria, quantities).
    draws : sequence of RunDraw
        The batch's runs.
    results : mapping of str to sequence of RunResult
        Scheme -> one result per draw.

    Returns
    -------
    dict of str to list
        Column -> values.
    """
    cols: dict[str, list[Any]] = {c: [] for c in column_names(spec)}
    qn = quantity_names(spec)
    for i, d in enumerate(draws):
        for scheme in spec.schemes:
            r = results[scheme][i]
            ok = r["status"] == "ok"
            checks = {"not_lost": ok}
            failed = [] if ok else [r["reason"]]
            for c in spec.criteria:
                v = float(r[c.metric])
                holds = ok and c.holds(v)
                checks[c.name] = holds
                if ok and not holds:
                    failed.append(f"{c.metric} = {v:.4g} {'>' if c.upper else '<'} {c.bound:g}")
            cols["run"].append(d.run)
            cols["scheme"].append(scheme)
            cols["status"].append(r["status"])
            cols["passed"].append(all(checks.values()))
            cols["reason"].append("; ".join(failed))
            cols["fault"].append(d.fault.label)
            for name, v in checks.items():
                cols[f"c.{name}"].append(bool(v))
            for m in METRICS:
                cols[f"m.{m}"].append(float(r[m]))
            for q in qn:
                cols[f"q.{q}"].append(float(d.quantities.get(q, math.nan)))
    return cols
