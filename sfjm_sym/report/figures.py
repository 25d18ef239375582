"""Figures of Sec. IV (Figs 2-15) from simulated trajectories (matplotlib, Agg backend).

Case 1: Figs 2-5 are θ_m, θ_l, w_m, w_l of the proposed scheme against a baseline.
Case 2: Figs 6-9 are the states with their estimates, Figs 10-14 the faults and
disturbances with their estimates (u_f, u_s, d_l, d_s, d_m; only the virtual
fault v = d_m + b u_f is identifiable, E6, so Figs 10 and 14 show v̂ beside
the true signal), Fig 15 the input u; ``fig_v.png`` adds v and v̂.

Axis labels and legend symbols come from the signal table (:func:`sfjm_sym.core.layout.label`,
:func:`sfjm_sym.core.layout.symbol`): the same symbols and units as the C macros' comments and the FMUs.
Every title names the scenario and the preset; legends sit outside the axes (they cover no curve).  A run
that leaves the workspace (lost, :func:`~sfjm_sym.simulation.simulate.workspace_exit`) is drawn clipped to the
range of the runs that stay bounded, labelled "lost at t = … s", with a dotted line at that time.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sfjm_sym.core.layout import U, X, label, symbol
from sfjm_sym.simulation.simulate import Trajectory, workspace_exit

__all__ = ["case_number", "plot_case"]

#: Figs 10-14: (true signal in W, estimated signal, title); ``v`` is the virtual fault v = d_m + b u_f, whose
#: estimate is the controller state ``v_hat``
_EST_FIGS = [
    ("u_f", "v", "Fig. 10: actuator fault $u_f$ (= $f_a$) and the virtual-fault estimate"),
    ("u_s", "u_s", "Fig. 11: sensor fault $u_s$ (= $f_s$) and its estimate"),
    ("d_l", "d_l", "Fig. 12: disturbance $d_l$ and its estimate"),
    ("d_s", "d_s", "Fig. 13: disturbance $d_s$ and its estimate"),
    ("d_m", "v", "Fig. 14: disturbance $d_m$ and the virtual-fault estimate"),
]


def case_number(scenario_name: str) -> int:
    """The paper's case a scenario belongs to (figure numbering): 1 for ``case1-*``, else 2."""
    return 1 if scenario_name.startswith("case1") else 2


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _lost_times(trajs: Sequence[Trajectory], workspace: float) -> list[float | None]:
    """The time each run left the workspace (None: it stayed in)."""
    out: list[float | None] = []
    for tr in trajs:
        ex = workspace_exit(tr, workspace)
        out.append(None if ex is None else float(tr.t[ex[0]]))
    return out


def _bounded_limits(curves: Sequence[np.ndarray]) -> tuple[float, float] | None:
    """y-limits covering ``curves`` with a 5 % margin (None if there is nothing finite to cover)."""
    vals = np.concatenate([np.asarray(c, dtype=float).ravel() for c in curves]) if curves else np.zeros(0)
    vals = vals[np.isfinite(vals)]
    if vals.size == 0:
        return None
    lo, hi = float(vals.min()), float(vals.max())
    pad = 0.05 * (hi - lo) if hi > lo else max(1.0, abs(hi)) * 0.05
    return lo - pad, hi + pad


def _plot_runs(ax: Any, trajs: Sequence[Trajectory], lost: Sequence[float | None], signal: str, lw: float) -> None:
    """``signal`` of every run; a lost run labelled with its time, a dotted line there (clipping: the y-limits)."""
    for tr, t_lost in zip(trajs, lost, strict=True):
        if t_lost is None:
            ax.plot(tr.t, tr.data[signal], lw=lw, label=tr.scheme)
            continue
        (line,) = ax.plot(tr.t, tr.data[signal], lw=lw, label=f"{tr.scheme} (lost at t = {t_lost:.3g} s, clipped)")
        ax.axvline(t_lost, color=line.get_color(), ls=":", lw=0.8)


def plot_case(
    trajs: Sequence[Trajectory], out: Path, case: int, prefix: str = "", workspace: float = 2 * math.pi
) -> list[Path]:
    """Write the figures of Case ``case`` (1 or 2) for the runs ``trajs`` (first = proposed scheme).

    Runs whose |θ| leaves ``workspace`` (rad) are drawn clipped to the range of the others and labelled
    with the time they were lost.  Returns the written PNG paths.
    """
    plt = _plt()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    main = trajs[0]
    written: list[Path] = []
    lost = _lost_times(trajs, workspace)
    bounded = [tr for tr, t_lost in zip(trajs, lost, strict=True) if t_lost is None] or list(trajs)

    def clip_to_bounded(ax: Any, curves: Sequence[np.ndarray]) -> None:
        """y-limits from the runs that stay bounded (only needed when some run is lost)."""
        lim = _bounded_limits(curves)
        if lim is not None and any(t_lost is not None for t_lost in lost):
            ax.set_ylim(*lim)

    def save(fig: Any, ax: Any, title: str, name: str) -> None:
        """Common finish of every figure: title with scenario and preset, legend outside the axes (it covers
        no curve), grid, PNG at 110 dpi."""
        ax.set_xlabel("t [s]")
        where = f"{main.scenario} ({main.params})"
        ax.set_title(title if where in title else f"{title}: {where}", fontsize=9)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        written.append(out / name)

    first = 2 if case == 1 else 6
    for k, n in enumerate(X.names):
        fig, ax = plt.subplots(figsize=(8.6, 3.2))
        ax.plot(main.t, main.data[n + "_ref"], "k--", lw=1.2, label=f"reference {symbol(n + '_ref')}")
        _plot_runs(ax, trajs, lost, n, 1.0)
        if n + "_hat" in main.data:
            ax.plot(main.t, main.data[n + "_hat"], ":", lw=1.0, label=f"{main.scheme} estimate {symbol(n + '_hat')}")
        clip_to_bounded(ax, [main.data[n + "_ref"], *(tr.data[n] for tr in bounded)])
        ax.set_ylabel(f"x_{k + 1} = {label(n)}")
        save(fig, ax, f"Fig. {first + k}: {main.scenario} ({main.params})", f"{prefix}fig{first + k:02d}_{n}.png")
    if case == 2:
        for j, (true, est, title) in enumerate(_EST_FIGS):
            fig, ax = plt.subplots(figsize=(8.6, 3.2))
            ax.plot(main.t, main.data[true], "k", lw=1.2, label=symbol(true))
            if est != true:
                ax.plot(main.t, main.data[est], "k--", lw=0.8, label=f"{est} (identifiable)")
            if est + "_hat" in main.data:
                ax.plot(main.t, main.data[est + "_hat"], lw=1.0, label=f"{symbol(est + '_hat')} ({main.scheme})")
            ax.set_ylabel(label(true))
            save(fig, ax, title, f"{prefix}fig{10 + j:02d}_{true}.png")
        fig, ax = plt.subplots(figsize=(8.6, 3.2))
        ax.plot(main.t, main.data["v"], "k", label="v = d_m + b u_f")
        if "v_hat" in main.data:
            ax.plot(main.t, main.data["v_hat"], label=f"{symbol('v_hat')} ({main.scheme})")
        ax.set_ylabel(label("v_hat"))
        save(fig, ax, "virtual fault v and its estimate (E6)", f"{prefix}fig_v.png")
    fig, ax = plt.subplots(figsize=(8.6, 3.2))
    _plot_runs(ax, trajs, lost, "u", 0.8)
    clip_to_bounded(ax, [tr.data["u"] for tr in bounded])
    ax.set_ylabel(label(U.names[0]))
    save(
        fig,
        ax,
        f"Fig. {15 if case == 2 else 'u'}: control input, {main.scenario} ({main.params})",
        f"{prefix}fig15_u.png" if case == 2 else f"{prefix}fig_u.png",
    )
    return written
