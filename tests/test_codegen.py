"""The generated embedded C (generated/c): regeneration, strict compilation, symbols, memory, stack,
the CasADi codegen-test loop (compile, load back, compare) and software in the loop on x86-64.

The helpers (tools, builds, the Python reference) are in tests/helpers.py, the x86 SIL fixture in conftest.py.
A missing tool fails in CI (``CI=true``) and skips with its reason locally; scripts/install-toolchains.sh
installs them all."""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
from pathlib import Path

import casadi as cs
import numpy as np
import pytest
from helpers import (
    FLOAT_TARGET,
    GEN,
    make,
    noise_file,
    python_reference,
    read_csv,
    require,
    run,
    run_sil,
    sil_errors,
    stack_usage,
    worst_step_stack,
)

from sfjm_codegen.build import check_c, registry_for, write_c
from sfjm_codegen.c_emit import CONTROLLER_FUNCTIONS, LOW_PRECISION_CONTROLLER_FUNCTIONS, SIL_FUNCTIONS
from sfjm_codegen.options import FLOAT_FLAGS, FORCED_FLAGS, STRICT_FLAGS, CodegenError, CodegenOptions
from sfjm_sym.embedded.registry import embedded_set

# ---------------------------------------------------------------------------------------------
# options, regeneration, --check
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw",
    [
        dict(variants=("float",)),
        dict(variants=("double", "half")),
        dict(variants=[]),
        dict(cse=1),
        dict(casadi_int="short"),
        dict(indent=-1),
        dict(indent=True),
    ],
)
def test_options_are_validated(kw):
    with pytest.raises(CodegenError):
        CodegenOptions(**kw)


def test_committed_sources_are_current():
    assert check_c(GEN)[1] == []


def test_check_lists_differing_files(tmp_path):
    write_c(tmp_path)
    first = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    assert check_c(tmp_path)[1] == []
    (tmp_path / "sfjm_ctrl_step.c").write_text("/* edited */\n")
    (tmp_path / "sfjm_config.h").unlink()
    problems = check_c(tmp_path)[1]
    assert "sfjm_ctrl_step.c: differs" in problems and "sfjm_config.h: missing" in problems
    write_c(tmp_path)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == first  # byte for byte


def test_manifest_records_provenance_and_hashes():
    es = embedded_set()
    m = json.loads((GEN / "MANIFEST.json").read_text())
    assert m["gains_hash"] == es.gains_hash() and m["parameter_preset"] == es.params.name
    assert m["versions"]["casadi"] == cs.__version__ and m["versions"]["numpy"] == np.__version__
    assert set(m["versions"]) == {"casadi", "numpy", "sfjm-sym"}
    files = sorted(p.name for p in GEN.iterdir() if p.name != "MANIFEST.json")
    assert sorted(m["files"]) == files
    for name, digest in m["files"].items():
        assert hashlib.sha256((GEN / name).read_bytes()).hexdigest() == digest, name


def test_config_header_macros():
    es = embedded_set()
    h = (GEN / "sfjm_config.h").read_text()
    for macro, value in [
        ("SFJM_NX", "4"),
        ("SFJM_NY", "4"),
        ("SFJM_NZ", str(es.nz)),
        ("SFJM_NR", str(es.nr)),
        ("SFJM_TS", repr(es.dt)),
        ("SFJM_X_THETA_L", "1"),
        ("SFJM_R_W_L_REF_DOT", "7"),
    ]:
        assert f"#define {macro} {value}" in h, macro


# ---------------------------------------------------------------------------------------------
# strict compilation, symbols, memory, stack
# ---------------------------------------------------------------------------------------------


#: the configuration macro that compiles CasADi's query functions into the controller files (casadi.external)
EXTERNAL = ("-DSFJM_CASADI_EXTERNAL",)
#: the documented API of the controller objects: all they export (nm)
API = {f"sfjm_controller_{op}{suf}" for op in ("init", "step", "output", "update") for suf in ("", "_f32")} | {
    "sfjm_ctrl_step",
    "sfjm_ctrl_init",
    "sfjm_ctrl_delta_f32",
    "sfjm_ctrl_init_f32",
}
#: extra warnings the controller files must pass (own prototypes seen, no implicit float/int/bool conversions)
CONTROLLER_WARNINGS = ("-Wmissing-prototypes", "-Wconversion")
CONTROLLER_FILES = (
    "sfjm_ctrl_step.c",
    "sfjm_ctrl_init.c",
    "sfjm_ctrl.c",
    "sfjm_ctrl_delta_f32.c",
    "sfjm_ctrl_init_f32.c",
    "sfjm_ctrl_f32.c",
)


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_controller_files_pass_missing_prototypes_and_conversion(cc, tmp_path):
    cc = require(cc)
    for name in CONTROLLER_FILES:
        src = GEN / name
        for ext in ((), EXTERNAL):
            run([cc, *_flags_for(src), *CONTROLLER_WARNINGS, *ext, "-O2", "-c", str(src), "-o", str(tmp_path / "x.o")])


def test_controller_objects_export_only_the_api(tmp_path):
    """ld -r of the six controller objects: only the documented API is global (was 74 symbols for 4 API
    functions: CasADi's metadata and _fabs helpers); CasADi's query functions only with SFJM_CASADI_EXTERNAL."""
    nm, ld = require("nm"), require("ld")
    objs = []
    for name in CONTROLLER_FILES:
        o = tmp_path / name.replace(".c", ".o")
        run([require("gcc"), *_flags_for(GEN / name), "-O2", "-c", str(GEN / name), "-o", str(o)])
        objs.append(str(o))
    run([ld, "-r", "-o", str(tmp_path / "ctrl.o"), *objs])
    out = run([nm, "-g", "--defined-only", "-P", str(tmp_path / "ctrl.o")]).stdout.split("\n")
    exported = {line.split()[0] for line in out if line.strip()}
    print(f"\ncontroller objects export {len(exported)} symbols")
    assert exported == API, exported ^ API


def test_casadi_int_is_refused_at_compile_time(tmp_path):
    r = subprocess.run(
        [
            require("gcc"),
            *STRICT_FLAGS,
            "-Dcasadi_int=int",
            "-c",
            str(GEN / "sfjm_ctrl_f32.c"),
            "-o",
            str(tmp_path / "x.o"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode != 0 and "#error" in r.stderr and "casadi_int is not a configuration macro" in r.stderr


def _c_files():
    """Every host C file (pil_sys.c is bare-metal Cortex-M code: built with the same flags by ``make pil``)."""
    return sorted(p for p in GEN.glob("*.c") if not p.name.startswith("pil_"))


def _flags_for(path: Path) -> list[str]:
    extra = list(FLOAT_FLAGS) if ("_f32" in path.name or path.name == "main_sil.c") else []
    return [*STRICT_FLAGS, *FORCED_FLAGS, *extra]


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_strict_compile_every_file(cc, tmp_path):
    cc = require(cc)
    for src in _c_files():
        for extra in ([], ["-DSFJM_SIL_F32"]) if src.name == "main_sil.c" else ([],):
            run([cc, *_flags_for(src), "-O2", *extra, "-c", str(src), "-o", str(tmp_path / (src.stem + ".o"))])
    # the umbrella header is self-contained
    (tmp_path / "inc.c").write_text('#include "sfjm.h"\nint sfjm_dummy(void) { return SFJM_NZ; }\n')
    run([cc, *STRICT_FLAGS, "-I", str(GEN), "-c", str(tmp_path / "inc.c"), "-o", str(tmp_path / "inc.o")])


def test_forced_flag_is_exactly_unused_parameter(tmp_path):
    """Without FORCED_FLAGS CasADi's files warn, and only with -Wunused-parameter."""
    cc = require("gcc")
    warned = set()
    for src in _c_files():
        r = subprocess.run(
            [cc, *STRICT_FLAGS[:-1], "-c", str(src), "-o", str(tmp_path / "x.o")], capture_output=True, text=True
        )
        warned |= set(re.findall(r"\[(-W[\w-]+)\]", r.stderr))
    assert warned == {"-Wunused-parameter"}
    assert FORCED_FLAGS == ("-Wno-unused-parameter",)


def _lib_objects(build: Path, cc: str = "gcc", opt: str = "-O2") -> list[Path]:
    make(build, str(build / "libsfjm.a"), CC=cc, OPT=f"{opt} -fstack-usage")
    return sorted(build.glob("*.o"))


MATH = {"sin", "cos", "sincos", "tan", "tanh", "exp", "log", "sqrt", "fabs", "fmin", "fmax", "pow", "atan2"}


def test_nm_only_prefixed_exports_no_heap(tmp_path):
    nm = require("nm")
    objs = _lib_objects(tmp_path) + [tmp_path / f"{n}.o" for n in SIL_FUNCTIONS]
    make(tmp_path, *(str(o) for o in objs[-len(SIL_FUNCTIONS) :]))
    for o in objs:
        out = run([nm, "-P", str(o)]).stdout.split("\n")
        rows = [line.split() for line in out if line.strip()]
        defined = [r[0] for r in rows if r[1] in "TDRBCSV"]
        undefined = {r[0] for r in rows if r[1] == "U"}
        assert defined and all(s.startswith("sfjm_") for s in defined), (o.name, defined)
        assert not undefined & {"malloc", "calloc", "realloc", "free"}, o.name
        allowed = (
            MATH
            | {m + "f" for m in MATH}
            | {"sfjm_ctrl_step", "sfjm_ctrl_init", "sfjm_ctrl_delta_f32", "sfjm_ctrl_init_f32"}
        )
        assert undefined <= allowed, (o.name, undefined - allowed)
        if "_f32" in o.name:
            assert not undefined & MATH, f"{o.name} calls double math {undefined & MATH}"


def test_size_no_writable_data(tmp_path):
    size = require("size")
    for o in _lib_objects(tmp_path):
        sections = dict(re.findall(r"^(\.\S+)\s+(\d+)", run([size, "-A", str(o)]).stdout, re.M))
        writable = {k: int(v) for k, v in sections.items() if k.startswith((".data", ".bss")) and int(v)}
        assert writable == {}, (o.name, writable)


def test_stack_of_the_step(tmp_path):
    _lib_objects(tmp_path)
    su = stack_usage(tmp_path)
    d, f = worst_step_stack(su), worst_step_stack(su, "_f32")
    print(
        f"\nworst stack of one sample (x86-64 gcc -O2): double {d} B, float {f} B; per function: "
        f"{ {k: v for k, v in su.items() if k.startswith(('sfjm_controller_step', 'sfjm_ctrl_')) and v > 8} }"
    )
    assert 0 < d <= 1024 and 0 < f <= 1024


# ---------------------------------------------------------------------------------------------
# the CasADi codegen-test loop: compile, load back, compare with the symbolic Function
# ---------------------------------------------------------------------------------------------


def _random_inputs(f: cs.Function, rng) -> list[np.ndarray]:
    out = []
    for i in range(f.n_in()):
        n = f.numel_in(i)
        out.append(rng.uniform(0, 20, n) if f.name_in(i) == "t" else rng.normal(0, 1, n))
    return out


def _shared(src: Path, build: Path, flags: list[str]) -> Path:
    lib = build / (src.stem + ".so")
    run([require("gcc"), *flags, "-O2", "-fPIC", "-shared", str(src), "-o", str(lib), "-lm"])
    return lib


@pytest.mark.parametrize("name", CONTROLLER_FUNCTIONS + SIL_FUNCTIONS)
def test_external_matches_symbolic(name, tmp_path):
    f = embedded_set().functions[name]
    ext = cs.external(name, str(_shared(GEN / f"{name}.c", tmp_path, [*STRICT_FLAGS, *FORCED_FLAGS, *EXTERNAL])))
    rng = np.random.default_rng(20240605)
    for _ in range(25):
        args = _random_inputs(f, rng)
        for a, b in zip(f.call(args), ext.call(args)):
            a, b = np.asarray(a).ravel(), np.asarray(b).ravel()
            np.testing.assert_allclose(b, a, rtol=1e-13, atol=1e-13)


def _ctypes_call(lib, name: str, f: cs.Function, args: list[np.ndarray], ctype):
    import ctypes

    P = ctypes.POINTER(ctype)
    ins = [np.ascontiguousarray(a, dtype=np.float32 if ctype is ctypes.c_float else np.float64) for a in args]
    outs = [np.zeros(f.numel_out(i), dtype=ins[0].dtype) for i in range(f.n_out())]
    arg = (P * len(ins))(*[a.ctypes.data_as(P) for a in ins])
    res = (P * len(outs))(*[o.ctypes.data_as(P) for o in outs])
    fn = getattr(lib, name)
    fn.restype = ctypes.c_int
    assert fn(arg, res, None, None, 0) == 0
    return outs


@pytest.mark.parametrize("name", LOW_PRECISION_CONTROLLER_FUNCTIONS)
def test_float_functions_match_symbolic(name, tmp_path):
    import ctypes

    f = embedded_set().functions[name]
    lib = ctypes.CDLL(str(_shared(GEN / f"{name}_f32.c", tmp_path, [*STRICT_FLAGS, *FORCED_FLAGS, *FLOAT_FLAGS])))
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(25):
        args = _random_inputs(f, rng)
        args32 = [a.astype(np.float32) for a in args]
        ref = [np.asarray(o).ravel() for o in f.call([a.astype(np.float64) for a in args32])]
        got = _ctypes_call(lib, f"{name}_f32", f, args32, ctypes.c_float)
        for a, b in zip(ref, got):
            scale = 1.0 + np.abs(a)
            worst = max(worst, float(np.max(np.abs(b - a) / scale)))
    print(f"\n{name}_f32: worst |f32 - f64| / (1 + |f64|) = {worst:.2e}")
    assert worst < 1e-5  # a few hundred float32 epsilons (measured 3.2e-7)


# ---------------------------------------------------------------------------------------------
# software in the loop (x86-64)
# ---------------------------------------------------------------------------------------------


def test_sil_double_equals_python_closed_loop(sil_x86):
    ref = python_reference()
    assert ref[-1, 0] > 19.99  # 20 s
    e = sil_errors(sil_x86["double"], ref)
    print(f"\nSIL double vs Python: {e}")
    assert max(e.values()) <= 1e-12, e


def test_sil_float_within_issue_target(sil_x86):
    e = sil_errors(sil_x86["float"], python_reference())
    print(f"\nSIL float vs Python (double): {e}")
    assert e["angles"] <= FLOAT_TARGET["angles"] and e["u"] <= FLOAT_TARGET["u"], e


def test_sil_clang_equals_gcc(tmp_path, sil_x86):
    make(tmp_path, "sil", CC=require("clang"), SIL_ARGS=f"--noise {noise_file(tmp_path)}")
    e = sil_errors(read_csv(tmp_path / "sil.csv"), sil_x86["double"])
    assert max(e.values()) <= 1e-12, e


def _sil_binary(build: Path, *defines: str) -> Path:
    """main_sil.c + the library and SIL sources, built with the strict flags and configuration macros ``defines``."""
    exe = build / ("sfjm_sil" + "".join(d.lower().replace("-dsfjm_sil", "") for d in defines))
    srcs = [str(GEN / "main_sil.c"), *(str(p) for p in sorted(GEN.glob("sfjm_*.c")))]
    run([require("gcc"), *STRICT_FLAGS, *FORCED_FLAGS, "-O2", *defines, *srcs, "-o", str(exe), "-lm"])
    return exe


@pytest.mark.parametrize("variant", ["double", "float"])
def test_output_then_update_equals_step_bit_for_bit(variant, tmp_path, sil_x86):
    """sfjm_controller_output + sfjm_controller_update (the interrupt split, -DSFJM_SIL_SPLIT) reproduce
    sfjm_controller_step bit for bit over the closed-loop run, also through a rejected sample (input guard)."""
    f32 = ["-DSFJM_SIL_F32"] if variant == "float" else []
    split, plain = _sil_binary(tmp_path, *f32, "-DSFJM_SIL_SPLIT"), _sil_binary(tmp_path, *f32)
    noise = noise_file(tmp_path)
    got = run_sil(split, tmp_path / "split.csv", "--noise", noise)
    assert np.array_equal(got, sil_x86[variant])  # %.17g: equal text <=> equal binary values
    bad = ("--noise", noise, "--bad-sample", "3.5", "nan")
    a, b = run_sil(split, tmp_path / "split_bad.csv", *bad), run_sil(plain, tmp_path / "plain_bad.csv", *bad)
    assert (a[:, -1] != 0).sum() == 1 and np.array_equal(a, b)


def test_float_files_are_single_precision_text():
    """No double literal, no double math call, no `double` in the _f32 files (beyond -Wdouble-promotion)."""
    from sfjm_codegen.c_emit import _LIT_RE, _MATH

    for src in GEN.glob("*_f32.[ch]"):
        code = "\n".join(
            line
            for line in src.read_text().splitlines()
            if not line.lstrip().startswith(("/*", "*", "#")) and '"' not in line
        )
        assert not re.search(r"\bdouble\b", code), src.name
        assert not re.search(r"\b(" + "|".join(_MATH) + r")\(", code), src.name
        assert all(m.group(0).endswith("f") or code[m.end() : m.end() + 1] == "f" for m in _LIT_RE.finditer(code)), (
            src.name
        )


@pytest.mark.parametrize("doc", ["README.md", "docs/embedded.md"])
def test_documented_integration_snippet_compiles_and_matches_python(doc, tmp_path):
    """The integration example of the docs, with stub I/O, is strict C99 and gives the registry's u
    (init from the first y and r, then two 1-ms samples)."""
    cc = require("gcc")
    text = (Path(__file__).resolve().parents[1] / doc).read_text()
    snippet = re.search(r"```c\n(#include \"sfjm.h\".*?)```", text, re.S).group(1)
    y0 = [0.01, -0.02, 0.3, -0.4]
    harness = (
        '#include <stdio.h>\n#include "sfjm.h"\n'
        "static void read_sensors(double *y);\nstatic void reference_sample(double t, double *r);\n"
        "static void write_motor_voltage(double u);\n"
        + snippet
        + "static void read_sensors(double *y) { static const double v[SFJM_NY] = {"
        + ", ".join(map(repr, y0))
        + "}; int i; for (i = 0; i < SFJM_NY; ++i) y[i] = v[i]; }\n"
        "static void reference_sample(double t, double *r) { int i; for (i = 0; i < SFJM_NR; ++i) r[i] = 0.1 * (i + 1) * (1 + t); }\n"
        'static void write_motor_voltage(double v) { printf("%.17g\\n", v); }\n'
        "int main(void) { control_start(); control_isr(); control_isr(); return 0; }\n"
    )
    (tmp_path / "snippet.c").write_text(harness)
    srcs = [str(GEN / f"{n}.c") for n in ("sfjm_ctrl_step", "sfjm_ctrl_init", "sfjm_ctrl")]
    run(
        [
            cc,
            *STRICT_FLAGS,
            *FORCED_FLAGS,
            "-I",
            str(GEN),
            str(tmp_path / "snippet.c"),
            *srcs,
            "-lm",
            "-o",
            str(tmp_path / "snippet"),
        ]
    )
    u_c = [float(v) for v in run([str(tmp_path / "snippet")]).stdout.split()]
    F = embedded_set().functions
    r = lambda t: np.array([0.1 * (i + 1) * (1 + t) for i in range(8)])  # noqa: E731
    z = F["sfjm_ctrl_init"](y0, r(0.0))
    u_py = []
    for k in range(2):
        u, z = F["sfjm_ctrl_step"](k * 1e-3, z, y0, r(k * 1e-3))
        u_py.append(float(u))
    np.testing.assert_allclose(u_c, u_py, rtol=1e-12, atol=1e-12)


def test_codegen_for_another_plant_and_tuning(tmp_path):
    """`sfjm codegen --params printed --tuning T --out DIR`: the C of that design (compiled, equal to the
    symbolic step of the same scheme), labelled in the config header; `--check` against the same options
    passes and the default registry's check fails; without --out it is refused (generated/ is the default)."""
    from sfjm_codegen.options import CodegenError
    from sfjm_sym.control.tuning import load_tuning, tuning_for
    from sfjm_sym.embedded.sampled import controller_step_function, plant_step_function
    from sfjm_sym.model.params import preset
    from sfjm_sym.simulation.schemes import make_scheme

    t = tmp_path / "t.toml"
    t.write_text("[controller]\nk_a = 3.0\n")
    out = tmp_path / "c"
    write_c(out, registry_for("printed", t))
    assert '#define SFJM_PARAM_PRESET "printed"' in (out / "sfjm_config.h").read_text()
    assert (out / "sfjm_ctrl_step.c").read_bytes() != (GEN / "sfjm_ctrl_step.c").read_bytes()
    from sfjm_sym.embedded.registry import SIL_SCENARIO
    from sfjm_sym.scenarios.scenario import load_scenario

    p = preset("printed")
    sc = load_scenario(SIL_SCENARIO)  # the registry's scheme: the scenario's limit, an observer for its noise
    scheme = make_scheme(
        "implementable",
        p,
        tuning=load_tuning(t, tuning_for(p)),
        u_max=sc.actuator.u_max,
        noise=sc.measurement.sigma,
    )
    f = controller_step_function(scheme)
    ext = cs.external(
        "sfjm_ctrl_step", str(_shared(out / "sfjm_ctrl_step.c", tmp_path, [*STRICT_FLAGS, *FORCED_FLAGS, *EXTERNAL]))
    )
    rng = np.random.default_rng(7)
    for _ in range(10):
        args = _random_inputs(f, rng)
        for a, b in zip(f.call(args), ext.call(args)):
            np.testing.assert_allclose(np.asarray(b).ravel(), np.asarray(a).ravel(), rtol=1e-13, atol=1e-13)
    plant = plant_step_function(p, 1e-3)  # the plant C is the printed plant's too
    ext_p = cs.external(
        "sfjm_plant_step", str(_shared(out / "sfjm_plant_step.c", tmp_path, [*STRICT_FLAGS, *FORCED_FLAGS]))
    )
    for _ in range(10):
        args = _random_inputs(plant, rng)
        for a, b in zip(plant.call(args), ext_p.call(args)):
            np.testing.assert_allclose(np.asarray(b).ravel(), np.asarray(a).ravel(), rtol=1e-13, atol=1e-13)
    assert check_c(out, registry_for("printed", t))[1] == []
    assert check_c(out)[1] != []
    with pytest.raises(CodegenError, match="--params/--tuning need --out"):
        write_c(None, registry_for("printed"))


def test_parameter_file_name_is_sanitized_in_c(tmp_path):
    """A parameter file's name (here with a quote and a comment terminator) cannot break the C it labels."""
    from sfjm_codegen.c_emit import plan, render_config
    from sfjm_sym.embedded.registry import embedded_set
    from sfjm_sym.model.params import preset

    es = embedded_set(preset("classic").replace(name='my "arm" */ v2'))
    text = render_config(plan(es))
    assert '#define SFJM_PARAM_PRESET "my__arm_____v2"' in text and "*/ v2" not in text


def test_codegen_cli_with_a_parameter_file(tmp_path):
    """`sfjm codegen --params soft.toml --out DIR` through the CLI: a file based on printed gets printed's tuning
    (recorded in MANIFEST.json), is labelled by its stem, and the same file spelled another way is up to date."""
    import json
    import subprocess
    import sys

    from sfjm_sym.control.tuning import TUNINGS

    f = tmp_path / "soft.toml"
    f.write_text('base = "printed"\na41 = 2.5\n')
    out = tmp_path / "c"
    cmd = [sys.executable, "-m", "sfjm_sym", "codegen", "--params", str(f), "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    man = json.loads((out / "MANIFEST.json").read_text())
    assert man["parameter_preset"] == "soft" and man["parameter_vector"][3] == 2.5
    assert man["tuning"] == json.loads(json.dumps(TUNINGS["printed"].as_dict()))
    assert '#define SFJM_PARAM_PRESET "soft"' in (out / "sfjm_config.h").read_text()
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "sfjm_sym",
            "codegen",
            "--params",
            str(tmp_path / "." / "soft.toml"),
            "--out",
            str(out),
            "--check",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    r = subprocess.run(
        [sys.executable, "-m", "sfjm_sym", "codegen", "--params", str(f)], capture_output=True, text=True
    )
    assert r.returncode == 2 and "need --out" in r.stderr and "Traceback" not in r.stderr
