"""Figures of Sec. IV (Figs 2-15) from simulated trajectories (matplotlib, Agg backend).

Case 1: Figs 2-5 are θ_m, θ_l, w_m, w_l of the proposed scheme against a baseline.
Case 2: Figs 6-9 are the states with their estimates, Figs 10-14 the faults and
disturbances with their estimates (u_f, u_s, d_l, d_s, d_m; only the virtual
fault v = d_m + b u_f is identifiable, E6, so Figs 10 and 14 show v̂ beside
the true signal), Fig 15 the input u; ``fig_v.png`` adds v and v̂.

Axis labels and legend symbols come from the signal table (:func:`sfjm_sym.core.layout.label`,
:func:`sfjm_sym.core.layout.symbol`): the same symbols and units as the C macros' comments and the FMUs.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from sfjm_sym.core.layout import U, X, label, symbol
from sfjm_sym.simulation.simulate import Trajectory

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


def plot_case(trajs: Sequence[Trajectory], out: Path, case: int, prefix: str = "") -> list[Path]:
    """Write the figures of Case ``case`` (1 or 2) for the runs ``trajs`` (first = proposed scheme).

    Returns the written PNG paths.
    """
    plt = _plt()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    main = trajs[0]
    written: list[Path] = []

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
        for tr in trajs:
            ax.plot(tr.t, tr.data[n], lw=1.0, label=tr.scheme)
        if n + "_hat" in main.data:
            ax.plot(main.t, main.data[n + "_hat"], ":", lw=1.0, label=f"{main.scheme} estimate {symbol(n + '_hat')}")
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
    for tr in trajs:
        ax.plot(tr.t, tr.data["u"], lw=0.8, label=tr.scheme)
    ax.set_ylabel(label(U.names[0]))
    save(
        fig,
        ax,
        f"Fig. {15 if case == 2 else 'u'}: control input, {main.scenario} ({main.params})",
        f"{prefix}fig15_u.png" if case == 2 else f"{prefix}fig_u.png",
    )
    return written
