"""``sfjm codegen [--out DIR] [--check]``: write the embedded C, or check the committed copy is current."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

__all__ = ["DEFAULT_OUT", "cmd_codegen", "check_generated"]

#: the committed output folder
DEFAULT_OUT = Path(__file__).resolve().parent.parent / "generated" / "c"


def check_generated(out: str | Path) -> list[str]:
    """Regenerate into a temporary folder and list the problems with ``out`` (empty when current).

    Each problem is one readable string: a file that differs, is missing, or is stale (present in
    ``out`` but no longer generated; only files recorded in ``out``'s MANIFEST.json count as stale).
    """
    import json

    from .c_emit import generate

    out = Path(out)
    problems = []
    with tempfile.TemporaryDirectory() as tmp:
        fresh = {p.name: p.read_bytes() for p in generate(tmp)}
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
        problems += [f"{name}: stale (no longer generated)" for name in sorted(recorded)
                     if name not in fresh and (out / name).exists()]
    return problems


def cmd_codegen(out: str | None, check: bool) -> int:
    """Write the C sources to ``out`` (default ``generated/c``); with ``check``, compare instead.

    Returns 0 on success; with ``check``, 1 when any file differs (each listed on stderr).
    """
    from .c_emit import generate
    from .options import CodegenError, output_dir

    if out is not None and not str(out).strip():
        raise CodegenError("sfjm codegen: --out is empty; give a folder (or leave --out out for generated/c)")
    target = DEFAULT_OUT if out is None else Path(out)
    if target.exists() and not target.is_dir():
        raise CodegenError(f"sfjm codegen: --out {str(target)!r} exists and is not a folder")
    if check:
        problems = check_generated(target)
        if problems:
            print(f"sfjm codegen --check: {target} is out of date ({len(problems)} file(s)); "
                  f"run `sfjm codegen{'' if out is None else ' --out ' + str(out)}`:", file=sys.stderr)
            for p in problems:
                print(f"  {p}", file=sys.stderr)
            return 1
        print(f"sfjm codegen --check: {target} is up to date")
        return 0
    files = generate(output_dir(target, "sfjm codegen"))
    print(f"sfjm codegen: wrote {len(files)} files to {target}")
    return 0
