"""The worst runs of a campaign as files that ``sfjm simulate`` replays.

For each exported run, ``DIR/worst/<scheme>-run<i>.toml`` is the run's scenario (the campaign's
scenario, the run's fault as a signal step or a ``[[measurement.faults]]`` / ``[[actuator.faults]]``
entry, ``measurement.seed`` the run's noise seed) and ``<scheme>-run<i>-plant.toml`` its sampled
plant (normalized parameters, every float written exactly).  The controller is designed for the
nominal parameters, so the replay is::

    sfjm simulate DIR/worst/<scheme>-run<i>.toml --scheme <scheme> --params <nominal> \\
        --plant-params DIR/worst/<scheme>-run<i>-plant.toml [--tuning T.toml] --json

and gives the metrics of the table's row to 1e-9 (``tests/test_campaign.py``).  ``DIR/worst/index.json``
lists each run with its command and expected metrics.
"""

from __future__ import annotations

import json
import math
import shlex
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from sfjm_sym.campaign.sampling import draw_run, run_scenario
from sfjm_sym.campaign.spec import METRICS, CampaignSpec
from sfjm_sym.core.jsonutil import to_jsonable
from sfjm_sym.model.params import PARAM_NAMES, Params

__all__ = ["export_run", "export_worst", "no_nan", "to_toml"]


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "inf" if v == math.inf else "-inf" if v == -math.inf else "nan" if math.isnan(v) else repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, Sequence):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {v!r} as TOML")


def _key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else json.dumps(k)


def to_toml(data: Mapping[str, Any], prefix: str = "") -> str:
    """``data`` as TOML text (tables, arrays of tables, numbers written so that they read back exactly).

    Parameters
    ----------
    data : mapping
        Nested dicts and lists of numbers, strings, booleans, dicts.
    prefix : str
        The dotted name of the table (for nested calls).

    Returns
    -------
    str
        The TOML text.

    Examples
    --------
    >>> import tomllib
    >>> d = {"a": 0.1, "b": {"c": [1, 2]}, "s": [{"t0": 0.0, "t1": math.inf}]}
    >>> tomllib.loads(to_toml(d)) == d
    True
    """
    lines, tables, arrays = [], [], []
    for k, v in data.items():
        if isinstance(v, Mapping):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, Mapping) for x in v):
            arrays.append((k, v))
        elif isinstance(v, str) and "\n" in v:
            lines.append(f'{_key(k)} = """\n{v}"""' if '"""' not in v else f"{_key(k)} = {_value(v)}")
        else:
            lines.append(f"{_key(k)} = {_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in tables:
        name = f"{prefix}{_key(k)}"
        out += f"\n[{name}]\n" + to_toml(v, name + ".")
    for k, items in arrays:
        name = f"{prefix}{_key(k)}"
        for it in items:
            out += f"\n[[{name}]]\n" + to_toml(it, name + ".")
    return out


def _params_toml(p: Params) -> str:
    data: dict[str, Any] = {"name": p.name, **{n: float(getattr(p, n)) for n in PARAM_NAMES}}
    if p.tuning_base is not None:
        data["tuning_base"] = p.tuning_base
    return "# a sampled plant of a robustness campaign (sfjm campaign); normalized parameters of eq (3)\n" + to_toml(
        data
    )


def export_run(spec: CampaignSpec, run: int, scheme: str, folder: Path, expected: Mapping[str, Any]) -> dict[str, Any]:
    """Write the scenario and plant files of one run and return its index entry.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    run : int
        The run.
    scheme : str
        The scheme whose row it is.
    folder : Path
        ``DIR/worst``.
    expected : mapping
        The row's status, reason and metrics (``m.<name>``).

    Returns
    -------
    dict
        ``run``, ``scheme``, ``scenario``, ``plant``, ``command``, ``expected``.
    """
    folder.mkdir(parents=True, exist_ok=True)
    d = draw_run(spec, run)
    stem = f"{scheme}-run{run}"
    sc_path, p_path = folder / f"{stem}.toml", folder / f"{stem}-plant.toml"
    header = (
        f"# run {run} of the campaign {spec.name!r} for scheme {scheme!r}; replay (the controller is designed for "
        f"the nominal plant):\n#   {_command(spec, scheme, sc_path, p_path)}\n"
    )
    sc = run_scenario(spec, d)
    sc_path.write_text(header + to_toml(sc.to_dict()))
    if d.plant is not None:
        p_path.write_text(_params_toml(d.plant))
    return {
        "run": run,
        "scheme": scheme,
        "fault": d.fault.label,
        "scenario": str(sc_path),
        "plant": str(p_path) if d.plant is not None else None,
        "command": _command(spec, scheme, sc_path, p_path),
        "expected": dict(expected),
    }


def _command(spec: CampaignSpec, scheme: str, sc_path: Path, p_path: Path) -> str:
    cmd = ["sfjm", "simulate", str(sc_path), "--scheme", scheme, "--params", spec.params_spec]
    cmd += ["--plant-params", str(p_path)]
    if spec.tuning is not None:
        cmd += ["--tuning", spec.tuning]
    return " ".join(shlex.quote(c) for c in cmd) + " --json"


def no_nan(v: Any) -> Any:
    """``v`` with every NaN float replaced by None (JSON has no NaN).

    Parameters
    ----------
    v : object
        Nested dicts and lists.

    Returns
    -------
    object
        The same structure.

    Examples
    --------
    >>> no_nan({"a": [1.0, float("nan")]})
    {'a': [1.0, None]}
    """
    if isinstance(v, float) and math.isnan(v):
        return None
    if isinstance(v, dict):
        return {k: no_nan(x) for k, x in v.items()}
    if isinstance(v, list):
        return [no_nan(x) for x in v]
    return v


def export_worst(spec: CampaignSpec, table: Any, out: Path, k: int = 3) -> list[dict[str, Any]]:
    """Export the ``k`` worst runs of every scheme by the main metric under ``out/worst``.

    The runs are chosen by :func:`sfjm_sym.campaign.results.worst_runs`; an ``error`` run whose draw is
    not a valid plant has no plant file (nothing to replay).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    table : pyarrow.Table
        The per-run table.
    out : Path
        The campaign folder.
    k : int
        Runs per scheme.

    Returns
    -------
    list of dict
        The index entries (also ``out/worst/index.json``).
    """
    from sfjm_sym.campaign.results import worst_runs

    cols = table.to_pydict()
    rows = {(r, s): i for i, (r, s) in enumerate(zip(cols["run"], cols["scheme"]))}
    entries = []
    for scheme in spec.schemes:
        for run in worst_runs(table, scheme, spec.main_metric, k):
            i = rows[(run, scheme)]
            expected = {"status": cols["status"][i], "reason": cols["reason"][i]}
            expected.update({m: cols[f"m.{m}"][i] for m in METRICS})
            entries.append(export_run(spec, int(run), scheme, out / "worst", expected))
    (out / "worst").mkdir(parents=True, exist_ok=True)
    (out / "worst" / "index.json").write_text(json.dumps(no_nan(to_jsonable(entries)), indent=2))
    return entries
