"""Emit the sources of every FMU and build the archives (the library call behind ``sfjm fmu``).

Output folders: in a source checkout the defaults are the committed ``generated/fmu`` (sources)
and ``build/fmu`` (archives, git-ignored); an installed copy needs an output folder (sources and
archives both go there), never site-packages.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["BuiltFmu", "build_all", "build_fmus"]


@dataclass(frozen=True)
class BuiltFmu:
    """One built FMU: its archive, its sources and what its model description says.

    ``archive`` (also ``path``) is the ``.fmu``; ``sources`` its folder of sources and model description;
    ``fmi_version`` "2.0" or "3.0"; ``interface`` "CS" or "ME"; the counts of variables, parameters and
    tunable parameters.
    """

    archive: Path
    sources: Path
    fmi_version: str
    interface: str  #: "CS" or "ME"
    n_variables: int
    n_parameters: int = 0
    n_tunable: int = 0

    @property
    def path(self) -> Path:
        """The ``.fmu`` archive (the same as :attr:`archive`)."""
        return self.archive

    @property
    def identifier(self) -> str:
        """The model identifier (the archive's stem)."""
        return self.archive.stem


def build_all(sources: str | Path, archives: str | Path, es: Any = None) -> list[Path]:
    """Emit every FMU's sources into ``sources`` and build ``<archives>/<id>.fmu``.

    Parameters
    ----------
    sources, archives : str or Path
        Output folders.
    es : EmbeddedSet or None
        The registry to wrap (None: the default build).

    Returns
    -------
    list of Path
        The archives.
    """
    from .emit import build_fmu, emit_fmu
    from .models import all_specs

    out = []
    for spec in all_specs(es):
        emitted = emit_fmu(spec, sources)
        out.append(build_fmu(emitted, archives))
    return out


def build_fmus(
    out: str | Path | None = None,
    es: Any = None,
    command: str = "sfjm fmu",
    platforms: Sequence[str] | None = None,
) -> list[BuiltFmu]:
    """Build all FMUs of ``es``: sources and archives into ``out``, and the SSP package of the loop.

    Every archive gets a binary per platform in ``platforms``, cross-compiled from its ``sources/``
    by :func:`sfjm_codegen.fmu.platforms.add_platform_binaries` (docs/fmu-platforms.md); with no
    platform it keeps the host compiler's binary.  ``sfjm_closed_loop.ssp``
    (:func:`sfjm_codegen.fmu.ssp.write_ssp`, docs/ssp.md) wires the plant, controller and reference
    FMUs next to them.

    Parameters
    ----------
    out : str, Path or None
        Output folder for sources and archives; None: ``generated/fmu`` and ``build/fmu`` of a
        source checkout (the default build only).
    es : EmbeddedSet or None
        From :func:`sfjm_codegen.build.registry_for`; None: the default build.
    command : str
        Named in error messages.
    platforms : sequence of str or None
        FMI 3 platform tuples from :data:`~sfjm_codegen.fmu.platforms.ALL_PLATFORMS`; None: all of them;
        empty: the host compiler's binary only.

    Returns
    -------
    list of BuiltFmu
        One per FMU, in build order (:func:`sfjm_codegen.fmu.models.all_specs`); ``.path`` is the archive.

    Raises
    ------
    CodegenError
        Bad ``out``, a non-default build without ``out``, no ``out`` in an installed copy.
    BuildError
        The C compiler failed (its output in the message), or a cross build did.
    PlatformError
        An unknown platform.
    """
    from fmpy import read_model_description

    from ..build import target_dir
    from ..options import output_dir

    sources = target_dir(out, es, command, "fmu")
    if out is None:
        archives = sources.parent.parent / "build" / "fmu"
    else:
        sources = archives = output_dir(sources, command)
    from .platforms import ALL_PLATFORMS, add_platform_binaries, check_platforms
    from .ssp import write_ssp

    # checked before any compilation (a bad name is one line, not an error after the host build)
    targets = ALL_PLATFORMS if platforms is None else (check_platforms(platforms) if platforms else ())
    fmus = build_all(sources, archives, es)
    for f in fmus if targets else ():
        add_platform_binaries(f, targets)
    write_ssp(archives, archives / "sfjm_plant.fmu", archives / "sfjm_controller.fmu", archives / "sfjm_reference.fmu")
    built = []
    for f in fmus:
        md = read_model_description(str(f))
        params = [v for v in md.modelVariables if v.causality == "parameter"]
        built.append(
            BuiltFmu(
                f,
                sources / f.stem,
                md.fmiVersion,
                "CS" if md.coSimulation else "ME",
                len(md.modelVariables),
                len(params),
                sum(v.variability == "tunable" for v in params),
            )
        )
    return built
