"""Figures with lost baselines: drawn clipped to the bounded runs' range and labelled with the time they were lost;
every axis with its unit, scenario and preset in every title, legends outside the axes (issue 13)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sfjm_sym.core.layout import R, U, W, X, Z
from sfjm_sym.simulation.simulate import Trajectory

KEYS = [*X.names, *R.names[: len(X)], *Z.names[:8], *W.names, *U.names, "v"]


def _run(scheme: str, grow: float = 0.0) -> Trajectory:
    """A fake Case 2 run: bounded sinusoids, or with ``grow`` > 0 angles and u that run away as e^(grow t)."""
    t = np.linspace(0.0, 10.0, 1001)
    data = {k: np.sin(t + i) for i, k in enumerate(KEYS)}
    if grow:
        for k in ("theta_m", "theta_l", "u"):
            data[k] = data[k] + np.expm1(grow * t)
    return Trajectory(t, data, scheme, "case2-consistent", "printed")


@pytest.fixture()
def figures(monkeypatch, tmp_path):
    """plot_case's figures of an implementable run, a bounded baseline and a lost one, by file name."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sfjm_sym.report.figures import plot_case

    kept: list = []
    real_close = plt.close
    monkeypatch.setattr(plt, "close", lambda fig=None: kept.append(fig))
    try:
        paths = plot_case([_run("implementable"), _run("lqg"), _run("lqr", grow=1.0)], tmp_path, 2)
    finally:
        monkeypatch.setattr(plt, "close", real_close)
    yield {p.name: fig for p, fig in zip(paths, kept, strict=True)}
    for fig in kept:
        real_close(fig)


def test_lost_run_is_clipped_and_labelled(figures):
    t_lost = _run("lqr", grow=1.0).t[np.argmax(np.abs(_run("lqr", grow=1.0).data["theta_m"]) > 2 * math.pi)]
    for name in ("fig06_theta_m.png", "fig07_theta_l.png", "fig15_u.png"):
        ax = figures[name].axes[0]
        lo, hi = ax.get_ylim()
        assert -1.2 < lo < -0.99 and 0.99 < hi < 1.2, (name, lo, hi)  # the bounded runs' range (sin), not e^10
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert f"lqr (lost at t = {t_lost:.3g} s, clipped)" in labels, labels
        assert "lqg" in labels and "implementable" in labels
        vlines = [ln for ln in ax.get_lines() if np.ptp(ln.get_xdata()) == 0 and ln.get_xdata()[0] == t_lost]
        assert vlines, name  # a dotted line at the time it was lost


def test_every_axis_has_unit_title_and_an_outside_legend(figures):
    for name, fig in figures.items():
        ax = fig.axes[0]
        assert "case2-consistent" in ax.get_title() and "printed" in ax.get_title(), (name, ax.get_title())
        assert ax.get_xlabel() == "t [s]" and "[" in ax.get_ylabel() and "]" in ax.get_ylabel(), name
        fig.canvas.draw()
        legend = ax.get_legend().get_window_extent()
        assert legend.x0 >= ax.get_window_extent().x1, name  # right of the axes: it covers no curve


def test_no_lost_run_keeps_the_automatic_limits(monkeypatch, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sfjm_sym.report.figures import plot_case

    kept: list = []
    real_close = plt.close
    monkeypatch.setattr(plt, "close", lambda fig=None: kept.append(fig))
    try:
        paths = plot_case([_run("implementable"), _run("lqg", grow=0.1)], tmp_path, 1)
    finally:
        monkeypatch.setattr(plt, "close", real_close)
    ax = dict(zip((p.name for p in paths), kept, strict=True))["fig02_theta_m.png"].axes[0]
    assert ax.get_ylim()[1] > np.expm1(1.0)  # e^(0.1·10) − 1 + sin stays within 2π: shown whole
    for fig in kept:
        real_close(fig)


def test_held_out_figure_titles_units_and_legend(tmp_path):
    """held_out.png: one panel per preset and angle, every scheme a curve, a lost run left out of its curve."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sfjm_sym.analysis.held_out import write_held_out

    rows = [
        {
            "preset": p,
            "omega": w,
            "scheme": s,
            "status": "lost" if (s == "lqr" and w > 2) else "ok",
            "theta_m_rms": 0.1 * (1 + j),
            "theta_l_rms": 0.2,
            "error": "",
        }
        for p in ("printed", "classic")
        for w in (0.4 * math.pi, 0.7 * math.pi)
        for j, s in enumerate(("implementable", "lqr", "adrc"))
    ]
    real_close = plt.close
    kept: list = []
    plt.close = lambda fig=None: kept.append(fig)  # type: ignore[assignment]
    try:
        write_held_out(rows, tmp_path)
    finally:
        plt.close = real_close  # type: ignore[assignment]
    fig = kept[0]
    assert len(fig.axes) == 4 and all(ax.get_legend() is None for ax in fig.axes) and len(fig.legends) == 1
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["implementable", "lqr", "adrc"]
    for ax in fig.axes:
        assert "Case 1" in ax.get_title() and ("printed" in ax.get_title() or "classic" in ax.get_title())
        assert ax.get_ylabel().endswith("RMS error [rad]") and "[rad/s]" in ax.get_xlabel()
    lqr = next(ln for ln in fig.axes[0].get_lines() if ln.get_label() == "lqr")
    assert math.isnan(lqr.get_ydata()[1]) and not math.isnan(lqr.get_ydata()[0])
    real_close(fig)
    assert (tmp_path / "held_out.csv").read_text().count("\n") == len(rows) + 1
