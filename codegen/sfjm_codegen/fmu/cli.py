"""``sfjm fmu [--params P] [--tuning T] [--out DIR]``: emit the sources of every FMU and build the archives."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

__all__ = ["DEFAULT_ARCHIVES", "DEFAULT_SOURCES", "build_all", "cmd_fmu"]

_REPO = Path(__file__).resolve().parents[3]
DEFAULT_SOURCES = _REPO / "generated" / "fmu"  #: committed: modelDescription.xml + sources/ per FMU
DEFAULT_ARCHIVES = _REPO / "build" / "fmu"  #: built .fmu archives (git-ignored)


def build_all(sources: str | Path, archives: str | Path, es: Any = None) -> list[Path]:
    """Emit every FMU's sources into ``sources`` and build ``<archives>/<id>.fmu``; returns the archives.

    ``es``: the :class:`~sfjm_sym.embedded.registry.EmbeddedSet` to wrap (None: the default registry)."""
    from .emit import build_fmu, emit_fmu
    from .models import all_specs

    out = []
    for spec in all_specs(es):
        emitted = emit_fmu(spec, sources)
        out.append(build_fmu(emitted, archives))
    return out


def cmd_fmu(out: str | None, params: str | None = None, tuning: str | None = None) -> int:
    """Build all FMUs: sources into ``out`` (default ``generated/fmu/``), archives into ``out``
    (default ``build/fmu/``).  ``params`` / ``tuning`` build them for another plant or tuning (need
    ``out``).  Prints what it built; returns the exit status (0: success)."""
    from sfjm_sym.core.errors import SfjmError

    from ..cli import registry_for
    from ..options import CodegenError, output_dir
    from .emit import BuildError

    try:
        from fmpy import read_model_description
    except ImportError as exc:  # before anything is written
        raise SfjmError(f"sfjm fmu needs fmpy (the 'fmu' extra): {exc}") from None
    if out is not None and not str(out).strip():
        raise CodegenError("sfjm fmu: --out is empty; give a folder (or leave --out out for generated/fmu)")
    es = registry_for(params, tuning, out, "sfjm fmu")
    sources = DEFAULT_SOURCES if out is None else output_dir(out, "sfjm fmu")
    archives = DEFAULT_ARCHIVES if out is None else sources
    t0 = time.perf_counter()
    try:
        fmus = build_all(sources, archives, es)
    except BuildError as e:
        print(f"sfjm fmu: C build failed:\n{e}", file=sys.stderr)
        return 1

    for f in fmus:
        md = read_model_description(str(f))
        kind = "CS" if md.coSimulation else "ME"
        print(
            f"built {f} (FMI {md.fmiVersion} {kind}, {len(md.modelVariables)} variables, "
            f"{f.stat().st_size} bytes); sources in {sources / f.stem}"
        )
    print(f"sfjm fmu: {len(fmus)} FMUs in {time.perf_counter() - t0:.1f} s")
    return 0
