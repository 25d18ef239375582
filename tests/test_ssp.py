"""SSP 1.0 package of the closed loop (issue 15 item 6): plant, controller and reference co-simulation FMUs.

The package is written once per session from the FMUs of the default registry (``build_all``).
Checks: XSD compliance (pyssp-standard's xmlschema check and FMPy's lxml check), units and connections
against the model descriptions and the signal table; ``run_ssp`` (our master: parameter bindings,
direct-feedthrough order) equal to the closed-loop FMU; FMPy's ``simulate_ssp`` equal to an explicit
model of its master's semantics, and its distance to the closed loop.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from ci_policy import require_module
from helpers import load_cs

fmpy = require_module("fmpy", "fmpy is needed for the FMU tests (extra 'fmu')")
pyssp = require_module("pyssp_standard", "pyssp-standard is needed for the SSP compliance check (extra 'fmu')")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.ssp.simulation import simulate_ssp  # noqa: E402
from fmpy.ssp.ssd import read_ssd, read_ssv  # noqa: E402

from sfjm_codegen.fmu.build import build_all  # noqa: E402
from sfjm_codegen.fmu.ssp import NS, SSV_PATH, SspError, connections, run_ssp, write_ssp  # noqa: E402
from sfjm_sym.core.layout import R, U, X, Y, Z  # noqa: E402

T_END = 20.0
ROLES = {"plant": "sfjm_plant", "controller": "sfjm_controller", "reference": "sfjm_reference"}


@pytest.fixture(scope="session")
def fmus(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("ssp-fmu")
    return {f.stem: f for f in build_all(root / "src", root / "fmu")}


@pytest.fixture(scope="session")
def package(fmus, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ssp")
    return write_ssp(out, *(fmus[ROLES[r]] for r in ("plant", "controller", "reference")))


def like_plant(fmus) -> dict[str, object]:
    """Start values that configure sfjm_closed_loop like the package's components: every parameter it shares with
    the plant, controller or reference FMU whose defaults differ (``exact_switches``: true in the plant, false in
    the closed loop, docs/fmu.md)."""
    comps = {}
    for name in ROLES.values():
        comps |= {
            v.name: v for v in read_model_description(str(fmus[name])).modelVariables if v.causality == "parameter"
        }
    out: dict[str, object] = {}
    for v in read_model_description(str(fmus["sfjm_closed_loop"])).modelVariables:
        p = comps.get(v.name)
        if v.causality == "parameter" and p is not None and p.start != v.start:
            out[v.name] = p.start == "true" if v.type == "Boolean" else float(p.start)
    return out


@pytest.fixture(scope="session")
def closed_loop(fmus) -> np.ndarray:
    kw = dict(stop_time=T_END, output_interval=1e-3, start_values=like_plant(fmus))
    return simulate_fmu(str(fmus["sfjm_closed_loop"]), **kw)


def _unzipped(package: Path, tmp_path: Path) -> Path:
    with zipfile.ZipFile(package) as zf:
        zf.extractall(tmp_path)
    return tmp_path


# ------------------------------------------------------------------ structure and compliance
def test_package_layout_and_reproducible(package, fmus, tmp_path):
    assert package.name == "sfjm_closed_loop.ssp"
    with zipfile.ZipFile(package) as zf:
        names = zf.namelist()
        assert names == sorted(names) and all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in zf.infolist())
        assert names == sorted(["SystemStructure.ssd", SSV_PATH, *(f"resources/{v}.fmu" for v in ROLES.values())])
        for v in ROLES.values():
            assert zf.read(f"resources/{v}.fmu") == fmus[v].read_bytes()
    again = write_ssp(tmp_path, *(fmus[ROLES[r]] for r in ("plant", "controller", "reference")))
    assert again.read_bytes() == package.read_bytes()


def test_xsd_compliance_pyssp_standard_and_fmpy(package, tmp_path):
    """Both validators: pyssp-standard (xmlschema, SSP 1.0 XSD) and FMPy's reader (lxml, its own copy of the XSD)."""
    root = _unzipped(package, tmp_path)
    with pyssp.SSD(root / "SystemStructure.ssd") as ssd:
        ssd.__check_compliance__()  # raises xmlschema.XMLSchemaValidationError on a violation
        warnings = ssd.check_connections(unconnected_inputs=True)
        kinds = {(e.name, c.name): c.kind for e in ssd.system.elements for c in e.connectors}
    assert ssd.check_connections() == []  # no output->output, no input fed twice
    # every input connector is connected; the "unconnected" ones are the parameters (set by the .ssv)
    unfed = [w.split(": ", 1)[1] for w in warnings]
    assert unfed and all(kinds[tuple(u.split(".", 1))] == "parameter" for u in unfed), warnings
    with pyssp.SSV(root / SSV_PATH) as ssv:
        ssv.__check_compliance__()
    read_ssd(str(package), validate=True)
    read_ssv(str(package), SSV_PATH, validate=True)


def test_connections_connectors_and_units_follow_the_fmus(package, fmus, tmp_path):
    root = ET.parse(_unzipped(package, tmp_path) / "SystemStructure.ssd").getroot()
    system = root.find("ssd:System", NS)
    got = [
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in system.findall("ssd:Connections/ssd:Connection", NS)
    ]
    assert got == connections()
    expect = [("controller", "u", "plant", "u")] + [("plant", f"y_{x}", "controller", f"y_{x}") for x in X.names]
    expect += [("reference", r, "controller", r) for r in R.names]
    assert got == expect and len(got) == len(U) + len(Y) + len(R)
    units = {u.get("name"): u.find("ssc:BaseUnit", NS).attrib for u in root.findall("ssd:Units/ssc:Unit", NS)}
    for comp in system.findall("ssd:Elements/ssd:Component", NS):
        md = read_model_description(str(fmus[ROLES[comp.get("name")]]))
        variables = {v.name: v for v in md.modelVariables}
        defs = {u.name: u.baseUnit for u in md.unitDefinitions}
        for c in comp.findall("ssd:Connectors/ssd:Connector", NS):
            v = variables[c.get("name")]
            assert c.get("kind") == v.causality
            (t,) = list(c)
            assert t.tag == f"{{{NS['ssc']}}}{v.type}"
            if v.unit is not None:
                assert t.get("unit") == v.unit
                base = {k: int(getattr(defs[v.unit], k)) for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad")}
                assert {k: int(units[v.unit].get(k, 0)) for k in base} == base, v.unit
    assert {"rad", "rad/s", "rad/s2", "V"} <= units.keys()


def test_parameter_set_holds_every_parameter_start_value(package, fmus):
    params = {p.name: p for p in read_ssv(str(package), SSV_PATH).parameters}
    n = 0
    for role, name in ROLES.items():
        for v in read_model_description(str(fmus[name])).modelVariables:
            if v.causality == "parameter":
                p = params[f"{role}.{v.name}"]
                assert p.type == v.type
                if v.type == "Real":
                    assert float(p.value) == float(v.start) and p.unit == v.unit
                else:
                    assert p.value.lower() == str(v.start).lower()
                n += 1
    assert n == len(params) > 12


# ------------------------------------------------------------------ running it
def test_own_master_reproduces_the_closed_loop_fmu(package, fmus, closed_loop):
    """run_ssp (parameters from the .ssv, reference -> plant output -> controller -> plant input, then step)
    against sfjm_closed_loop over the 20-s Case 2 run (two CasADi builds of the same loop; measured ~1e-14)."""
    print("sfjm_closed_loop set like the plant:", like_plant(fmus))
    r = run_ssp(package)
    assert len(r) == len(closed_loop) == round(T_END / 1e-3) + 1
    np.testing.assert_array_equal(r["time"], closed_loop["time"])
    pairs = [(f"plant.{x}", x) for x in X.names] + [("controller.u", "u")]
    pairs += [(f"controller.{z}", z) for z in Z.fmu_names] + [(f"reference.{n}", n) for n in R.names[:4]]
    d = {a: float(np.max(np.abs(r[a] - closed_loop[b]))) for a, b in pairs}
    worst = max(d, key=d.get)
    print(f"run_ssp vs sfjm_closed_loop: max |diff| over {len(pairs)} signals = {d[worst]:.3e} ({worst})")
    assert max(d.values()) <= 1e-12, d


def test_ssv_values_reach_the_fmus(fmus, package, tmp_path):
    """A package whose .ssv moves the first actuator-fault switch to 2.5 s runs like the closed-loop FMU with
    that start value, and unlike the default."""
    pkg = write_ssp(
        tmp_path,
        *(fmus[ROLES[r]] for r in ("plant", "controller", "reference")),
        {"plant.switch_u_f_1": 2.5},
    )
    assert {p.name: p.value for p in read_ssv(str(pkg), SSV_PATH).parameters}["plant.switch_u_f_1"] == "2.5"
    cols = [f"plant.{x}" for x in X.names]
    r = run_ssp(pkg, stop_time=4.0, outputs=cols)
    ref = simulate_fmu(
        str(fmus["sfjm_closed_loop"]),
        stop_time=4.0,
        output_interval=1e-3,
        start_values=like_plant(fmus) | {"switch_u_f_1": 2.5},
    )
    d = max(float(np.max(np.abs(r[f"plant.{x}"] - ref[x]))) for x in X.names)
    print(f"run_ssp (switch_u_f_1 = 2.5 from the .ssv) vs sfjm_closed_loop (the same start value): {d:.3e}")
    assert d <= 1e-12  # two CasADi builds of the same loop (plant + controller FMUs vs one FMU): ulps
    base = run_ssp(package, stop_time=4.0, outputs=cols)  # the Case 2 package: the fault starts at 2 s
    k = int(np.flatnonzero(r["time"] == 2.0)[0])  # t_k = k dt: the sample at 2 s is exact
    same = all(np.array_equal(r[c][: k + 1], base[c][: k + 1]) for c in cols)
    assert same and np.max(np.abs(r["plant.theta_m"][k + 1 :] - base["plant.theta_m"][k + 1 :])) > 1e-4


def _fmpy_semantics(package: Path, tmp_path: Path) -> dict[str, np.ndarray]:
    """An explicit model of FMPy 0.3's ``simulate_ssp`` loop (fmpy/ssp/simulation.py): connector values start at
    0 (the controller initialises from y = 0, r = 0), every step sets each input from the previous step's outputs,
    steps every component, then reads its outputs (a one-step delay on every connection)."""
    root = _unzipped(package, tmp_path)
    slaves = {role: load_cs(root / "resources" / f"{name}.fmu") for role, name in ROLES.items()}
    for fmu, _ in slaves.values():
        fmu.setupExperiment(startTime=0.0)
    for p in read_ssv(str(package), SSV_PATH).parameters:  # the Real ones (Booleans: all at their default, true)
        role, var = p.name.split(".", 1)
        fmu, vr = slaves[role]
        if p.type == "Real":
            fmu.setReal([vr[var]], [float(p.value)])
    for fmu, _ in slaves.values():
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
    value = {(a, ca): 0.0 for a, ca, _, _ in connections()}
    n = round(T_END / 1e-3)
    out = {x: np.zeros(n) for x in X.names}
    for k in range(n):
        for role in ("reference", "controller", "plant"):  # the .ssd's element order
            fmu, vr = slaves[role]
            src = [(value[a, ca], vr[cb]) for a, ca, b, cb in connections() if b == role]
            if src:
                fmu.setReal([r for _, r in src], [v for v, _ in src])
            fmu.doStep(k * 1e-3, 1e-3)
        for a, ca in value:
            fmu, vr = slaves[a]
            value[a, ca] = fmu.getReal([vr[ca]])[0]
        fmu, vr = slaves["plant"]
        for i, x in enumerate(fmu.getReal([vr[x] for x in X.names])):
            out[X.names[i]][k] = x
    for fmu, _ in slaves.values():
        fmu.terminate()
        fmu.freeInstance()
    return out


@pytest.mark.slow
def test_fmpy_simulate_ssp_runs_the_package(package, closed_loop, tmp_path):
    """FMPy's simulate_ssp runs the package over 20 s. Its master differs from the closed loop's: one step of delay
    on every connection and inputs 0 at initialisation (the controller starts from z0 = init(0, 0) instead of
    init(y(0), r(0))). It equals an explicit model of those semantics to 1e-12 (measured 0); its distance to the
    closed-loop FMU is that initial-condition transient, which decays (bounds below, from the measured run)."""
    params = read_ssv(str(package), SSV_PATH)  # simulate_ssp ignores the .ssd's bindings unless given the set
    f = simulate_ssp(str(package), stop_time=T_END, step_size=1e-3, parameter_set=params)
    model = _fmpy_semantics(package, tmp_path)
    assert len(f) == len(model["theta_l"]) == round(T_END / 1e-3)
    d_model = max(float(np.max(np.abs(f[f"plant.{x}"] - model[x]))) for x in X.names)
    assert d_model <= 1e-12, d_model
    # row k of simulate_ssp holds the outputs after the step from t_k, i.e. at t_{k+1}
    cl = {x: closed_loop[x][1:] for x in X.names}
    t = closed_loop["time"][1:]
    d = np.abs(f["plant.theta_l"] - cl["theta_l"])
    e_cl = closed_loop["theta_l"] - closed_loop["theta_l_ref"]
    e_f = f["plant.theta_l"] - f["reference.theta_l_ref"]
    rms = (float(np.sqrt(np.mean(e_f**2))), float(np.sqrt(np.mean(e_cl**2))))
    late = float(d[t >= 10.0].max())
    print(
        f"simulate_ssp vs its semantics: {d_model:.3e}; vs sfjm_closed_loop: max |dtheta_l| = {d.max():.3e} rad "
        f"(t >= 10 s: {late:.3e}); theta_l tracking RMS {rms[0]:.4f} vs {rms[1]:.4f} rad"
    )
    assert d.max() < 0.15 and late < 0.2 * d.max()  # a decaying transient (measured 0.093 rad, 0.0071 after 10 s)
    assert abs(rms[0] - rms[1]) < 0.05 * rms[1]  # the same tracking quality (measured 0.1198 vs 0.1229 rad)


# ------------------------------------------------------------------ bad inputs
def test_bad_inputs_give_one_clear_error(fmus, tmp_path):
    p, c, r = (fmus[ROLES[x]] for x in ("plant", "controller", "reference"))
    with pytest.raises(SspError, match=r"unknown parameter 'plant\.nope'; valid: controller\."):
        write_ssp(tmp_path, p, c, r, {"plant.nope": 1.0})
    with pytest.raises(SspError, match=r"plant\.switch_u_f_1 = nan: give a finite number"):
        write_ssp(tmp_path, p, c, r, {"plant.switch_u_f_1": float("nan")})
    with pytest.raises(SspError, match=r"plant\.scenario = 2: give true or false"):
        write_ssp(tmp_path, p, c, r, {"plant.scenario": 2})
    with pytest.raises(SspError, match=r"is FMI 3\.0 ME; an SSP 1.0 package needs FMI 2.0 co-simulation FMUs"):
        write_ssp(tmp_path, fmus["sfjm_plant_me"], c, r)
    not_a_controller = tmp_path / "not_a_controller.fmu"
    not_a_controller.write_bytes(r.read_bytes())
    with pytest.raises(SspError, match=r"controller FMU .* has no output 'u'"):
        write_ssp(tmp_path, p, not_a_controller, r)
    with pytest.raises(SspError, match=r"reference FMU 'missing\.fmu': no such file"):
        write_ssp(tmp_path, p, c, "missing.fmu")
    (tmp_path / "x.ssp").write_text("no zip")
    with pytest.raises(SspError, match="not an SSP package"):
        run_ssp(tmp_path / "x.ssp")
    pkg = write_ssp(tmp_path, p, c, r)
    with pytest.raises(SspError, match=r"stop time 0\.0015 is not a multiple of the step 0\.001"):
        run_ssp(pkg, stop_time=0.0015)
    with pytest.raises(SspError, match=r"output 'plant\.nope' names no Real variable"):
        run_ssp(pkg, stop_time=0.01, outputs=["plant.nope"])
