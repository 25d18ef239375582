"""C and FMU emission from the CasADi functions registered in :mod:`sfjm_sym.embedded.registry`.

This package only emits; it never builds expressions (those live in ``sfjm_sym``).

* :mod:`sfjm_codegen.options` — :class:`~sfjm_codegen.options.CodegenOptions`, the one validated options object,
  and the compiler flag sets the generated C is tested with;
* :mod:`sfjm_codegen.c_emit` — the embedded C (``generated/c``): plan → emit → wrappers → manifest;
* :mod:`sfjm_codegen.cli` — ``sfjm codegen [--out DIR] [--check]`` (:func:`~sfjm_codegen.cli.cmd_codegen`).
"""
