"""The compiled run of a campaign: the sampled loop of one scheme with the per-run quantities as inputs.

The graph of one sample is :func:`sfjm_sym.simulation.sampled_loop.sample_graph`, the one that
``sfjm simulate`` runs, with three changes that leave its numbers alone:

* the plant's parameter vector and every fault library entry's window and size ``(t0, t1, value)``
  are inputs carried in the loop state (an entry a run did not draw has an empty window, so its
  term is an exact 0 and its ``if_else`` passes the value through);
* the references ``[x_r; ẋ_r](t_k)`` and the base scenario's signals w at t_k, t_k + dt/2, t_{k+1}
  (the same for every run) are a table computed once from the same expressions;
* instead of logging every sample, the state carries the metrics' sums and maxima (tracking RMS
  and max, RMS after the fault onset, max |u|, RMS of u, total variation, samples at the limit,
  the first sample outside the workspace, the largest magnitude of x, z, y, u for the divergence check).

The sample is generated as C by CasADi and stepped over the horizon and the runs by a C loop
(:class:`sfjm_sym.campaign.native.NativeFold`: the fold of ``Function.fold`` without its unrolled
call sites), compiled once per worker, scheme and spec and cached on disk by the hash of the C;
never a Python loop per step and never a compilation per run.  A run's noise is drawn on the host
exactly as ``Measurement.noise_samples`` draws it from the run's noise seed.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import casadi as cs
import numpy as np

from sfjm_sym.campaign.sampling import NEVER, RunDraw
from sfjm_sym.campaign.spec import METRICS, CampaignSpec
from sfjm_sym.core import layout
from sfjm_sym.scenarios.sensing import Measurement
from sfjm_sym.simulation.sampled_loop import (
    ChainFault,
    parametric_plant_step,
    sample_graph,
    sampled_controller,
    sensor_chain,
)
from sfjm_sym.simulation.simulate import steps_of

__all__ = ["RUNS_PER_CALL", "WORKSPACE", "Kernel", "RunResult", "draw_noise", "scheme_options"]

#: runs per call of the compiled loop (bounds the memory of the noise arrays: 8 x 20001 x 4 doubles)
RUNS_PER_CALL = 8
#: |θ| beyond it is a lost run (as sfjm_sym.simulation.simulate.metrics)
WORKSPACE = 2 * math.pi
#: a magnitude beyond it is a divergence (as simulate_sampled's bound)
BOUND = 1e6

_ACC = (
    "sum_em2",
    "sum_el2",
    "max_em",
    "max_el",
    "sum_el2_after",
    "n_after",
    "max_u",
    "sum_u2",
    "sum_du",
    "n_sat",
    "u_prev",
    "exit_m",
    "exit_m_val",
    "exit_l",
    "exit_l_val",
    "max_abs",
)


_TABLES: dict[tuple[str, float, float], np.ndarray] = {}


def _table(key: str, sc: Any, params: Any, dt: float, n: int) -> np.ndarray:
    """The references and base signals at the n + 1 samples (one row a sample), shared by the schemes of a spec."""
    k = (key, sc.t_end, dt)
    if k not in _TABLES:
        kk = cs.SX.sym("k")
        r = sc.reference_expr(kk * dt, params, order=1)  # the same expressions as simulate_sampled's
        w = (sc.exo_expr(kk * dt), sc.exo_expr(kk * dt + dt / 2), sc.exo_expr((kk + 1) * dt))
        tabf = cs.Function("tab", [kk], [cs.vertcat(r[0], r[1], *w)])
        tab = np.array(tabf.map(n + 1)(np.arange(n + 1, dtype=float).reshape(1, -1)).full()).T
        _TABLES.clear()  # one spec at a time per worker: the table of a long horizon is large
        _TABLES[k] = np.ascontiguousarray(tab)
    return _TABLES[k]


def draw_noise(meas: Measurement, seed: int, out: np.ndarray) -> np.ndarray:
    """``Measurement.noise_samples`` of ``meas`` with ``seed``, drawn into ``out`` (n, 4) in place.

    The same numbers (``noise_samples(n, out=out)`` of ``meas`` with the run's seed), without the
    temporary arrays of the product and of the stacking of the runs.

    Parameters
    ----------
    meas : Measurement
        The noise's standard deviations.
    seed : int
        The run's noise seed.
    out : ndarray
        C-contiguous (n, 4) float64.

    Returns
    -------
    ndarray
        ``out``.

    Examples
    --------
    >>> from sfjm_sym.scenarios.sensing import Measurement
    >>> m = Measurement(noise={"theta_m": 1e-3, "theta_l": 2e-3}, seed=7)
    >>> draw_noise(m, 7, np.empty((500, 4))).tobytes() == m.noise_samples(500).tobytes()
    True
    """
    return replace(meas, seed=seed).noise_samples(out.shape[0], out=out)


class RunResult(dict):
    """One run's ``status`` (ok / lost / error), ``reason`` and metrics (:data:`~sfjm_sym.campaign.spec.METRICS`)."""


def scheme_options(spec: CampaignSpec) -> dict[str, Any]:
    """The options :func:`~sfjm_sym.simulation.schemes.make_scheme` gets, as ``run_scheme`` passes them.

    Parameters
    ----------
    spec : CampaignSpec
        The campaign (its scenario's limit and noise, its tuning file).

    Returns
    -------
    dict
        ``u_max``, ``noise`` and, with a tuning file, ``tuning``.
    """
    sc = spec.scenario
    kw: dict[str, Any] = {"u_max": sc.actuator.u_max if sc.actuator.limited else None, "noise": sc.measurement.sigma}
    if spec.tuning_obj is not None:
        kw["tuning"] = spec.tuning_obj
    return kw


class Kernel:
    """The compiled campaign run of one scheme (module docstring).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    scheme : str
        A scheme name.
    dt : float
        Sample period, s.
    compiled : bool
        Generate and compile C (False: CasADi's virtual machine, for tests of the graph).

    Examples
    --------
    >>> from sfjm_sym.campaign.spec import load_spec
    >>> from sfjm_sym.campaign.sampling import draw_run
    >>> s = load_spec("robustness-classic")
    >>> k = Kernel(s, "lqr", t_end=0.05, compiled=False)
    >>> r = k.run([draw_run(s, 0)])[0]
    >>> r["status"], r["theta_l_rms"] < 0.1
    ('ok', True)
    """

    def __init__(
        self, spec: CampaignSpec, scheme: str, dt: float = 1e-3, *, compiled: bool = True, t_end: float | None = None
    ) -> None:
        from sfjm_sym.simulation.observer_schemes import ImplementableScheme
        from sfjm_sym.simulation.schemes import make_scheme

        self.spec, self.name, self.dt = spec, scheme, dt
        sc = spec.scenario if t_end is None else replace(spec.scenario, t_end=float(t_end))
        self.scenario = sc
        params = spec.params
        self.n = n = steps_of(sc.t_end, dt)
        self.scheme = scm = make_scheme(scheme, params, **scheme_options(spec))
        self._implementable = isinstance(scm, ImplementableScheme)
        ctrl = sampled_controller(scm, sc, params, dt)
        nx, nw = len(layout.X), len(layout.W)

        # per-run constants: plant p, (t0, t1, value) per library entry, the first onset
        nf = len(spec.faults)
        C = cs.SX.sym("C", len(layout.P) + 3 * nf + 1)
        p = C[: len(layout.P)]
        fp = [C[len(layout.P) + 3 * j : len(layout.P) + 3 * j + 3] for j in range(nf)]
        onset = C[-1]
        sensor, act, signal = [], [], []
        for j, e in enumerate(spec.faults):
            where, target = e.acts_on
            f = ChainFault(target, layout.Y.index(e.channel) if e.channel else -1, fp[j][0], fp[j][1], fp[j][2])
            if where == "sensor":
                sensor.append(f)
            elif where == "actuator":
                act.append(f)
            elif where == "signal":
                signal.append((layout.W.index(target), f))
        self._sensor_entries = [j for j, e in enumerate(spec.faults) if e.acts_on[0] == "sensor"]

        tab = cs.SX.sym("tab", 2 * nx + 3 * nw)  # [r; w(t_k); w(t_k + dt/2); w(t_k+1)] of the base scenario
        plant = parametric_plant_step(dt)

        def with_faults(wb: Any, t: Any) -> Any:
            parts = [wb[i] for i in range(nw)]
            for i, f in signal:
                parts[i] = parts[i] + cs.if_else(f.active(t), f.value, 0.0)
            return cs.vertcat(*parts)

        def exo(k: Any) -> tuple[Any, Any, Any]:
            w0, wh, w1 = (tab[2 * nx + i * nw : 2 * nx + (i + 1) * nw] for i in range(3))
            return with_faults(w0, k * dt), with_faults(wh, k * dt + dt / 2), with_faults(w1, (k + 1) * dt)

        g = sample_graph(
            sc,
            ctrl,
            scm.nz,
            dt,
            plant_next=lambda t, x, u, w0, wh, w1: plant(t, x, u, w0, wh, w1, p),
            exo=exo,
            refs=lambda k: tab[: 2 * nx],
            sensor_faults=sensor,
            act_faults=act,
            p_truth=p,
        )
        A = cs.SX.sym("A", len(_ACC))
        a = dict(zip(_ACC, [A[i] for i in range(len(_ACC))]))
        k = g.S[0]
        e = g.x - g.x_ref
        em, el = e[0], e[1]
        after = g.t >= onset
        u_max = sc.actuator.u_max
        sat = cs.fabs(g.u) >= u_max * (1 - 1e-12) if math.isfinite(u_max) else cs.SX(0)
        out_m = cs.fabs(g.x[0]) > WORKSPACE
        out_l = cs.fabs(g.x[1]) > WORKSPACE
        mags = cs.vertcat(g.x, g.z, g.y, g.u_cmd)
        max_abs = a["max_abs"]
        for i in range(mags.numel()):
            max_abs = cs.fmax(max_abs, cs.fabs(mags[i]))
        A_next = cs.vertcat(
            a["sum_em2"] + em**2,
            a["sum_el2"] + el**2,
            cs.fmax(a["max_em"], cs.fabs(em)),
            cs.fmax(a["max_el"], cs.fabs(el)),
            a["sum_el2_after"] + cs.if_else(after, el**2, 0.0),
            a["n_after"] + after,
            cs.fmax(a["max_u"], cs.fabs(g.u)),
            a["sum_u2"] + g.u**2,
            a["sum_du"] + cs.if_else(k > 0, cs.fabs(g.u - a["u_prev"]), 0.0),
            a["n_sat"] + sat,
            g.u,
            cs.if_else(cs.logic_and(a["exit_m"] < 0, out_m), k, a["exit_m"]),
            cs.if_else(cs.logic_and(a["exit_m"] < 0, out_m), g.x[0], a["exit_m_val"]),
            cs.if_else(cs.logic_and(a["exit_l"] < 0, out_l), k, a["exit_l"]),
            cs.if_else(cs.logic_and(a["exit_l"] < 0, out_l), g.x[1], a["exit_l_val"]),
            max_abs,
        )
        X = cs.vertcat(g.S, A)
        step = cs.Function("sfjm_campaign_step", [X, g.noise, tab, C], [cs.vertcat(g.S_next, A_next)])
        self.step = step  #: one sample (SX), for the benchmarks
        self._nS = g.S.numel()
        # samples 0..n, as the logged trajectory of simulate_sampled
        if compiled:
            from sfjm_sym.campaign.native import NativeFold

            self._native: NativeFold | None = NativeFold(step)
        else:
            self._native, self._fold = None, step.fold(n + 1)

        self._tab = _table(spec.hash, sc, params, dt, n)

        # the first measurement and the controller's initial state, as initial_loop_state computes them
        noise0, prev = cs.SX.sym("noise", len(layout.Y)), cs.SX.sym("prev", 2)
        x0 = np.asarray(sc.x0, dtype=float)
        from sfjm_sym.model.plant import default_model

        y0_true = np.array(
            default_model()
            .output_function(0.0, x0, 0.0, sc.exo_values(np.array([0.0]))[0], cs.DM(params.vector()))
            .full()
        ).ravel()
        first = sensor_chain(sc.measurement, cs.DM(y0_true), noise0, prev, dt, 0.0, None, sensor)
        self._meas0 = cs.Function("m0", [noise0, prev, C], [first.y, first.angles, first.hold])
        self._meas0_map: dict[int, cs.Function] = {}  # _meas0 over R runs at once, by R
        self._x0 = x0
        self._A0 = np.zeros(len(_ACC))
        self._A0[[_ACC.index("exit_m"), _ACC.index("exit_l")]] = -1.0  # no sample outside the workspace yet
        self._z0_fixed = None if hasattr(scm, "z0_from") else scm.z0(sc, params)
        if self._implementable:
            from sfjm_sym.simulation.observer_schemes import reference_start

            self._x_r0 = reference_start(sc, params)

    def _z0(self, y0: np.ndarray) -> np.ndarray:
        if self._z0_fixed is not None:
            return self._z0_fixed
        if self._implementable:  # z0_from without recomputing x_r(0) for every run
            return np.asarray(self.scheme.initial_state(np.asarray(y0, dtype=float), self._x_r0))
        return np.asarray(self.scheme.z0_from(y0, self.scenario, self.spec.params))

    def _constants(self, d: RunDraw) -> np.ndarray:
        assert d.plant is not None
        c = [d.plant.vector()]
        for j in range(len(self.spec.faults)):
            c.append([d.t0, d.t1, d.value] if j == d.fault_index else [NEVER, NEVER, 0.0])
        c.append([d.t0])
        return np.concatenate(c)

    def initial(self, d: RunDraw) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The loop's initial state, constants and noise of run ``d`` (``(X0, C, noise (n+1, 4))``).

        Parameters
        ----------
        d : RunDraw
            A run whose draw is valid.

        Returns
        -------
        (ndarray, ndarray, ndarray)
            X0, the run's constants (plant, fault windows) and the noise samples.
        """
        noise = draw_noise(self.scenario.measurement, d.noise_seed, np.empty((self.n + 1, len(layout.Y))))
        X0, C = self._starts([d], noise[:1])
        return X0[0], C[0], noise

    def _starts(self, ds: list[RunDraw], noise0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """X0 (R, nX) and the constants (R, nC) of the runs ``ds`` whose first noise samples are ``noise0`` (R, 4)."""
        R, d = len(ds), self.scenario.measurement.delay_samples
        C = np.stack([self._constants(run) for run in ds])
        if R not in self._meas0_map:
            self._meas0_map[R] = self._meas0.map(R)
        m0 = self._meas0_map[R]
        _, a0, _ = m0(noise0.T, np.zeros((2, R)), C.T)
        y0, _, h0 = m0(noise0.T, a0, C.T)  # the first difference is 0: the previous angles are the first ones
        y0, a0, h0 = (np.array(v.full()).T.reshape(R, -1) for v in (y0, a0, h0))
        z0 = np.stack([self._z0(y) for y in y0])
        x0, A0 = np.tile(self._x0, (R, 1)), np.tile(self._A0, (R, 1))
        k0 = np.zeros((R, 1))
        return np.hstack([k0, x0, z0, np.tile(y0, (1, d)), a0, h0, A0]), C

    def run(self, draws: list[RunDraw]) -> list[RunResult]:
        """Run ``draws`` (any number; cut into calls of :data:`RUNS_PER_CALL`).

        Parameters
        ----------
        draws : list of RunDraw
            The runs.

        Returns
        -------
        list of RunResult
            In the order of ``draws``.
        """
        results: list[RunResult | None] = [None] * len(draws)
        todo = []
        for i, d in enumerate(draws):
            if d.error:
                results[i] = self._failed("error", f"error: {d.error}")
            else:
                todo.append(i)
        meas = self.scenario.measurement
        noise = np.empty((min(RUNS_PER_CALL, len(todo)), self.n + 1, len(layout.Y)))  # reused by every call
        for c in range(0, len(todo), RUNS_PER_CALL):
            idx = todo[c : c + RUNS_PER_CALL]
            nz = noise[: len(idx)]
            for row, i in enumerate(idx):
                draw_noise(meas, draws[i].noise_seed, nz[row])
            X0, C = self._starts([draws[i] for i in idx], nz[:, 0])
            XN = self._call(X0, C, nz)
            for row, i in enumerate(idx):
                results[i] = self._result(XN[row, self._nS :])
        return [r for r in results if r is not None]

    def _call(self, X0: np.ndarray, C: np.ndarray, noise: np.ndarray) -> np.ndarray:
        """Final loop states (R, nX) of runs X0 (R, nX) with their constants (R, nC) and noise (R, n+1, 4)."""
        if self._native is not None:
            return self._native(X0, noise, self._tab, C)
        tab, n1 = self._tab.T, self.n + 1
        return np.stack(
            [
                np.array(self._fold(x, nz.T, tab, np.tile(c.reshape(-1, 1), (1, n1))).full()).ravel()
                for x, c, nz in zip(X0, C, noise)
            ]
        )

    def _failed(self, status: str, reason: str) -> RunResult:
        return RunResult(status=status, reason=reason, **dict.fromkeys(METRICS, math.nan))

    def _result(self, acc: np.ndarray) -> RunResult:
        a = dict(zip(_ACC, acc.tolist()))
        n1 = self.n + 1
        if not np.all(np.isfinite(acc)) or a["max_abs"] > BOUND:
            return self._failed(
                "error",
                f"error: the run diverged (a state, measurement or command is NaN, inf or beyond {BOUND:g}; "
                "sfjm simulate stops with SimulationError)",
            )
        exits = [(int(a[f"exit_{c}"]), n, a[f"exit_{c}_val"]) for c, n in (("l", "theta_l"), ("m", "theta_m"))]
        exits = [e for e in exits if e[0] >= 0]
        if exits:
            k, nm, val = min(exits)
            return self._failed(
                "lost",
                f"lost: {nm} left the workspace |theta| <= {WORKSPACE:.4g} rad at t = {k * self.dt:.4g} s "
                f"({nm} = {val:.4g} rad)",
            )
        T = self.n * self.dt
        return RunResult(
            status="ok",
            reason="",
            theta_m_rms=math.sqrt(a["sum_em2"] / n1),
            theta_l_rms=math.sqrt(a["sum_el2"] / n1),
            theta_m_max=a["max_em"],
            theta_l_max=a["max_el"],
            theta_l_rms_after_fault=math.sqrt(a["sum_el2_after"] / a["n_after"]) if a["n_after"] > 0 else math.nan,
            u_max_abs=a["max_u"],
            u_rms=math.sqrt(a["sum_u2"] / n1),
            u_tv=a["sum_du"] / T,
            sat_fraction=a["n_sat"] / n1,
        )
