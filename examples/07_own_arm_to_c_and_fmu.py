"""Example 7: your own arm, from a parameter file to a tuned surface, embedded C and FMUs.

1. A parameter file (data, never evaluated) describes the arm: here the printed soft spring with
   k/J_l = 2.5 instead of 1.95 (``base = "printed"``, so the printed preset's tuning is the start).
2. ``search_surface`` (what ``sfjm tune-surface`` runs) re-tunes the sliding surface's zero dynamics
   against LQR-I and SMC on Case 1, with a short budget, and writes a tuning file.
3. ``sj.codegen`` and ``sj.build_fmus`` (``sfjm codegen`` / ``sfjm fmu`` with ``--params``/``--tuning``)
   emit the C controller and the FMUs
   for that arm and tuning (into their own folder: ``generated/`` stays the default build).

Shell equivalent::

    sfjm tune-surface --params soft.toml --evals 6 -o soft-tuning.toml
    sfjm codegen --params soft.toml --tuning soft-tuning.toml --out soft-c
    sfjm fmu --params soft.toml --tuning soft-tuning.toml --out soft-fmu --platforms x86_64-linux

Run: ``python examples/07_own_arm_to_c_and_fmu.py``; output goes to ``$SFJM_EXAMPLE_OUT``
(default ./out/example07).
"""

import os
from pathlib import Path

import sfjm_sym as sj
from sfjm_sym.analysis.surface_search import search_surface, write_tuning_file


def main() -> None:
    out = Path(os.environ.get("SFJM_EXAMPLE_OUT", "out")) / "example07"
    out.mkdir(parents=True, exist_ok=True)
    pfile = out / "soft.toml"
    pfile.write_text('# the printed soft-spring arm with a stiffer spring\nbase = "printed"\na41 = 2.5\n')
    params = sj.load_params(pfile)
    print(f"arm {params.name!r}: a41 = {params.a41}, c_g = {params.c_g}; tuning of preset {params.tuning_base!r}")

    res = search_surface(params, max_evals=6, progress=print)
    tfile = write_tuning_file(out / "soft-tuning.toml", res, params)
    print(f"worst ratio against the best baseline: {res.worst_ratio:.4f} (start {res.start_ratio:.4f}); wrote {tfile}")

    files = sj.codegen(params, out=out / "soft-c", tuning=tfile)
    print(f"wrote {len(files)} C files to {out / 'soft-c'}")
    # needs fmpy and ziglang (the 'fmu' extra); platforms=None (the default) cross-builds all five platforms
    fmus = sj.build_fmus(params, out=out / "soft-fmu", tuning=tfile, platforms=["x86_64-linux"])
    print("built " + ", ".join(f.name for f in fmus))


if __name__ == "__main__":
    main()
