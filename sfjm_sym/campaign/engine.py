"""Running a campaign on Dask: batches of runs as tasks, each batch streamed to Parquet as it completes.

* **Cluster**: an embedded ``distributed.LocalCluster`` (one single-threaded worker process per
  core, or ``workers``), or an existing scheduler (``scheduler="tcp://HOST:8786"``, started with
  ``dask scheduler`` and ``dask worker tcp://HOST:8786 --nthreads 1`` on each machine).
* **Tasks**: batch ``b`` is the runs ``[b·B, min((b+1)·B, runs))``, every scheme of the spec on each.
  A worker builds the compiled kernel of each scheme once (:class:`~sfjm_sym.campaign.kernel.Kernel`,
  cached in the worker process; its C in the jit cache on disk) and reuses it for every batch.
  At most ``IN_FLIGHT_PER_WORKER`` tasks per worker are submitted at a time, so memory stays
  bounded whatever the run count.
* **Batch size** (:func:`batch_size_for`): large enough that the task overhead (scheduling,
  transfer of the result and its Parquet write, measured by ``benchmarks/bench_campaign.py``) is
  below 5 % of the task's compute, small enough that every worker gets at least 4 tasks; a multiple
  of :data:`~sfjm_sym.campaign.kernel.RUNS_PER_CALL`.
* **Storage**: ``DIR/batches/batch-<b>.parquet`` (written to a temporary name, then renamed: a file
  that exists is complete), ``DIR/campaign.json`` (spec name, hash, run count, batch size, seed,
  versions), ``DIR/spec.toml`` (the spec's text), at the end ``DIR/runs.parquet`` (every batch, in run
  order), the results of :func:`sfjm_sym.campaign.results.write_results` and ``DIR/worst/``.
  ``resume=True`` keeps the complete batches of an interrupted campaign with the same spec hash,
  run count and batch size and runs the others.
* **Determinism**: a run's draws depend only on ``(seed, run)`` and a run's result only on its
  draws, so the table is the same for any worker count, batch size or scheduler.
"""

from __future__ import annotations

import itertools
import json
import logging
import math
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from sfjm_sym.campaign.kernel import RUNS_PER_CALL, Kernel
from sfjm_sym.campaign.sampling import draw_run
from sfjm_sym.campaign.spec import CampaignSpec, CampaignSpecError
from sfjm_sym.campaign.table import batch_columns, schema
from sfjm_sym.core.errors import SfjmError

__all__ = [
    "IN_FLIGHT_PER_WORKER",
    "TASK_RUN_SCHEMES",
    "CampaignError",
    "batch_size_for",
    "read_table",
    "run_batch",
    "run_campaign",
]

#: run×scheme evaluations per task: about 0.7 s of compute (20-s runs at 3-4 ms), against a task
#: overhead of a few ms (benchmarks/bench_campaign.py measures it), so the overhead stays below 5 %
TASK_RUN_SCHEMES = 200
#: tasks submitted per worker at a time (bounds the memory of pending results)
IN_FLIGHT_PER_WORKER = 3

_KERNELS: dict[tuple[str, str, float], Kernel] = {}
_TASK_KEYS = ("build_s", "compute_s", "cpu_s", "worker", "span")  # what run_campaign keeps of a task


class CampaignError(SfjmError):
    """A campaign cannot run as asked (output folder, resume mismatch, cluster)."""


def batch_size_for(runs: int, n_schemes: int, workers: int) -> int:
    """The default runs per task (module docstring).

    Parameters
    ----------
    runs : int
        Runs of the campaign.
    n_schemes : int
        Schemes per run.
    workers : int
        Workers of the cluster.

    Returns
    -------
    int
        ``min(ceil(TASK_RUN_SCHEMES / n_schemes), ceil(runs / (4 workers)))``, at least
        :data:`RUNS_PER_CALL`, rounded up to a multiple of it.

    Examples
    --------
    >>> batch_size_for(10_000, 6, 2), batch_size_for(200, 6, 2), batch_size_for(10, 1, 8)
    (40, 32, 8)
    """
    b = min(math.ceil(TASK_RUN_SCHEMES / max(n_schemes, 1)), math.ceil(runs / (4 * max(workers, 1))))
    b = max(b, RUNS_PER_CALL)
    return RUNS_PER_CALL * math.ceil(b / RUNS_PER_CALL)


def _kernel(spec: CampaignSpec, scheme: str) -> Kernel:
    key = (spec.hash, scheme, spec.scenario.t_end)
    if key not in _KERNELS:
        _KERNELS[key] = Kernel(spec, scheme)
    return _KERNELS[key]


def run_batch(spec: CampaignSpec, start: int, stop: int) -> dict[str, Any]:
    """The rows of the runs ``start .. stop - 1`` (the task a worker runs).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    start, stop : int
        The runs.

    Returns
    -------
    dict
        ``columns``: the batch's columns (:func:`sfjm_sym.campaign.table.batch_columns`); ``build_s``: the
        time spent building kernels (the first task on a worker), ``compute_s``: the rest of the task;
        ``cpu_s``: the processor time the task's thread got for that rest (below ``compute_s`` when
        other processes share the cores); ``worker``: the process id, ``span``: the task's start and
        end (``time.time()``, s).

    Examples
    --------
    >>> from sfjm_sym.campaign.spec import load_spec, spec_from_dict
    >>> s = load_spec("robustness-classic")
    >>> s = spec_from_dict({**s.data, "schemes": ["lqr"], "base": {**s.data["base"], "t_end": 0.05}})
    >>> b = run_batch(s, 3, 5)
    >>> b["columns"]["run"], b["columns"]["scheme"]
    ([3, 4], ['lqr', 'lqr'])
    """
    w0 = time.time()
    t0 = time.perf_counter()
    kernels = {s: _kernel(spec, s) for s in spec.schemes}
    t1, c1 = time.perf_counter(), time.thread_time()
    draws = [draw_run(spec, i) for i in range(start, stop)]
    cols = batch_columns(spec, draws, {s: k.run(draws) for s, k in kernels.items()})
    t2, c2 = time.perf_counter(), time.thread_time()
    return {
        "columns": cols,
        "build_s": t1 - t0,
        "compute_s": t2 - t1,
        "cpu_s": c2 - c1,
        "worker": os.getpid(),
        "span": (w0, w0 + t2 - t0),
    }


def _versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": platform.python_version()}
    for pkg in ("sfjm-sym", "casadi", "numpy", "scipy", "dask", "distributed", "pyarrow"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def _manifest(spec: CampaignSpec, batch: int, n_batches: int) -> dict[str, Any]:
    return {
        "campaign": spec.name,
        "spec_hash": spec.hash,
        "source": spec.source,
        "runs": spec.runs,
        "seed": spec.seed,
        "schemes": list(spec.schemes),
        "batch_size": batch,
        "batches": n_batches,
        "t_end": spec.scenario.t_end,
    }


def _prepare_out(out: Path, spec: CampaignSpec, batch: int, n_batches: int, resume: bool) -> Path:
    manifest = _manifest(spec, batch, n_batches)
    mpath = out / "campaign.json"
    if resume:
        if not mpath.is_file():
            raise CampaignError(f"--resume: {out} holds no campaign (no campaign.json); run it without --resume")
        try:
            old = json.loads(mpath.read_text())
        except (OSError, ValueError) as exc:
            raise CampaignError(f"--resume: {mpath} is not a readable campaign manifest ({exc})") from None
        for key in ("spec_hash", "runs", "batch_size", "t_end"):
            if old.get(key) != manifest[key]:
                raise CampaignError(
                    f"--resume: {out} holds a campaign with {key} = {old.get(key)!r}, not {manifest[key]!r}; "
                    "resume with the same spec, --runs and --batch-size, or use another --out"
                )
    elif out.exists() and any(out.iterdir()):
        raise CampaignError(f"--out {out}: the folder is not empty; use --resume to continue it, or another folder")
    try:
        (out / "batches").mkdir(parents=True, exist_ok=True)
        mpath.write_text(json.dumps({**manifest, "versions": _versions()}, indent=2))
        if spec.text:
            (out / "spec.toml").write_text(spec.text)
    except OSError as exc:
        raise CampaignError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    return out / "batches"


def _write_batch(path: Path, spec: CampaignSpec, cols: dict[str, list[Any]]) -> int:
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.table(cols, schema=schema(spec))
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return table.num_rows


def read_table(out: Path) -> Any:
    """The per-run table of a campaign folder (``runs.parquet``, else its batches), sorted by run and scheme.

    Parameters
    ----------
    out : Path
        The campaign's folder.

    Returns
    -------
    pyarrow.Table
        The table.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    out = Path(out)
    if (out / "runs.parquet").is_file():
        return pq.read_table(out / "runs.parquet")
    files = sorted((out / "batches").glob("batch-*.parquet"))
    if not files:
        raise CampaignError(f"{out}: no batches")
    return pa.concat_tables([pq.read_table(f) for f in files])


class _Progress:
    """A one-line progress bar on stderr (redrawn on a terminal, a line every 10 % otherwise)."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self.total, self.done, self.enabled = total, done, enabled
        self.t0, self.start_done = time.perf_counter(), done
        self.tty = sys.stderr.isatty()
        self.last_decile = -1

    def update(self, n: int) -> None:
        self.done += n
        if not self.enabled:
            return
        el = time.perf_counter() - self.t0
        rate = (self.done - self.start_done) / el if el > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        frac = self.done / self.total
        bar = "#" * int(30 * frac) + "." * (30 - int(30 * frac))
        line = f"campaign [{bar}] {self.done}/{self.total} runs {100 * frac:3.0f} % {rate:7.1f} runs/s ETA {eta:5.0f} s"
        if self.tty:
            print("\r" + line, end="" if self.done < self.total else "\n", file=sys.stderr, flush=True)
        elif int(10 * frac) > self.last_decile:
            self.last_decile = int(10 * frac)
            print(line, file=sys.stderr, flush=True)


def _client(workers: int | None, scheduler: str | None) -> tuple[Any, Any, int]:
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:  # ValueError: not an address (e.g. no port)
            raise CampaignError(
                f"--scheduler {scheduler}: cannot connect ({exc}); give the scheduler's address, e.g. tcp://HOST:8786"
            ) from None
        n = len(client.scheduler_info().get("workers", {}))
        if n == 0:
            client.wait_for_workers(1, timeout=60)
            n = len(client.scheduler_info().get("workers", {}))
        return client, None, max(n, 1)
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=logging.ERROR
    )
    return Client(cluster), cluster, n


def run_campaign(
    spec: CampaignSpec,
    out: Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    batch_size: int | None = None,
    progress: bool = True,
    on_batch: Callable[[int], None] | None = None,
) -> dict[str, Any]:
    """Run every batch of ``spec`` not yet in ``out`` and write ``runs.parquet`` (module docstring).

    Parameters
    ----------
    spec : CampaignSpec
        The campaign.
    out : Path
        Output folder (empty or new; with ``resume``, an interrupted campaign's).
    workers : int, optional
        Worker processes of the embedded cluster (default: one per core).
    scheduler : str, optional
        Address of an existing Dask scheduler instead of the embedded cluster.
    resume : bool
        Keep the complete batches of ``out``.
    batch_size : int, optional
        Runs per task (default: the spec's, else :func:`batch_size_for`).
    progress : bool
        Show the progress bar.
    on_batch : callable, optional
        Called with the batch index after each batch is written.

    Returns
    -------
    dict
        ``batches``, ``batch_size``, ``workers``, ``ran`` (runs computed now), ``wall_s``, ``runs_per_s``,
        ``build_s`` and ``compute_s`` (the tasks' kernel builds and the rest of their time, summed over the
        workers), ``first_batch_s`` (wall time to the first result), ``tasks`` (per task: batch, runs,
        build_s, compute_s, cpu_s, worker, span; see :func:`run_batch`).
    """
    if workers is not None and scheduler is not None:
        raise CampaignError("give --workers (the embedded cluster) or --scheduler (an existing one), not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise CampaignError(f"--workers {workers!r}: expected an integer >= 1")
    if batch_size is not None and (isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1):
        raise CampaignSpecError(f"--batch-size {batch_size!r}: expected an integer >= 1")
    import distributed  # noqa: F401 - both extras before any cluster starts (a missing one: MissingExtraError)
    import pyarrow.parquet  # noqa: F401

    out = Path(out)
    if not resume and out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise CampaignError(f"--out {out}: the folder is not empty; use --resume to continue it, or another folder")
    t0 = time.perf_counter()
    client, cluster, n_workers = _client(workers, scheduler)
    try:
        batch = batch_size or spec.batch_size or batch_size_for(spec.runs, len(spec.schemes), n_workers)
        n_batches = math.ceil(spec.runs / batch)
        bdir = _prepare_out(out, spec, batch, n_batches, resume)
        todo = [b for b in range(n_batches) if not (bdir / f"batch-{b:06d}.parquet").is_file()]
        done_runs = spec.runs - sum(min(batch, spec.runs - b * batch) for b in todo)
        bar = _Progress(spec.runs, done_runs, progress)
        from distributed import as_completed

        spec_f = client.scatter(spec, broadcast=True)
        pending = iter(todo)
        window = max(1, IN_FLIGHT_PER_WORKER * n_workers)

        batch_of: dict[str, int] = {}

        def submit(b: int) -> Any:
            stop = min((b + 1) * batch, spec.runs)
            key = f"sfjm-campaign-{spec.hash[:12]}-{batch}-{b}"
            batch_of[key] = b
            return client.submit(run_batch, spec_f, b * batch, stop, key=key, pure=False)

        ac = as_completed([submit(b) for b in itertools.islice(pending, window)])
        ran, build_s, compute_s, t_first = 0, 0.0, 0.0, math.nan
        tasks: list[dict[str, Any]] = []

        def n_runs_of(b: int) -> int:
            return min((b + 1) * batch, spec.runs) - b * batch

        for fut in ac:
            b = batch_of[fut.key]
            try:
                task = fut.result()
            except SfjmError:
                raise
            except Exception as exc:  # a task that failed on the cluster (after its retries)
                raise CampaignError(f"batch {b} failed on the cluster: {type(exc).__name__}: {exc}") from None
            rows = _write_batch(bdir / f"batch-{b:06d}.parquet", spec, task["columns"])
            build_s += task["build_s"]
            compute_s += task["compute_s"]
            if math.isnan(t_first):
                t_first = time.perf_counter() - t0
            tasks.append(
                {
                    "batch": b,
                    "runs": n_runs_of(b),
                    **{k: task[k] for k in ("build_s", "compute_s", "cpu_s", "worker", "span")},
                }
            )
            fut.release()
            n_runs = rows // len(spec.schemes)
            ran += n_runs
            bar.update(n_runs)
            if on_batch is not None:
                on_batch(b)
            nxt = next(pending, None)
            if nxt is not None:
                ac.add(submit(nxt))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    _combine(out, spec)
    wall = time.perf_counter() - t0
    return {
        "batches": n_batches,
        "batch_size": batch,
        "workers": n_workers,
        "ran": ran,
        "wall_s": wall,
        "runs_per_s": ran / wall if wall > 0 else math.nan,
        "build_s": build_s,
        "compute_s": compute_s,
        "first_batch_s": t_first,
        "tasks": tasks,
    }


def _combine(out: Path, spec: CampaignSpec) -> None:
    """``runs.parquet``: the batches in run order, streamed (one batch in memory at a time)."""
    import pyarrow.parquet as pq

    files = sorted((out / "batches").glob("batch-*.parquet"))
    tmp = out / f".runs.{os.getpid()}.tmp"
    with pq.ParquetWriter(tmp, schema(spec)) as w:
        for f in files:
            w.write_table(pq.read_table(f, schema=schema(spec)))
    os.replace(tmp, out / "runs.parquet")
