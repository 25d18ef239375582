"""FMU descriptions as data: variables, units, and the XML files written from them.

An :class:`FmuSpec` holds everything that differs between the sfjm FMUs: the variables
(value references are assigned here, in declaration order, from 1; value reference 0 is
``time`` in FMI 3.0 and unused in FMI 2.0), the CasADi functions to generate, the thin
``model.c`` hooks and the output dependencies (computed from CasADi sparsity by the
caller, never written by hand).  ``modelDescription.xml``, ``buildDescription.xml`` and
``config.h`` are rendered from it.
"""

from __future__ import annotations

import hashlib
import math
import uuid
from dataclasses import dataclass, field
from typing import Literal
from xml.sax.saxutils import quoteattr

import casadi as cs

from sfjm_sym.core.errors import SfjmError

__all__ = ["AUTHOR", "DISPLAY_UNITS", "LICENSE", "UNITS", "FmuSpec", "SpecError", "Var", "sfjm_version", "vr_macro"]

FmiKind = Literal["fmi2-cs", "fmi2-me", "fmi3-cs", "fmi3-me"]

#: author and license fields of every model description (the project's, pyproject.toml)
AUTHOR = "sfjm-sym authors"
LICENSE = "MIT (generated code); FMI headers: 2-clause BSD (Modelica Association)"


class SpecError(SfjmError, ValueError):
    """An FMU description is inconsistent (raised before anything is written)."""


#: SI base-unit exponents of every unit an sfjm FMU uses (FMI <BaseUnit> attributes).
UNITS: dict[str, dict[str, int]] = {
    "s": {"s": 1},
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
    "V": {"kg": 1, "m": 2, "s": -3, "A": -1},
    "1": {},
    "N.m/rad": {"kg": 1, "m": 2, "s": -2, "rad": -1},
    "kg.m2": {"kg": 1, "m": 2},
    "1/s": {"s": -1},
    "1/s2": {"s": -2},
    "V/s": {"kg": 1, "m": 2, "s": -4, "A": -1},
    "rad/(V.s2)": {"rad": 1, "kg": -1, "m": -2, "s": 1, "A": 1},
}

#: display units (name, factor: display = factor * value) of the angular units
DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    "rad": ("deg", 180.0 / math.pi),
    "rad/s": ("deg/s", 180.0 / math.pi),
    "rad/s2": ("deg/s2", 180.0 / math.pi),
}


def sfjm_version() -> str:
    """The installed sfjm-sym version (``sfjm_sym.__version__``, read from the package metadata: importing
    ``sfjm_sym`` itself here would close an import cycle through ``sfjm_sym.api``).

    Returns
    -------
    str
        For example ``"0.2.0"``; ``"unknown"`` in a source tree that is not installed.

    Examples
    --------
    >>> sfjm_version().count(".") >= 1 or sfjm_version() == "unknown"
    True
    """
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("sfjm-sym")
    except PackageNotFoundError:  # pragma: no cover - source checkout without install
        return "unknown"


def vr_macro(name: str) -> str:
    """The C macro of a variable's value reference in ``config.h``: ``VR_`` + ``name`` with every
    character that is not a letter or digit replaced by ``_``.

    Parameters
    ----------
    name : str
        An FMU variable name.

    Returns
    -------
    str
        The macro name.

    Examples
    --------
    >>> vr_macro("z_v_hat"), vr_macro("der(theta_m)")
    ('VR_z_v_hat', 'VR_der_theta_m_')
    """
    return "VR_" + "".join(ch if ch.isalnum() else "_" for ch in name)


@dataclass
class Var:
    """One scalar model variable."""

    name: str
    causality: str  # parameter | input | output | local | independent
    variability: str  # fixed | tunable | continuous | discrete
    description: str
    unit: str | None = None
    start: float | bool | None = None
    initial: str | None = None  # None: the FMI default for (causality, variability)
    type: str = "Float64"  # Float64 | Boolean
    derivative_of: str | None = None  # ME: name of the state this is the derivative of
    guard: float = 0.0  # > 0: a guarded input: a value that is not finite or beyond ±guard is stored with a warning
    min: float | None = None
    max: float | None = None
    nominal: float | None = None
    vr: int = -1

    def settable(self, kind: FmiKind) -> str:
        """C mask of the instance states in which fmiXSet* may write this variable."""
        cs_ = kind.endswith("-cs")
        if self.causality == "parameter" and self.variability == "fixed":
            return "Instantiated | InitializationMode"
        if self.causality == "parameter" and self.variability == "tunable":
            return "Instantiated | InitializationMode | " + ("StepComplete" if cs_ else "EventMode")
        if self.causality == "input":
            return "Instantiated | InitializationMode | " + (
                "StepComplete" if cs_ else "EventMode | ContinuousTimeMode"
            )
        if self.initial in ("exact", "approx"):
            return "Instantiated | InitializationMode"
        return "0"


@dataclass
class FmuSpec:
    """One FMU: identity, variables, CasADi functions and model hooks."""

    identifier: str
    kind: FmiKind
    description: str
    variables: list[Var]
    functions: list[cs.Function]
    model_c: str
    stop_time: float
    step: float | None = None  # CS: fixed internal step (s)
    #: output name -> names of the inputs (CS) or knowns (ME) it depends on; None: all
    dependencies: dict[str, list[str] | None] = field(default_factory=dict)
    derivative_dependencies: dict[str, list[str] | None] = field(default_factory=dict)
    provenance: str = ""
    tolerance: float | None = 1e-8
    #: initial unknown name -> the knowns (inputs, exact start values, parameters) it depends on; None: all
    initial_dependencies: dict[str, list[str] | None] = field(default_factory=dict)
    substeps: bool = False  #: CS: any communication step (pieces of a sample: model_substep)
    directional: bool = False  #: ME: model_directional (CasADi forward mode)
    #: what a communication step does (into the description of a CS FMU)
    timing: str = ""

    def __post_init__(self) -> None:
        first = 1
        names = set()
        for i, v in enumerate(self.variables):
            v.vr = first + i
            if v.name in names:
                raise SpecError(f"{self.identifier}: duplicate variable name {v.name!r}")
            names.add(v.name)
            if v.unit is not None and v.unit not in UNITS:
                raise SpecError(f"{self.identifier}: variable {v.name!r} has unit {v.unit!r} missing from UNITS")
            if v.causality in ("parameter", "input") or v.initial in ("exact", "approx"):
                if v.start is None:
                    raise SpecError(f"{self.identifier}: variable {v.name!r} needs a start value")
        for v in self.variables:
            if v.derivative_of is not None and v.derivative_of not in names:
                raise SpecError(f"{self.identifier}: {v.name!r} is the derivative of unknown {v.derivative_of!r}")

    # ------------------------------------------------------------------ lookups
    def var(self, name: str) -> Var:
        """The variable called ``name`` (a :class:`SpecError` naming it if there is none)."""
        for v in self.variables:
            if v.name == name:
                return v
        raise SpecError(f"{self.identifier}: no variable {name!r}")

    def vr(self, name: str) -> int:
        """The value reference of the variable ``name``."""
        return self.var(name).vr

    @property
    def n_vr(self) -> int:
        return len(self.variables) + 1

    @property
    def states(self) -> list[Var]:
        derived = {v.derivative_of for v in self.variables if v.derivative_of}
        return [v for v in self.variables if v.name in derived]

    @property
    def derivatives(self) -> list[Var]:
        return [v for v in self.variables if v.derivative_of]

    @property
    def units(self) -> list[str]:
        used = {v.unit for v in self.variables if v.unit}
        if self.fmi3:
            used.add("s")
        return sorted(used)

    @property
    def fmi3(self) -> bool:
        return self.kind.startswith("fmi3")

    @property
    def is_cs(self) -> bool:
        return self.kind.endswith("-cs")

    @property
    def interface(self) -> str:
        """``"CS"`` or ``"ME"``."""
        return "CS" if self.is_cs else "ME"

    @property
    def fmi_version(self) -> str:
        return "3.0" if self.fmi3 else "2.0"

    @property
    def source_file(self) -> str:
        return f"{self.identifier}.c"

    @property
    def casadi_file(self) -> str:
        return f"{self.identifier}_casadi.c"

    # ------------------------------------------------------------------ work sizes
    def work_sizes(self) -> dict[str, int]:
        """The largest CasADi work-array sizes (arg, res, iw, w) over the FMU's functions, for ``config.h``."""
        sz = {"SZ_ARG": 1, "SZ_RES": 1, "SZ_IW": 0, "SZ_W": 0}
        for f in self.functions:
            sz["SZ_ARG"] = max(sz["SZ_ARG"], int(f.sz_arg()))
            sz["SZ_RES"] = max(sz["SZ_RES"], int(f.sz_res()))
            sz["SZ_IW"] = max(sz["SZ_IW"], int(f.sz_iw()))
            sz["SZ_W"] = max(sz["SZ_W"], int(f.sz_w()))
        return sz

    # ------------------------------------------------------------------ XML
    def _token(self, body: str) -> str:
        return "{" + str(uuid.UUID(hashlib.sha256(body.encode()).hexdigest()[:32])) + "}"

    def model_description(self) -> tuple[str, str]:
        """``(modelDescription.xml text, instantiation token)``; the token hashes the rest."""
        body = self._model_description("@TOKEN@")
        token = self._token(body)
        return body.replace("@TOKEN@", token), token

    def _unit_definitions(self) -> list[str]:
        out = ["  <UnitDefinitions>"]
        for u in self.units:
            exps = " ".join(f'{k}="{e}"' for k, e in UNITS[u].items())
            display = ""
            if u in DISPLAY_UNITS:
                dn, factor = DISPLAY_UNITS[u]
                display = f'<DisplayUnit name="{dn}" factor="{factor!r}"/>'
            out.append(f"    <Unit name={quoteattr(u)}><BaseUnit{(' ' + exps) if exps else ''}/>{display}</Unit>")
        out.append("  </UnitDefinitions>")
        return out

    def _model_description(self, token: str) -> str:
        tool = f"sfjm-sym {sfjm_version()} sfjm_codegen.fmu (CasADi {cs.CasadiMeta.version()})"
        description = self.description + (f"; {self.timing}" if self.timing else "")
        common = (
            f'fmiVersion="{self.fmi_version}" modelName="{self.identifier}" '
            f"description={quoteattr(description)} author={quoteattr(AUTHOR)} "
            f'version="{sfjm_version()}" license={quoteattr(LICENSE)} '
            f"generationTool={quoteattr(tool)} "
            'variableNamingConvention="structured"'
        )
        state = "true"  # every sfjm FMU saves and restores its state (fmu_common.h)
        lines = ['<?xml version="1.0" encoding="UTF-8"?>']
        dd = "true" if self.directional else "false"
        if not self.fmi3:
            lines.append(f'<fmiModelDescription {common} guid="{token}" numberOfEventIndicators="0">')
            flags = (
                f'canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="{state}" '
                f'canSerializeFMUstate="{state}" providesDirectionalDerivative="{dd}"'
            )
            if self.is_cs:
                variable = "true" if self.substeps else "false"
                lines.append(
                    f'  <CoSimulation modelIdentifier="{self.identifier}" '
                    f'canHandleVariableCommunicationStepSize="{variable}" {flags}>'
                )
                tag = "CoSimulation"
            else:
                lines.append(
                    f'  <ModelExchange modelIdentifier="{self.identifier}" completedIntegratorStepNotNeeded="true" '
                    f"{flags}>"
                )
                tag = "ModelExchange"
            lines.append("    <SourceFiles>")
            lines.append(f'      <File name="{self.source_file}"/>')
            lines.append("    </SourceFiles>")
            lines.append(f"  </{tag}>")
        else:
            lines.append(f'<fmiModelDescription {common} instantiationToken="{token}">')
            flags = (
                f'canGetAndSetFMUState="{state}" canSerializeFMUState="{state}" '
                f'providesDirectionalDerivatives="{dd}" providesAdjointDerivatives="false"'
            )
            if self.is_cs:
                variable = "true" if self.substeps else "false"
                lines.append(
                    f'  <CoSimulation modelIdentifier="{self.identifier}" {flags} '
                    f'canHandleVariableCommunicationStepSize="{variable}" fixedInternalStepSize="{self.step!r}" '
                    'hasEventMode="false"/>'
                )
            else:
                lines.append(
                    f'  <ModelExchange modelIdentifier="{self.identifier}" {flags} '
                    'needsCompletedIntegratorStep="false"/>'
                )
        lines += self._unit_definitions()
        lines += [
            "  <LogCategories>",
            '    <Category name="logEvents" description="Time events (scenario switches)"/>',
            '    <Category name="logStatusWarning" description="Warnings: rejected (implausible) inputs"/>',
            '    <Category name="logStatusError" description="Errors: bad value references, call order, '
            'invalid values"/>',
            "  </LogCategories>",
        ]
        exp = f'  <DefaultExperiment startTime="0" stopTime="{self.stop_time!r}"'
        if self.tolerance is not None:
            exp += f' tolerance="{self.tolerance!r}"'
        if self.step is not None:
            exp += f' stepSize="{self.step!r}"'
        lines.append(exp + "/>")
        lines.append("  <ModelVariables>")
        if not self.fmi3:
            lines += self._variables_fmi2()
        else:
            lines += self._variables_fmi3()
        lines.append("  </ModelVariables>")
        lines += self._structure()
        lines.append("</fmiModelDescription>")
        return "\n".join(lines) + "\n"

    @staticmethod
    def _fmt(value: float | bool) -> str:
        if isinstance(value, bool):
            return "true" if value else "false"
        return repr(float(value))

    def _value_attrs(self, v: Var) -> str:
        """unit, displayUnit, min, max, nominal of a Float64 variable (FMI 2 and 3 spell them alike)."""
        out = ""
        if v.unit is not None:
            out += f" unit={quoteattr(v.unit)}"
            if v.unit in DISPLAY_UNITS:
                out += f' displayUnit="{DISPLAY_UNITS[v.unit][0]}"'
        for attr in ("min", "max", "nominal"):
            value = getattr(v, attr)
            if value is not None:
                out += f' {attr}="{float(value)!r}"'
        return out

    def _variables_fmi2(self) -> list[str]:
        out = []
        for i, v in enumerate(self.variables, start=1):
            attrs = (
                f'name={quoteattr(v.name)} valueReference="{v.vr}" description={quoteattr(v.description)} '
                f'causality="{v.causality}" variability="{v.variability}"'
            )
            if v.initial is not None:
                attrs += f' initial="{v.initial}"'
            tag = "Real" if v.type == "Float64" else "Boolean"
            inner = ""
            if v.type == "Float64" and v.derivative_of is not None:
                inner += f' derivative="{self.vr(v.derivative_of)}"'
            if v.start is not None:
                inner += f' start="{self._fmt(v.start)}"'
            if v.type == "Float64":
                inner += self._value_attrs(v)
            out.append(f"    <!-- index {i} -->")
            out.append(f"    <ScalarVariable {attrs}>")
            out.append(f"      <{tag}{inner}/>")
            out.append("    </ScalarVariable>")
        return out

    def _variables_fmi3(self) -> list[str]:
        out = [
            '    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" '
            'description="Simulation time" unit="s"/>'
        ]
        for v in self.variables:
            attrs = (
                f'name={quoteattr(v.name)} valueReference="{v.vr}" description={quoteattr(v.description)} '
                f'causality="{v.causality}" variability="{v.variability}"'
            )
            if v.initial is not None:
                attrs += f' initial="{v.initial}"'
            if v.start is not None:
                attrs += f' start="{self._fmt(v.start)}"'
            if v.type == "Float64":
                attrs += self._value_attrs(v)
            if v.derivative_of is not None:
                attrs += f' derivative="{self.vr(v.derivative_of)}"'
            out.append(f"    <{v.type} {attrs}/>")
        return out

    def _deps(self, names: list[str] | None) -> str:
        if names is None:
            return ""
        # FMI 2.0 wants 1-based indices into ModelVariables, FMI 3.0 value references: here they are the
        # same numbers (value references start at 1, in ModelVariables order)
        vrs = [str(self.vr(n)) for n in names]
        return f' dependencies="{" ".join(vrs)}"' + (
            f' dependenciesKind="{" ".join("dependent" for _ in vrs)}"' if vrs else ""
        )

    def _structure(self) -> list[str]:
        outputs = [v for v in self.variables if v.causality == "output"]
        initial = [
            v
            for v in self.variables
            if (v.causality == "output" and v.initial in (None, "calculated", "approx")) or v.derivative_of is not None
        ]
        out = ["  <ModelStructure>"]
        if not self.fmi3:
            out.append("    <Outputs>")
            for v in outputs:
                out.append(f'      <Unknown index="{v.vr}"{self._deps(self.dependencies.get(v.name))}/>')
            out.append("    </Outputs>")
            if self.derivatives:
                out.append("    <Derivatives>")
                for v in self.derivatives:
                    out.append(f'      <Unknown index="{v.vr}"{self._deps(self.derivative_dependencies.get(v.name))}/>')
                out.append("    </Derivatives>")
            if initial:
                out.append("    <InitialUnknowns>")
                for v in initial:
                    out.append(f'      <Unknown index="{v.vr}"{self._deps(self.initial_dependencies.get(v.name))}/>')
                out.append("    </InitialUnknowns>")
        else:
            for v in outputs:
                out.append(f'    <Output valueReference="{v.vr}"{self._deps(self.dependencies.get(v.name))}/>')
            for v in self.derivatives:
                out.append(
                    f'    <ContinuousStateDerivative valueReference="{v.vr}"'
                    f"{self._deps(self.derivative_dependencies.get(v.name))}/>"
                )
            for v in initial:
                out.append(
                    f'    <InitialUnknown valueReference="{v.vr}"{self._deps(self.initial_dependencies.get(v.name))}/>'
                )
        out.append("  </ModelStructure>")
        return out

    def build_description(self) -> str:
        """``sources/buildDescription.xml`` (FMI 3.0 format, read by fmpy's build tooling)."""
        return (
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            '<fmiBuildDescription fmiVersion="3.0">\n'
            f'  <BuildConfiguration modelIdentifier="{self.identifier}" '
            f'description="single translation unit: glue + model + CasADi code">\n'
            '    <SourceFileSet language="C99" compilerOptions="-O2 -fvisibility=hidden -ffp-contract=off">\n'
            f'      <SourceFile name="{self.source_file}"/>\n'
            "    </SourceFileSet>\n"
            '    <Library name="m" external="true" description="C math library (link with -lm)"/>\n'
            "  </BuildConfiguration>\n"
            "</fmiBuildDescription>\n"
        )

    # ------------------------------------------------------------------ C
    def config_h(self, token: str) -> str:
        """The FMU's ``config.h``: identity (``token``), sizes, value references and variable table for the C layer."""
        sz = self.work_sizes()
        lines = [
            f"/* config.h of {self.identifier}: generated by sfjm_codegen.fmu from the sfjm-sym registry. */",
            f"/* {self.provenance} */" if self.provenance else "",
            "#ifndef SFJM_FMU_CONFIG_H",
            "#define SFJM_FMU_CONFIG_H",
            "",
            "#define casadi_real double",
            "#define casadi_int long long int",
            "",
            f'#define MODEL_IDENTIFIER "{self.identifier}"',
            f'#define INSTANTIATION_TOKEN "{token}"',
            f"#define N_VR {self.n_vr}",
        ]
        for k, size in sz.items():
            lines.append(f"#define {k} {size}")
        lines.append(f"#define INTERFACE_CS {int(self.is_cs)}")
        lines.append(f"#define SUBSTEPS {int(self.substeps)}")
        lines.append(f"#define HAS_DIRECTIONAL {int(self.directional)}")
        if self.step is not None:
            lines.append(f"#define FIXED_SOLVER_STEP {self.step!r}")
        lines.append("")
        lines.append("/* value references */")
        if self.fmi3:
            lines.append("#define VR_time 0")
        for v in self.variables:
            lines.append(f"#define {vr_macro(v.name)} {v.vr}  /* {v.name} */")
        lines.append("")
        if not self.is_cs:
            lines.append(f"#define NX {len(self.states)}")
            lines.append("static const unsigned STATE_VR[NX] = {" + ", ".join(str(v.vr) for v in self.states) + "};")
            by_state = {v.derivative_of: v for v in self.derivatives}
            lines.append(
                "static const unsigned DER_VR[NX] = {" + ", ".join(str(by_state[s.name].vr) for s in self.states) + "};"
            )
            lines.append(
                "static const double STATE_NOMINAL[NX] = {"
                + ", ".join(repr(float(s.nominal or 1.0)) for s in self.states)
                + "};"
            )
            lines.append("")
        lines.append(
            "/* variable table indexed by value reference: name, type, settable-in states, start, kind, guard"
            " (> 0: plausibility bound of a guarded input) */"
        )
        lines.append("#define VAR_TABLE { \\")
        if self.fmi3:
            lines.append('    {"time", TYPE_FLOAT64, 0, 0.0, "independent", 0.0}, \\')
        else:
            lines.append('    {NULL, TYPE_FLOAT64, 0, 0.0, "", 0.0}, \\')
        for v in self.variables:
            start = 0.0 if v.start is None else float(v.start)
            typ = "TYPE_FLOAT64" if v.type == "Float64" else "TYPE_BOOLEAN"
            lines.append(
                f'    {{"{v.name}", {typ}, {v.settable(self.kind)}, {start!r}, "{v.causality}, {v.variability}", '
                f"{float(v.guard)!r}}}, \\"
            )
        lines.append("}")
        lines += ["", "#endif", ""]
        return "\n".join(lines)

    def unit_c(self) -> str:
        """The single translation unit: model code hidden, only fmi* exported."""
        glue = "fmi3.c" if self.fmi3 else "fmi2.c"
        return (
            f"/* {self.source_file}: the whole FMU {self.identifier} as one translation unit.\n"
            " * Everything but the fmi* functions has hidden visibility (GCC/Clang), so two sfjm FMUs\n"
            " * loaded into one process cannot interfere.  Build: cc -shared -fPIC -O2 this file -lm. */\n"
            "/* system headers first: declared outside the hidden region, libc/libm stay external */\n"
            "#include <math.h>\n#include <stdarg.h>\n#include <stdio.h>\n#include <stdlib.h>\n#include <string.h>\n"
            '#include "config.h"\n'
            "#if defined(__GNUC__)\n#pragma GCC visibility push(hidden)\n#endif\n"
            f'#include "{self.casadi_file}"\n'
            '#include "fmu_common.h"\n'
            '#include "model.c"\n'
            "#if defined(__GNUC__)\n#pragma GCC visibility pop\n#endif\n"
            f'#include "{glue}"\n'
        )
