"""C and FMU emission from the CasADi functions registered in :mod:`sfjm_sym.embedded.registry`.

This package only emits; it never builds expressions (those live in ``sfjm_sym``).

* :mod:`sfjm_codegen.options` — :class:`~sfjm_codegen.options.CodegenOptions`, the one validated options object,
  and the compiler flag sets the generated C is tested with;
* :mod:`sfjm_codegen.c_emit` — the embedded C (``generated/c``): plan → emit → wrappers → manifest;
* :mod:`sfjm_codegen.build` — where the C goes and whether a copy is current (:func:`~sfjm_codegen.build.write_c`,
  :func:`~sfjm_codegen.build.check_c`; ``sfjm codegen`` prints what they return);
* :mod:`sfjm_codegen.fmu` — the FMUs (``sfjm fmu``).
"""
