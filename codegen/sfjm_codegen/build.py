"""Build the embedded C: where it goes, for which plant and tuning, and whether a copy is current.

:func:`write_c` and :func:`check_c` are the library calls behind ``sfjm codegen`` (which only
prints).  Output folders: in a source checkout the default is the committed ``generated/c``
(the default build, checked byte for byte in CI); an installed copy has no such folder, so there
the caller must name one (``--out``): nothing is ever written into site-packages.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any

from .options import CodegenError, output_dir

__all__ = ["check_c", "default_out", "registry_for", "source_checkout", "target_dir", "write_c"]


def source_checkout() -> Path | None:
    """The repository root if this package runs from a source checkout, else None.

    Returns
    -------
    Path or None
        The folder holding ``pyproject.toml`` (project ``sfjm-sym``) and ``generated/`` next to
        ``codegen/``; None for an installed copy (wheel, ``pip install .``).

    Examples
    --------
    >>> root = source_checkout()
    >>> root is None or (root / "generated").is_dir()
    True
    """
    root = Path(__file__).resolve().parents[2]
    pyproject = root / "pyproject.toml"
    if not (pyproject.is_file() and (root / "generated").is_dir() and (root / "codegen").is_dir()):
        return None
    return root if 'name = "sfjm-sym"' in pyproject.read_text(errors="replace") else None


def default_out(kind: str, command: str) -> Path:
    """The default output folder ``generated/<kind>`` of a source checkout.

    Parameters
    ----------
    kind : {"c", "fmu"}
        Which sources.
    command : str
        The command, for the message (e.g. ``"sfjm codegen"``).

    Returns
    -------
    Path
        ``<checkout>/generated/<kind>``.

    Raises
    ------
    CodegenError
        In an installed copy (there is no committed folder to write into): give ``--out``.
    """
    root = source_checkout()
    if root is None:
        raise CodegenError(
            f"{command}: give --out DIR (an installed sfjm-sym has no generated/ folder of its own; "
            "the default generated/ exists only in a source checkout)"
        )
    return root / "generated" / kind


def registry_for(params: Any = None, tuning: Any = None) -> Any:
    """The :class:`~sfjm_sym.embedded.registry.EmbeddedSet` of a plant and tuning (None, None: the default).

    Parameters
    ----------
    params : str, Path, Params or None
        A preset, a parameter file or a :class:`~sfjm_sym.model.params.Params`; None: the registry's preset.
    tuning : str, Path, Tuning or None
        A tuning file or a :class:`~sfjm_sym.control.tuning.Tuning`; None: the plant's default tuning.

    Returns
    -------
    EmbeddedSet or None
        None for the default build (preset and tuning of :mod:`sfjm_sym.embedded.registry`).
    """
    from sfjm_sym.control.tuning import Tuning, load_tuning, tuning_for
    from sfjm_sym.embedded.registry import EMBEDDED_PRESET, embedded_set
    from sfjm_sym.model.params import load_params

    if params is None and tuning is None:
        return None
    p = load_params(EMBEDDED_PRESET if params is None else params)
    t = tuning if tuning is None or isinstance(tuning, Tuning) else load_tuning(tuning, base=tuning_for(p), params=p)
    return embedded_set(p, tuning=t)


def target_dir(out: str | Path | None, es: Any, command: str, kind: str = "c") -> Path:
    """The output folder of a build: ``out``, or the source checkout's ``generated/<kind>`` for the default build.

    Parameters
    ----------
    out : str, Path or None
        The ``--out`` folder (not created here).
    es : EmbeddedSet or None
        None for the default build; a non-default build needs ``out``.
    command : str
        Named in the messages.
    kind : {"c", "fmu"}
        Which committed folder is the default.

    Returns
    -------
    Path
        The folder to write into.

    Raises
    ------
    CodegenError
        Empty ``out``, a file at ``out``, a non-default build without ``out``, or no ``out`` outside a checkout.
    """
    if out is not None and not str(out).strip():
        raise CodegenError(f"{command}: --out is empty; give a folder")
    if out is None:
        if es is not None:
            raise CodegenError(
                f"{command}: --params/--tuning need --out DIR (the committed generated/ sources are the default build)"
            )
        return default_out(kind, command)
    target = Path(out)
    if target.exists() and not target.is_dir():
        raise CodegenError(f"{command}: --out {str(target)!r} exists and is not a folder")
    return target


def write_c(out: str | Path | None = None, es: Any = None, command: str = "sfjm codegen") -> list[Path]:
    """Write the embedded C of ``es`` into ``out``.

    Parameters
    ----------
    out : str, Path or None
        Output folder (created if needed); None: ``generated/c`` of a source checkout (default build only).
    es : EmbeddedSet or None
        From :func:`registry_for`; None: the default build.
    command : str
        Named in error messages.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    CodegenError
        Bad ``out``, or a non-default build without ``out``, or no ``out`` in an installed copy.
    """
    from .c_emit import generate

    return generate(output_dir(target_dir(out, es, command), command), es=es)


def check_c(out: str | Path | None = None, es: Any = None, command: str = "sfjm codegen") -> tuple[Path, list[str]]:
    """Regenerate into a temporary folder and list the problems with ``out`` (empty when current).

    Parameters
    ----------
    out, es, command
        As for :func:`write_c`.

    Returns
    -------
    (Path, list of str)
        The folder checked and one readable string per problem: a file that differs, is missing,
        or is stale (present but no longer generated; only files recorded in ``out``'s
        MANIFEST.json count as stale).
    """
    from .c_emit import generate

    target = target_dir(out, es, command)
    problems = []
    with tempfile.TemporaryDirectory() as tmp:
        fresh = {p.name: p.read_bytes() for p in generate(tmp, es=es)}
    for name, data in sorted(fresh.items()):
        have = target / name
        if not have.exists():
            problems.append(f"{name}: missing")
        elif have.read_bytes() != data:
            problems.append(f"{name}: differs")
    man = target / "MANIFEST.json"
    if man.exists():
        try:
            recorded = json.loads(man.read_text()).get("files", {})
        except ValueError:
            recorded = {}
        problems += [
            f"{name}: stale (no longer generated)"
            for name in sorted(recorded)
            if name not in fresh and (target / name).exists()
        ]
    return target, problems
