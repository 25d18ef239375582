"""Binaries of a built FMU for every platform, cross-compiled on this machine with ``zig cc``.

:func:`add_platform_binaries` takes an archive with complete ``sources/`` (the build description
``sources/buildDescription.xml``, or FMI 2's ``<SourceFiles>``), compiles them with the ``ziglang``
package (``python -m ziglang cc -target ...``) for each requested platform and rewrites the archive
reproducibly (sorted members, fixed timestamps): the same FMU and zig version give the same bytes.

Platforms are named by their FMI 3 platform tuple; the folder under ``binaries/`` depends on the
FMI version of the FMU (read from its ``modelDescription.xml``):

==================  =======================  =================  ==============================
platform            zig target               FMI 3 folder       FMI 2 folder
==================  =======================  =================  ==============================
``x86_64-linux``    x86_64-linux-gnu.2.17    x86_64-linux       linux64
``x86_64-windows``  x86_64-windows-gnu       x86_64-windows     win64
``x86_64-darwin``   x86_64-macos.11.0        x86_64-darwin      darwin64 (universal, see below)
``aarch64-darwin``  aarch64-macos.11.0       aarch64-darwin     aarch64-darwin
``aarch64-linux``   aarch64-linux-gnu.2.17   aarch64-linux      aarch64-linux
==================  =======================  =================  ==============================

FMI 2.0.4 standardises ``win64``, ``linux64`` and ``darwin64`` for 64-bit x86 only and says to use
the FMI 3 platform tuples for any other platform, hence ``aarch64-darwin`` and ``aarch64-linux``
in FMI 2 FMUs too. Because many FMI 2 importers on Apple silicon (FMPy among them) look only in
``darwin64``, ``darwin64`` holds a universal (fat) Mach-O with the x86_64 and the arm64 code when
both macOS platforms are built (its x86_64 slice is what the standard asks for).
See ``docs/fmu-platforms.md``.
"""

from __future__ import annotations

import importlib.util
import os
import re
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from ..options import CodegenError
from .emit import BuildError

__all__ = [
    "ALL_PLATFORMS",
    "CFLAGS",
    "TARGETS",
    "CrossBuildError",
    "PlatformBinary",
    "PlatformError",
    "Target",
    "add_platform_binaries",
    "check_platforms",
    "fat_macho",
    "write_zip",
]

#: compiler flags of every target (deterministic output: no debug info, stripped, no FP contraction)
CFLAGS: tuple[str, ...] = (
    "-std=c99",
    "-O2",
    "-fPIC",
    "-shared",
    "-fvisibility=hidden",
    "-ffp-contract=off",
    "-g0",
    "-s",
)
#: ELF version script: only the FMI functions are global
VERSION_SCRIPT = "{ global: fmi2*; fmi3*; local: *; };\n"
#: build-description compiler options passed on (the archive is data: no linker, plugin or output options)
SAFE_OPTION = re.compile(r"-(O[0-3sz]?|g0?|std=[\w+]+|W(?![lap],)[\w=+-]*|f(?!plugin)[\w=+-]+)")
_NAME = re.compile(r"[A-Za-z_][\w]*(=[\w.+-]*)?|[A-Za-z0-9_.+-]+")
#: fixed timestamp of every archive member (the earliest a zip can hold)
ZIP_DATE = (1980, 1, 1, 0, 0, 0)


class PlatformError(CodegenError):
    """A bad platform name or option, or an FMU that cannot be cross-built (no sources, no build description)."""


class CrossBuildError(BuildError):
    """zig cc failed on an FMU's sources for one platform (the message carries the command and its output)."""


@dataclass(frozen=True)
class Target:
    """One platform: its FMI 3 tuple, the zig target, the library suffix and its FMI 2 folder."""

    platform: str
    zig: str
    suffix: str
    fmi2_folder: str

    @property
    def kind(self) -> str:
        """Binary format: ``"elf"``, ``"pe"`` or ``"macho"``."""
        return {".so": "elf", ".dll": "pe", ".dylib": "macho"}[self.suffix]


#: every supported platform by its FMI 3 tuple
TARGETS: dict[str, Target] = {
    t.platform: t
    for t in (
        Target("x86_64-linux", "x86_64-linux-gnu.2.17", ".so", "linux64"),
        Target("x86_64-windows", "x86_64-windows-gnu", ".dll", "win64"),
        Target("x86_64-darwin", "x86_64-macos.11.0", ".dylib", "darwin64"),
        Target("aarch64-darwin", "aarch64-macos.11.0", ".dylib", "aarch64-darwin"),
        Target("aarch64-linux", "aarch64-linux-gnu.2.17", ".so", "aarch64-linux"),
    )
}
#: the default: all of them
ALL_PLATFORMS: tuple[str, ...] = tuple(TARGETS)


@dataclass(frozen=True)
class PlatformBinary:
    """One binary written into the archive.

    Parameters
    ----------
    member : str
        Its path in the archive (``binaries/<folder>/<modelIdentifier><suffix>``).
    platforms : tuple of str
        The platform tuples whose code it holds (two for FMI 2's universal ``darwin64``).
    size : int
        Bytes.
    """

    member: str
    platforms: tuple[str, ...]
    size: int

    @property
    def folder(self) -> str:
        """The folder under ``binaries/``."""
        return PurePosixPath(self.member).parent.name


@dataclass(frozen=True)
class _Build:
    """What to compile for one model identifier (from the build description)."""

    identifier: str
    sources: tuple[str, ...]
    includes: tuple[str, ...]
    defines: tuple[str, ...]
    libraries: tuple[str, ...]
    options: tuple[str, ...]


# ------------------------------------------------------------------ reading the FMU
def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _children(elem: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in elem if _local(c.tag) == name]


def _read_xml(zf: zipfile.ZipFile, member: str, fmu: Path) -> ET.Element | None:
    if member not in zf.namelist():
        return None
    try:
        return ET.fromstring(zf.read(member))
    except ET.ParseError as exc:
        raise PlatformError(f"{fmu}: {member} is not valid XML: {exc}") from None


def _safe_member(name: str, fmu: Path) -> str:
    p = PurePosixPath(name)
    if p.is_absolute() or ".." in p.parts or "\\" in name:
        raise PlatformError(f"{fmu}: archive member {name!r} escapes the archive; refusing to extract it")
    return name


def _builds(zf: zipfile.ZipFile, fmu: Path) -> tuple[str, list[_Build]]:
    """FMI version and, per model identifier, the sources to compile."""
    md = _read_xml(zf, "modelDescription.xml", fmu)
    if md is None or _local(md.tag) != "fmiModelDescription":
        raise PlatformError(f"{fmu}: no modelDescription.xml with an fmiModelDescription; not an FMU")
    version = md.get("fmiVersion", "")
    major = version.split(".")[0]
    if major not in ("2", "3"):
        raise PlatformError(f"{fmu}: fmiVersion {version!r} is not supported; valid: 2.0, 3.0")
    ifaces = [c for c in md if _local(c.tag) in ("CoSimulation", "ModelExchange", "ScheduledExecution")]
    ids = sorted({c.get("modelIdentifier", "") for c in ifaces})
    if not ids or "" in ids:
        raise PlatformError(f"{fmu}: modelDescription.xml declares no interface with a modelIdentifier")
    bd = _read_xml(zf, "sources/buildDescription.xml", fmu)
    builds = []
    for ident in ids:
        if bd is not None:
            confs = [c for c in _children(bd, "BuildConfiguration") if c.get("modelIdentifier") == ident]
            if not confs:
                raise PlatformError(f"{fmu}: sources/buildDescription.xml has no BuildConfiguration for {ident!r}")
            conf = confs[0]
            sets = _children(conf, "SourceFileSet")
            sources = tuple(s.get("name", "") for fs in sets for s in _children(fs, "SourceFile"))
            includes = tuple(i.get("name", "") for fs in sets for i in _children(fs, "IncludeDirectory"))
            defines = tuple(
                d.get("name", "") + ("" if d.get("value") is None else f"={d.get('value')}")
                for fs in sets
                for d in _children(fs, "PreprocessorDefinition")
            )
            options = tuple(o for fs in sets for o in (fs.get("compilerOptions") or "").split())
            libraries = tuple(lib.get("name", "") for lib in _children(conf, "Library"))
        elif major == "3":
            raise PlatformError(f"{fmu}: an FMI 3 FMU needs sources/buildDescription.xml to be built from sources")
        else:
            iface = next(c for c in ifaces if c.get("modelIdentifier") == ident)
            sources = tuple(f.get("name", "") for sf in _children(iface, "SourceFiles") for f in _children(sf, "File"))
            includes, defines, options, libraries = (), (), (), ("m",)
        if not sources or "" in sources:
            raise PlatformError(f"{fmu}: no source files listed for {ident!r} (buildDescription.xml / SourceFiles)")
        for s in sources:
            if f"sources/{_safe_member(s, fmu)}" not in zf.namelist():
                raise PlatformError(f"{fmu}: the source file sources/{s} named in the build description is missing")
        for i in includes:
            _safe_member(i, fmu)
        bad = [o for o in options if not SAFE_OPTION.fullmatch(o)]
        bad += [x for x in (*defines, *libraries) if not _NAME.fullmatch(x)]
        if bad:
            raise PlatformError(
                f"{fmu}: build description entry {bad[0]!r} for {ident!r} is not accepted "
                "(compiler options: -O, -g, -std=, -W and -f options; definitions NAME[=value]; library names)"
            )
        builds.append(_Build(ident, sources, includes, defines, tuple(x for x in libraries if x), options))
    return major, builds


# ------------------------------------------------------------------ compiling
def _zig_command() -> list[str]:
    if importlib.util.find_spec("ziglang") is None:
        from sfjm_sym.core.extras import MissingExtraError

        raise MissingExtraError(
            "ziglang is not installed (needed for the cross-platform FMU binaries): "
            "pip install 'sfjm-sym[fmu]' (or 'sfjm-sym[all]')"
        )
    return [sys.executable, "-m", "ziglang", "cc"]


def _command(zig: list[str], b: _Build, t: Target, out: str) -> list[str]:
    cmd = [*zig, "-target", t.zig, *CFLAGS]
    cmd += [o for o in b.options if o not in CFLAGS]
    cmd += [f"-Isources/{i}" for i in b.includes] + ["-Isources"]
    cmd += [f"-D{d}" for d in b.defines]
    cmd += [f"sources/{s}" for s in b.sources]
    cmd += ["-o", out]
    if t.kind == "elf":
        cmd.append("-Wl,--version-script=version.map")
    elif t.kind == "macho":
        cmd.append(f"-Wl,-install_name,@rpath/{b.identifier}{t.suffix}")
    cmd += [f"-l{lib}" for lib in b.libraries]
    return cmd


def _compile(zig: list[str], root: Path, b: _Build, t: Target, env: dict[str, str]) -> bytes:
    """Compile one model for one target in ``root`` (holding ``sources/`` and ``version.map``)."""
    out = f"out/{t.platform}/{b.identifier}{t.suffix}"
    (root / out).parent.mkdir(parents=True, exist_ok=True)
    cmd = _command(zig, b, t, out)
    try:
        proc = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True)
    except OSError as exc:
        raise CrossBuildError(f"cannot run zig cc ({' '.join(cmd[:4])}): {exc}") from None
    if proc.returncode != 0 or proc.stderr.strip():
        raise CrossBuildError(f"zig cc failed for {b.identifier} on {t.platform}:\n{' '.join(cmd)}\n{proc.stderr}")
    return (root / out).read_bytes()


# ------------------------------------------------------------------ universal Mach-O
_FAT_MAGIC = 0xCAFEBABE
_MH_MAGIC_64 = 0xFEEDFACF
_CPU_ARM64 = 0x0100000C


def fat_macho(slices: Sequence[bytes]) -> bytes:
    """A universal (fat) Mach-O holding the thin 64-bit Mach-O ``slices`` (what ``lipo -create`` writes).

    Parameters
    ----------
    slices : sequence of bytes
        Thin 64-bit little-endian Mach-O images (``MH_MAGIC_64``), one per CPU type.

    Returns
    -------
    bytes
        The fat image: big-endian ``fat_header`` and ``fat_arch`` entries, each slice aligned to
        16 KiB (arm64) or 4 KiB (others).

    Raises
    ------
    PlatformError
        A slice is not a thin 64-bit Mach-O, or two slices share a CPU type.

    Examples
    --------
    >>> thin = struct.pack("<IiiI", 0xFEEDFACF, 0x01000007, 3, 6) + bytes(16)
    >>> fat = fat_macho([thin])
    >>> fat[:4].hex(), len(fat) == 4096 + len(thin)
    ('cafebabe', True)
    """
    heads = []
    for s in slices:
        magic, cpu, sub = struct.unpack_from("<Iii", s) if len(s) >= 12 else (0, 0, 0)
        if magic != _MH_MAGIC_64:
            raise PlatformError("fat_macho: a slice is not a thin 64-bit little-endian Mach-O")
        heads.append((cpu, sub & 0x00FFFFFF))  # without the capability bits, as lipo
    if len({c for c, _ in heads}) != len(heads):
        raise PlatformError("fat_macho: two slices have the same CPU type")
    offset = 8 + 20 * len(slices)
    entries, body = [], b""
    for (cpu, sub), s in zip(heads, slices):
        align = 14 if cpu == _CPU_ARM64 else 12
        start = -(-offset // (1 << align)) * (1 << align)
        body += bytes(start - offset) + s
        entries.append(struct.pack(">iiIII", cpu, sub, start, len(s), align))
        offset = start + len(s)
    return struct.pack(">II", _FAT_MAGIC, len(slices)) + b"".join(entries) + body


# ------------------------------------------------------------------ the archive
def write_zip(path: Path, members: dict[str, bytes]) -> Path:
    """Write ``members`` (archive name -> bytes) as a reproducible zip: sorted, fixed dates, deflated.

    Parameters
    ----------
    path : Path
        The archive (replaced atomically).
    members : dict of str to bytes
        Contents by archive name.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> a = write_zip(d / "a.zip", {"b": b"2", "a": b"1"}).read_bytes()
    >>> a == write_zip(d / "b.zip", {"a": b"1", "b": b"2"}).read_bytes()
    True
    """
    tmp = path.with_name(path.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(members):
            info = zipfile.ZipInfo(name, date_time=ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            info.create_system = 3  # unix, whatever the host
            zf.writestr(info, members[name])
    tmp.replace(path)
    return path


def _layout(major: str, ident: str, thin: dict[str, bytes]) -> dict[str, tuple[bytes, tuple[str, ...]]]:
    """Archive member -> (bytes, platforms) of one model's thin binaries, by the FMI version's folder rule."""
    out: dict[str, tuple[bytes, tuple[str, ...]]] = {}
    for platform, data in thin.items():
        t = TARGETS[platform]
        folder = t.platform if major == "3" else t.fmi2_folder
        out[f"binaries/{folder}/{ident}{t.suffix}"] = (data, (platform,))
    if major == "2" and {"x86_64-darwin", "aarch64-darwin"} <= thin.keys():
        both = ("x86_64-darwin", "aarch64-darwin")
        out[f"binaries/darwin64/{ident}.dylib"] = (fat_macho([thin[p] for p in both]), both)
    return out


def check_platforms(platforms: Sequence[str]) -> tuple[str, ...]:
    """``platforms`` (a name or names of :data:`ALL_PLATFORMS`) in the table's order; PlatformError otherwise."""
    if isinstance(platforms, str):
        platforms = [platforms]
    bad = [p for p in platforms if p not in TARGETS]
    if bad:
        raise PlatformError(f"unknown platform {bad[0]!r}; valid: {', '.join(ALL_PLATFORMS)}")
    if not platforms:
        raise PlatformError(f"no platform given; valid: {', '.join(ALL_PLATFORMS)}")
    return tuple(p for p in ALL_PLATFORMS if p in platforms)


def add_platform_binaries(
    fmu: str | os.PathLike,
    platforms: Sequence[str] = ALL_PLATFORMS,
    *,
    cache_dir: str | os.PathLike | None = None,
    jobs: int | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[PlatformBinary]:
    """Cross-compile the FMU's ``sources/`` for ``platforms`` and rewrite the archive with the binaries.

    Every other member (model description, sources, documentation, binaries of other platforms)
    is kept; binaries of the built platforms are replaced (the linux64 binary of the system
    compiler needs a recent glibc; this one needs glibc 2.17).

    Parameters
    ----------
    fmu : str or PathLike
        A built FMU archive (FMI 2 or 3) with its sources and ``sources/buildDescription.xml``
        (FMI 3; optional for FMI 2, which may list ``<SourceFiles>`` instead).
    platforms : sequence of str
        FMI 3 platform tuples, from :data:`ALL_PLATFORMS` (default: all).
    cache_dir : str, PathLike or None
        zig's cache (global and local); None: ``$ZIG_GLOBAL_CACHE_DIR``, else ``zig/`` in the project's
        cache folder (:func:`sfjm_sym.core.jit.cache_dir`: ``$SFJM_CACHE`` or ``~/.cache/sfjm-sym``), shared
        by every build and never inside the output folder. The first Windows build fills it with
        mingw-w64's C runtime (about a minute).
    jobs : int or None
        Parallel compilations (None: the number of CPUs, at most 4).
    progress : callable or None
        Called with one line per finished compilation.

    Returns
    -------
    list of PlatformBinary
        The binaries written, sorted by archive member.

    Raises
    ------
    PlatformError
        Unknown platform, bad ``jobs``, not an FMU, no build description or sources.
    CrossBuildError
        zig cc failed (the command and its output in the message); the archive is left as it was.
    MissingExtraError
        The ``ziglang`` package is not installed.

    Examples
    --------
    >>> add_platform_binaries("build/fmu/sfjm_plant.fmu", ["x86_64-linux"])  # doctest: +SKIP
    [PlatformBinary(member='binaries/linux64/sfjm_plant.so', platforms=('x86_64-linux',), size=29536)]
    """
    path = Path(fmu)
    chosen = check_platforms(platforms)
    if jobs is not None and (not isinstance(jobs, int) or jobs < 1):
        raise PlatformError(f"jobs = {jobs!r}: give a positive integer (or None)")
    if not path.is_file() or not zipfile.is_zipfile(path):
        raise PlatformError(f"{path}: not an FMU archive (no such file, or not a zip)")
    zig = _zig_command()
    with zipfile.ZipFile(path) as zf:
        major, builds = _builds(zf, path)
        members = {n: zf.read(n) for n in zf.namelist() if not n.endswith("/")}
    if cache_dir is None and not os.environ.get("ZIG_GLOBAL_CACHE_DIR"):
        from sfjm_sym.core.jit import cache_dir as project_cache

        cache_dir = project_cache() / "zig"
    cache = Path(cache_dir or os.environ["ZIG_GLOBAL_CACHE_DIR"]).resolve()
    env = dict(os.environ, ZIG_GLOBAL_CACHE_DIR=str(cache), ZIG_LOCAL_CACHE_DIR=str(cache))
    tasks = [(b, TARGETS[p]) for b in builds for p in chosen]
    with tempfile.TemporaryDirectory(prefix="sfjm-fmu-") as tmp:
        root = Path(tmp)
        for name, data in members.items():
            if name.startswith("sources/"):
                dest = root / _safe_member(name, path)
                dest.parent.mkdir(parents=True, exist_ok=True)
                dest.write_bytes(data)
        (root / "version.map").write_text(VERSION_SCRIPT)

        def run(task: tuple[_Build, Target]) -> bytes:
            b, t = task
            data = _compile(zig, root, b, t, env)
            if progress is not None:
                progress(f"{b.identifier}: {t.platform} ({t.zig}, {len(data)} B)")
            return data

        n = jobs or min(4, os.cpu_count() or 1)
        with ThreadPoolExecutor(max_workers=n) as pool:
            thin = list(pool.map(run, tasks))
    written: dict[str, tuple[bytes, tuple[str, ...]]] = {}
    for b in builds:
        written |= _layout(major, b.identifier, {t.platform: d for (bb, t), d in zip(tasks, thin) if bb is b})
    folders = {PurePosixPath(m).parent.as_posix() + "/" for m in written}
    kept = {n: d for n, d in members.items() if not any(n.startswith(f) for f in folders)}
    write_zip(path, kept | {m: d for m, (d, _) in written.items()})
    return [PlatformBinary(m, ps, len(d)) for m, (d, ps) in sorted(written.items())]
