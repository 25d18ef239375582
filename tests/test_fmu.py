"""FMUs (issue 6): validation, error handling, rebuild, symbols, and numerical agreement.

The FMUs are built once per session from the registry into a temporary folder
(``sfjm_codegen.fmu.build_all``); the committed ``generated/fmu`` sources are checked for drift.
"""

from __future__ import annotations

import ctypes
import filecmp
import json
import shutil
import subprocess
import zipfile
from pathlib import Path

import casadi as cs
import numpy as np
import pytest
from ci_policy import missing as _missing
from ci_policy import require_module
from helpers import Log, console_script
from helpers import cosim as _cosim
from helpers import load_cs as _cs

fmpy = require_module("fmpy", "fmpy is needed for the FMU tests (extra 'fmu')")
from fmpy import extract, read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import (  # noqa: E402
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Model  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

import sfjm_sym  # noqa: E402
from sfjm_codegen.build import default_out  # noqa: E402
from sfjm_codegen.fmu.build import build_all, build_fmus  # noqa: E402
from sfjm_codegen.fmu.switches import check_against_registry, switch_table  # noqa: E402
from sfjm_sym.core.layout import R, Z  # noqa: E402
from sfjm_sym.embedded.registry import embedded_set  # noqa: E402
from sfjm_sym.embedded.sil_reference import sampled_closed_loop  # noqa: E402
from sfjm_sym.model.plant import EXO_NAMES, STATE_NAMES, default_model  # noqa: E402

DEFAULT_SOURCES = default_out("fmu", "tests")
NAMES = (
    "sfjm_plant",
    "sfjm_plant_fmi3",
    "sfjm_plant_me",
    "sfjm_plant_me_fmi2",
    "sfjm_controller",
    "sfjm_controller_fmi3",
    "sfjm_closed_loop",
    "sfjm_closed_loop_fmi3",
    "sfjm_reference",
    "sfjm_reference_fmi3",
)
T_END = 20.0


@pytest.fixture(scope="session")
def built(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("fmu")
    fmus = build_all(root / "src", root / "fmu")
    return {f.stem: f for f in fmus} | {"_src": root / "src"}


@pytest.fixture(scope="session")
def es():
    return embedded_set()


@pytest.fixture(scope="session")
def reference(es):
    """The Python reference of the FMUs: the registry's scenario (case2-realistic: 12-V limit, clipped in the
    controller) with an ideal sensor (the closed-loop FMU and the Python co-simulation master feed y directly)."""
    return sampled_closed_loop(es.scenario, es.params, es.scheme, es.dt, T_END, ideal_sensor=True)


# ------------------------------------------------------------------ loading helpers
def _me(path: Path, log: Log) -> tuple[FMU3Model, dict[str, int]]:
    md = read_model_description(str(path))
    fmu = FMU3Model(
        guid=md.guid,
        unzipDirectory=extract(str(path)),
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName=md.modelName,
    )
    fmu.instantiate(logMessage=log.fmi3)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


# ------------------------------------------------------------------ structure
@pytest.mark.parametrize("name", NAMES)
def test_validate_fmu(built, name):
    assert validate_fmu(str(built[name])) == []


@pytest.mark.parametrize("name", NAMES)
def test_model_description_content(built, name):
    md = read_model_description(str(built[name]))
    units = {u.name for u in md.unitDefinitions}
    for v in md.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.unit is not None:
            assert v.unit in units
    states = [v for v in md.modelVariables if v.name in STATE_NAMES]
    if not name.startswith(("sfjm_controller", "sfjm_reference")):
        assert len(states) == 4 and all(v.initial == "exact" and v.start is not None for v in states)
    params = [v for v in md.modelVariables if v.causality == "parameter"]
    assert (params or name.startswith("sfjm_reference")) and all(v.start is not None for v in params)
    iface = md.coSimulation or md.modelExchange
    with zipfile.ZipFile(built[name]) as zf:
        xml = zf.read("modelDescription.xml").decode()
    dd = 'providesDirectionalDerivative="true"' in xml or 'providesDirectionalDerivatives="true"' in xml
    assert dd == (md.modelExchange is not None)
    assert iface.canGetAndSetFMUstate and iface.canSerializeFMUstate
    assert md.version == sfjm_sym.__version__ and md.author and md.license and "sfjm-sym" in md.generationTool
    assert md.generationDateAndTime is None  # byte-reproducible: no wall-clock date
    assert md.defaultExperiment.tolerance is not None
    angles = [v for v in md.modelVariables if v.unit == "rad"]
    assert all(v.displayUnit == "deg" for v in angles)
    rad = next((u for u in md.unitDefinitions if u.name == "rad"), None)
    assert rad is None or [(d.name, d.factor) for d in rad.displayUnits] == [("deg", 180 / np.pi)]
    with zipfile.ZipFile(built[name]) as zf:
        assert "sources/buildDescription.xml" in zf.namelist()


def test_generated_sources_are_up_to_date(built):
    """The committed generated/fmu equals a fresh emission (drift check)."""
    for name in NAMES:
        fresh, committed = built["_src"] / name, DEFAULT_SOURCES / name
        files = sorted(p.relative_to(fresh) for p in fresh.rglob("*") if p.is_file())
        assert files == sorted(p.relative_to(committed) for p in committed.rglob("*") if p.is_file()), name
        mismatch = [str(f) for f in files if not filecmp.cmp(fresh / f, committed / f, shallow=False)]
        assert mismatch == [], f"{name}: regenerate with `sfjm fmu` ({mismatch})"


def test_switch_gating_is_bitwise_the_registry_exo(es):
    table = switch_table(es.scenario)
    assert {p.value for p in table.params} == {b for b in es.scenario.breakpoints() if b != 11.0}
    assert check_against_registry(es.scenario, table, es.functions["sfjm_sil_exo"], T_END) == 0.0


@pytest.mark.parametrize("name", NAMES)
def test_only_fmi_symbols_exported(built, name, tmp_path):
    nm = shutil.which("nm")
    if nm is None:
        _missing("nm (binutils) not installed")
    with zipfile.ZipFile(built[name]) as zf:
        zf.extractall(tmp_path)
    (lib,) = list((tmp_path / "binaries").rglob("*.so"))
    out = subprocess.run([nm, "-D", "--defined-only", str(lib)], capture_output=True, text=True, check=True).stdout
    syms = [line.split()[-1] for line in out.splitlines() if line.strip()]
    prefix = "fmi3" if read_model_description(str(built[name])).fmiVersion == "3.0" else "fmi2"
    assert syms and all(s.startswith(prefix) for s in syms), syms


@pytest.mark.parametrize("name", ("sfjm_plant", "sfjm_plant_me", "sfjm_plant_me_fmi2", "sfjm_closed_loop_fmi3"))
def test_rebuild_from_sources_with_fmpy_build(built, name, tmp_path):
    """fmpy's build tooling (CMake, buildDescription.xml / SourceFiles) rebuilds the binary;
    the rebuilt FMU exports only fmi* and simulates like the original (one FMU per FMI version and interface:
    every FMU's sources/ are the same glue and layout)."""
    if shutil.which("cmake") is None:
        _missing("cmake not installed")
    from fmpy.build import build_platform_binary

    unzip = tmp_path / "unzipped"
    with zipfile.ZipFile(built[name]) as zf:
        zf.extractall(unzip)
    shutil.rmtree(unzip / "binaries")
    (tmp_path / "cmake").mkdir()
    build_platform_binary(unzip.resolve(), build_dir=tmp_path / "cmake")
    rebuilt = tmp_path / f"{name}.fmu"
    from fmpy.util import create_zip_archive

    create_zip_archive(rebuilt, unzip)
    assert validate_fmu(str(rebuilt)) == []
    kw = dict(stop_time=0.5, output_interval=0.01)
    if name.startswith("sfjm_plant_me"):
        kw |= dict(fmi_type="ModelExchange", relative_tolerance=1e-8)
    a, b = simulate_fmu(str(built[name]), **kw), simulate_fmu(str(rebuilt), **kw)
    for n in a.dtype.names:
        np.testing.assert_allclose(a[n], b[n], rtol=0, atol=1e-12 if name.startswith("sfjm_plant_me") else 0.0)


# ------------------------------------------------------------------ errors: status + message, no crash
@pytest.mark.parametrize("name", ("sfjm_plant", "sfjm_controller", "sfjm_closed_loop"))
def test_fmi2_bad_value_reference(built, name):
    log = Log()
    fmu, vr = _cs(built[name], log)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    for call in (
        lambda: fmu.getReal([9999]),
        lambda: fmu.setReal([9999], [1.0]),
        lambda: fmu.getReal([0]),
        lambda: fmu.getBoolean([vr["theta_m"] if name != "sfjm_controller" else vr["u"]]),
        lambda: fmu.getInteger([1]),
    ):
        with pytest.raises(FMICallException) as e:
            call()
        assert e.value.status == 3
    errs = log.errors()
    assert len(errs) == 5
    assert "unknown value reference 9999" in errs[0] and "unknown value reference 0" in errs[2]
    assert "another type" in errs[3] and "no variables of this type" in errs[4]
    # the instance is still usable
    fmu.doStep(0.0, 0.001)
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("name", ("sfjm_plant", "sfjm_controller", "sfjm_closed_loop"))
def test_fmi2_illegal_call_order(built, name):
    log = Log()
    fmu, vr = _cs(built[name], log)
    param = "theta_m" if "theta_m" in vr else next(n for n in vr if n.endswith("_start"))  # start values only
    checks = [
        (lambda: fmu.doStep(0.0, 0.001), "fmi2DoStep: illegal call sequence"),
        (lambda: fmu.getReal([1]), "fmi2GetReal: illegal call sequence"),
        (lambda: fmu.exitInitializationMode(), "fmi2ExitInitializationMode: illegal call sequence"),
    ]
    for call, msg in checks:
        with pytest.raises(FMICallException) as e:
            call()
        assert e.value.status == 3 and msg in log.errors()[-1]
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    later = [
        (lambda: fmu.setReal([vr[param]], [1.0]), "cannot be set in state StepComplete"),
        (lambda: fmu.enterInitializationMode(), "illegal call sequence"),
        (lambda: fmu.doStep(0.5, 0.001), "differs from the FMU time"),
        (lambda: fmu.doStep(0.0, -0.001), "must be > 0"),
        (lambda: fmu.setFMUstate(ctypes.c_void_p(0)), "NULL FMU state"),
    ]
    for call, msg in later:
        with pytest.raises(FMICallException) as e:
            call()
        assert e.value.status == 3 and msg in log.errors()[-1], log.errors()[-1]
    fmu.doStep(0.0, 0.002)
    fmu.terminate()
    fmu.freeInstance()


def test_fmi2_wrong_guid_and_invalid_switch_times(built):
    log = Log()
    md = read_model_description(str(built["sfjm_closed_loop"]))
    fmu = FMU2Slave(
        guid="{00000000-0000-0000-0000-000000000000}",
        unzipDirectory=extract(str(built["sfjm_closed_loop"])),
        modelIdentifier="sfjm_closed_loop",
        instanceName="x",
    )
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(log.fmi2)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
    with pytest.raises(Exception, match="Failed to instantiate"):  # fmpy raises a bare Exception
        fmu.instantiate(callbacks=cb)
    assert "wrong GUID" in log.errors()[-1] and md.guid in log.errors()[-1]
    fmu2, vr = _cs(built["sfjm_closed_loop"], log)
    fmu2.setReal([vr["switch_u_f_1"]], [3.5])  # after switch_u_f_2 = 3: not increasing
    fmu2.setupExperiment(startTime=0.0)
    fmu2.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu2.exitInitializationMode()
    assert "switch times of u_f must increase" in log.errors()[-1]
    fmu2.freeInstance()


def test_fmi3_bad_value_reference_and_call_order(built):
    log = Log()
    fmu, vr = _me(built["sfjm_plant_me"], log)
    with pytest.raises(FMICallException) as e:
        fmu.enterContinuousTimeMode()
    assert e.value.status == 3 and "illegal call sequence" in log.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.getFloat64([vr["theta_m"]])
    assert "fmi3GetFloat64: illegal call sequence" in log.errors()[-1]
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    for call, msg in [
        (lambda: fmu.getFloat64([9999]), "unknown value reference 9999"),
        (lambda: fmu.setFloat64([9999], [0.0]), "unknown value reference 9999"),
        (lambda: fmu.getBoolean([vr["theta_m"]]), "another type"),
        (lambda: fmu.getInt32([1]), "no variables of this type"),
        (lambda: fmu.setFloat64([vr["switch_u_f_1"]], [1.0]), "cannot be set in state EventMode"),
        (lambda: fmu.setFloat64([vr["theta_m"]], [float("nan")]), "cannot be set"),
        (lambda: fmu.getDirectionalDerivative([vr["der(theta_m)"]], [vr["a31"]], [1.0]), "not a state or an input"),
        (lambda: fmu.getContinuousStates((ctypes.c_double * 3)(), 3), "expected 4 states"),
    ]:
        n0 = len(log.errors())
        with pytest.raises(FMICallException) as exc:
            call()
        assert exc.value.status == 3  # fmi3Error, returned by the FMU itself
        assert len(log.errors()) == n0 + 1 and msg in log.errors()[-1], (msg, log.errors()[n0:])
    assert fmu.getNumberOfEventIndicators() == 0 and fmu.getNumberOfContinuousStates() == 4
    assert fmu.getEventIndicators((ctypes.c_double * 1)(), 0) == 0  # no indicators: fmi3OK, not Fatal
    fmu.enterContinuousTimeMode()
    fmu.terminate()
    fmu.freeInstance()


# ------------------------------------------------------------------ numerics
@pytest.fixture(scope="session")
def library_convention(built, tmp_path_factory) -> dict[str, Path]:
    """``built`` with the plant CS FMU rebuilt with exact_switches = false by default: the RK4 stages select their
    signal segments at their own times, the convention of the Python sampled loop and the C SIL."""
    from sfjm_codegen.fmu.emit import build_fmu, emit_fmu
    from sfjm_codegen.fmu.models import all_specs

    spec = next(s for s in all_specs() if s.identifier == "sfjm_plant")
    spec.var("exact_switches").start = False
    root = tmp_path_factory.mktemp("fmu_library")
    return {**built, "sfjm_plant": build_fmu(emit_fmu(spec, root / "src"), root / "fmu")}


def test_cosimulation_plant_and_controller_reproduce_sampled_closed_loop(library_convention, es, reference):
    """Python master, plant CS (exact_switches = false) + controller CS at 1 ms, Case 2, 20 s: ≤ 1e-12 of
    sampled_closed_loop (measured 0)."""
    X, U = _cosim(library_convention, es, T_END)
    dx, du = np.max(np.abs(X - reference.x)), np.max(np.abs(U - reference.u))
    print(f"co-simulation vs sampled_closed_loop: max|dx| = {dx:.3e}, max|du| = {du:.3e}")
    assert dx <= 1e-12 and du <= 1e-12  # measured 0


def test_closed_loop_fmu_reproduces_sampled_closed_loop(built, es, reference):
    names = list(STATE_NAMES) + ["u", *Z.fmu_names]
    r = simulate_fmu(str(built["sfjm_closed_loop"]), stop_time=T_END, output_interval=es.dt, output=names)
    n = len(reference.t)
    np.testing.assert_allclose(r["time"][:n], reference.t, rtol=0, atol=1e-9)
    X = np.stack([r[s] for s in STATE_NAMES], 1)[:n]
    zk = np.stack([r[s] for s in Z.fmu_names], 1)[:n]
    assert zk.shape[1] == reference.z.shape[1] == es.nz
    dx, du = np.max(np.abs(X - reference.x)), np.max(np.abs(r["u"][:n] - reference.u))
    dz = np.max(np.abs(zk - reference.z))
    print(f"sfjm_closed_loop vs sampled_closed_loop: max|dx| = {dx:.3e}, max|du| = {du:.3e}, max|dz| = {dz:.3e}")
    assert dx <= 1e-12 and du <= 1e-12 and dz <= 1e-12  # same CasADi C, same operations: measured 0


def test_reference_fmu_is_the_scenario_reference_at_the_samples(built, es):
    """sfjm_reference under fmpy: r(k dt) of sfjm_sil_ref (the scenario's reference expressions) at every sample."""
    r = simulate_fmu(str(built["sfjm_reference"]), stop_time=12.0, output_interval=es.dt)
    k = np.round(r["time"] / es.dt)
    assert np.all(np.abs(k * es.dt - r["time"]) < 1e-12)
    ref = np.array(es.functions["sfjm_sil_ref"].map(len(k))(k * es.dt))
    got = np.stack([r[n] for n in R.fmu_names])
    assert np.max(np.abs(got - ref)) <= 1e-15 and np.ptp(got[1]) > 0.5


def test_closed_loop_switch_time_parameter_moves_the_fault(built, es):
    """switch_u_f_1 = 2.5: the actuator fault (output u_f) starts at 2.5 instead of 2."""
    r = simulate_fmu(
        str(built["sfjm_closed_loop"]),
        stop_time=3.0,
        output_interval=es.dt,
        start_values={"switch_u_f_1": 2.5},
        output=["u_f", "d_m"],
    )
    w = es.scenario.exo_values(r["time"])
    # the FMU's time is t_k = k * dt from an integer counter: the sample at 2.5 s itself is t = 2.5 exactly,
    # so the fault is on there (2.5 <= t) and off on the sample before
    k = int(np.flatnonzero(r["time"] == 2.5)[0])
    assert r["time"][k] == 2500 * es.dt == 2.5
    on, off = r["time"] >= 2.5, r["time"] < 2.5
    assert np.all(r["u_f"][off] == 0.0) and r["u_f"][k] != 0.0
    np.testing.assert_allclose(r["u_f"][on], w[on, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(r["d_m"], w[:, 1], rtol=0, atol=1e-9)


DU = 0.047  # input hold: a step grid that never lands on a switch time


def _input_sequence(es, reference, t_end: float):
    tu = np.arange(0.0, t_end + 1e-12, DU)
    uk = reference.u[np.minimum(np.round(tu / es.dt).astype(int), len(reference.u) - 1)]
    tt, uu = [0.0], [uk[0]]
    for i in range(1, len(tu)):
        tt += [tu[i], tu[i]]
        uu += [uk[i - 1], uk[i]]
    return tu, uk, np.array(tt), np.array(uu)


def _reference_me(es, tu, uk, t_end: float):
    """scipy DOP853 on sfjm_plant_rhs with restarts at every switch time and input step; on each
    interval the active segments of the scenario signals are fixed (their own SX bodies)."""
    from scipy.integrate import solve_ivp

    m, p, sc = default_model(), es.params.vector(), es.scenario
    t, x, u = cs.SX.sym("t"), cs.SX.sym("x", 4), cs.SX.sym("u")
    cache: dict = {}
    bps = sorted({*tu.tolist(), *sc.breakpoints(), t_end})
    bps = [b for b in bps if b <= t_end]
    pieces, xk = [], np.array(sc.x0)
    for a, b in zip(bps[:-1], bps[1:]):
        segs = tuple(s.segment_at(0.5 * (a + b)) for s in sc.exo_signals().values())
        key = tuple(id(s) for s in segs)
        if key not in cache:
            w = cs.vertcat(*(s.expr(t) if s is not None else cs.SX(0.0) for s in segs))
            cache[key] = cs.Function("f", [t, x, u], [m.rhs_function(t, x, u, w, p)])
        f = cache[key]
        uval = float(uk[min(int(np.floor(a / DU + 1e-9)), len(uk) - 1)])
        sol = solve_ivp(
            lambda tt, xx, f=f, uval=uval: np.array(f(tt, xx, uval)).ravel(),
            (a, b),
            xk,
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
            dense_output=True,
        )
        pieces.append((a, b, sol.sol))
        xk = sol.y[:, -1]

    def at(tq: float) -> np.ndarray:
        for a, b, s in pieces:
            if a <= tq <= b:
                return s(tq)
        raise ValueError(tq)

    return at


def _me_input(tt, uu):
    sig = np.zeros(len(tt), dtype=[("time", float), ("u", float)] + [(n, float) for n in EXO_NAMES])
    sig["time"], sig["u"] = tt, uu
    return sig


def test_me_plant_cvode_matches_casadi_reference(built, es, reference):
    tu, uk, tt, uu = _input_sequence(es, reference, T_END)
    r = simulate_fmu(
        str(built["sfjm_plant_me"]),
        fmi_type="ModelExchange",
        stop_time=T_END,
        input=_me_input(tt, uu),
        relative_tolerance=1e-10,
        output_interval=DU,
        record_events=True,
        output=list(STATE_NAMES),
    )
    at = _reference_me(es, tu, uk, T_END)
    X = np.stack([r[n] for n in STATE_NAMES], 1)
    err = np.max(np.abs(X - np.array([at(t) for t in r["time"]])))
    print(f"ME plant (fmpy CVode) vs scipy reference: max|dx| = {err:.3e}")
    assert err <= 1e-6
    times = r["time"].tolist()
    for T in switch_table(es.scenario).defaults():
        assert times.count(T) >= 2, f"switch time {T} not hit exactly as an event"  # before/after the event


def test_me_plant_time_event_follows_switch_parameter(built):
    r = simulate_fmu(
        str(built["sfjm_plant_me"]),
        fmi_type="ModelExchange",
        stop_time=3.0,
        output_interval=0.1,
        record_events=True,
        start_values={"switch_u_f_1": 2.345},
        output=["theta_m"],
    )
    times = r["time"].tolist()
    assert times.count(2.345) >= 2  # the event moved to the new switch time ...
    assert times.count(2.0) == 1  # ... and left the default one (2.0 is only an output point)
    r = simulate_fmu(
        str(built["sfjm_plant_me"]),
        fmi_type="ModelExchange",
        stop_time=3.0,
        output_interval=0.1,
        record_events=True,
        start_values={"scenario": False},
        output=["theta_m"],
    )
    assert np.all(np.diff(r["time"]) > 0)  # scenario off: no time events anywhere (no repeated time stamps)


def test_fmutool_check_passes(built):
    require_module("fmu_manipulation_toolbox", "fmu-manipulation-toolbox not installed (extra 'fmu')")
    exe = console_script("fmutool")
    for name in NAMES:
        out = subprocess.run([exe, "-input", str(built[name]), "-check"], capture_output=True, text=True)
        text = out.stdout + out.stderr
        assert out.returncode == 0, text
        assert "seems to be compliant" in text and "No semantic error" in text, text
        assert "ERROR" not in text, text


@pytest.mark.parametrize("name", ("sfjm_plant_me", "sfjm_plant_me_fmi2"))
def test_container_runtime_runs_me_plant_like_fmpy(built, es, reference, tmp_path, name):
    """fmu-manipulation-toolbox's container (its own C runtime, RK4 at 1 ms, time events) as a second
    importer of the ME plant (FMI 3 and FMI 2), against fmpy's CVode."""
    require_module("fmu_manipulation_toolbox", "fmu-manipulation-toolbox not installed (extra 'fmu')")
    exe = console_script("fmucontainer")
    shutil.copy(built[name], tmp_path)
    (tmp_path / "c.json").write_text(
        json.dumps(
            {
                "name": "sfjm_plant_me_container.fmu",
                "step_size": es.dt,
                "auto_input": True,
                "auto_output": True,
                "fmu": [f"{name}.fmu"],
            }
        )
    )
    out = subprocess.run(
        [exe, "-container", "c.json", "-fmi", "3", "-fmu-directory", str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    container = tmp_path / "sfjm_plant_me_container.fmu"
    assert container.exists(), out.stdout + out.stderr
    md = read_model_description(str(container))
    u_in = next(v.name for v in md.modelVariables if v.causality == "input" and v.name.split(".")[-1] == "u")
    outs = {v.name.split(".")[-1]: v.name for v in md.modelVariables if v.causality == "output"}
    _, _, tt, uu = _input_sequence(es, reference, T_END)
    sig = np.zeros(len(tt), dtype=[("time", float), (u_in, float)])
    sig["time"], sig[u_in] = tt, uu
    rc = simulate_fmu(
        str(container),
        stop_time=T_END,
        output_interval=es.dt,
        input=sig,
        start_values={"container.solver": 1},
        output=[outs[n] for n in STATE_NAMES],
    )
    rf = simulate_fmu(
        str(built[name]),
        fmi_type="ModelExchange",
        stop_time=T_END,
        input=_me_input(tt, uu),
        relative_tolerance=1e-10,
        output_interval=es.dt,
        output=list(STATE_NAMES),
    )
    idx = np.searchsorted(rf["time"], rc["time"], side="right") - 1
    assert np.all(np.abs(rf["time"][idx] - rc["time"]) < 1e-12)
    Xc = np.stack([rc[outs[n]] for n in STATE_NAMES], 1)
    Xf = np.stack([rf[n] for n in STATE_NAMES], 1)[idx]
    err = np.max(np.abs(Xc - Xf))
    print(f"container runtime (RK4, 1 ms) vs fmpy CVode, {name}: max|dx| = {err:.3e}")
    assert err <= 1e-6


def test_closed_loop_fmu_matches_c_sil(built, es, tmp_path):
    """sfjm_closed_loop against the embedded-C SIL, double: ≤ 1e-12 (measured 0).  The closed-loop FMU has an
    ideal sensor (docs/fmu.md), so the SIL is the one of the same controller (12-V limit, the same gains) emitted
    for the registry's scenario without its [measurement] table: its harness applies an identity sensor chain."""
    from dataclasses import replace

    from sfjm_codegen.c_emit import generate
    from sfjm_sym.embedded.registry import EmbeddedSet, _scenario_functions
    from sfjm_sym.scenarios.sensing import Measurement

    if shutil.which("make") is None or shutil.which("cc") is None:
        _missing("make/cc not available")
    sc = replace(es.scenario, measurement=Measurement())
    ideal: EmbeddedSet = replace(
        es, scenario=sc, functions={**es.functions, **_scenario_functions(sc, es.params, es.dt)}
    )
    gen = tmp_path / "c"
    generate(gen, es=ideal)
    assert (gen / "sfjm_ctrl_step.c").read_bytes().split(b"\n", 3)[3] == (
        (DEFAULT_SOURCES.parent / "c" / "sfjm_ctrl_step.c").read_bytes().split(b"\n", 3)[3]
    )  # the same controller as generated/c (after the banner)
    subprocess.run(["make", "-s", "-C", str(gen), f"BUILD={tmp_path}", "sil"], check=True, capture_output=True)
    sil = np.genfromtxt(tmp_path / "sil.csv", delimiter=",", names=True)
    k_xi = Z.fmu_name("k_xi_hat")  # the same name in the FMU and the SIL CSV
    names = list(STATE_NAMES) + ["u", k_xi]
    r = simulate_fmu(str(built["sfjm_closed_loop"]), stop_time=T_END, output_interval=es.dt, output=names)
    n = len(sil)
    X = np.stack([r[s] for s in STATE_NAMES], 1)[:n]
    Xs = np.stack([sil[s] for s in STATE_NAMES], 1)
    dx, du = np.max(np.abs(X - Xs)), np.max(np.abs(r["u"][:n] - sil["u"]))
    dk = np.max(np.abs(r[k_xi][:n] - sil[k_xi]))
    print(f"sfjm_closed_loop vs C SIL: max|dx| = {dx:.3e}, max|du| = {du:.3e}, max|dk| = {dk:.3e}")
    assert dx <= 1e-12 and du <= 1e-12 and dk <= 1e-12


def test_fmus_for_another_plant_reproduce_its_sampled_closed_loop(tmp_path, capsys):
    """`sfjm fmu --params printed --out DIR`: the closed-loop FMU of the printed design reproduces that design's
    sampled closed loop (over 2 s), and its model description names the preset; without --out it is refused."""
    from sfjm_codegen.build import registry_for
    from sfjm_codegen.options import CodegenError

    # the host binary only (platforms=()): the cross builds are tests/test_fmu_platforms.py's (~75 s here)
    assert len(build_fmus(tmp_path, registry_for("printed"), platforms=())) == len(NAMES)
    es_p = embedded_set("printed")
    ref = sampled_closed_loop(es_p.scenario, es_p.params, es_p.scheme, es_p.dt, 2.0, ideal_sensor=True)
    fmu = tmp_path / "sfjm_closed_loop.fmu"
    assert "preset printed" in read_model_description(str(tmp_path / "sfjm_plant.fmu")).description
    r = simulate_fmu(str(fmu), stop_time=2.0, output_interval=es_p.dt, output=[*STATE_NAMES, "u"])
    n = len(ref.t)
    X = np.stack([r[s] for s in STATE_NAMES], 1)[:n]
    assert np.max(np.abs(X - ref.x)) <= 1e-12 and np.max(np.abs(r["u"][:n] - ref.u)) <= 1e-12
    es_d = embedded_set()
    default = sampled_closed_loop(es_d.scenario, es_d.params, es_d.scheme, 1e-3, 2.0, ideal_sensor=True)
    assert np.max(np.abs(default.u - ref.u)) > 1e-3  # it is another design, not the default one
    with pytest.raises(CodegenError, match="--params/--tuning need --out"):
        build_fmus(None, registry_for("printed"))
