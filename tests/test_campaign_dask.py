"""Campaigns on real Dask clusters: the same table for any worker count, batch size and scheduler; a campaign run
through a `dask scheduler` and two `dask worker` processes (one killed midway) still has every run exactly once;
a stopped campaign resumed gives the uninterrupted table."""

from __future__ import annotations

import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from ci_policy import missing, require_module
from helpers import small_spec

import sfjm_sym as sj
from sfjm_sym.campaign.engine import CampaignError, read_table, run_campaign
from sfjm_sym.campaign.spec import spec_from_dict

pytestmark = pytest.mark.slow

RUNS = 48
require_module("distributed", "dask.distributed not installed (extra 'campaign')")
require_module("pyarrow", "pyarrow not installed (extra 'campaign')")
DASK = Path(sys.executable).with_name("dask")


def _spec(t_end: float = 1.5) -> dict:
    return small_spec(runs=RUNS, base={**small_spec()["base"], "t_end": t_end})


def _same(a, b) -> None:
    """Two tables are identical column by column (NaN equal to NaN)."""
    assert a.column_names == b.column_names
    da, db = a.to_pydict(), b.to_pydict()
    for c in a.column_names:
        if c.startswith(("m.", "q.")):
            np.testing.assert_array_equal(np.array(da[c], dtype=float), np.array(db[c], dtype=float), err_msg=c)
        else:
            assert da[c] == db[c], c


def _sorted(t):
    import pyarrow.compute as pc

    return t.take(pc.sort_indices(t, sort_keys=[("run", "ascending"), ("scheme", "ascending")]))


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory):
    """The campaign on the embedded cluster with 2 workers and batches of 8 (the acceptance layout)."""
    out = tmp_path_factory.mktemp("a") / "A"
    s = sj.run_campaign(_spec(), out=out, workers=2, batch_size=8, progress=False, worst=1)
    return s, read_table(out)


def test_summary_has_a_wilson_interval_per_scheme(reference) -> None:
    s, table = reference
    assert table.num_rows == 2 * RUNS
    for scheme in ("implementable", "lqr"):
        r = s["schemes"][scheme]
        lo, hi = r["wilson"]
        assert 0.0 <= lo <= r["pass_probability"] <= hi <= 1.0 and r["n"] == RUNS
    assert Path(s["replay"][0]["scenario"]).is_file() and "--plant-params" in s["replay"][0]["command"]


def test_one_worker_and_another_batch_size_give_the_same_table(reference, tmp_path: Path) -> None:
    sj.run_campaign(_spec(), out=tmp_path / "B", workers=1, batch_size=16, progress=False, worst=1)
    _same(_sorted(reference[1]), _sorted(read_table(tmp_path / "B")))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_cluster(tmp_path: Path):
    """A `dask scheduler` and two `dask worker` processes (no nanny: killing one kills the worker) on 127.0.0.1."""
    if not DASK.is_file():
        missing(f"{DASK} not found (pip install 'sfjm-sym[campaign]')")
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    procs: dict[str, subprocess.Popen] = {}
    logs = []

    def start(name: str, *args: str) -> None:
        log = open(tmp_path / f"{name}.log", "w")  # closed in the finalizer
        logs.append(log)
        procs[name] = subprocess.Popen([str(DASK), *args], stdout=log, stderr=subprocess.STDOUT, cwd=tmp_path)

    try:
        start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard")
        for w in ("w1", "w2"):
            start(w, "worker", addr, "--nthreads", "1", "--no-nanny", "--name", w, "--no-dashboard")
        from distributed import Client

        with Client(addr, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        yield addr, procs
    finally:
        for p in procs.values():
            if p.poll() is None:
                p.kill()
            p.wait(timeout=30)
        for log in logs:
            log.close()


def test_scheduler_with_a_killed_worker(reference, dask_cluster, tmp_path: Path) -> None:
    """Through an existing scheduler, one of its two workers killed after the first batch: every run once."""
    from distributed import Client

    addr, procs = dask_cluster
    spec = spec_from_dict(_spec())
    killed: list[str] = []
    watcher = Client(addr, timeout="30s")

    def kill_a_busy_worker(batch: int) -> None:
        if killed:
            return
        info = watcher.scheduler_info()["workers"]
        busy = [a for a, keys in watcher.processing().items() if keys]
        assert busy, "no worker had a task when the first batch came back"
        name = info[busy[0]]["name"]
        procs[name].kill()  # SIGKILL: its tasks are lost and must run again on the other worker
        procs[name].wait(timeout=30)
        killed.append(name)

    try:
        info = run_campaign(
            spec, tmp_path / "S", scheduler=addr, batch_size=8, progress=False, on_batch=kill_a_busy_worker
        )
    finally:
        watcher.close()
    assert killed and info["batches"] == RUNS // 8
    table = read_table(tmp_path / "S")
    pairs = list(zip(table.column("run").to_pylist(), table.column("scheme").to_pylist()))
    assert len(pairs) == len(set(pairs)) == 2 * RUNS
    _same(_sorted(reference[1]), _sorted(table))


class _StopError(Exception):
    pass


def test_stopped_campaign_resumes_to_the_same_table(reference, tmp_path: Path) -> None:
    spec = spec_from_dict(_spec())
    out = tmp_path / "R"

    def stop_after_two(batch: int) -> None:
        if len(list((out / "batches").glob("batch-*.parquet"))) >= 2:
            raise _StopError

    with pytest.raises(_StopError):
        run_campaign(spec, out, workers=1, batch_size=8, progress=False, on_batch=stop_after_two)
    assert len(list((out / "batches").glob("*.parquet"))) == 2 and not (out / "runs.parquet").exists()
    with pytest.raises(CampaignError, match="not empty; use --resume"):
        run_campaign(spec, out, workers=1, batch_size=8, progress=False)
    with pytest.raises(CampaignError, match="batch_size = 8, not 16"):
        run_campaign(spec, out, workers=1, batch_size=16, resume=True, progress=False)
    info = run_campaign(spec, out, workers=1, batch_size=8, resume=True, progress=False)
    assert info["ran"] == RUNS - 16
    _same(_sorted(reference[1]), _sorted(read_table(out)))


def test_no_worker_processes_are_left() -> None:
    """The embedded clusters above closed their worker processes."""
    import multiprocessing

    deadline = time.time() + 10
    while multiprocessing.active_children() and time.time() < deadline:
        time.sleep(0.2)
    assert multiprocessing.active_children() == []


def test_cli_json_is_strict_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`sfjm campaign SPEC --json` prints the summary as JSON without NaN (null where undefined)."""
    import json

    from sfjm_sym.campaign.replay import to_toml
    from sfjm_sym.cli import main

    spec = tmp_path / "c.toml"
    spec.write_text(to_toml(small_spec(schemes=["lqr"])))
    assert main(["campaign", str(spec), "--runs", "8", "--workers", "1", "--out", str(tmp_path / "o"), "--json"]) == 0

    def no_nan(text: str) -> None:
        raise AssertionError(f"{text} in the JSON")

    s = json.loads(capsys.readouterr().out, parse_constant=no_nan)
    assert s["runs"] == 8 and set(s["schemes"]) == {"lqr"} and s["replay"][0]["command"].startswith("sfjm simulate")
