"""Compile a CasADi function to a shared library (C code generation + the system C compiler), cached.

Used by the simulation (``compiled=True``) to run the closed loop as native code.
The cache key is the SHA-256 of the generated C source, so a changed expression
never reuses a stale library.  Cache folder: ``$SFJM_CACHE`` or ``~/.cache/sfjm-sym``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as cs

from sfjm_sym.core.errors import SfjmError

__all__ = ["cache_dir", "compile_c", "compile_function", "generate_c"]


def cache_dir() -> Path:
    """Folder of the compiled libraries."""
    d = Path(os.environ.get("SFJM_CACHE", Path.home() / ".cache" / "sfjm-sym"))
    d.mkdir(parents=True, exist_ok=True)
    return d


def _compiler() -> str:
    for cc in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cc and shutil.which(cc):
            return cc
    raise SfjmError("no C compiler found (set CC, or install gcc/clang); run without compilation instead")


def generate_c(fun: cs.Function) -> str:
    """The C source of ``fun`` from CasADi's code generator (no header; the entry point is ``fun.name()``).

    Parameters
    ----------
    fun : casadi.Function
        The function to generate.

    Returns
    -------
    str
        The translation unit.

    Examples
    --------
    >>> x = cs.SX.sym("x")
    >>> "int sfjm_twice(" in generate_c(cs.Function("sfjm_twice", [x], [2 * x]))
    True
    """
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / f"{fun.name()}.c"
        cg = cs.CodeGenerator(src.name, {"with_header": False})
        cg.add(fun)
        cwd = os.getcwd()
        try:
            os.chdir(tmp)
            cg.generate()
        finally:
            os.chdir(cwd)
        return src.read_text()


def compile_c(code: str, name: str, flags: tuple[str, ...] = ("-O2",)) -> Path:
    """Compile the C source ``code`` to a shared library in :func:`cache_dir`, once per source and flags.

    Parameters
    ----------
    code : str
        A self-contained translation unit.
    name : str
        The library's stem (before the hash of ``code`` and ``flags``) and the name in error messages.
    flags : tuple of str
        Compiler flags (``-fPIC -shared`` and ``-lm`` are added).

    Returns
    -------
    Path
        The library (written atomically: concurrent processes may build the same one).

    Raises
    ------
    SfjmError
        No C compiler, or the compiler failed (its first line of output).

    Examples
    --------
    >>> compile_c("double sfjm_one(void) { return 1.0; }", "sfjm_one").suffix
    '.so'
    """
    key = hashlib.sha256(code.encode() + " ".join(flags).encode()).hexdigest()[:20]
    lib = cache_dir() / f"{name}_{key}.so"
    if not lib.exists():
        work = cache_dir() / f".{key}.{os.getpid()}.c"
        work.write_text(code)
        tmp_lib = lib.with_suffix(f".{os.getpid()}.tmp")
        r = subprocess.run(
            [_compiler(), *flags, "-fPIC", "-shared", str(work), "-o", str(tmp_lib), "-lm"],
            capture_output=True,
            text=True,
        )
        work.unlink(missing_ok=True)
        if r.returncode != 0:
            raise SfjmError(f"compiling {name} failed: {r.stderr.strip().splitlines()[:1]}")
        tmp_lib.replace(lib)
    return lib


def compile_function(fun: cs.Function, flags: tuple[str, ...] = ("-O2",)) -> cs.Function:
    """Return ``fun`` as native code loaded with ``casadi.external`` (same inputs and outputs)."""
    return cs.external(fun.name(), str(compile_c(generate_c(fun), fun.name(), flags)))
