"""FMUs of issue 15: tunable parameters, exact switch timing, any communication step, FMU state rewind,
directional derivatives and the FMI 3 CS / FMI 2 ME variants (items 1-5), against independent references:
the registry's constant-parameter CasADi functions run from Python, a rebuilt FMU set, scipy-free finite
differences and a second importer (fmu-manipulation-toolbox's container runtime).

The default FMU set is built once per module; the rebuilt sets only for the FMUs a test compares.
"""

from __future__ import annotations

import ctypes
import dataclasses
import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from ci_policy import require_module

fmpy = require_module("fmpy", "fmpy is needed for the FMU tests (extra 'fmu')")
from fmpy import extract, instantiate_fmu, read_model_description, simulate_fmu  # noqa: E402

from sfjm_codegen.fmu.build import build_all  # noqa: E402
from sfjm_codegen.fmu.emit import build_fmu, emit_fmu  # noqa: E402
from sfjm_codegen.fmu.models import all_specs  # noqa: E402
from sfjm_codegen.fmu.switches import switch_table  # noqa: E402
from sfjm_sym.core.layout import R, W, X, Y, Z  # noqa: E402
from sfjm_sym.embedded.registry import embedded_set  # noqa: E402
from sfjm_sym.embedded.sil_reference import sampled_closed_loop  # noqa: E402
from sfjm_sym.model.plant import STATE_NAMES, default_model  # noqa: E402


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("fmu_tunable")
    return {f.stem: f for f in build_all(root / "src", root / "fmu")}


@pytest.fixture(scope="module")
def es():
    return embedded_set()


def _rebuild(es_other, names, out: Path) -> dict[str, Path]:
    """Only the FMUs ``names`` of another registry (its values compiled in as the parameters' defaults)."""
    return {
        s.identifier: build_fmu(emit_fmu(s, out / "src"), out / "fmu")
        for s in all_specs(es_other)
        if s.identifier in names
    }


class Cs:
    """A co-simulation FMU of either FMI version under fmpy, with name-based get/set."""

    def __init__(self, path: Path, start: dict[str, float] | None = None, t0: float = 0.0) -> None:
        self.md = read_model_description(str(path))
        self.fmi3 = self.md.fmiVersion == "3.0"
        self.fmu = instantiate_fmu(extract(str(path)), self.md, fmi_type="CoSimulation")
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        if not self.fmi3:
            self.fmu.setupExperiment(startTime=t0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=t0)
        if start:
            self.set(start)

    def set(self, values: dict[str, float]) -> None:
        vrs, vals = [self.vr[n] for n in values], [float(v) for v in values.values()]
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(vrs, vals)

    def get(self, names) -> np.ndarray:
        vrs = [self.vr[n] for n in names]
        return np.array((self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)(vrs))

    def start(self) -> Cs:
        self.fmu.exitInitializationMode()
        return self

    def step(self, t: float, h: float) -> None:
        self.fmu.doStep(t, h)

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


def _u_sequence(t):
    return 2.0 * np.sin(3.0 * t) + 0.5  # a plant input that excites every state


def _run_plant(path: Path, n: int, dt: float, start=None, at=None) -> np.ndarray:
    """Plant CS, u_k = _u_sequence(t_k) held over each sample, ``at[k]``: parameter values set before step k."""
    f = Cs(path, start).start()
    out = np.zeros((n + 1, 4))
    for k in range(n):
        out[k] = f.get(STATE_NAMES)
        if at and k in at:
            f.set(at[k])
        f.set({"u": _u_sequence(k * dt)})
        f.step(k * dt, dt)
    out[n] = f.get(STATE_NAMES)
    f.close()
    return out


def _python_plant(es_list, switch_k: int, n: int, dt: float) -> np.ndarray:
    """The registry's sfjm_plant_step (parameters compiled in as constants) with sfjm_sil_exo, from Python:
    ``es_list[0]`` before sample ``switch_k``, ``es_list[1]`` from it on."""
    exo = es_list[0].functions["sfjm_sil_exo"]
    x = np.array(es_list[0].scenario.x0, dtype=float)
    out = np.zeros((n + 1, 4))
    for k in range(n):
        out[k] = x
        plant = es_list[0 if k < switch_k else 1].functions["sfjm_plant_step"]
        w = [np.array(exo(tt).full()).ravel() for tt in (k * dt, k * dt + dt / 2, (k + 1) * dt)]
        x = np.array(plant(k * dt, x, _u_sequence(k * dt), *w)[0].full()).ravel()
    out[n] = x
    return out


# ------------------------------------------------------------------ item 1: parameters
def test_plant_parameters_set_equal_rebuild_and_python(built, es, tmp_path):
    """Setting a31, c_g of the CS plant (FMI 2 and 3) gives the trajectory of the FMU rebuilt for those values and
    of the registry's constant-parameter plant step run from Python (3 s, u excites every state); a change at
    1.5 s (tunable) equals Python switching plant functions there."""
    p2 = dataclasses.replace(es.params, a31=es.params.a31 * 1.05, c_g=es.params.c_g * 0.9)
    es2 = embedded_set(p2)
    new = {"a31": p2.a31, "c_g": p2.c_g}
    rebuilt = _rebuild(es2, {"sfjm_plant"}, tmp_path)["sfjm_plant"]
    n = round(3.0 / es.dt)
    ref = _python_plant([es2, es2], 0, n, es.dt)
    worst = 0.0
    for name in ("sfjm_plant", "sfjm_plant_fmi3"):
        got = _run_plant(built[name], n, es.dt, start=new)
        worst = max(worst, np.max(np.abs(got - ref)))
    d_rebuild = np.max(np.abs(_run_plant(rebuilt, n, es.dt) - got))
    assert np.max(np.abs(_run_plant(built["sfjm_plant"], n, es.dt) - ref)) > 1e-3  # the change matters
    mid = round(1.5 / es.dt)
    d_mid = np.max(
        np.abs(_run_plant(built["sfjm_plant"], n, es.dt, at={mid: new}) - _python_plant([es, es2], mid, n, es.dt))
    )
    print(f"plant parameters: set vs Python {worst:.3e}, vs rebuilt {d_rebuild:.3e}, mid-run change {d_mid:.3e}")
    assert worst <= 1e-12 and d_rebuild <= 1e-12 and d_mid <= 1e-12


def _closed_loop(path: Path, t_end: float, dt: float, start=None) -> dict[str, np.ndarray]:
    names = [*STATE_NAMES, "u", *W.fmu_names]
    return simulate_fmu(str(path), stop_time=t_end, output_interval=dt, start_values=start or {}, output=names)


def _loop_diff(r, ref) -> float:
    """max |dx|, |du| of a closed-loop FMU result ``r`` against a sampled_closed_loop run ``ref`` (its samples)."""
    n = len(ref.t)
    x = np.stack([r[s] for s in STATE_NAMES], 1)[:n]
    return float(max(np.max(np.abs(x - ref.x)), np.max(np.abs(r["u"][:n] - ref.u))))


def _set_vs_registry(built, es2, values: dict[str, float], out: Path, t_end: float = 5.0):
    """``values`` set in the default closed-loop FMUs (FMI 2 and 3) against sampled_closed_loop of the registry
    ``es2`` and against the closed-loop FMU rebuilt from ``es2``: ``(reference run, {what: max difference})``."""
    ref = sampled_closed_loop(es2.scenario, es2.params, es2.scheme, es2.dt, t_end, ideal_sensor=True)
    diffs = {n: _loop_diff(_closed_loop(built[n], t_end, es2.dt, values), ref) for n in CLOSED_LOOPS}
    rebuilt = _rebuild(es2, {"sfjm_closed_loop"}, out)["sfjm_closed_loop"]
    a, b = _closed_loop(rebuilt, t_end, es2.dt), _closed_loop(built["sfjm_closed_loop"], t_end, es2.dt, values)
    diffs["rebuilt"] = max(np.max(np.abs(a[s] - b[s])) for s in [*STATE_NAMES, "u"])
    return ref, diffs


CLOSED_LOOPS = ("sfjm_closed_loop", "sfjm_closed_loop_fmi3")


def test_controller_gains_set_equal_rebuild_and_sampled_closed_loop(built, es, tmp_path):
    """eta and beta1 of the closed-loop FMU (FMI 2 and 3) and of the controller FMU (via the Python master) set as
    parameters give the run of the registry with that tuning: sampled_closed_loop (5 s) and the rebuilt FMU."""
    cfg = dataclasses.replace(es.tuning.controller, eta=2.5, beta1=0.6)
    es2 = embedded_set(es.params, tuning=dataclasses.replace(es.tuning, controller=cfg))
    ref, diffs = _set_vs_registry(built, es2, {"eta": 2.5, "beta1": 0.6}, tmp_path)
    n = len(ref.t)
    default = _closed_loop(built["sfjm_closed_loop"], 5.0, es.dt)
    print("gains set vs sampled_closed_loop / rebuilt:", {k: f"{v:.3e}" for k, v in diffs.items()})
    assert max(diffs.values()) <= 1e-12
    assert np.max(np.abs(default["u"][:n] - ref.u)) > 1e-3  # the new gains change the run


def test_u_max_is_a_parameter(built, es):
    """u_max = 3 V set in the closed-loop FMU gives sampled_closed_loop of the registry built for 3 V (4 s, u at the
    limit on many samples); u_max = -1 and eps = 0 are refused at initialisation with a message naming them."""
    from fmpy.fmi1 import FMICallException
    from helpers import Log, load_cs

    es3 = embedded_set(u_max=3.0)
    ref = sampled_closed_loop(es3.scenario, es3.params, es3.scheme, es3.dt, 4.0, ideal_sensor=True)
    r = _closed_loop(built["sfjm_closed_loop"], 4.0, es.dt, {"u_max": 3.0})
    n = len(ref.t)
    d = max(np.max(np.abs(np.stack([r[s] for s in STATE_NAMES], 1)[:n] - ref.x)), np.max(np.abs(r["u"][:n] - ref.u)))
    assert d <= 1e-12 and np.sum(np.abs(ref.u) == 3.0) > 10
    for name, value, msg in (("u_max", -1.0, "u_max = -1 must be > 0"), ("eps", 0.0, "eps = 0 must be > 0")):
        log = Log()
        fmu, vr = load_cs(built["sfjm_controller"], log)
        fmu.setReal([vr[name]], [value])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        with pytest.raises(FMICallException):
            fmu.exitInitializationMode()
        assert msg in log.errors()[-1], log.errors()
        fmu.freeInstance()


def _feed_controller(path: Path, dt: float, y, r, start=None, at=None) -> tuple[np.ndarray, np.ndarray]:
    """A controller CS FMU fed the samples ``y[k]``, ``r[k]`` (``at[k]``: parameter values set before sample k):
    u_k and z_k at every sample."""
    ctrl = Cs(path, start)
    n = len(y)
    u, z = np.zeros(n), np.zeros((n, len(Z)))
    for k in range(n):
        if at and k in at:
            ctrl.set(at[k])
        ctrl.set({**dict(zip(Y.fmu_names, y[k], strict=True)), **dict(zip(R.fmu_names, r[k], strict=True))})
        if k == 0:
            ctrl.start()
        u[k], z[k] = ctrl.get(["u"])[0], ctrl.get(Z.fmu_names)
        ctrl.step(k * dt, dt)
    ctrl.close()
    return u, z


@pytest.fixture(scope="module")
def redesigned(es):
    """The registry with another sliding surface (zero dynamics s^3 + 40 s^2 + 250 s + 1000, offset rate 4) and
    another observer (decay 0.5: a new LMI design of L), and the FMU parameter values that describe it."""
    from sfjm_codegen.fmu.models import observer_gain_names

    cfg = dataclasses.replace(es.tuning.controller, zero_dynamics=(40.0, 250.0, 1000.0), surface_offset_rate=4.0)
    es2 = embedded_set(es.params, tuning=dataclasses.replace(es.tuning, controller=cfg, observer_decay=0.5))
    values = {"zero_dynamics_a2": 40.0, "zero_dynamics_a1": 250.0, "zero_dynamics_a0": 1000.0}
    values["surface_offset_rate"] = 4.0
    values.update(zip(observer_gain_names(), np.asarray(es2.scheme.L, dtype=float).ravel(), strict=True))
    assert np.max(np.abs(es2.scheme.L - es.scheme.L)) > 1.0  # a different observer
    return es2, values


def test_surface_and_observer_gain_set_equal_rebuild_and_sampled_closed_loop(built, es, redesigned, tmp_path):
    """The sliding surface (a2, a1, a0, c) and the 32 entries of L set in the closed-loop FMU (FMI 2 and 3) give
    sampled_closed_loop of the registry designed with them (5 s) and the FMU rebuilt for them (<= 1e-12); the
    controller FMU (FMI 3) fed that run's y and r gives its u and z, and set at 1 s (FMI 2) the run of Python switching
    from the default registry's controller step to the new one there; only the surface set: also its run."""
    es2, values = redesigned
    ref, diffs = _set_vs_registry(built, es2, values, tmp_path)
    n = len(ref.t)
    # the controller FMU alone, fed the reference run's measurements and references at the samples
    rk = np.array(es.functions["sfjm_sil_ref"].map(n)(ref.t)).T
    u, z = _feed_controller(built["sfjm_controller_fmi3"], es.dt, ref.y, rk, values)
    diffs["controller u, z"] = max(np.max(np.abs(u - ref.u)), np.max(np.abs(z - ref.z)))
    # set mid-run (tunable): from sample k0 on the controller is es2's, from the same z_k0 (Python: the registries'
    # constant-parameter sfjm_ctrl_step, switched at k0)
    k0, m = round(1.0 / es.dt), round(2.0 / es.dt)
    u_mid, z_mid = _feed_controller(built["sfjm_controller"], es.dt, ref.y[:m], rk[:m], at={k0: values})
    zk = np.array(es.functions["sfjm_ctrl_init"](ref.y[0], rk[0])).ravel()
    u_py, z_py = np.zeros(m), np.zeros((m, es.nz))
    for k in range(m):
        step = (es if k < k0 else es2).functions["sfjm_ctrl_step"]
        z_py[k] = zk
        uk, zn = step(k * es.dt, zk, ref.y[k], rk[k])
        u_py[k], zk = float(uk), np.array(zn).ravel()
    diffs["controller set at 1 s"] = max(np.max(np.abs(u_mid - u_py)), np.max(np.abs(z_mid - z_py)))
    # only the surface (L stays the default design's)
    es3 = embedded_set(es.params, tuning=dataclasses.replace(es.tuning, controller=es2.tuning.controller))
    ref3 = sampled_closed_loop(es3.scenario, es3.params, es3.scheme, es3.dt, 5.0, ideal_sensor=True)
    surface = {k: v for k, v in values.items() if not k.startswith("L_")}
    r3 = _closed_loop(built["sfjm_closed_loop_fmi3"], 5.0, es.dt, surface)
    diffs["surface only"] = _loop_diff(r3, ref3)
    default = _closed_loop(built["sfjm_closed_loop"], 5.0, es.dt)
    change = {"L": np.max(np.abs(ref3.u - ref.u)), "surface": np.max(np.abs(default["u"][:n] - ref3.u))}
    print("surface and L set vs sampled_closed_loop / rebuilt / controller:", {k: f"{v:.3e}" for k, v in diffs.items()})
    print("change of u by the new surface / L:", {k: f"{v:.3g}" for k, v in change.items()})
    assert max(diffs.values()) <= 1e-12
    assert min(change.values()) > 1e-3  # both changes matter


@pytest.mark.parametrize(
    ("name", "values", "msg"),
    [
        (
            "sfjm_controller",
            {"zero_dynamics_a0": 100.0},
            "zero_dynamics_a0 = 100 must be > zero_dynamics_a2 c_g = 173.8",
        ),
        (
            "sfjm_controller",
            {"zero_dynamics_a1": 10.0},
            "zero_dynamics_a1 zero_dynamics_a2 = 522 must be > zero_dynamics_a0",
        ),
        ("sfjm_controller", {"zero_dynamics_a2": -1.0}, "zero_dynamics_a2 = -1 must be > 0"),
        ("sfjm_closed_loop", {"surface_offset_rate": -0.5}, "surface_offset_rate = -0.5 must be >= 0"),
    ],
)
def test_bad_surface_is_refused_with_its_value(built, name, values, msg):
    """A surface whose zero dynamics are not Hurwitz for every cos(theta_l) (Routh-Hurwitz: a0 > a2 c_g, a1 a2 > a0,
    all > 0) or a negative offset rate is refused at initialisation, the message naming the value."""
    from fmpy.fmi1 import FMICallException
    from helpers import Log, load_cs

    log = Log()
    fmu, vr = load_cs(built[name], log)
    fmu.setReal([vr[n] for n in values], list(values.values()))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert msg in log.errors()[-1], log.errors()
    fmu.freeInstance()


def test_bad_surface_set_mid_run_stops_the_step(built):
    """Tunable: a non-finite L entry is refused when set (the instance goes on); set after a step, an unstable surface
    makes the next doStep fail with its value in the log (FMI 2 closed loop)."""
    from fmpy.fmi1 import FMICallException
    from helpers import Log, load_cs

    log = Log()
    fmu, vr = load_cs(built["sfjm_closed_loop"], log)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(0.0, 1e-3)
    with pytest.raises(FMICallException):
        fmu.setReal([vr["L_3_2"]], [float("nan")])
    assert "L_3_2" in log.errors()[-1] and "not finite" in log.errors()[-1], log.errors()
    fmu.setReal([vr["zero_dynamics_a0"]], [50.0])
    with pytest.raises(FMICallException):
        fmu.doStep(1e-3, 1e-3)
    assert "zero_dynamics_a0 = 50 must be > zero_dynamics_a2 c_g" in log.errors()[-1], log.errors()
    fmu.freeInstance()


def test_amplitudes_and_fault_inputs_of_the_closed_loop(built, es):
    """d_l_1_sin = 4 (Case 2: 5) and u_s_2_cos = 1.5 (2) scale those segments of the applied w, a fault input d_m_in
    adds to d_m from 6 s, switch_u_f_1 = 1.5 set at 1 s (tunable) starts the actuator fault at 1.5 s instead of 2;
    everything else stays the scenario's (exo_values)."""
    f = Cs(built["sfjm_closed_loop"], {"d_l_1_sin": 4.0, "u_s_2_cos": 1.5}).start()
    t = np.arange(0, 12000) * es.dt
    w = np.zeros((len(t), len(W)))
    for k, tk in enumerate(t):
        if k == 1000:
            f.set({"switch_u_f_1": 1.5})
        if k == 6000:
            f.set({"d_m_in": 0.3})
        w[k] = f.get(W.fmu_names)
        f.step(tk, es.dt)
    f.close()
    ref = es.scenario.exo_values(t)
    i_dl, i_us, i_dm = (W.index(n) for n in ("d_l", "u_s", "d_m"))
    ref[t < 8.0, i_dl] *= 0.8
    ref[(t >= 4.0) & (t < 10.0), i_us] *= 0.75
    ref[6000:, i_dm] += 0.3
    early = (t >= 1.5) & (t < 2.0)
    ref[early, W.index("u_f")] = es.scenario.exo_values(t[early] + 14.0)[:, W.index("u_f")]  # 0.6 sin(pi t), period 2
    err = np.max(np.abs(w - ref))
    print(f"closed-loop applied w vs scaled scenario: {err:.3e}")
    assert err <= 1e-12


def test_me_parameters_and_amplitudes_are_tunable_in_event_mode(built, es):
    """ME plant (FMI 3): a31 and d_l_1_sin set in event mode change der(x) to the model's rhs at those values."""
    md = read_model_description(str(built["sfjm_plant_me"]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = instantiate_fmu(extract(str(built["sfjm_plant_me"])), md, fmi_type="ModelExchange")
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    fmu.setFloat64([vr["a31"], vr["d_l_1_sin"], vr["u"]], [es.params.a31 * 1.1, 4.0, 1.0])
    fmu.updateDiscreteStates()
    fmu.enterContinuousTimeMode()
    fmu.setTime(0.7)
    dx = np.array(fmu.getFloat64([vr[f"der({n})"] for n in STATE_NAMES]))
    fmu.terminate()
    fmu.freeInstance()
    w = es.scenario.exo_values(np.array([0.7]))[0]
    w[W.index("d_l")] *= 0.8
    p = es.params.vector().copy()
    p[0] *= 1.1
    ref = np.array(default_model().rhs_function(0.7, es.scenario.x0, 1.0, w, p)).ravel()
    assert np.max(np.abs(dx - ref)) <= 1e-12 * max(1.0, np.max(np.abs(ref)))


# ------------------------------------------------------------------ item 2: exact timing
def test_cs_and_me_plant_agree_right_after_every_switch(built, es):
    """u = 0.5 V, built-in Case 2: the CS plant (RK4, 1 ms, integer sample counter) and the ME plant (CVode,
    rtol 1e-10, time events) at every switch time T and at T + dt: within 1e-6."""
    t_end = 15.5
    cs_ = simulate_fmu(
        str(built["sfjm_plant"]),
        stop_time=t_end,
        output_interval=es.dt,
        start_values={"u": 0.5},
        output=list(STATE_NAMES),
    )
    me = simulate_fmu(
        str(built["sfjm_plant_me"]),
        fmi_type="ModelExchange",
        stop_time=t_end,
        output_interval=es.dt,
        relative_tolerance=1e-10,
        start_values={"u": 0.5},
        output=list(STATE_NAMES),
    )
    worst = {}
    for T in sorted(set(switch_table(es.scenario).defaults())):
        for tq in (T, T + es.dt):
            i = int(np.flatnonzero(np.abs(cs_["time"] - tq) < 1e-12)[0])
            j = int(np.flatnonzero(np.abs(me["time"] - tq) < 1e-12)[-1])  # after the event at T
            worst[round(tq, 6)] = max(abs(cs_[n][i] - me[n][j]) for n in STATE_NAMES)
    print("CS vs ME after each switch:", {k: f"{v:.1e}" for k, v in worst.items()})
    assert max(worst.values()) <= 1e-6
    lib = simulate_fmu(
        str(built["sfjm_plant"]),
        stop_time=8.1,
        output_interval=es.dt,
        start_values={"u": 0.5, "exact_switches": False},
        output=list(STATE_NAMES),
    )
    i = int(np.flatnonzero(np.abs(lib["time"] - 8.001) < 1e-12)[0])
    j = int(np.flatnonzero(np.abs(me["time"] - 8.001) < 1e-12)[-1])
    late = max(abs(lib[n][i] - me[n][j]) for n in STATE_NAMES)
    print(f"exact_switches = false (the sampled loop's convention): {late:.1e} after the 8-s switch")
    assert late > 1e-5  # the last RK4 stage before 8 s on the new segment: an O(dt) error


# ------------------------------------------------------------------ item 3: any communication step
def test_plant_takes_any_communication_step(built, es):
    """Steps of 0.5 ms to 1.0005 s (FMI 2 and 3): the plant ends at 1.0005 and agrees with the ME plant (CVode)
    at every point; with 1.5-ms steps too."""
    me = simulate_fmu(
        str(built["sfjm_plant_me"]),
        fmi_type="ModelExchange",
        stop_time=1.0005,
        output_interval=0.0005,
        relative_tolerance=1e-10,
        start_values={"u": 0.5},
        output=list(STATE_NAMES),
    )
    worst = 0.0
    for name, h in (("sfjm_plant", 0.0005), ("sfjm_plant_fmi3", 0.0005), ("sfjm_plant", 0.0015)):
        r = simulate_fmu(
            str(built[name]), stop_time=1.0005, output_interval=h, start_values={"u": 0.5}, output=list(STATE_NAMES)
        )
        assert abs(r["time"][-1] - 1.0005) < 1e-12, r["time"][-3:]
        for k, tk in enumerate(r["time"]):
            j = int(np.argmin(np.abs(me["time"] - tk)))
            if abs(me["time"][j] - tk) < 1e-12:
                worst = max(worst, max(abs(r[n][k] - me[n][j]) for n in STATE_NAMES))
    print(f"plant CS with 0.5/1.5-ms steps vs ME: {worst:.3e}")
    assert worst <= 1e-6


def test_closed_loop_takes_any_communication_step(built, es):
    """The closed loop (FMI 3) in 0.5-ms steps to 1.0005 s: at the sample instants within 1e-6 of the 1-ms run
    (the plant in two RK4 pieces per sample), u held at the half samples."""
    names = [*STATE_NAMES, "u"]
    a = simulate_fmu(str(built["sfjm_closed_loop_fmi3"]), stop_time=1.0, output_interval=es.dt, output=names)
    b = simulate_fmu(str(built["sfjm_closed_loop_fmi3"]), stop_time=1.0005, output_interval=es.dt / 2, output=names)
    assert abs(b["time"][-1] - 1.0005) < 1e-12
    grid, half = b[0:-1:2][: len(a)], b[1::2]
    dx = max(np.max(np.abs(grid[n] - a[n])) for n in STATE_NAMES)
    du = np.max(np.abs(grid["u"] - a["u"]))
    print(f"closed loop, 0.5-ms steps vs 1 ms at the samples: max|dx| = {dx:.2e}, max|du| = {du:.2e}")
    assert dx <= 1e-6 and du <= 1e-6
    assert np.array_equal(half["u"][: len(grid)], grid["u"][: len(half)])


def test_controller_holds_u_between_samples(built, es):
    """Controller FMU stepped by 0.5 ms with the inputs set at the sample instants only: u and z at every sample
    instant equal a 1-ms run bit for bit; at the half samples u is the last sample's."""
    ref = sampled_closed_loop(es.scenario, es.params, es.scheme, es.dt, 0.3, ideal_sensor=True)
    rf = es.functions["sfjm_sil_ref"]
    runs = []
    for h in (es.dt, es.dt / 2):
        f = Cs(built["sfjm_controller_fmi3"])
        f.set(dict(zip(Y.fmu_names, ref.y[0], strict=True)))
        f.set(dict(zip([f"{n}_ref" for n in X.fmu_names], ref.x_ref[0], strict=True)))
        f.start()
        us, half = [], []
        t = 0.0
        for k in range(len(ref.t)):
            f.set(dict(zip(Y.fmu_names, ref.y[k], strict=True)))
            r = np.array(rf(k * es.dt).full()).ravel()
            f.set(dict(zip([v.name for v in f.md.modelVariables if v.causality == "input"][4:], r, strict=True)))
            us.append(f.get(["u"])[0])
            for _ in range(round(es.dt / h)):
                f.step(t, h)
                t = t + h
                if abs(t - (k + 1) * es.dt) > 1e-12:
                    half.append(f.get(["u"])[0])
            t = (k + 1) * es.dt
        runs.append((np.array(us), np.array(half)))
        f.close()
    assert np.array_equal(runs[0][0], runs[1][0])
    assert np.array_equal(runs[1][1], runs[0][0])  # the half-sample u is u_k
    assert np.max(np.abs(runs[0][0] - ref.u)) <= 1e-12


# ------------------------------------------------------------------ item 5: FMU state, directional derivatives
@pytest.mark.parametrize("name", ("sfjm_plant", "sfjm_closed_loop_fmi3", "sfjm_controller"))
def test_fmu_state_rewind(built, es, name):
    """get the FMU state at 1 s, run to 1.5 s, set it back (and a serialized-deserialized copy), run again: the
    same trajectories bit for bit."""
    f = Cs(built[name], {"u": 0.5} if name == "sfjm_plant" else None)
    if name == "sfjm_controller":
        f.set({"y_theta_m": 0.01})
    f.start()
    outs = [v.name for v in f.md.modelVariables if v.causality == "output"]
    n1, n2 = 1000, 1500
    for k in range(n1):
        f.step(k * es.dt, es.dt)
    fmu = f.fmu
    get, put = (fmu.getFMUState, fmu.setFMUState) if f.fmi3 else (fmu.getFMUstate, fmu.setFMUstate)
    ser, des = (
        (fmu.serializeFMUState, fmu.deserializeFMUState) if f.fmi3 else (fmu.serializeFMUstate, fmu.deSerializeFMUstate)
    )
    state = get()
    blob = ser(state)
    copy = des(blob)

    def run():
        rows = []
        for k in range(n1, n2):
            if name == "sfjm_controller":
                f.set({"y_theta_m": 0.01 * np.sin(k * es.dt)})
            rows.append(f.get(outs))
            f.step(k * es.dt, es.dt)
        return np.array(rows)

    a = run()
    put(state)
    b = run()
    put(copy)
    c = run()
    assert np.array_equal(a, b) and np.array_equal(a, c) and np.ptp(a[:, 0]) > 0
    (fmu.freeFMUState if f.fmi3 else fmu.freeFMUstate)(state)
    f.close()


@pytest.mark.parametrize("name", ("sfjm_plant_me", "sfjm_plant_me_fmi2"))
def test_me_directional_derivatives_match_finite_differences(built, es, name):
    """getDirectionalDerivative of der(x) and y along x, u, w (CasADi forward mode) against central differences
    of the FMU's own derivatives and outputs (relative 1e-6), at t = 4.5 (u_s, d_m, d_l active); every non-zero
    sensitivity is among the model description's dependencies."""
    md = read_model_description(str(built[name]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmi3 = md.fmiVersion == "3.0"
    fmu = instantiate_fmu(extract(str(built[name])), md, fmi_type="ModelExchange")
    if fmi3:
        fmu.enterInitializationMode(startTime=4.5)
    else:
        fmu.setupExperiment(startTime=4.5)
        fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    get = fmu.getFloat64 if fmi3 else fmu.getReal
    set_inputs = fmu.setFloat64 if fmi3 else fmu.setReal

    def put(vrs, values):  # states through setContinuousStates, the inputs u, d_l, u_s through set*
        fmu.setContinuousStates((ctypes.c_double * 4)(*values[:4]), 4)
        set_inputs(vrs[4:], values[4:])

    (fmu.updateDiscreteStates if fmi3 else fmu.newDiscreteStates)()
    fmu.enterContinuousTimeMode()
    knowns = [vr[n] for n in (*STATE_NAMES, "u", "d_l", "u_s")]
    unknowns = [vr[f"der({n})"] for n in STATE_NAMES] + [vr[n] for n in Y.fmu_names] + [vr["theta_l"]]
    base = np.array([0.3, -0.2, 1.5, -0.7, 2.0, 0.4, 0.1])
    put(knowns, list(base))
    worst = 0.0
    declared = {u.variable.valueReference: {d.valueReference for d in u.dependencies or []} for u in md.derivatives}
    declared.update({u.variable.valueReference: {d.valueReference for d in u.dependencies or []} for u in md.outputs})
    for i in range(len(knowns)):
        seed = np.zeros(len(knowns))
        seed[i] = 1.0
        dd = np.array(fmu.getDirectionalDerivative(unknowns, knowns, list(seed)))
        for j in np.flatnonzero(dd):  # a non-zero sensitivity is a declared dependency (CasADi sparsity)
            assert knowns[i] in declared[unknowns[j]], (unknowns[j], knowns[i])
        eps = 1e-6
        put(knowns, list(base + eps * seed))
        fp = np.array(get(unknowns))
        put(knowns, list(base - eps * seed))
        fm = np.array(get(unknowns))
        put(knowns, list(base))
        fd = (fp - fm) / (2 * eps)
        worst = max(worst, np.max(np.abs(dd - fd) / np.maximum(1.0, np.abs(fd))))
    fmu.terminate()
    fmu.freeInstance()
    print(f"{name}: directional derivatives vs central differences: {worst:.2e}")
    assert worst <= 1e-6


# ------------------------------------------------------------------ item 7: a second importer
@pytest.mark.slow
@pytest.mark.parametrize("name,fmi", (("sfjm_closed_loop", "2"), ("sfjm_closed_loop_fmi3", "3")))
def test_container_runtime_runs_closed_loop_like_fmpy(built, es, name, fmi, tmp_path):
    """fmu-manipulation-toolbox's container (its own C importer) runs the closed-loop FMU (FMI 2 and 3 CS) with a
    changed gain (eta = 2.5) and a fault input: the same trajectory as fmpy."""
    require_module("fmu_manipulation_toolbox", "fmu-manipulation-toolbox not installed (extra 'fmu')")
    from helpers import console_script

    exe = console_script("fmucontainer")
    shutil.copy(built[name], tmp_path)
    (tmp_path / "c.json").write_text(
        json.dumps(
            {
                "name": f"{name}_container.fmu",
                "step_size": es.dt,
                "auto_input": True,
                "auto_output": True,
                "auto_parameter": True,
                "fmu": [f"{name}.fmu"],
            }
        )
    )
    out = subprocess.run(
        [exe, "-container", "c.json", "-fmi", fmi, "-fmu-directory", str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    container = tmp_path / f"{name}_container.fmu"
    assert container.exists(), out.stdout + out.stderr
    md = read_model_description(str(container))
    full = {v.name.split(".")[-1]: v.name for v in md.modelVariables}
    t_end = 4.0
    sig = np.zeros(2, dtype=[("time", float), (full["u_f_in"], float)])
    sig["time"], sig[full["u_f_in"]] = [0.0, t_end], [0.2, 0.2]
    start = {full["eta"]: 2.5} if "eta" in full else {}
    rc = simulate_fmu(
        str(container),
        stop_time=t_end,
        output_interval=es.dt,
        input=sig,
        start_values=start,
        output=[full[n] for n in (*STATE_NAMES, "u")],
    )
    sig2 = np.zeros(2, dtype=[("time", float), ("u_f_in", float)])
    sig2["time"], sig2["u_f_in"] = [0.0, t_end], [0.2, 0.2]
    rf = simulate_fmu(
        str(built[name]), stop_time=t_end, output_interval=es.dt, input=sig2, start_values={"eta": 2.5} if start else {}
    )
    n = min(len(rc), len(rf))
    err = max(np.max(np.abs(rc[full[s]][:n] - rf[s][:n])) for s in (*STATE_NAMES, "u"))
    print(f"container runtime vs fmpy, {name}: {err:.3e} (eta set: {bool(start)})")
    assert err <= 1e-12


def test_state_of_another_fmu_is_refused(built):
    """A serialized state is checked: another FMU's bytes, a changed instantiation token or a truncated buffer give
    fmi2Error with a message; the FMU's own bytes restore."""
    from fmpy.fmi1 import FMICallException
    from helpers import Log, load_cs

    log = Log()
    a, _ = load_cs(built["sfjm_plant"], log)
    b, _ = load_cs(built["sfjm_controller"], log)
    for f in (a, b):
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
    own = a.serializeFMUstate(a.getFMUstate())
    wrong_token = bytearray(own)
    wrong_token[10] ^= 1  # inside the token field (after magic and size)
    for blob, msg in (
        (b.serializeFMUstate(b.getFMUstate()), "bytes, a serialized state of sfjm_plant"),
        (bytes(wrong_token), "not an FMU state of sfjm_plant"),
        (own[:-3], "bytes, a serialized state of sfjm_plant"),
    ):
        with pytest.raises(FMICallException):
            a.deSerializeFMUstate(blob)
        assert msg in log.errors()[-1], log.errors()[-1]
    a.setFMUstate(a.deSerializeFMUstate(own))
    for f in (a, b):
        f.terminate()
        f.freeInstance()
