"""The one validated options object of the C emitter (acados style: validate first, fail early)."""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass
from pathlib import Path

from sfjm_sym.core.errors import SfjmError

__all__ = ["FLOAT_FLAGS", "FORCED_FLAGS", "STRICT_FLAGS", "VARIANTS", "CodegenError", "CodegenOptions", "output_dir"]

#: precision variants: name -> (C type, function-name suffix)
VARIANTS: dict[str, tuple[str, str]] = {"double": ("double", ""), "float": ("float", "_f32")}

#: the strict flag set every generated file is compiled with (gcc and clang)
STRICT_FLAGS: tuple[str, ...] = ("-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror")
#: flags CasADi's output forces on top of STRICT_FLAGS: its generated functions take
#: ``iw``, ``w``, ``mem`` (and ``*_release(int mem)``) that the straight-line SX code never reads
FORCED_FLAGS: tuple[str, ...] = ("-Wno-unused-parameter",)
#: extra flags the single-precision files must also pass (no float is ever promoted to double)
FLOAT_FLAGS: tuple[str, ...] = ("-Wdouble-promotion",)

_INT_TYPES = ("long long int", "long int", "int")


class CodegenError(SfjmError):
    """An invalid code-generation option, or a registry the emitter cannot emit."""


def output_dir(out: str | Path, what: str) -> Path:
    """``out`` as a usable output folder (created if missing), or a :class:`CodegenError` naming it.

    Rejects an empty string (which would silently mean the current folder or the default), a path
    that exists and is not a folder, and a folder that cannot be created or written.
    """
    if isinstance(out, str) and not out.strip():
        raise CodegenError(f"{what}: --out is empty; give a folder (or leave --out out for the default)")
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise CodegenError(f"{what}: --out {str(path)!r} exists and is not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CodegenError(f"{what}: cannot create the folder {str(path)!r}: {exc.strerror or exc}") from None
    if not os.access(path, os.W_OK):
        raise CodegenError(f"{what}: the folder {str(path)!r} is not writable")
    return path


@dataclass(frozen=True)
class CodegenOptions:
    """Options of :func:`sfjm_codegen.c_emit.generate`; every field is checked on construction.

    Parameters
    ----------
    variants : tuple of str
        Precision variants of the controller functions, from ``"double"`` (always emitted; the
        plant and the SIL scenario functions exist only in double) and ``"float"`` (``_f32`` names).
    cse : bool
        Wrap each registry Function with CasADi's SX common-subexpression elimination (Function
        option ``cse``) before emission: 4 instead of 26 ``sin`` calls in the step, but CasADi's CSE
        also reorders some sums, so results differ from the registry Function by ~1e-15, which the
        sliding-mode loop amplifies to ~1e-11 over 20 s.  Default off: the C then evaluates exactly
        the registry's operations and the SIL equals the Python closed loop bit for bit.
    casadi_int : str
        The C integer type of CasADi's index arrays (``casadi_int``); ``"long long int"`` keeps the
        libraries loadable by ``casadi.external``.
    indent : int
        Indentation of CasADi's output (spaces).
    """

    variants: tuple[str, ...] = ("double", "float")
    cse: bool = False
    casadi_int: str = "long long int"
    indent: int = 2

    def __post_init__(self) -> None:
        if not isinstance(self.variants, tuple) or not self.variants:
            raise CodegenError(f"variants={self.variants!r} must be a non-empty tuple drawn from {tuple(VARIANTS)}")
        bad = [v for v in self.variants if v not in VARIANTS]
        if bad:
            raise CodegenError(f"unknown variant(s) {bad}; valid: {tuple(VARIANTS)}")
        if "double" not in self.variants:
            raise CodegenError("variants must include 'double' (the SIL harness and the plant are double)")
        if len(set(self.variants)) != len(self.variants):
            raise CodegenError(f"variants={self.variants!r} has duplicates")
        if not isinstance(self.cse, bool):
            raise CodegenError(f"cse={self.cse!r} must be True or False")
        if self.casadi_int not in _INT_TYPES:
            raise CodegenError(f"casadi_int={self.casadi_int!r} must be one of {_INT_TYPES}")
        if isinstance(self.indent, bool) or not isinstance(self.indent, int) or not 0 <= self.indent <= 8:
            raise CodegenError(f"indent={self.indent!r} must be an integer in 0..8")

    def as_dict(self) -> dict:
        """The options as plain JSON data (recorded in MANIFEST.json)."""
        d = asdict(self)
        d["variants"] = list(self.variants)
        return d
