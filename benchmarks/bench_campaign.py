"""Benchmark: robustness campaigns (issue 14): the compiled run, the engine's runs/s and parallel efficiency.

Measured in one process, each against a baseline measured in the same run:

* **kernel**: ms per 20-s, 1-kHz run of the implementable scheme (``sfjm_sym.campaign.kernel.Kernel``,
  8 runs per call; the C loop alone with 1, 2 and 4 runs stepped at once, checked bit-identical, and
  the host's noise draw apart), against the single-run command (``sj.simulate(..., compiled=True)`` of a run's
  replay files, what ``sfjm simulate`` does: scheme, graph, compiled C from the cache, the run) and
  against the same sample stepped in Python (``numpy_eval.numpy_step`` of the kernel's SX sample, one
  numpy call per instruction; timed on ``--numpy-steps`` samples and extrapolated to 20 s);
* **engine**: steady runs/s of ``run_campaign`` (embedded LocalCluster) with 1 and 2 workers, from the
  completion times of the batches after the first (so the cluster start and the kernels' build are
  left out: reported apart), against the single-process ideal 1000 / (kernel ms per run); the
  parallel efficiency is runs/s(W) / (W · ideal) and the task overhead 1 − runs/s(1) / ideal;
* **10 000 runs**: the wall time of a 10 000-run campaign of the implementable scheme on the two
  cores, extrapolated from the 2-worker measurement (start-up + runs / steady rate), or run for real
  with ``--full``.

Targets: kernel <= 5 ms per run, >= 400 runs/s on 2 cores, efficiency >= 0.9.  The machine may be
shared: the numbers are meaningful as the ratios printed next to them.

Run: ``python benchmarks/bench_campaign.py [--runs 96] [--full]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from numpy_eval import numpy_step

import sfjm_sym as sj
from sfjm_sym.campaign.engine import run_campaign
from sfjm_sym.campaign.kernel import RUNS_PER_CALL, Kernel, draw_noise
from sfjm_sym.campaign.native import NativeFold
from sfjm_sym.campaign.replay import export_run
from sfjm_sym.campaign.sampling import draw_run
from sfjm_sym.campaign.spec import load_spec, spec_from_dict


def _spec(runs: int):
    data = {**load_spec("robustness-classic").data, "schemes": ["implementable"], "runs": runs}
    return spec_from_dict(data)


def kernel_times(spec, repeat: int, numpy_steps: int) -> dict[str, float]:
    t0 = time.perf_counter()
    k = Kernel(spec, "implementable")
    build = time.perf_counter() - t0
    draws = [draw_run(spec, i) for i in range(2 * RUNS_PER_CALL)]
    k.run(draws)
    per_run = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        k.run(draws)
        per_run.append((time.perf_counter() - t0) / len(draws))
    inits = [k.initial(d) for d in draws[:RUNS_PER_CALL]]
    X0, C, noise = (np.stack([it[j] for it in inits]) for j in range(3))
    call = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        k._call(X0, C, noise)
        call.append((time.perf_counter() - t0) / RUNS_PER_CALL)
    # the C loop with 1, 2 and 4 runs at once (the same numbers: checked), in turn in the same run
    lanes: dict[int, list[float]] = {}
    folds = {n: NativeFold(k.step, n) for n in (1, 2, 4)}
    ref = folds[1](X0, noise, k._tab, C).tobytes()
    for _ in range(repeat):
        for n, f in folds.items():
            t0 = time.perf_counter()
            out = f(X0, noise, k._tab, C)
            lanes.setdefault(f.lanes, []).append((time.perf_counter() - t0) / RUNS_PER_CALL)
            assert out.tobytes() == ref, f"{n} lanes differ from the scalar loop"
    buf = np.empty_like(noise[0])
    drawn = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for d in draws[:RUNS_PER_CALL]:
            draw_noise(spec.scenario.measurement, d.noise_seed, buf)
        drawn.append((time.perf_counter() - t0) / RUNS_PER_CALL)
    # the single-run command on the replay files of run 0
    with tempfile.TemporaryDirectory() as d:
        e = export_run(spec, 0, "implementable", Path(d), {})
        sj.simulate(e["scenario"], spec.params, "implementable", plant=e["plant"], compiled=True)
        t0 = time.perf_counter()
        sj.simulate(e["scenario"], spec.params, "implementable", plant=e["plant"], compiled=True)
        single = time.perf_counter() - t0
    # the same sample stepped in Python (numpy calls), extrapolated
    step = numpy_step(k.step)
    x, c, nz = k.initial(draws[0])
    X = x.copy()
    t0 = time.perf_counter()
    for i in range(numpy_steps):
        X = np.asarray(step(X, nz[i], k._tab[i], c)[0], dtype=float).ravel()
    py = (time.perf_counter() - t0) / numpy_steps * (k.n + 1)
    return {
        "build_s": build,
        "kernel_ms": 1e3 * statistics.median(per_run),
        "call_ms": 1e3 * statistics.median(call),
        "lanes_ms": {n: 1e3 * statistics.median(v) for n, v in sorted(lanes.items())},
        "noise_ms": 1e3 * statistics.median(drawn),
        "single_ms": 1e3 * single,
        "python_ms": 1e3 * py,
    }


def engine_rate(spec, workers: int) -> dict[str, float]:
    """Steady runs/s and task overhead from the workers' own clocks (one machine: time.time() is shared)."""
    batch = spec.runs // (8 * workers)
    batch = max(RUNS_PER_CALL, RUNS_PER_CALL * (batch // RUNS_PER_CALL))
    with tempfile.TemporaryDirectory() as d:
        t0, c0 = time.perf_counter(), time.process_time()
        info = run_campaign(spec, Path(d) / "c", workers=workers, batch_size=batch, progress=False)
        wall, client_cpu = time.perf_counter() - t0, time.process_time() - c0
    by_worker: dict[int, list[dict]] = {}
    for t in info["tasks"]:
        by_worker.setdefault(t["worker"], []).append(t)
    busy = idle = runs = cpu = 0.0
    ends, starts = [], []
    for tasks in by_worker.values():
        tasks.sort(key=lambda t: t["span"][0])
        steady = tasks[1:]  # after the worker's first task (its kernel build)
        for prev, t in zip(tasks, steady):
            idle += t["span"][0] - prev["span"][1]  # waiting for the next task: scheduling, transfer
            busy += t["span"][1] - t["span"][0]
            cpu += t["cpu_s"]
            runs += t["runs"]
        if steady:
            starts.append(tasks[0]["span"][1])
            ends.append(steady[-1]["span"][1])
    span = max(ends) - min(starts)
    per_run_ms = 1e3 * busy / runs  # a worker's time per run inside its tasks
    return {
        "wall_s": wall,
        "runs_per_s": runs / span,
        "batch": batch,
        "overhead": idle / (idle + busy),
        "per_run_ms": per_run_ms,
        "cpu_per_run_ms": 1e3 * cpu / runs,  # the processor time a worker's thread got per run
        "client_cpu": client_cpu / wall,  # cores the client (scheduler, Parquet writes) used on average
        "startup_s": info["first_batch_s"],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=96, help="runs of the engine measurements")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--numpy-steps", type=int, default=300)
    ap.add_argument("--full", action="store_true", help="run the 10 000-run campaign for real")
    a = ap.parse_args()
    spec = _spec(a.runs)
    k = kernel_times(spec, a.repeat, a.numpy_steps)
    print(f"kernel build (scheme, graph, C from the cache): {k['build_s']:.2f} s")
    by_lanes = ", ".join(f"{n} at once {ms:.2f} ms" for n, ms in k["lanes_ms"].items())
    scalar = k["lanes_ms"][1]
    print(
        f"C loop per run by runs stepped at once (same bits): {by_lanes} "
        f"({scalar / min(k['lanes_ms'].values()):.2f}x); noise draw on the host {k['noise_ms']:.2f} ms per run"
    )
    print(
        f"kernel: {k['kernel_ms']:.2f} ms per 20-s run (compiled call alone {k['call_ms']:.2f} ms; target <= 5 ms); "
        f"single-run command {k['single_ms']:.0f} ms ({k['single_ms'] / k['kernel_ms']:.0f}x); "
        f"Python/numpy loop {k['python_ms']:.0f} ms ({k['python_ms'] / k['kernel_ms']:.0f}x)"
    )
    ideal = 1e3 / k["kernel_ms"]
    e1 = engine_rate(spec, 1)
    e2 = engine_rate(spec, 2)
    eff1, eff2 = e1["runs_per_s"] / ideal, e2["runs_per_s"] / (2 * ideal)
    print(f"single-process ideal: {ideal:.1f} runs/s")
    for w, e, eff in ((1, e1, eff1), (2, e2, eff2)):
        print(
            f"engine {w} worker(s): {e['runs_per_s']:.1f} runs/s steady (batch {e['batch']}), efficiency {eff:.3f}; "
            f"task overhead {100 * e['overhead']:.1f} % of the workers' time (target < 5 %); a worker's time per run "
            f"{e['per_run_ms']:.2f} ms (in-process {k['kernel_ms']:.2f}), of which it got {e['cpu_per_run_ms']:.2f} ms of "
            f"processor time ({e['cpu_per_run_ms'] / e['per_run_ms']:.2f} of a core; the rest: other processes); "
            f"client {e['client_cpu']:.2f} cores; first result after {e['startup_s']:.1f} s "
            f"(cluster + kernel build), wall {e['wall_s']:.1f} s for {a.runs} runs"
        )
    print(f"targets: >= 400 runs/s on 2 cores (got {e2['runs_per_s']:.0f}), efficiency >= 0.9 (got {eff2:.2f})")
    if a.full:
        big = _spec(10_000)
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            run_campaign(big, Path(d) / "c", workers=2, progress=True)
            print(f"10 000-run campaign (implementable, 2 workers): {time.perf_counter() - t0:.0f} s wall")
    else:
        est = e2["startup_s"] + 10_000 / e2["runs_per_s"]
        print(f"10 000-run campaign (implementable, 2 workers), extrapolated: {est:.0f} s wall")
    return 0


if __name__ == "__main__":
    sys.exit(main())
