"""Issue 12 on the C and FMU side: the realistic SIL (sensor chain, 12-V limit), the integer sample counter,
the input guard of the embedded controller (double and float) and of the controller FMU.

The SIL harness (generated/c/main_sil.c) reads the scenario's noise samples from a file written by the Python
side; its reference is :func:`sfjm_sym.embedded.sil_reference.sampled_closed_loop` (simulate_sampled with z logged).
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import casadi as cs
import numpy as np
import pytest
from helpers import GEN, make, noise_file, python_reference, require, run, run_sil, sil_errors

from sfjm_codegen.c_emit import SIL_COLUMNS, generate
from sfjm_codegen.options import FLOAT_FLAGS, FORCED_FLAGS, STRICT_FLAGS
from sfjm_sym.embedded.registry import PLAUSIBLE, embedded_set
from sfjm_sym.embedded.sil_reference import sampled_closed_loop, write_sil_noise

COL = {n: i for i, n in enumerate(SIL_COLUMNS)}


@pytest.fixture(scope="module")
def sil(tmp_path_factory):
    """The double and float SIL binaries of generated/c and the noise file of the registry's scenario."""
    build = tmp_path_factory.mktemp("sil_realistic")
    make(build, str(build / "sfjm_sil"), str(build / "sfjm_sil_f32"), CC=require("gcc"))
    return {"build": build, "noise": noise_file(build), "d": build / "sfjm_sil", "f": build / "sfjm_sil_f32"}


@pytest.fixture(scope="module")
def clean(sil):
    return run_sil(sil["d"], sil["build"] / "clean.csv", 20, "--noise", sil["noise"])


def _rms_theta_l(c: np.ndarray, t0: float = 6.0) -> float:
    m = c[:, 0] >= t0
    e = c[m, COL["theta_l"]] - c[m, COL["theta_l_ref"]]
    return float(np.sqrt(np.mean(e**2)))


# ------------------------------------------------------------------ (c) SIL vs Python on case2-realistic
def test_default_build_is_the_realistic_rig():
    es = embedded_set()
    h = (GEN / "sfjm_config.h").read_text()
    assert es.scenario.name == "case2-realistic" and es.u_max == es.scenario.actuator.u_max == 12.0
    assert es.scheme.config.u_max == 12.0  # the clip is in the CasADi law, not re-typed in C
    assert "#define SFJM_U_MAX 12.0" in h and '#define SFJM_SIL_SCENARIO "case2-realistic"' in h
    assert f"#define SFJM_SIL_DELAY_SAMPLES {es.scenario.measurement.delay_samples}" in h
    assert "fmin" not in (GEN / "sfjm_ctrl.c").read_text()  # the wrapper does not clip: the generated step does
    assert re.search(r"fmin|fmax", (GEN / "sfjm_ctrl_step.c").read_text())


def test_sil_double_equals_python_with_the_noise_file(clean):
    ref = python_reference()
    e = sil_errors(clean, ref)
    print(f"\nSIL double vs Python (case2-realistic, noise file): {e}")
    assert max(e.values()) <= 1e-12, e  # measured 0: bit for bit
    assert np.all(clean[:, COL["status"]] == 0)


def test_sil_without_the_noise_file_is_another_run(sil, clean):
    """The noise file matters: without it the harness runs the chain with zero noise (quantization, delay)."""
    quiet = run_sil(sil["d"], sil["build"] / "quiet.csv", 20)
    assert np.max(np.abs(quiet[:, COL["u"]] - clean[:, COL["u"]])) > 1e-3


def test_sil_float_with_the_noise_file_within_target(sil):
    from helpers import FLOAT_TARGET

    c = run_sil(sil["f"], sil["build"] / "f32.csv", 20, "--noise", sil["noise"])
    e = sil_errors(c, python_reference())
    print(f"\nSIL float vs Python (case2-realistic): {e}")
    assert e["angles"] <= FLOAT_TARGET["angles"] and e["u"] <= FLOAT_TARGET["u"], e


def test_short_noise_file_is_an_error(sil, tmp_path):
    es = embedded_set()
    short = write_sil_noise(tmp_path / "short.csv", es.scenario, 10)
    r = subprocess.run([str(sil["d"]), str(tmp_path / "o.csv"), "0.02", "--noise", str(short)], capture_output=True)
    assert r.returncode != 0 and b"ends before sample 10" in r.stderr


# ------------------------------------------------------------------ (a) bad samples
@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e30"])
def test_bad_sample_is_rejected_on_its_sample_only(sil, clean, value):
    c = run_sil(sil["d"], sil["build"] / f"bad_{value}.csv", 20, "--noise", sil["noise"], "--bad-sample", 5, value)
    k = 5000
    status = c[:, COL["status"]].astype(int)
    assert status[k] == (1 << 4) - 1  # every y entry rejected: SFJM_BAD_Y(0..3)
    assert np.count_nonzero(status) == 1
    assert np.all(np.isfinite(c[:, COL["u"]]))
    assert c[k, COL["u"]] == c[k - 1, COL["u"]]  # the last good command is held
    z = slice(COL["z_theta_m_hat"], COL["z_phi"] + 1)
    np.testing.assert_array_equal(c[k + 1, z], c[k, z])  # the state is kept over the rejected sample
    np.testing.assert_array_equal(c[:k], clean[:k])  # identical before
    ratio = _rms_theta_l(c) / _rms_theta_l(clean)
    print(f"\n--bad-sample 5 {value}: theta_l RMS error over [6, 20] s / clean = {ratio:.6f}")
    assert abs(ratio - 1) <= 0.10


def test_bad_sample_option_is_validated(sil, tmp_path):
    for args in (["--bad-sample", "5"], ["--bad-sample", "5", "abc"], ["--bad-sample", "x", "1"], ["--noise"]):
        r = subprocess.run([str(sil["d"]), str(tmp_path / "o.csv"), "0.01", *args], capture_output=True)
        assert r.returncode == 2 and b"usage" in r.stderr, args


# ------------------------------------------------------------------ (d) the integer counter
def test_integer_counter_time_column_and_switch_sample(sil, tmp_path):
    c = run_sil(sil["d"], tmp_path / "t.csv", 10.001)
    assert c.shape[0] == 10001 and c[10000, 0] == 10.0  # exactly, after 10 000 steps
    np.testing.assert_array_equal(c[:, 0], np.arange(10001) * 1e-3)
    acc = 0.0
    for _ in range(10000):
        acc += 1e-3
    assert acc != 10.0  # what `t += dt` would have given (9.999999999998...)
    # the switch of d_m and u_s at t = 10 s lands on sample 10 000 (as Python): the C of sfjm_sil_sample
    lib = tmp_path / "sample.so"
    run([require("gcc"), *STRICT_FLAGS, *FORCED_FLAGS, "-O2", "-fPIC", "-shared", str(GEN / "sfjm_sil_sample.c"),
         "-o", str(lib), "-lm"])  # fmt: skip
    f = cs.external("sfjm_sil_sample", str(lib))
    es = embedded_set()
    w = {k: np.array(f(k, np.zeros(4))[1]).ravel() for k in (9999, 10000)}
    d_m, u_s = 1, 3
    assert w[10000][d_m] == 2.0 and w[10000][u_s] == 1.0  # the t >= 10 pieces
    assert w[9999][d_m] == pytest.approx(np.exp(0.9999)) and w[9999][u_s] == pytest.approx(2 * np.cos(29.997))
    np.testing.assert_array_equal(w[10000], es.scenario.exo_values(np.array([10.0]))[0])
    assert es.scenario.exo_values(np.array([acc]))[0][d_m] != 2.0  # accumulated time would miss the switch


# ------------------------------------------------------------------ (b) saturation: C and FMU vs Python
@pytest.fixture(scope="module")
def saturating(tmp_path_factory):
    """A registry whose limit (3 V) the Case 2 command exceeds for part of the run, emitted into a tmp folder."""
    es = embedded_set(u_max=3.0)
    out = tmp_path_factory.mktemp("sat")
    generate(out / "c", es=es)
    ref = sampled_closed_loop(es.scenario, es.params, es.scheme, es.dt)
    return {"es": es, "out": out, "ref": ref}


def test_saturating_sil_equals_python(saturating):
    es, out, ref = saturating["es"], saturating["out"], saturating["ref"]
    at_limit = np.mean(np.abs(ref.u) == 3.0)
    assert np.count_nonzero(np.abs(ref.u) == 3.0) >= 10 and at_limit < 0.9, at_limit  # at the limit for part of it
    assert "#define SFJM_U_MAX 3.0" in (out / "c" / "sfjm_config.h").read_text()
    build = out / "b"
    run(["make", "-s", "-C", str(out / "c"), f"BUILD={build}", str(build / "sfjm_sil")])
    noise = write_sil_noise(out / "noise.csv", es.scenario, len(ref.t))
    c = run_sil(build / "sfjm_sil", out / "sil.csv", es.scenario.t_end, "--noise", noise)
    py = np.column_stack([ref.t, ref.x, ref.u, ref.z, ref.x_ref, np.zeros(len(ref.t))])
    e = sil_errors(c, py)
    print(f"\nsaturating (u_max = 3 V, {at_limit:.1%} of samples at the limit): SIL vs Python {e}")
    assert max(e.values()) <= 1e-12, e
    assert np.max(np.abs(c[:, COL["u"]])) == 3.0


def test_saturating_controller_fmu_equals_python(saturating):
    """The controller FMU of the saturating registry, fed the Python run's y_k and r_k: its u equals Python's."""
    pytest.importorskip("fmpy")
    from helpers import load_cs

    from sfjm_codegen.fmu.build import build_fmus
    from sfjm_sym.core.layout import R, Y

    es, out, ref = saturating["es"], saturating["out"], saturating["ref"]
    build_fmus(out / "fmu", es, platforms=())
    fmu, vr = load_cs(out / "fmu" / "sfjm_controller.fmu")
    rf = es.functions["sfjm_sil_ref"]
    y_vr, r_vr = [vr[n] for n in Y.fmu_names], [vr[n] for n in R.fmu_names]
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal(y_vr, list(ref.y[0]))
    fmu.setReal(r_vr, list(np.array(rf(0.0)).ravel()))
    fmu.exitInitializationMode()
    assert fmu.getReal([vr["u_max"]]) == [3.0]
    n = 6000
    U = np.zeros(n)
    for k in range(n):
        t = k * es.dt
        fmu.setReal(y_vr, list(ref.y[k]))
        fmu.setReal(r_vr, list(np.array(rf(t)).ravel()))
        U[k] = fmu.getReal([vr["u"]])[0]
        fmu.doStep(t, es.dt)
    fmu.terminate()
    fmu.freeInstance()
    du = float(np.max(np.abs(U - ref.u[:n])))
    print(f"\nsaturating controller FMU vs Python: max|du| = {du:.3e}, at the limit {np.mean(np.abs(U) == 3):.1%}")
    assert du <= 1e-12 and np.any(np.abs(U) == 3.0)


# ------------------------------------------------------------------ (e) the guard, double and float
_GUARD_C = r"""
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sfjm.h"
#ifdef F32
typedef float T;
#define C sfjm_controller_f32
#define INIT sfjm_controller_init_f32
#define STEP sfjm_controller_step_f32
#else
typedef double T;
#define C sfjm_controller
#define INIT sfjm_controller_init
#define STEP sfjm_controller_step
#endif
static T y[SFJM_NY] = {0.01f, -0.02f, 0.3f, -0.4f}, r[SFJM_NR];
int main(void) {
  static C c;
  C before;
  T u = 0, bad[3];
  int i, j, k, rc;
  bad[0] = (T)NAN; bad[1] = (T)INFINITY; bad[2] = (T)1e30;
  for (i = 0; i < SFJM_NR; ++i) r[i] = (T)(0.1 * (i + 1));
  INIT(&c, y, r);
  rc = STEP(&c, 0, y, r, &u);
  printf("init_u_last %d first %d %.9g %d\n", 0, rc, (double)u, u == c.u_last);
  for (j = 0; j < 3; ++j) {
    for (k = 0; k < SFJM_NY + SFJM_NR; ++k) {
      T *v = k < SFJM_NY ? &y[k] : &r[k - SFJM_NY], keep = *v, u2 = -7;
      memcpy(&before, &c, sizeof c);
      *v = bad[j];
      rc = STEP(&c, (T)0.001, y, r, &u2);
      printf("bad %d %d %d %d %d\n", j, k, rc, u2 == u, memcmp(before.z, c.z, sizeof c.z) == 0);
      *v = keep;
    }
  }
  /* an implausible but finite value just past the limit, and one just inside */
  y[SFJM_Y_W_M] = (T)(SFJM_Y_SPEED_MAX * 1.01);
  printf("over %d\n", STEP(&c, (T)0.001, y, r, &u));
  y[SFJM_Y_W_M] = (T)(SFJM_Y_SPEED_MAX * 0.99);
  printf("inside %d\n", STEP(&c, (T)0.001, y, r, &u));
  return 0;
}
"""


@pytest.mark.parametrize("variant", ["double", "float"])
def test_input_guard_keeps_state_and_holds_the_command(variant, tmp_path):
    cc = require("gcc")
    (tmp_path / "g.c").write_text(_GUARD_C)
    srcs = (
        ["sfjm_ctrl_step.c", "sfjm_ctrl_init.c", "sfjm_ctrl.c"]
        if variant == "double"
        else ["sfjm_ctrl_delta_f32.c", "sfjm_ctrl_init_f32.c", "sfjm_ctrl_f32.c"]
    )
    flags = [*STRICT_FLAGS, *FORCED_FLAGS, *(["-DF32", *FLOAT_FLAGS] if variant == "float" else [])]
    exe = tmp_path / "g"
    run(
        [cc, *flags, "-O2", "-I", str(GEN), str(tmp_path / "g.c"), *(str(GEN / s) for s in srcs), "-lm", "-o", str(exe)]
    )
    lines = run([str(exe)]).stdout.splitlines()
    first = lines[0].split()
    assert first[3] == "0" and first[5] == "1"  # a good sample: status 0, u_last = u
    rows = [list(map(int, ln.split()[1:])) for ln in lines if ln.startswith("bad ")]
    assert len(rows) == 3 * 12
    for j, k, rc, held, kept in rows:
        assert rc == 1 << k, (j, k, rc)  # SFJM_BAD_Y(k) for k < 4, SFJM_BAD_R(k - 4) after
        assert held == 1 and kept == 1, (j, k)
    assert lines[-2] == f"over {1 << 2}" and lines[-1] == "inside 0"


def test_plausibility_ranges_cover_the_realistic_run():
    """The ranges are 5x or more beyond what the Case 2 rig measures and references (faults included)."""
    es = embedded_set()
    r = sampled_closed_loop(es.scenario, es.params, es.scheme, es.dt)
    assert np.max(np.abs(r.y[:, :2])) * 5 <= PLAUSIBLE["rad"]
    assert np.max(np.abs(r.y[:, 2:])) * 5 <= PLAUSIBLE["rad/s"]
    refs = np.array([np.array(es.functions["sfjm_sil_ref"](t)).ravel() for t in r.t[::50]])
    assert (
        np.max(np.abs(refs[:, :2])) * 5 <= PLAUSIBLE["rad"] and np.max(np.abs(refs[:, 6:])) * 5 <= PLAUSIBLE["rad/s2"]
    )
    h = (GEN / "sfjm_config.h").read_text()
    assert "#define SFJM_Y_ANGLE_MAX 50.0" in h and "#define SFJM_R_ACCEL_MAX 100000.0" in h


# ------------------------------------------------------------------ the controller FMU's guard
def test_controller_fmu_warns_and_holds_on_a_bad_input(tmp_path):
    pytest.importorskip("fmpy")
    import ctypes

    from fmpy.fmi2 import fmi2Real, fmi2ValueReference
    from helpers import Log, load_cs

    from sfjm_codegen.fmu.build import build_fmus
    from sfjm_sym.core.layout import R, Y, Z

    es = embedded_set()
    out = tmp_path / "fmu"
    build_fmus(out, es, platforms=())
    log = Log()
    fmu, vr = load_cs(out / "sfjm_controller.fmu", log)
    y_vr, r_vr, z_vr = [vr[n] for n in Y.fmu_names], [vr[n] for n in R.fmu_names], [vr[n] for n in Z.fmu_names]
    r0 = list(np.array(es.functions["sfjm_sil_ref"](0.0)).ravel())
    y0 = [0.0, 0.01, 0.01, 0.01]
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal(y_vr, y0)
    fmu.setReal(r_vr, r0)
    fmu.exitInitializationMode()
    u0 = fmu.getReal([vr["u"]])[0]
    fmu.doStep(0.0, es.dt)
    z1 = fmu.getReal(z_vr)
    u1 = fmu.getReal([vr["u"]])[0]

    def set_raw(refs, values):
        n = len(refs)
        return fmu.fmi2SetReal(fmu.component, (fmi2ValueReference * n)(*refs), n, (fmi2Real * n)(*values))

    assert set_raw([vr["y_theta_l"]], [float("nan")]) == 1  # fmi2Warning, stored
    assert any("y_theta_l" in m and s == 1 for s, _, m in log.records)
    assert fmu.getReal([vr["u"]])[0] == u1 and fmu.getReal([vr["input_status"]])[0] == 2.0
    st = fmu.fmi2DoStep(fmu.component, ctypes.c_double(es.dt), ctypes.c_double(es.dt), 1)
    assert st == 1 and fmu.getReal(z_vr) == z1 and fmu.getReal([vr["u"]])[0] == u1
    assert any("rejected" in m and "y_theta_l" in m for _, _, m in log.records)
    assert set_raw([vr["theta_m_ref_dot"]], [1e30]) == 1 and fmu.getReal([vr["input_status"]])[0] == 2.0 + 2**8
    fmu.setReal([vr["y_theta_l"], vr["theta_m_ref_dot"]], [0.01, r0[4]])  # good again: resumes
    assert fmu.getReal([vr["input_status"]])[0] == 0.0
    fmu.doStep(2 * es.dt, es.dt)
    assert fmu.getReal(z_vr) != z1 and np.isfinite(u0)
    assert log.errors() == []
    fmu.terminate()
    fmu.freeInstance()


@pytest.fixture(scope="module")
def built_fmus(tmp_path_factory):
    """The registry's FMUs, built once for this module."""
    pytest.importorskip("fmpy")
    from sfjm_codegen.fmu.build import build_fmus

    out = tmp_path_factory.mktemp("fmu")
    build_fmus(out, embedded_set(), platforms=())
    return out


def test_controller_fmu_u_max_is_checked(built_fmus):
    """u_max is a tunable parameter of the controller FMU; a non-positive one is refused with its value."""
    from fmpy.fmi1 import FMICallException
    from helpers import Log, load_cs

    log = Log()
    fmu, vr = load_cs(built_fmus / "sfjm_controller.fmu", log)
    fmu.setReal([vr["u_max"]], [-1.0])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert "controller gain u_max = -1 must be > 0" in log.errors()[-1]
    fmu.freeInstance()


def test_cs_fmu_start_time_must_be_a_sample_instant(built_fmus):
    from fmpy.fmi1 import FMICallException
    from helpers import Log, load_cs

    log = Log()
    fmu, _ = load_cs(built_fmus / "sfjm_plant.fmu", log)
    with pytest.raises(FMICallException):
        fmu.setupExperiment(startTime=0.0005)
    assert "not a multiple of the fixed step" in log.errors()[-1]
    fmu.freeInstance()


def test_noise_file_round_trip_is_exact(tmp_path):
    es = embedded_set()
    p = write_sil_noise(tmp_path / "n.csv", es.scenario, 100)
    np.testing.assert_array_equal(np.loadtxt(p, delimiter=","), es.scenario.measurement.noise_samples(100))
    assert len(Path(p).read_text().splitlines()) == 100
