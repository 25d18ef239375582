"""Cross-platform FMU binaries (issue 15 item 7): zig cc builds for linux64 (glibc 2.17), win64, darwin64
(x86_64 + arm64) and aarch64-linux, checked with the LLVM binary tools, FMPy and qemu-user.

One session build (``built_cross``): the FMUs of the default registry (``build_all``), then
:func:`add_platform_binaries` on the FMI 2 closed loop and on one FMI 3 FMU, every platform, with a
zig cache in the session's temporary folder (cold: the Windows target builds mingw-w64's C runtime
first, about a minute), or ``$ZIG_GLOBAL_CACHE_DIR`` when set.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import time
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from ci_policy import missing, require_module, require_tool

fmpy = require_module("fmpy", "fmpy is needed for the FMU tests (extra 'fmu')")
require_module("ziglang", "ziglang is needed for the cross-platform FMU binaries (extra 'fmu')")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from sfjm_codegen.fmu.build import build_all  # noqa: E402
from sfjm_codegen.fmu.platforms import (  # noqa: E402
    ALL_PLATFORMS,
    TARGETS,
    CrossBuildError,
    PlatformError,
    add_platform_binaries,
    fat_macho,
)

pytestmark = pytest.mark.slow  # the session build: ~80 s with a cold zig cache

FMI2 = "sfjm_closed_loop"
#: symbols the zig Mach-O linker always exports (the image header and the DSO handle); not FMI, but
#: harmless: macOS resolves symbols per library (two-level namespace), so two FMUs cannot clash on them
MACHO_LINKER_SYMBOLS = {"__mh_dylib_header", "___dso_handle"}


def _fmi_version(fmu: Path) -> str:
    return read_model_description(str(fmu), validate=False).fmiVersion


@pytest.fixture(scope="session")
def zig_cache(tmp_path_factory) -> Path:
    import os

    from sfjm_sym.core.jit import cache_dir

    env = os.environ.get("ZIG_GLOBAL_CACHE_DIR")
    return Path(env) if env else cache_dir() / "zig"  # the library's default, shared with the other FMU builds


@pytest.fixture(scope="session")
def built_cross(tmp_path_factory, zig_cache) -> dict:
    """{"plain": {id: system-cc archive}, "cross": {id: archive with every platform}, "binaries": {id: [...]}}."""
    root = tmp_path_factory.mktemp("fmu-cross")
    plain = {f.stem: f for f in build_all(root / "src", root / "plain")}
    # an FMI 3 co-simulation FMU (the qemu test drives it), the closed loop's if there is one
    fmi3 = sorted(
        (
            n
            for n, f in plain.items()
            if _fmi_version(f).startswith("3") and read_model_description(str(f)).coSimulation
        ),
        key=lambda n: (not n.startswith(FMI2), n),
    )
    assert FMI2 in plain and fmi3, sorted(plain)
    (root / "cross").mkdir()
    cross = {n: shutil.copy(plain[n], root / "cross" / plain[n].name) for n in (FMI2, fmi3[0])}

    def build(name: str) -> tuple[list, float]:
        t0 = time.perf_counter()
        return add_platform_binaries(cross[name], cache_dir=zig_cache), time.perf_counter() - t0

    # both at once: the second FMU's compilations overlap the first's mingw-w64 runtime build (zig locks its cache)
    with ThreadPoolExecutor(max_workers=2) as pool:
        done = dict(zip(cross, pool.map(build, cross)))
    binaries = {n: b for n, (b, _) in done.items()}
    seconds = {n: s for n, (_, s) in done.items()}
    print(f"add_platform_binaries: {', '.join(f'{n} {s:.1f} s' for n, s in seconds.items())}")
    for name, bins in binaries.items():
        print(name, ", ".join(f"{b.folder} {b.size} B" for b in bins))
    return {"plain": plain, "cross": cross, "binaries": binaries, "root": root, "fmi3": fmi3[0]}


def _tool(name: str) -> str:
    """An LLVM binary tool: ``name`` or the newest versioned ``name-<N>`` on PATH (Debian's llvm-lipo-14)."""
    import os

    found = shutil.which(name)
    if found is None:
        versioned = sorted(
            (int(p.name.rsplit("-", 1)[1]), str(p))
            for d in os.environ.get("PATH", "").split(os.pathsep)
            if Path(d).is_dir()
            for p in Path(d).glob(f"{name}-[0-9]*")
            if p.name.rsplit("-", 1)[1].isdigit()
        )
        found = versioned[-1][1] if versioned else None
    if found is None:
        missing(f"{name} not found (run scripts/install-toolchains.sh: package llvm)")
    return found  # type: ignore[return-value]


def _out(cmd: list[str]) -> str:
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout


def _extract(fmu: Path, dest: Path) -> Path:
    with zipfile.ZipFile(fmu) as zf:
        zf.extractall(dest)
    return dest


def _exports(lib: Path, kind: str) -> list[str]:
    """Exported (defined, global) symbol names of a shared library, by the LLVM tools."""
    if kind == "elf":
        out = _out([_tool("llvm-nm"), "-D", "--defined-only", str(lib)])
        return [line.split()[-1] for line in out.splitlines() if line.strip()]
    if kind == "pe":
        out = _out([_tool("llvm-readobj"), "--coff-exports", str(lib)])
        return re.findall(r"^\s*Name: (\S+)$", out, flags=re.M)
    out = _out([_tool("llvm-nm"), "-gU", "--arch=all", str(lib)])
    return [line.split()[-1] for line in out.splitlines() if re.match(r"^[0-9a-f]{8,} ", line)]


def _glibc_needed(lib: Path) -> list[tuple[int, ...]]:
    """The GLIBC_x.y versions the ELF library needs (its version-needs section)."""
    out = _out([_tool("llvm-readelf"), "--version-info", str(lib)])
    need = out.split("Version needs section", 1)
    assert len(need) == 2, out
    return sorted({tuple(map(int, v.split("."))) for v in re.findall(r"Name: GLIBC_([0-9.]+)", need[1])})


# ------------------------------------------------------------------ layout and archive
def test_layout_per_fmi_version(built_cross):
    for name, fmu in built_cross["cross"].items():
        major = _fmi_version(fmu)[0]
        with zipfile.ZipFile(fmu) as zf:
            bins = sorted(n for n in zf.namelist() if n.startswith("binaries/"))
        if major == "2":
            folders = ["aarch64-darwin", "aarch64-linux", "darwin64", "linux64", "win64"]
        else:
            folders = sorted(ALL_PLATFORMS)
        sfx = {"win64": ".dll", "x86_64-windows": ".dll", "linux64": ".so"}
        expect = sorted(f"binaries/{f}/{name}{sfx.get(f, '.dylib' if 'darwin' in f else '.so')}" for f in folders)
        assert bins == expect, (name, bins)
        assert [b.member for b in built_cross["binaries"][name]] == expect
        assert validate_fmu(str(fmu)) == []


def test_only_binaries_change_and_linux64_is_replaced(built_cross):
    for name, fmu in built_cross["cross"].items():
        with zipfile.ZipFile(built_cross["plain"][name]) as a, zipfile.ZipFile(fmu) as b:
            old = {n: a.read(n) for n in a.namelist()}
            new = {n: b.read(n) for n in b.namelist()}
            assert all(i.date_time == (1980, 1, 1, 0, 0, 0) for i in b.infolist())
            assert b.namelist() == sorted(b.namelist())
        assert {n: d for n, d in old.items() if not n.startswith("binaries/")} == {
            n: d for n, d in new.items() if not n.startswith("binaries/")
        }
        (host,) = [n for n in old if n.startswith("binaries/")]  # the system compiler's x86-64 Linux binary
        assert host in new and new[host] != old[host]


def test_fmi3_build_description_present(built_cross):
    """FMI 3 needs sources/buildDescription.xml: valid against the FMI 3.0 XSD (FMPy's copy, with lxml), naming
    the model's translation unit."""
    from lxml import etree

    xsd = etree.XMLSchema(etree.parse(str(Path(fmpy.__file__).parent / "schema/fmi3/fmi3BuildDescription.xsd")))
    name = built_cross["fmi3"]
    with zipfile.ZipFile(built_cross["cross"][name]) as zf:
        bd = zf.read("sources/buildDescription.xml")
        assert xsd.validate(etree.fromstring(bd)), xsd.error_log
        assert f'modelIdentifier="{name}"'.encode() in bd and f'<SourceFile name="{name}.c"/>'.encode() in bd
        assert f"sources/{name}.c" in zf.namelist()


# ------------------------------------------------------------------ symbols and glibc
@pytest.mark.parametrize("platform", ALL_PLATFORMS)
def test_every_binary_exports_only_fmi_symbols(built_cross, platform, tmp_path):
    t = TARGETS[platform]
    for name, bins in built_cross["binaries"].items():
        root = _extract(built_cross["cross"][name], tmp_path / name)
        for b in (b for b in bins if platform in b.platforms):
            syms = _exports(root / b.member, t.kind)
            prefix = "_fmi" if t.kind == "macho" else "fmi"
            major = _fmi_version(built_cross["cross"][name])[0]
            fmi = [s for s in syms if s.startswith(f"{prefix}{major}")]
            other = set(syms) - set(fmi) - (MACHO_LINKER_SYMBOLS if t.kind == "macho" else set())
            assert len(fmi) >= 20 and not other, (b.member, sorted(other))


def test_windows_dll_needs_only_the_system_runtime(built_cross, tmp_path):
    """The DLL imports only KERNEL32 and the Universal CRT (api-ms-win-crt-*), no mingw runtime DLL."""
    objdump = _tool("llvm-objdump")
    for name, bins in built_cross["binaries"].items():
        root = _extract(built_cross["cross"][name], tmp_path / name)
        (dll,) = [b for b in bins if b.member.endswith(".dll")]
        dlls = re.findall(r"DLL Name: (\S+)", _out([objdump, "-p", str(root / dll.member)]))
        assert "KERNEL32.dll" in dlls and all(d == "KERNEL32.dll" or d.startswith("api-ms-win-crt-") for d in dlls)


def test_linux_binaries_need_glibc_at_most_2_17(built_cross, tmp_path):
    worst = {}
    for name, bins in built_cross["binaries"].items():
        root = _extract(built_cross["cross"][name], tmp_path / name)
        for b in (b for b in bins if b.member.endswith(".so")):
            versions = _glibc_needed(root / b.member)
            assert versions, b.member  # the parser found the version needs
            worst[b.member] = max(versions)
            assert max(versions) <= (2, 17), (b.member, versions)
        plain = _extract(built_cross["plain"][name], tmp_path / f"{name}-plain")
        (host,) = plain.glob("binaries/*/*.so")
        print(f"{name}: system cc needs GLIBC {'.'.join(map(str, max(_glibc_needed(host))))}")
    print("zig builds need at most:", {m: ".".join(map(str, v)) for m, v in worst.items()})


# ------------------------------------------------------------------ Mach-O
def test_darwin64_is_universal_and_matches_lipo(built_cross, tmp_path):
    lipo = _tool("llvm-lipo")
    objdump = _tool("llvm-objdump")
    root = _extract(built_cross["cross"][FMI2], tmp_path / "x")
    fat, arm = root / f"binaries/darwin64/{FMI2}.dylib", root / f"binaries/aarch64-darwin/{FMI2}.dylib"
    assert _out([lipo, "-info", str(fat)]).split(":")[-1].split() == ["x86_64", "arm64"]
    thin = {a: tmp_path / f"{a}.dylib" for a in ("x86_64", "arm64")}
    for a, p in thin.items():
        subprocess.run([lipo, "-thin", a, str(fat), "-output", str(p)], check=True)
    assert thin["arm64"].read_bytes() == arm.read_bytes()
    assert fat_macho([thin["x86_64"].read_bytes(), thin["arm64"].read_bytes()]) == fat.read_bytes()
    subprocess.run(
        [lipo, "-create", str(thin["x86_64"]), str(thin["arm64"]), "-output", str(tmp_path / "l")], check=True
    )
    assert (tmp_path / "l").read_bytes() == fat.read_bytes()  # our writer = lipo -create, byte for byte
    for p in thin.values():
        head = _out([objdump, "--macho", "--private-headers", str(p)])
        assert f"name @rpath/{FMI2}.dylib" in head and re.search(r"minos 11\.0\b", head), p
        assert "LC_CODE_SIGNATURE" in head or "x86_64" in str(p)  # arm64 macOS needs a signature


def test_fat_macho_rejects_bad_slices():
    thin = (0xFEEDFACF).to_bytes(4, "little") + (0x01000007).to_bytes(4, "little") + bytes(24)
    with pytest.raises(PlatformError, match="not a thin 64-bit"):
        fat_macho([b"\x7fELF" + bytes(28)])
    with pytest.raises(PlatformError, match="same CPU type"):
        fat_macho([thin, thin])


# ------------------------------------------------------------------ running the builds
def test_fmpy_runs_the_linux64_build_like_the_system_cc_build(built_cross):
    """FMPy simulates the zig x86_64-linux (glibc 2.17) closed loop over the 20-s scenario: bit for bit the
    system compiler's build (same operations: -O2 -ffp-contract=off, same libm)."""
    kw = dict(stop_time=20.0, output_interval=1e-3)
    a = simulate_fmu(str(built_cross["cross"][FMI2]), **kw)
    b = simulate_fmu(str(built_cross["plain"][FMI2]), **kw)
    assert len(a) == len(b) == 20001
    d = max(float(np.max(np.abs(a[n] - b[n]))) for n in a.dtype.names)
    print(f"linux64 zig vs system cc, {len(a.dtype.names)} outputs x {len(a)} samples: max |diff| = {d:.3e}")
    assert d <= 1e-12  # measured 0


DRIVER = r"""
/* Minimal co-simulation master (FMI 2, or FMI 3 with -DFMI3): dlopen LIB, instantiate with TOKEN, step N times
   by DT, print the Float64/Real values of VR... (hex floats, one line per communication point). */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
typedef void *Inst;
#define SYM(T, name) T name = (T)dlsym(h, #name); if (!name) { fprintf(stderr, "no %s\n", #name); return 3; }
#ifdef FMI3
static void logger(void *e, int s, const char *c, const char *m) { fprintf(stderr, "[%d %s] %s\n", s, c, m); }
typedef Inst (*Instantiate)(const char *, const char *, const char *, bool, bool, bool, bool, const unsigned *,
                            size_t, void *, void (*)(void *, int, const char *, const char *), void *);
typedef int (*Enter)(Inst, bool, double, double, bool, double);
typedef int (*Get)(Inst, const unsigned *, size_t, double *, size_t);
typedef int (*Step)(Inst, double, double, bool, bool *, bool *, bool *, double *);
#else
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *env;
} Callbacks;
static void logger(void *e, const char *n, int s, const char *c, const char *m, ...) {
    va_list ap; va_start(ap, m); fprintf(stderr, "[%d %s] ", s, c); vfprintf(stderr, m, ap); fputc('\n', stderr); va_end(ap);
}
typedef Inst (*Instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int);
typedef int (*Setup)(Inst, int, double, double, int, double);
typedef int (*Get)(Inst, const unsigned *, size_t, double *);
typedef int (*Step)(Inst, double, double, int);
#endif
typedef int (*Call)(Inst);
typedef void (*Free)(Inst);
int main(int argc, char **argv) {
    if (argc < 6) return 2;
    void *h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!h) { fprintf(stderr, "%s\n", dlerror()); return 3; }
    long n = atol(argv[3]); double dt = atof(argv[4]);
    int nv = argc - 5; unsigned *vr = malloc(sizeof(unsigned) * nv); double *v = malloc(sizeof(double) * nv);
    for (int i = 0; i < nv; i++) vr[i] = (unsigned)atol(argv[5 + i]);
#ifdef FMI3
    SYM(Instantiate, fmi3InstantiateCoSimulation) SYM(Enter, fmi3EnterInitializationMode)
    SYM(Call, fmi3ExitInitializationMode) SYM(Get, fmi3GetFloat64) SYM(Step, fmi3DoStep)
    SYM(Call, fmi3Terminate) SYM(Free, fmi3FreeInstance)
    Inst c = fmi3InstantiateCoSimulation("qemu", argv[2], "", false, false, false, false, NULL, 0, NULL, logger, NULL);
    if (!c || fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) || fmi3ExitInitializationMode(c)) return 4;
#define GET(c) fmi3GetFloat64(c, vr, nv, v, nv)
    bool ev, term, early; double last;
#define STEP(c, t) fmi3DoStep(c, t, dt, true, &ev, &term, &early, &last)
#define TERMINATE(c) fmi3Terminate(c); fmi3FreeInstance(c)
#else
    SYM(Instantiate, fmi2Instantiate) SYM(Setup, fmi2SetupExperiment) SYM(Call, fmi2EnterInitializationMode)
    SYM(Call, fmi2ExitInitializationMode) SYM(Get, fmi2GetReal) SYM(Step, fmi2DoStep)
    SYM(Call, fmi2Terminate) SYM(Free, fmi2FreeInstance)
    Callbacks cb = {logger, calloc, free, NULL, NULL};
    Inst c = fmi2Instantiate("qemu", 1, argv[2], "", &cb, 0, 0);
    if (!c || fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) || fmi2EnterInitializationMode(c) || fmi2ExitInitializationMode(c))
        return 4;
#define GET(c) fmi2GetReal(c, vr, nv, v)
#define STEP(c, t) fmi2DoStep(c, t, dt, 1)
#define TERMINATE(c) fmi2Terminate(c); fmi2FreeInstance(c)
#endif
    for (long k = 0; k <= n; k++) {
        if (GET(c)) return 5;
        for (int i = 0; i < nv; i++) printf(i ? " %a" : "%a", v[i]);
        putchar('\n');
        if (k < n && STEP(c, k * dt)) return 6;
    }
    TERMINATE(c);
    dlclose(h);
    return 0;
}
"""


@pytest.mark.parametrize("version", ["2", "3"])
def test_aarch64_linux_build_under_qemu_matches_x86_64(built_cross, version, tmp_path, zig_cache):
    """The aarch64-linux closed loop (FMI 2 and FMI 3 co-simulation), driven by a small C master (zig-built for
    aarch64-linux, dlopen) under qemu-aarch64 over 20 s, gives the outputs of the x86_64-linux build driven by the
    same master natively; that native run equals FMPy's."""
    import os
    import sys

    qemu = require_tool("qemu-aarch64")
    sysroot = Path("/usr/aarch64-linux-gnu")
    if not (sysroot / "lib" / "ld-linux-aarch64.so.1").exists():
        missing("aarch64 glibc not found in /usr/aarch64-linux-gnu (package libc6-arm64-cross)")
    name = FMI2 if version == "2" else built_cross["fmi3"]
    fmu = built_cross["cross"][name]
    root = _extract(fmu, tmp_path / "fmu")
    (tmp_path / "driver.c").write_text(DRIVER)
    env = dict(os.environ, ZIG_GLOBAL_CACHE_DIR=str(zig_cache), ZIG_LOCAL_CACHE_DIR=str(zig_cache))
    md = read_model_description(str(fmu))
    assert md.coSimulation is not None
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64")]
    args = [md.guid, "20000", "0.001", *(str(v.valueReference) for v in outs)]
    folders = {"x86_64": "linux64" if version == "2" else "x86_64-linux", "aarch64": "aarch64-linux"}
    runs = {}
    for arch, prefix in (("x86_64", []), ("aarch64", [qemu, "-L", str(sysroot)])):
        exe = tmp_path / f"driver-{arch}"
        cc = [sys.executable, "-m", "ziglang", "cc", "-target", f"{arch}-linux-gnu.2.17", "-std=c99", "-O2"]
        cc += ["-DFMI3"] if version == "3" else []
        built = subprocess.run([*cc, str(tmp_path / "driver.c"), "-o", str(exe), "-ldl"], capture_output=True, env=env)
        assert built.returncode == 0, built.stderr.decode()
        lib = root / "binaries" / folders[arch] / f"{name}.so"
        out = subprocess.run([*prefix, str(exe), str(lib), *args], capture_output=True, text=True)
        assert out.returncode == 0, (arch, out.returncode, out.stderr[-2000:])
        runs[arch] = np.array([[float.fromhex(x) for x in line.split()] for line in out.stdout.splitlines()])
    assert runs["x86_64"].shape == runs["aarch64"].shape == (20001, len(outs))
    fm = simulate_fmu(str(fmu), stop_time=20.0, output_interval=1e-3, output=[v.name for v in outs])
    assert np.array_equal(runs["x86_64"], np.stack([fm[v.name] for v in outs], 1))  # the C master = FMPy
    d = np.abs(runs["aarch64"] - runs["x86_64"])
    worst = outs[int(np.argmax(d.max(0)))].name
    print(f"{name}: aarch64 (qemu) vs x86_64: max |diff| = {d.max():.3e} ({worst}), bitwise {np.mean(d == 0):.4%}")
    # measured 0 (bit for bit). The two glibc ports' libm could differ by an ulp on another CPU (x86-64 picks
    # FMA variants of some functions at run time), hence a bound of 1e-12 of each signal's scale, not equality
    scale = np.maximum(np.abs(runs["x86_64"]).max(0), 1.0)
    assert np.all(d.max(0) <= 1e-12 * scale), d.max(0)


# ------------------------------------------------------------------ reproducibility and errors
def test_rebuild_is_byte_identical(built_cross, zig_cache, tmp_path):
    """(a) the same FMU rebuilt: the same archive bytes; (b) the sources touched (a trailing comment, so zig's
    cache misses and every platform is compiled and linked again): the same binaries, byte for byte."""
    plain = built_cross["plain"][FMI2]
    again = shutil.copy(plain, tmp_path / plain.name)
    add_platform_binaries(again, cache_dir=zig_cache)
    assert Path(again).read_bytes() == built_cross["cross"][FMI2].read_bytes()
    touched = tmp_path / "touched" / plain.name
    touched.parent.mkdir()
    with zipfile.ZipFile(plain) as zin, zipfile.ZipFile(touched, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            if info.filename == f"sources/{FMI2}.c":
                data += b"\n/* rebuild probe */\n"
            zout.writestr(info, data)
    add_platform_binaries(touched, cache_dir=zig_cache)
    with zipfile.ZipFile(touched) as a, zipfile.ZipFile(built_cross["cross"][FMI2]) as b:
        mine = {n: a.read(n) for n in a.namelist() if n.startswith("binaries/")}
        ref = {n: b.read(n) for n in b.namelist() if n.startswith("binaries/")}
    assert mine.keys() == ref.keys() and all(mine[n] == ref[n] for n in mine), [n for n in mine if mine[n] != ref[n]]


def test_bad_inputs_give_one_clear_error(built_cross, zig_cache, tmp_path):
    fmu = built_cross["plain"][FMI2]
    with pytest.raises(PlatformError, match=r"unknown platform 'x86_64-solaris'; valid: x86_64-linux, "):
        add_platform_binaries(fmu, ["x86_64-solaris"])
    with pytest.raises(PlatformError, match="no platform given"):
        add_platform_binaries(fmu, [])
    with pytest.raises(PlatformError, match="jobs = 0"):
        add_platform_binaries(fmu, jobs=0)
    (tmp_path / "x.fmu").write_text("not a zip")
    with pytest.raises(PlatformError, match="not an FMU archive"):
        add_platform_binaries(tmp_path / "x.fmu")
    fmi3 = built_cross["plain"][built_cross["fmi3"]]
    bare = tmp_path / "bare.fmu"
    with zipfile.ZipFile(fmi3) as zin, zipfile.ZipFile(bare, "w") as zout:
        for info in zin.infolist():
            if info.filename != "sources/buildDescription.xml":
                zout.writestr(info, zin.read(info))
    with pytest.raises(PlatformError, match=r"FMI 3 FMU needs sources/buildDescription\.xml"):
        add_platform_binaries(bare)
    linker = tmp_path / "linker.fmu"
    with zipfile.ZipFile(fmu) as zin, zipfile.ZipFile(linker, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            if info.filename == "sources/buildDescription.xml":
                data = data.replace(b'compilerOptions="', b'compilerOptions="-Wl,-rpath,/tmp ')
            zout.writestr(info, data)
    with pytest.raises(PlatformError, match=r"build description entry '-Wl,-rpath,/tmp' for 'sfjm_closed_loop' is not"):
        add_platform_binaries(linker)
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(fmu) as zin, zipfile.ZipFile(broken, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info)
            zout.writestr(
                info, data + b"\n#error broken on purpose\n" if info.filename == f"sources/{FMI2}.c" else data
            )
    before = broken.read_bytes()
    with pytest.raises(CrossBuildError, match="zig cc failed for sfjm_closed_loop on x86_64-linux") as e:
        add_platform_binaries(broken, ["x86_64-linux"], cache_dir=zig_cache)
    assert "broken on purpose" in str(e.value) and broken.read_bytes() == before  # the archive is left as it was
