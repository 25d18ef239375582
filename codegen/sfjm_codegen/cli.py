"""``sfjm codegen [--params P] [--tuning T] [--out DIR] [--check]``: write the embedded C, or check a copy is current."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path
from typing import Any

__all__ = ["DEFAULT_OUT", "check_generated", "cmd_codegen", "registry_for"]

#: the committed output folder
DEFAULT_OUT = Path(__file__).resolve().parents[2] / "generated" / "c"


def registry_for(params: str | None, tuning: str | None, out: str | None, command: str) -> Any:
    """The :class:`~sfjm_sym.embedded.registry.EmbeddedSet` of ``--params`` / ``--tuning`` (None: the default registry).

    A non-default build must go to its own ``--out``: the committed ``generated/`` folders are the
    default registry's build, which CI checks byte for byte.
    """
    from sfjm_sym.control.tuning import load_tuning, tuning_for
    from sfjm_sym.embedded.registry import EMBEDDED_PRESET, embedded_set
    from sfjm_sym.model.params import load_params

    from .options import CodegenError

    if params is None and tuning is None:
        return None
    if out is None:
        raise CodegenError(
            f"{command}: --params/--tuning need --out DIR (the committed generated/ sources are the "
            f"default build, preset {EMBEDDED_PRESET!r})"
        )
    p = load_params(EMBEDDED_PRESET if params is None else params)
    t = None if tuning is None else load_tuning(tuning, base=tuning_for(p), params=p)
    return embedded_set(p, tuning=t)


def check_generated(out: str | Path, es: Any = None) -> list[str]:
    """Regenerate into a temporary folder and list the problems with ``out`` (empty when current).

    Each problem is one readable string: a file that differs, is missing, or is stale (present in
    ``out`` but no longer generated; only files recorded in ``out``'s MANIFEST.json count as stale).
    """
    import json

    from .c_emit import generate

    out = Path(out)
    problems = []
    with tempfile.TemporaryDirectory() as tmp:
        fresh = {p.name: p.read_bytes() for p in generate(tmp, es=es)}
    for name, data in sorted(fresh.items()):
        have = out / name
        if not have.exists():
            problems.append(f"{name}: missing")
        elif have.read_bytes() != data:
            problems.append(f"{name}: differs")
    man = out / "MANIFEST.json"
    if man.exists():
        try:
            recorded = json.loads(man.read_text()).get("files", {})
        except ValueError:
            recorded = {}
        problems += [
            f"{name}: stale (no longer generated)"
            for name in sorted(recorded)
            if name not in fresh and (out / name).exists()
        ]
    return problems


def cmd_codegen(out: str | None, check: bool, params: str | None = None, tuning: str | None = None) -> int:
    """Write the C sources to ``out`` (default ``generated/c``); with ``check``, compare instead.

    ``params`` / ``tuning`` (a preset or parameter file, a tuning TOML file) build the controller for another
    plant or tuning; they need ``out``.  Returns 0 on success; with ``check``, 1 when any file differs (each
    listed on stderr).
    """
    from .c_emit import generate
    from .options import CodegenError, output_dir

    if out is not None and not str(out).strip():
        raise CodegenError("sfjm codegen: --out is empty; give a folder (or leave --out out for generated/c)")
    es = registry_for(params, tuning, out, "sfjm codegen")
    target = DEFAULT_OUT if out is None else Path(out)
    if target.exists() and not target.is_dir():
        raise CodegenError(f"sfjm codegen: --out {str(target)!r} exists and is not a folder")
    if check:
        problems = check_generated(target, es)
        if problems:
            again = "".join(
                f" {opt} {v}"
                for opt, v in (("--params", params), ("--tuning", tuning), ("--out", out))
                if v is not None
            )
            print(
                f"sfjm codegen --check: {target} is out of date ({len(problems)} file(s)); run `sfjm codegen{again}`:",
                file=sys.stderr,
            )
            for p in problems:
                print(f"  {p}", file=sys.stderr)
            return 1
        print(f"sfjm codegen --check: {target} is up to date")
        return 0
    files = generate(output_dir(target, "sfjm codegen"), es=es)
    print(f"sfjm codegen: wrote {len(files)} files to {target}")
    return 0
