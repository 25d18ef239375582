"""The Case 1 comparison at reference frequencies the tuning did not see (docs/tuning.md).

The zero dynamics of the sliding surface were tuned on Case 1, whose references are sinusoids at
π/2 rad/s (E16, docs/tuning.md). On inconsistent references (E17) the surface sets how the error
splits between θ_m and θ_l, and that split depends on the frequency, so a comparison at the tuned
frequency alone is in-sample. :func:`case1_at` builds Case 1 (corrected, E18) with every reference
at another frequency, as scenario data; :func:`held_out_runs` runs schemes on it and
:func:`write_held_out` writes the RMS errors as CSV and PNG.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from sfjm_sym.core.validation import finite_number
from sfjm_sym.model.params import preset
from sfjm_sym.scenarios.scenario import Scenario, ScenarioError, load_scenario

__all__ = [
    "HELD_OUT_FREQUENCIES",
    "HELD_OUT_SCHEMES",
    "TIE",
    "case1_at",
    "held_out_runs",
    "held_out_verdicts",
    "write_held_out",
]

#: reference frequencies [rad/s]; 0.5π is the paper's (in-sample), the others are held out
HELD_OUT_FREQUENCIES = (0.4 * math.pi, 0.5 * math.pi, 0.7 * math.pi)
TIE = 1e-3  #: relative difference below which a comparison is a tie
ANGLES = ("theta_m_rms", "theta_l_rms")


def case1_at(omega: float) -> Scenario:
    """Case 1 with every reference at ``omega`` rad/s, else as ``case1-corrected``.

    θ_mr = 0.5 sin ωt; θ_lr = 0.6 sin ωt before t = 8 s and 0.4 sin ωt after; w_mr and w_lr are the
    derivatives (E18); x0 = 0, 20 s, no faults or disturbances.  At ω = π/2 this is case1-corrected.
    """
    finite_number(omega, "omega", positive=True, expected="a finite number > 0 (rad/s)", error=ScenarioError)

    def piece(kind: str, amp: float, t0: float = 0.0, t1: float = math.inf) -> dict[str, Any]:
        return {"t0": t0, "t1": t1, "terms": [{"kind": kind, "amplitude": amp, "omega": float(omega)}]}

    return load_scenario(
        {
            "name": f"case1-at-{omega / math.pi:.2g}pi",
            "t_end": 20.0,
            "x0": [0.0, 0.0, 0.0, 0.0],
            "signals": {},
            "description": (
                f"Case 1 (corrected, E18) with every reference at {omega:.6g} rad/s (sfjm_sym.analysis.held_out)"
            ),
            "references": {
                "kind": "explicit",
                "theta_mr": [piece("sin", 0.5)],
                "theta_lr": [piece("sin", 0.6, t1=8.0), piece("sin", 0.4, t0=8.0)],
                "w_mr": [piece("cos", 0.5 * omega)],
                "w_lr": [piece("cos", 0.6 * omega, t1=8.0), piece("cos", 0.4 * omega, t0=8.0)],
            },
        }
    )


#: every scheme the report compares at the held-out frequencies: the implementable scheme and every baseline
HELD_OUT_SCHEMES = ("implementable", "lqr", "smc", "observer-lqr", "lqg", "adrc")


def held_out_runs(
    presets: Sequence[str] = ("printed", "classic"),
    schemes: Sequence[str] = HELD_OUT_SCHEMES,
    frequencies: Sequence[float] = HELD_OUT_FREQUENCIES,
    *,
    compiled: bool = True,
    progress: Callable[[str], None] | None = None,
) -> list[dict[str, Any]]:
    """RMS θ_m, θ_l of each scheme on :func:`case1_at` each frequency, for each preset (one row per run).

    The default, :data:`HELD_OUT_SCHEMES`, is the implementable scheme and every baseline (as in ``sfjm reproduce``).

    A run that diverges (:class:`~sfjm_sym.simulation.simulate.SimulationError`) is a result, not an abort: its row has
    ``status = "diverged"``, the error, and NaN RMS; a run that leaves the workspace has ``status = "lost"`` and
    its reason (and its RMS, which the verdicts do not use).
    """
    from sfjm_sym.simulation.schemes import run_scheme
    from sfjm_sym.simulation.simulate import SimulationError, metrics

    rows = []
    for pname in presets:
        p = preset(pname)
        for omega in frequencies:
            sc = case1_at(omega)
            for scheme in schemes:
                row: dict[str, Any] = {"preset": pname, "omega": float(omega), "scheme": scheme}
                try:
                    m = metrics(run_scheme(sc, scheme, p, compiled=compiled))
                except SimulationError as exc:
                    row |= {"status": "diverged", "theta_m_rms": math.nan, "theta_l_rms": math.nan, "error": str(exc)}
                    line = f"held-out {sc.name}/{scheme}/{pname}: diverged"
                else:
                    row |= {
                        "status": m["status"],
                        "theta_m_rms": m["theta_m_rms"],
                        "theta_l_rms": m["theta_l_rms"],
                        "error": m["status_reason"] or "",
                    }
                    line = (
                        f"held-out {sc.name}/{scheme}/{pname}: theta_m / theta_l RMS "
                        f"{m['theta_m_rms']:.3g} / {m['theta_l_rms']:.3g} rad"
                        + ("" if m["status"] == "ok" else f" ({m['status']})")
                    )
                rows.append(row)
                if progress is not None:
                    progress(line)
    return rows


def held_out_verdicts(
    rows: Sequence[dict[str, Any]], scheme: str = "implementable", tie: float = TIE
) -> list[dict[str, Any]]:
    """``scheme`` against the better of the other schemes, per preset and frequency, angle by angle.

    Each item: ``preset``, ``omega``, ``status`` of the scheme's run, ``own`` (RMS per angle), ``best``
    (``{angle: (RMS, scheme)}`` of the other runs that did not diverge), ``lost`` (angles worse by more than
    ``tie``) and ``ties`` (``{angle: relative difference}`` within ``tie``).
    """
    out = []
    for r in rows:
        if r["scheme"] != scheme:
            continue
        others = [
            q
            for q in rows
            if q["preset"] == r["preset"] and q["omega"] == r["omega"] and q is not r and q["status"] == "ok"
        ]
        item: dict[str, Any] = {
            "preset": r["preset"],
            "omega": r["omega"],
            "status": r["status"],
            "own": {a: r[a] for a in ANGLES},
            "best": {},
            "lost": [],
            "ties": {},
        }
        if r["status"] == "ok" and others:
            for a in ANGLES:
                q = min(others, key=lambda q: q[a])
                item["best"][a] = (q[a], q["scheme"])
                rel = r[a] / q[a] - 1
                if rel > tie:
                    item["lost"].append(a)
                elif rel >= -tie:
                    item["ties"][a] = rel
        out.append(item)
    return out


def write_held_out(rows: Sequence[dict[str, Any]], out: Path) -> list[Path]:
    """``held_out.csv`` and ``held_out.png`` (RMS against frequency, one panel per preset and angle) in ``out``."""
    from sfjm_sym.report.figures import _plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "held_out.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    presets = list(dict.fromkeys(r["preset"] for r in rows))
    schemes = list(dict.fromkeys(r["scheme"] for r in rows))
    plt = _plt()
    fig, axes = plt.subplots(
        2, len(presets), figsize=(4.5 * len(presets) + 2.0, 6), sharex=True, squeeze=False, constrained_layout=True
    )
    for i, pname in enumerate(presets):
        for j, angle in enumerate(ANGLES):
            ax = axes[j, i]
            for scheme in schemes:
                pts = [
                    (r["omega"] / math.pi, r[angle] if r["status"] == "ok" else math.nan)
                    for r in rows
                    if r["preset"] == pname and r["scheme"] == scheme
                ]
                ax.plot(*zip(*pts), marker="o", label=scheme)
            ax.axvline(0.5, color="0.7", lw=0.8)  # the frequency the tuning saw
            sym = {"theta_m_rms": "θ_m", "theta_l_rms": "θ_l"}[angle]
            ax.set_title(f"Case 1 (corrected) at ω, {pname}: {sym} RMS", fontsize=9)
            ax.set_ylabel(f"{sym} RMS error [rad]")
            ax.set_xlabel("reference frequency ω / π [rad/s]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right upper", fontsize=8)  # outside the axes: it covers no curve
    fig.savefig(out / "held_out.png", dpi=120)
    plt.close(fig)
    return [out / "held_out.csv", out / "held_out.png"]
