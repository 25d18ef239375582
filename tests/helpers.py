"""Helpers shared by several test modules (and the benchmarks): tools and builds of the generated C, the
Python reference of the software-in-the-loop runs, the FMU loader and the co-simulation master.

Test modules import from here (``from helpers import ...``), never from each other; the fixtures built on
these helpers are in ``tests/conftest.py``.  Optional packages (fmpy) are imported inside the functions that
need them, so importing this module needs none of the extras.
"""

from __future__ import annotations

import subprocess
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from ci_policy import require_tool

from sfjm_codegen.build import default_out
from sfjm_codegen.c_emit import SIL_COLUMNS, Z_NAMES
from sfjm_sym.core.layout import R
from sfjm_sym.model.plant import OUTPUT_NAMES, STATE_NAMES

#: the committed embedded C (generated/c)
GEN = default_out("c", "tests")

#: path of a tool; missing: fail in CI (``CI=true``), skip locally (tests/ci_policy.py)
require = require_tool

#: the issue's float target: single-precision controller vs the double Python reference (double plant)
FLOAT_TARGET = {"angles": 1e-6, "u": 1e-5}


# ------------------------------------------------------------------ the generated C: tools, builds, SIL
def run(cmd: list[str], cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``cmd``; a non-zero exit fails the test with its output."""
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        pytest.fail(f"{' '.join(map(str, cmd))} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r


def make(build: Path, *targets: str, **var: str) -> None:
    """``make -C generated/c BUILD=build VAR=... targets``."""
    require("make")
    run(["make", "-s", "-C", str(GEN), f"BUILD={build}", *(f"{k}={v}" for k, v in var.items()), *targets])


def read_csv(path: Path) -> np.ndarray:
    """A SIL CSV (header skipped) as an array, columns as in :data:`sfjm_codegen.c_emit.SIL_COLUMNS`."""
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


@lru_cache(maxsize=1)
def python_reference() -> np.ndarray:
    """The Python closed loop (:func:`sampled_closed_loop`: the scenario's sensor chain with its seeded noise and
    actuator limit) of the registry over the scenario, as SIL columns (status 0 on every sample)."""
    from sfjm_sym.embedded.registry import embedded_set
    from sfjm_sym.embedded.sil_reference import sampled_closed_loop

    es = embedded_set()
    r = sampled_closed_loop(es.scenario, es.params, es.scheme, es.dt, es.scenario.t_end)
    return np.column_stack([r.t, r.x, r.u, r.z, r.x_ref, np.zeros(len(r.t))])


def noise_file(build: Path, es: Any = None, t_end: float | None = None) -> Path:
    """The scenario's noise samples for the C harness (``--noise``), one row per sample of [0, t_end]."""
    from sfjm_sym.embedded.registry import embedded_set
    from sfjm_sym.embedded.sil_reference import write_sil_noise

    es = embedded_set() if es is None else es
    n = round((es.scenario.t_end if t_end is None else t_end) / es.dt)
    return write_sil_noise(build / "noise.csv", es.scenario, n)


def run_sil(exe: Path, out: Path, *args: str) -> np.ndarray:
    """Run a SIL harness binary (``sfjm_sil OUT.csv [T_END] [--noise F] [--bad-sample T V]``) and read its CSV."""
    run([str(exe), str(out), *map(str, args)])
    return read_csv(out)


def sil_errors(c: np.ndarray, ref: np.ndarray) -> dict[str, float]:
    """Max |C - reference| of angles, velocities, u, z, x_ref and the status column over the run."""
    assert c.shape == ref.shape, (c.shape, ref.shape)
    d = np.abs(c - ref)
    nz = len(Z_NAMES)  # columns: t, x (4), u, z (nz), x_ref (4), status, as SIL_COLUMNS
    assert c.shape[1] == len(SIL_COLUMNS) == 6 + nz + 4 + 1, c.shape
    return {
        "t": float(d[:, 0].max()),
        "angles": float(d[:, 1:3].max()),
        "velocities": float(d[:, 3:5].max()),
        "u": float(d[:, 5].max()),
        "z": float(d[:, 6 : 6 + nz].max()),
        "x_ref": float(d[:, 6 + nz : 10 + nz].max()),
        "status": float(d[:, -1].max()),
    }


def stack_usage(build: Path) -> dict[str, int]:
    """Function -> bytes from the ``.su`` files of ``build``."""
    out = {}
    for su in build.glob("*.su"):
        for line in su.read_text().splitlines():
            loc, nbytes, _kind = line.rsplit("\t", 2)
            out[loc.rsplit(":", 1)[-1]] = int(nbytes)
    return out


def worst_step_stack(su: dict[str, int], suffix: str = "") -> int:
    """Worst stack of one controller sample: wrapper + CasADi entry + its body (when not inlined)."""
    core = "sfjm_ctrl_step" if not suffix else "sfjm_ctrl_delta"  # low precision: increment + Kahan sum
    chain = [f"sfjm_controller_step{suffix}", f"{core}{suffix}", f"{core}{suffix}_f0"]
    return sum(su.get(f, 0) for f in chain)


# ------------------------------------------------------------------ FMUs: loader and co-simulation master
class Log:
    """Collects (status, category, message) from an FMU's logger."""

    def __init__(self) -> None:
        self.records: list[tuple[int, str, str]] = []

    def fmi2(self, env, name, status, category, message) -> None:
        self.records.append((status, category.decode(), message.decode()))

    def fmi3(self, env, status, category, message) -> None:
        self.records.append((status, category.decode(), message.decode()))

    def errors(self) -> list[str]:
        return [m for s, _, m in self.records if s >= 3]


def load_cs(path: Path, log: Log | None = None) -> tuple[Any, dict[str, int]]:
    """An instantiated FMI 2 co-simulation slave of the FMU ``path`` (logging into ``log``) and its value references."""
    import fmpy
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import (
        FMU2Slave,
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )

    md = read_model_description(str(path))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(str(path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=md.modelName,
    )
    if log is None:
        fmu.instantiate()
    else:
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(log.fmi2)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        log._keep = cb  # keep the callbacks alive
        fmu.instantiate(callbacks=cb)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def cosim(built: dict[str, Path], es: Any, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """Python co-simulation master: plant CS + controller CS FMUs of ``built`` at the registry's period over
    [0, t_end]; returns the plant state and the input at every sample (used by test_fmu and bench_fmu)."""
    plant, pv = load_cs(built["sfjm_plant"])
    ctrl, cv = load_cs(built["sfjm_controller"])
    ref = es.functions["sfjm_sil_ref"]
    y_p = [pv[n] for n in OUTPUT_NAMES]
    y_c, r_c = [cv[n] for n in OUTPUT_NAMES], [cv[n] for n in R.fmu_names]
    x_p = [pv[n] for n in STATE_NAMES]
    for f in (plant, ctrl):
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
    ctrl.setReal(y_c, plant.getReal(y_p))
    ctrl.setReal(r_c, list(np.array(ref(0.0).full()).ravel()))
    plant.exitInitializationMode()
    ctrl.exitInitializationMode()
    n = round(t_end / es.dt)
    X, U = np.zeros((n, 4)), np.zeros(n)
    for k in range(n):
        t = k * es.dt  # the integer sample counter, as the FMUs and the Python reference
        X[k] = plant.getReal(x_p)
        ctrl.setReal(y_c, plant.getReal(y_p))
        ctrl.setReal(r_c, list(np.array(ref(t).full()).ravel()))
        U[k] = ctrl.getReal([cv["u"]])[0]
        plant.setReal([pv["u"]], [U[k]])
        plant.doStep(t, es.dt)
        ctrl.doStep(t, es.dt)
    for f in (plant, ctrl):
        f.terminate()
        f.freeInstance()
    return X, U


# ------------------------------------------------------------------------------------------- campaigns
_CAMPAIGN_WINDOW = {
    "onset": {"dist": "uniform", "low": 0.2, "high": 1.0},
    "duration": {"dist": "uniform", "low": 0.2, "high": 0.6},
}


def small_spec(**changes: object) -> dict:
    """robustness-classic on a 1.5-s horizon with every fault kind early enough to act (and each weighted alike)."""
    from sfjm_sym.campaign.spec import load_spec

    base = load_spec("robustness-classic").data
    faults = []
    for f in base["faults"]:
        g = dict(f)
        if g["kind"] != "none":
            g["onset"] = _CAMPAIGN_WINDOW["onset"]
            if "duration" in g:
                g["duration"] = _CAMPAIGN_WINDOW["duration"]
        faults.append(g)
    data = {**base, "faults": faults, "schemes": ["implementable", "lqr"], "runs": 40}
    data["base"] = {**base["base"], "t_end": 1.5}
    data.update(changes)
    return data


def console_script(name: str) -> str:
    """The console script ``name`` of an installed package: on PATH, else next to this interpreter (a venv's
    ``bin``), else :func:`ci_policy.missing` (fail in CI, skip locally)."""
    import shutil
    import sys
    from pathlib import Path

    from ci_policy import missing

    exe = shutil.which(name) or str(Path(sys.executable).parent / name)
    if not Path(exe).is_file():
        missing(f"{name} not found (pip install 'sfjm-sym[fmu]')")
    return exe
