"""FMU emitter: thin FMI 2.0 CS / FMI 3.0 ME layers over CasADi-generated model functions.

Stages (each runnable alone): :func:`sfjm_codegen.fmu.models.all_specs` derives the FMU
descriptions from the registry (fails early: switch-time gating checked bitwise against
``sfjm_sil_exo``); :func:`sfjm_codegen.fmu.emit.emit_fmu` writes ``modelDescription.xml`` and
``sources/``; :func:`sfjm_codegen.fmu.emit.build_fmu` compiles and zips the archive.
:func:`sfjm_codegen.fmu.build.build_fmus` runs all of them (``sfjm fmu`` prints what it returns).  See ``docs/fmu.md``.
"""
