"""FMU emitter: thin FMI 2.0 CS / FMI 3.0 ME layers over CasADi-generated model functions.

Stages (each runnable alone): :func:`sfjm_codegen.fmu.models.all_specs` derives the FMU
descriptions from the registry (fails early: switch-time gating checked bitwise against
``sfjm_sil_exo``); :func:`sfjm_codegen.fmu.emit.emit_fmu` writes ``modelDescription.xml`` and
``sources/``; :func:`sfjm_codegen.fmu.emit.build_fmu` compiles and zips the archive.
:func:`sfjm_codegen.fmu.cli.cmd_fmu` runs all of them (``sfjm fmu``).  See ``docs/fmu.md``.
"""

from .cli import build_all, cmd_fmu

__all__ = ["build_all", "cmd_fmu"]
