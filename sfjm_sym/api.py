"""The public API: one call per task of the pipeline (the command line is a thin layer over it).

>>> import sfjm_sym as sj
>>> p = sj.preset("classic")
>>> r = sj.simulate("case2-consistent", p, t_end=0.05)
>>> r["theta_l"].shape, round(float(r.t[-1]), 3)
((51,), 0.05)

Every function takes the plant as a :class:`~sfjm_sym.model.params.Params`, a preset name or a
parameter file, and the tuning explicitly (``tuning=``: a :class:`~sfjm_sym.control.tuning.Tuning`
or a TOML file; None: the plant's default, :func:`~sfjm_sym.control.tuning.tuning_for`).  Bad
input raises an :class:`~sfjm_sym.core.errors.SfjmError` whose message is one line naming the
value and what would be valid; a missing optional package raises
:class:`~sfjm_sym.core.extras.MissingExtraError` naming the extra to install.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sfjm_sym.control.tuning import Tuning, load_tuning, tuning_for
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.extras import names_extra
from sfjm_sym.core.jsonutil import to_jsonable
from sfjm_sym.model.params import Params, load_params
from sfjm_sym.scenarios.scenario import Scenario, load_scenario
from sfjm_sym.structure.checks import Check

__all__ = [
    "Gains",
    "SimulationResult",
    "build_fmus",
    "check_codegen",
    "codegen",
    "design",
    "diagnose",
    "resolve_tuning",
    "run_campaign",
    "simulate",
    "verify",
]

ParamsLike = Params | str | Path
TuningLike = Tuning | str | Path | None


def resolve_tuning(params: ParamsLike, tuning: TuningLike = None) -> Tuning:
    """The tuning to use with ``params``: ``tuning`` itself, a tuning file over the plant's default, or the default.

    Parameters
    ----------
    params : Params, str or Path
        The plant (a preset, a parameter file or a :class:`Params`).
    tuning : Tuning, str, Path or None
        A :class:`Tuning`; a TOML tuning file (read over the plant's default tuning and checked
        against the plant); None: :func:`~sfjm_sym.control.tuning.tuning_for` the plant.

    Returns
    -------
    Tuning
        The tuning.

    Raises
    ------
    ParameterError
        Unknown file, bad TOML, an unstable sliding surface for this plant.

    Examples
    --------
    >>> resolve_tuning("printed").controller.zero_dynamics
    (21.6, 74.05, 166.5)
    """
    p = load_params(params)
    if isinstance(tuning, Tuning):
        return tuning
    if tuning is None:
        return tuning_for(p)
    if not isinstance(tuning, (str, Path)):
        raise SfjmError(f"tuning={tuning!r}: give a Tuning, a TOML tuning file or None")
    return load_tuning(tuning, base=tuning_for(p), params=p)


# ---------------------------------------------------------------------------------------------- design
@dataclass(frozen=True)
class Gains:
    """Observer gains of one scheme for one plant, with their certificate (a gains file in memory).

    Parameters
    ----------
    scheme : {"paper", "implementable"}
        The scheme designed for.
    payload : dict
        The gains-file content (:mod:`sfjm_sym.synthesis.gains`): gains, certified matrices, the
        certificate (solver, LMI eigenvalues, decay) and the model hash.
    """

    scheme: str
    payload: dict[str, Any] = field(repr=False)

    @property
    def certificate(self) -> dict[str, Any]:
        """The design's certificate (status, solver, LMI maximum eigenvalue, decay)."""
        return dict(self.payload["certificate"])

    @property
    def matrices(self) -> dict[str, np.ndarray]:
        """The gain matrices by name (``L`` for implementable; ``H1``, ``H2``, ``L``, ``P_w`` for paper)."""
        return {k: np.asarray(v, dtype=float) for k, v in self.payload["gains"].items()}

    def save(self, path: str | Path) -> Path:
        """Write the gains file (JSON), readable by ``sfjm design --check`` and ``simulate(gains=path)``.

        Parameters
        ----------
        path : str or Path
            Where to write.

        Returns
        -------
        Path
            ``path``.

        Examples
        --------
        >>> import tempfile, sfjm_sym as sj
        >>> g = sj.design("classic", scheme="implementable")
        >>> with tempfile.TemporaryDirectory() as d:
        ...     f = g.save(Path(d) / "g.json")
        ...     sj.Gains.load(f).scheme
        'implementable'
        """
        from sfjm_sym.synthesis.gains import write_gains

        return write_gains(self.payload, path)

    @classmethod
    def load(cls, path: str | Path) -> Gains:
        """Read a gains file (structurally validated; every problem named).

        Parameters
        ----------
        path : str or Path
            A file written by :meth:`save` or ``sfjm design -o``.

        Returns
        -------
        Gains
            The gains.
        """
        from sfjm_sym.synthesis.gains import read_gains

        data = read_gains(path)  # validates (a GainsFileError names the field)
        return cls(str(data["scheme"]), json.loads(Path(path).read_text()))

    def check(self) -> list[str]:
        """Re-verify the certificate with numpy only.

        Returns
        -------
        list of str
            The problems found; empty when the gains hold.
        """
        from sfjm_sym.synthesis.gains import check_gains_file

        return check_gains_file(self.payload)


@names_extra
def design(
    params: ParamsLike, scheme: str = "implementable", *, decay: float | None = None, tuning: TuningLike = None
) -> Gains:
    """Design the observer of ``scheme`` for ``params``.

    Parameters
    ----------
    params : Params, str or Path
        The plant.
    scheme : {"implementable", "paper"}
        ``implementable``: the Riccati-LMI observer of measured signals; ``paper``: the salvage
        design of LMI (31) (the corrected (31) itself is infeasible, E11/E13; its certificate is in
        ``certificate["lmi31_corrected"]``).
    decay : float, optional
        Certified decay rate α (default: the tuning's ``observer_decay`` / ``paper_decay``).
    tuning : Tuning, str, Path or None
        See :func:`resolve_tuning`.

    Returns
    -------
    Gains
        Gains and certificate.

    Raises
    ------
    InfeasibleDesign
        If the design LMI has no solution (its certificate is attached).
    MissingExtraError
        Without the ``design`` extra (cvxpy, clarabel).

    Examples
    --------
    >>> import sfjm_sym as sj
    >>> g = sj.design("classic")
    >>> g.matrices["L"].shape, g.certificate["status"]
    ((8, 4), 'optimal')
    """
    from sfjm_sym.core.validation import finite_number
    from sfjm_sym.synthesis.payload import design_payload

    p = load_params(params)
    if scheme not in ("paper", "implementable"):
        raise SfjmError(f"scheme={scheme!r}; valid for a design: implementable, paper")
    tn = resolve_tuning(p, tuning)
    alpha = (tn.paper_decay if scheme == "paper" else tn.observer_decay) if decay is None else decay
    alpha = finite_number(alpha, "decay", positive=True)
    _design, payload = design_payload(scheme, p, alpha)
    return Gains(scheme, payload)


# ------------------------------------------------------------------------------------------ simulation
@dataclass(frozen=True)
class SimulationResult:
    """One closed-loop run: the time grid, every logged signal, its metrics.

    Signals are looked up by name (``r["theta_l"]``, ``r["v_hat"]``, ``r["u"]``; the names of
    :mod:`sfjm_sym.core.layout`, references ``<x>_ref``, measurements ``y_<x>``).

    Parameters
    ----------
    t : ndarray
        Sample times, s (``k·dt``).
    data : dict of str to ndarray
        Logged signals by name.
    scheme, scenario, params : str
        What ran.
    metrics : dict
        Tracking, effort, chattering and estimation metrics (:func:`sfjm_sym.simulation.simulate.metrics`).
    """

    t: np.ndarray
    data: Mapping[str, np.ndarray] = field(repr=False)
    scheme: str
    scenario: str
    params: str
    metrics: dict[str, Any] = field(repr=False)

    @property
    def names(self) -> list[str]:
        """The logged signals' names (the CSV columns after ``t``)."""
        return list(self.data)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[name]
        except KeyError:
            raise KeyError(f"no signal {name!r} in this run; logged: {', '.join(self.data)}") from None

    def __contains__(self, name: object) -> bool:
        return name in self.data

    def __iter__(self) -> Iterator[str]:
        return iter(self.data)

    def to_csv(self, path: str | Path) -> Path:
        """Write ``t`` and every signal as CSV columns (header = names).

        Parameters
        ----------
        path : str or Path
            Output file.

        Returns
        -------
        Path
            ``path``.
        """
        cols = ["t", *self.data]
        arr = np.column_stack([self.t, *self.data.values()])
        np.savetxt(path, arr, delimiter=",", header=",".join(cols), comments="", fmt="%.10g")
        return Path(path)

    def summary(self) -> dict[str, Any]:
        """What ran and its metrics, as JSON-ready data (the ``--json`` of ``sfjm simulate``)."""
        return to_jsonable(
            {"scenario": self.scenario, "scheme": self.scheme, "params": self.params, "metrics": self.metrics}
        )


def _gains_arg(gains: Gains | str | Path | None) -> Any:
    if gains is None or isinstance(gains, (str, Path)):
        return None if gains is None else str(gains)
    if isinstance(gains, Gains):
        return gains.payload
    raise SfjmError(f"gains={gains!r}: give a Gains (from design), a gains file or None")


@names_extra
def simulate(
    scenario: Scenario | str | Path,
    params: ParamsLike = "classic",
    scheme: str = "implementable",
    *,
    gains: Gains | str | Path | None = None,
    tuning: TuningLike = None,
    t_end: float | None = None,
    dt: float = 1e-3,
    compiled: bool = False,
    plant: ParamsLike | None = None,
) -> SimulationResult:
    """Simulate ``scenario`` in closed loop with ``scheme`` on ``params``.

    The paper's scenarios (ideal sensor, unlimited actuator) run the continuous closed loop (RK4);
    a scenario with a measurement chain (noise, quantization, delay) or an actuator limit runs the
    sampled loop at ``dt`` (:func:`sfjm_sym.simulation.sampled_loop.simulate_sampled`).  Metrics are
    on the true state.

    Parameters
    ----------
    scenario : Scenario, str or Path
        A built-in name (``sfjm scenarios``), a TOML file or a :class:`Scenario`.
    params : Params, str or Path
        The plant.
    scheme : str
        ``implementable``, ``paper`` (oracle inputs from the simulation) or a baseline (``lqr``, ``smc``).
    gains : Gains, str, Path or None
        Observer gains (from :func:`design` or a gains file); None: designed on the fly.
    tuning : Tuning, str, Path or None
        See :func:`resolve_tuning` (observer schemes only).
    t_end : float, optional
        Horizon, s (default: the scenario's).
    dt : float
        Step, s.
    compiled : bool
        Generate and compile the whole run as C (faster for long runs; same result to rounding).
    plant : Params, str, Path or None
        A plant other than ``params`` (e.g. a sampled plant of a campaign, ``DIR/worst/*-plant.toml``):
        the controller and the references stay designed for ``params``.  Only for scenarios that run
        the sampled loop (a ``[measurement]`` or ``[actuator]`` table).

    Returns
    -------
    SimulationResult
        Signals and metrics.

    Raises
    ------
    SimulationError
        The run diverged or produced NaN (the message names the time and signal).

    Examples
    --------
    >>> import sfjm_sym as sj
    >>> r = sj.simulate("case1-printed", "classic", "lqr", t_end=0.01)
    >>> sorted(k for k in r.metrics if k.startswith("theta"))
    ['theta_l_max', 'theta_l_rms', 'theta_m_max', 'theta_m_rms']
    """
    from sfjm_sym.simulation.schemes import run_scheme
    from sfjm_sym.simulation.simulate import metrics

    p = load_params(params)
    sc = load_scenario(scenario)
    kw: dict[str, Any] = {}
    if gains is not None:
        kw["gains"] = _gains_arg(gains)
    if tuning is not None:
        kw["tuning"] = resolve_tuning(p, tuning)
    if plant is None:
        traj = run_scheme(sc, scheme, p, compiled=compiled, dt=dt, t_end=t_end, **kw)
    else:
        traj = _simulate_other_plant(sc, scheme, p, load_params(plant), dt, t_end, compiled, kw)
    return SimulationResult(traj.t, traj.data, traj.scheme, traj.scenario, traj.params, metrics(traj))


def _simulate_other_plant(
    sc: Scenario, scheme: str, p: Params, plant: Params, dt: float, t_end: float | None, compiled: bool, kw: Any
) -> Any:
    """The sampled loop of ``scheme`` designed for ``p`` (as run_scheme builds it) on the plant ``plant``."""
    from sfjm_sym.simulation.sampled_loop import simulate_sampled
    from sfjm_sym.simulation.schemes import make_scheme

    if sc.measurement.ideal and not sc.actuator.limited:
        raise SfjmError(
            f"plant={plant.name!r}: a plant other than the design parameters needs the sampled loop; the scenario "
            f"{sc.name!r} has an ideal sensor and no actuator limit (add a [measurement] or [actuator] table)"
        )
    limit = sc.actuator.u_max if sc.actuator.limited else None
    scm = make_scheme(scheme, p, u_max=limit, noise=sc.measurement.sigma, **kw)
    return simulate_sampled(sc, p, scm, dt, t_end, compiled=compiled, plant=plant)


# ------------------------------------------------------------------------------------------ campaigns
@names_extra
def run_campaign(
    spec: str | Path | Mapping[str, Any],
    *,
    runs: int | None = None,
    out: str | Path = "campaign",
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    batch_size: int | None = None,
    sobol: bool = False,
    progress: bool = True,
    worst: int = 3,
) -> dict[str, Any]:
    """Run a robustness campaign on Dask and write its table, results and worst runs under ``out``.

    Parameters
    ----------
    spec : str, Path or mapping
        A built-in campaign (``robustness-classic``, ``robustness-printed``), a TOML spec file or its data
        (docs/campaign.md).
    runs : int, optional
        Instead of the spec's run count.
    out : str or Path
        Output folder (new or empty; with ``resume``, an interrupted campaign's).
    workers : int, optional
        Worker processes of the embedded Dask cluster (default: one per core).
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://HOST:8786``) instead of the embedded cluster.
    resume : bool
        Keep the complete batches of ``out`` and run the others.
    batch_size : int, optional
        Runs per task (default: the spec's, else :func:`sfjm_sym.campaign.engine.batch_size_for`).
    sobol : bool
        Also estimate Sobol' indices (needs the ``sensitivity`` extra).
    progress : bool
        Show a progress bar on stderr.
    worst : int
        Worst runs per scheme exported under ``out/worst``.

    Returns
    -------
    dict
        The summary of :func:`sfjm_sym.campaign.results.write_results` (per scheme the pass probability
        with its 95 % Wilson interval, the worst runs, the sensitivities), plus ``engine`` (batches,
        workers, wall time, runs/s), ``out``, ``table`` (the Parquet file) and ``replay`` (the worst runs'
        files and ``sfjm simulate`` commands).

    Raises
    ------
    CampaignSpecError
        A malformed spec.
    CampaignError
        A non-empty ``out`` without ``resume``, a resume of another campaign, an unreachable scheduler.

    Examples
    --------
    >>> import tempfile
    >>> from sfjm_sym.campaign.spec import load_spec
    >>> spec = load_spec("robustness-classic").data
    >>> spec = {**spec, "schemes": ["lqr"], "base": {**spec["base"], "t_end": 0.5}}
    >>> with tempfile.TemporaryDirectory() as d:
    ...     s = run_campaign(spec, runs=8, out=Path(d) / "c", workers=1, progress=False, worst=1)
    >>> s["runs"], 0.0 <= s["schemes"]["lqr"]["pass_probability"] <= 1.0
    (8, True)
    """
    from sfjm_sym.campaign.engine import read_table, run_campaign
    from sfjm_sym.campaign.replay import export_worst, no_nan
    from sfjm_sym.campaign.results import write_results
    from sfjm_sym.campaign.spec import load_spec

    s = load_spec(spec).with_runs(runs)
    out = Path(out)
    info = run_campaign(
        s, out, workers=workers, scheduler=scheduler, resume=resume, batch_size=batch_size, progress=progress
    )
    table = read_table(out)
    summary = write_results(
        out,
        table,
        spec_name=s.name,
        main_metric=s.main_metric,
        criteria=s.criteria_rules(),
        schemes=list(s.schemes),
        sobol=sobol,
    )
    entries = export_worst(s, table, out, k=worst)
    out_info = {"engine": info, "out": str(out), "table": str(out / "runs.parquet"), "replay": entries}
    return {**summary, **no_nan(out_info)}


# ----------------------------------------------------------------------------------- structure checks
def verify(params: ParamsLike = "classic") -> list[Check]:
    """Check every printed matrix of Sec. IV and every structural claim of the paper.

    Parameters
    ----------
    params : Params, str or Path
        The plant the structural checks run on (the printed-number checks always use the paper's).

    Returns
    -------
    list of Check
        Each ``holds``, ``erratum-confirmed`` (the paper is wrong as docs/errata.md records, id in
        ``erratum``) or ``fails``.

    Examples
    --------
    >>> import sfjm_sym as sj
    >>> checks = sj.verify("classic")
    >>> any(c.status == "fails" for c in checks)
    False
    """
    from sfjm_sym.structure.verify import run_checks

    return run_checks(load_params(params))


def diagnose(params: ParamsLike = "classic") -> dict[str, Any]:
    """Solvability of the fault/disturbance estimation problem (Remark 9, (26)).

    Parameters
    ----------
    params : Params, str or Path
        The plant.

    Returns
    -------
    dict
        Normal rank, invariant zeros (with directions), identifiable signals, observability of the
        augmented pairs, ranks of B_a and B_f.

    Examples
    --------
    >>> import sfjm_sym as sj
    >>> [round(z["re"], 6) for z in sj.diagnose("printed")["invariant_zeros"]]
    [0.5]
    """
    from sfjm_sym.structure.diagnose import diagnose as run

    return run(load_params(params))


# ------------------------------------------------------------------------------------- C and FMUs
def _registry(params: ParamsLike | None, tuning: TuningLike) -> Any:
    from sfjm_codegen.build import registry_for

    if params is None and tuning is None:
        return None
    p = load_params("classic" if params is None else params)
    return registry_for(p, None if tuning is None else resolve_tuning(p, tuning))


def codegen(
    params: ParamsLike | None = None, out: str | Path | None = None, *, tuning: TuningLike = None
) -> list[Path]:
    """Emit the embedded C of the implementable controller and the plant.

    Parameters
    ----------
    params : Params, str, Path or None
        The plant; None with ``tuning=None``: the default build (preset ``classic``).
    out : str or Path
        Output folder.  Only in a source checkout may it be left out for the default build (the
        committed ``generated/c``).
    tuning : Tuning, str, Path or None
        See :func:`resolve_tuning`.

    Returns
    -------
    list of Path
        The files written.

    Examples
    --------
    >>> import tempfile, sfjm_sym as sj
    >>> with tempfile.TemporaryDirectory() as d:
    ...     "sfjm.h" in {f.name for f in sj.codegen("classic", out=d)}
    True
    """
    from sfjm_codegen.build import write_c

    return write_c(out, _registry(params, tuning), "codegen")


def check_codegen(
    params: ParamsLike | None = None, out: str | Path | None = None, *, tuning: TuningLike = None
) -> list[str]:
    """Whether the C in ``out`` is what :func:`codegen` would write now.

    Parameters
    ----------
    params, out, tuning
        As for :func:`codegen`.

    Returns
    -------
    list of str
        One line per file that differs, is missing or is stale; empty when current.

    Examples
    --------
    >>> import sfjm_sym as sj
    >>> from sfjm_codegen.build import source_checkout
    >>> source_checkout() is None or sj.check_codegen() == []
    True
    """
    from sfjm_codegen.build import check_c

    return check_c(out, _registry(params, tuning), "check_codegen")[1]


@names_extra
def build_fmus(
    params: ParamsLike | None = None,
    out: str | Path | None = None,
    *,
    tuning: TuningLike = None,
    platforms: Sequence[str] | None = None,
) -> list[Path]:
    """Build the FMUs (plant, controller, closed loop, reference; FMI 2.0 and 3.0) and the SSP package.

    Parameters
    ----------
    params, tuning
        As for :func:`codegen`.
    out : str or Path
        Folder for the sources and the ``.fmu`` archives (in a source checkout, None: the default
        build into ``generated/fmu`` and ``build/fmu``).
    platforms : sequence of str or None
        FMI 3 platform tuples to cross-compile for (``x86_64-linux``, ``x86_64-windows``,
        ``x86_64-darwin``, ``aarch64-darwin``, ``aarch64-linux``; docs/fmu-platforms.md); None: all of
        them; empty: only the host compiler's binary.

    Returns
    -------
    list of Path
        The ``.fmu`` archives (``sfjm_closed_loop.ssp`` is written next to them).

    Raises
    ------
    MissingExtraError
        Without the ``fmu`` extra (fmpy, ziglang).

    Examples
    --------
    >>> import tempfile, sfjm_sym as sj
    >>> with tempfile.TemporaryDirectory() as d:
    ...     names = {f.name for f in sj.build_fmus("classic", out=d, platforms=["x86_64-linux"])}
    >>> {"sfjm_closed_loop.fmu", "sfjm_controller.fmu", "sfjm_plant_me_fmi2.fmu"} <= names
    True
    """
    from sfjm_codegen.fmu.build import build_fmus as run

    return [b.archive for b in run(out, _registry(params, tuning), "build_fmus", platforms)]
