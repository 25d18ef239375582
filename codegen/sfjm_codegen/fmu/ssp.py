"""SSP 1.0 package of the closed loop: plant, controller and reference co-simulation FMUs wired together.

:func:`write_ssp` writes ``<out>/sfjm_closed_loop.ssp``: ``SystemStructure.ssd`` (the three FMI 2.0
co-simulation FMUs as components under ``resources/``, every input, output and parameter as a typed
connector with its unit, the unit definitions, the connections ``controller.u -> plant.u``,
``plant.y_* -> controller.y_*`` and ``reference.*_ref* -> controller.*_ref*``, names from
:mod:`sfjm_sym.core.layout`) and ``resources/parameters.ssv`` (every parameter's value, bound to the
system). Everything is read from the FMUs' model descriptions; the zip is reproducible.

:func:`run_ssp` is a small co-simulation master for such a package (FMPy's ``simulate_ssp`` ignores
the ``.ssv`` bindings and feeds every input from the previous step): it applies the parameter
bindings and, at every communication point, evaluates the components in the order of their direct
feedthrough (reference, plant output, controller), then steps all of them. See ``docs/ssp.md``.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sfjm_sym.core.layout import R, U, Y

from ..options import CodegenError
from .platforms import write_zip

__all__ = ["COMPONENTS", "SSP_NAME", "SspError", "connections", "run_ssp", "write_ssp"]

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
#: the package's file name (without ``.ssp``)
SSP_NAME = "sfjm_closed_loop"
#: component names in the package, in the order of the signal flow
COMPONENTS: tuple[str, ...] = ("reference", "controller", "plant")
SSV_PATH = "resources/parameters.ssv"
_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_MAX_STEPS = 10_000_000


class SspError(CodegenError):
    """A component FMU that does not fit the package, a bad parameter, or a package the master cannot run."""


def connections() -> list[tuple[str, str, str, str]]:
    """The package's connections ``(start element, start connector, end element, end connector)``.

    Returns
    -------
    list of tuple of str
        ``controller.u -> plant.u``, ``plant.y_<x> -> controller.y_<x>`` (4) and
        ``reference.<r> -> controller.<r>`` (8), with the names of the signal table.

    Examples
    --------
    >>> connections()[:2]
    [('controller', 'u', 'plant', 'u'), ('plant', 'y_theta_m', 'controller', 'y_theta_m')]
    """
    out = [("controller", n, "plant", n) for n in U.fmu_names]
    out += [("plant", n, "controller", n) for n in Y.fmu_names]
    out += [("reference", n, "controller", n) for n in R.fmu_names]
    return out


# ------------------------------------------------------------------ reading the component FMUs
@dataclass(frozen=True)
class _Var:
    name: str
    causality: str
    type: str  # Real, Integer, Boolean, String
    unit: str | None
    start: str | None


@dataclass(frozen=True)
class _Fmu:
    path: Path
    variables: dict[str, _Var]
    units: dict[str, dict[str, float]]
    stop_time: float | None  # DefaultExperiment


def _type(t: str) -> str | None:
    if t in ("Real", "Float64", "Float32"):
        return "Real"
    if t in ("Boolean", "String"):
        return t
    if t == "Integer" or t.startswith(("Int", "UInt")):
        return "Integer"
    return None  # enumerations, binaries, clocks: not connectors of this package


def _read_fmu(path: str | os.PathLike, role: str) -> _Fmu:
    from fmpy import read_model_description

    p = Path(path)
    if not p.is_file() or not zipfile.is_zipfile(p):
        raise SspError(f"{role} FMU {str(p)!r}: no such file, or not an FMU archive")
    try:
        md = read_model_description(str(p), validate=False)
    except Exception as exc:  # fmpy raises bare exceptions on a bad model description
        raise SspError(f"{role} FMU {str(p)!r}: cannot read its modelDescription.xml: {exc}") from None
    if md.fmiVersion != "2.0" or md.coSimulation is None:
        raise SspError(
            f"{role} FMU {str(p)!r} is FMI {md.fmiVersion} {'CS' if md.coSimulation else 'ME'}; "
            "an SSP 1.0 package needs FMI 2.0 co-simulation FMUs"
        )
    variables = {}
    for v in md.modelVariables:
        t = _type(v.type)
        if t is not None and v.causality in ("input", "output", "parameter"):
            variables[v.name] = _Var(v.name, v.causality, t, v.unit if t == "Real" else None, v.start)
    units = {
        u.name: {b: float(getattr(u.baseUnit, b) or 0) for b in (*_BASE, "factor", "offset")}
        for u in md.unitDefinitions
    }
    exp = md.defaultExperiment
    stop = None if exp is None or exp.stopTime is None else float(exp.stopTime)
    return _Fmu(p, variables, units, stop)


def _check_connections(fmus: Mapping[str, _Fmu]) -> None:
    for a, ca, b, cb in connections():
        va, vb = fmus[a].variables.get(ca), fmus[b].variables.get(cb)
        if va is None or va.causality != "output":
            raise SspError(f"{a} FMU {str(fmus[a].path)!r} has no output {ca!r} (needed for {a}.{ca} -> {b}.{cb})")
        if vb is None or vb.causality != "input":
            raise SspError(f"{b} FMU {str(fmus[b].path)!r} has no input {cb!r} (needed for {a}.{ca} -> {b}.{cb})")
        if (va.type, va.unit) != (vb.type, vb.unit):
            raise SspError(f"{a}.{ca} ({va.type} {va.unit}) and {b}.{cb} ({vb.type} {vb.unit}) do not match")


def _units(fmus: Mapping[str, _Fmu]) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for role, f in fmus.items():
        for name, base in f.units.items():
            if out.setdefault(name, base) != base:
                raise SspError(f"unit {name!r} is defined differently in the {role} FMU {str(f.path)!r}")
    return dict(sorted(out.items()))


# ------------------------------------------------------------------ writing
def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _units_element(prefix: str, units: Mapping[str, Mapping[str, float]], used: set[str]) -> ET.Element:
    el = ET.Element(_q(prefix, "Units"))
    for name in (n for n in units if n in used):
        u = ET.SubElement(el, _q("ssc", "Unit"), name=name)
        base = units[name]
        attrs = {b: str(int(base[b])) for b in _BASE if base[b]}
        attrs |= {k: repr(base[k]) for k, d in (("factor", 1.0), ("offset", 0.0)) if base[k] != d}
        ET.SubElement(u, _q("ssc", "BaseUnit"), attrs)
    return el


def _xml(root: ET.Element) -> bytes:
    for p, uri in NS.items():
        ET.register_namespace(p, uri)
    ET.indent(root, space="  ")
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8") + b"\n"


def _value(var: _Var, value: Any, where: str) -> str:
    """The SSV literal of ``value`` for ``var``, or an SspError naming the bad value."""
    if var.type == "Real":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SspError(f"{where} = {value!r}: give a finite number")
        return repr(float(value))
    if var.type == "Integer":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
            raise SspError(f"{where} = {value!r}: give an integer")
        return str(int(value))
    if var.type == "Boolean":
        if value not in (True, False, 0, 1):
            raise SspError(f"{where} = {value!r}: give true or false")
        return "true" if value else "false"
    return str(value)


def _start_literal(var: _Var) -> str:
    s = str(var.start)
    if var.type == "Boolean":
        return "true" if s.lower() in ("true", "1") else "false"
    return repr(float(s)) if var.type == "Real" else s


def _ssv(fmus: Mapping[str, _Fmu], units: Mapping, parameters: Mapping[str, Any], name: str) -> bytes:
    known = {
        f"{role}.{v.name}": v for role, f in fmus.items() for v in f.variables.values() if v.causality == "parameter"
    }
    bad = sorted(set(parameters) - set(known))
    if bad:
        raise SspError(f"unknown parameter {bad[0]!r}; valid: {', '.join(sorted(known))}")
    root = ET.Element(_q("ssv", "ParameterSet"), version="1.0", name=name)
    params = ET.SubElement(root, _q("ssv", "Parameters"))
    used = set()
    for full, var in known.items():
        if full in parameters:
            literal = _value(var, parameters[full], full)
        elif var.start is not None:
            literal = _start_literal(var)
        else:
            continue
        p = ET.SubElement(params, _q("ssv", "Parameter"), name=full)
        attrs = {"value": literal} | ({"unit": var.unit} if var.unit else {})
        ET.SubElement(p, _q("ssv", var.type), attrs)
        used |= {var.unit} if var.unit else set()
    if used:
        root.append(_units_element("ssv", units, used))
    return _xml(root)


def _ssd(fmus: Mapping[str, _Fmu], units: Mapping, name: str, parameter_set: str) -> bytes:
    root = ET.Element(_q("ssd", "SystemStructureDescription"), version="1.0", name=name)
    what = f"{', '.join(f'{r} {f.path.stem}' for r, f in fmus.items())}; parameter set {parameter_set} ({SSV_PATH})"
    system = ET.SubElement(root, _q("ssd", "System"), name=name, description=what)
    binds = ET.SubElement(system, _q("ssd", "ParameterBindings"))
    ET.SubElement(binds, _q("ssd", "ParameterBinding"), source=SSV_PATH)
    elements = ET.SubElement(system, _q("ssd", "Elements"))
    used = set()
    # only connected inputs are connectors: the others keep their FMUs' defaults (and FMPy 0.3's SSP reader
    # wires an input connector without a connection to the source of the connection read before it)
    fed = {(b, cb) for _, _, b, cb in connections()}
    for role in COMPONENTS:
        f = fmus[role]
        comp = ET.SubElement(
            elements,
            _q("ssd", "Component"),
            name=role,
            type="application/x-fmu-sharedlibrary",
            source=f"resources/{f.path.name}",
        )
        conns = ET.SubElement(comp, _q("ssd", "Connectors"))
        for v in (v for v in f.variables.values() if v.causality != "input" or (role, v.name) in fed):
            c = ET.SubElement(conns, _q("ssd", "Connector"), name=v.name, kind=v.causality)
            ET.SubElement(c, _q("ssc", v.type), {"unit": v.unit} if v.unit else {})
            used |= {v.unit} if v.unit else set()
    cons = ET.SubElement(system, _q("ssd", "Connections"))
    for a, ca, b, cb in connections():
        ET.SubElement(cons, _q("ssd", "Connection"), startElement=a, startConnector=ca, endElement=b, endConnector=cb)
    root.append(_units_element("ssd", units, used))
    stop_time = fmus["plant"].stop_time
    if stop_time is not None:
        ET.SubElement(root, _q("ssd", "DefaultExperiment"), startTime="0.0", stopTime=repr(stop_time))
    return _xml(root)


def write_ssp(
    out: str | os.PathLike,
    plant: str | os.PathLike,
    controller: str | os.PathLike,
    reference: str | os.PathLike,
    parameters: Mapping[str, float] | None = None,
    *,
    parameter_set: str = "case2",
) -> Path:
    """Write the SSP 1.0 package ``<out>/sfjm_closed_loop.ssp`` of the three co-simulation FMUs.

    Parameters
    ----------
    out : str or PathLike
        Output folder (created if missing).
    plant, controller, reference : str or PathLike
        FMI 2.0 co-simulation FMUs: the plant (input ``u``, outputs ``y_<x>``), the controller
        (inputs ``y_<x>`` and the reference names, output ``u``) and the reference source.
    parameters : mapping of str to float, or None
        Values that replace start values in the parameter set, by ``<component>.<parameter>``
        (``"plant.switch_u_f_1"``); the other parameters keep the FMUs' start values (Case 2).
    parameter_set : str
        Name of the parameter set in the ``.ssv``.

    Returns
    -------
    Path
        The package.

    Raises
    ------
    SspError
        An FMU that is not FMI 2.0 CS, a missing or mismatched connection variable, conflicting
        unit definitions, an unknown parameter or a bad value.

    Examples
    --------
    >>> write_ssp("build/fmu", "build/fmu/sfjm_plant.fmu", "build/fmu/sfjm_controller.fmu",
    ...           "build/fmu/sfjm_reference.fmu")  # doctest: +SKIP
    PosixPath('build/fmu/sfjm_closed_loop.ssp')
    """
    from ..options import output_dir

    fmus = {
        "reference": _read_fmu(reference, "reference"),
        "controller": _read_fmu(controller, "controller"),
        "plant": _read_fmu(plant, "plant"),
    }
    if len({f.path.name for f in fmus.values()}) != 3:
        raise SspError("the plant, controller and reference FMUs must have different file names")
    _check_connections(fmus)
    units = _units(fmus)
    members = {
        "SystemStructure.ssd": _ssd(fmus, units, SSP_NAME, parameter_set),
        SSV_PATH: _ssv(fmus, units, dict(parameters or {}), parameter_set),
    }
    members |= {f"resources/{f.path.name}": f.path.read_bytes() for f in fmus.values()}
    return write_zip(output_dir(Path(out), "write_ssp") / f"{SSP_NAME}.ssp", members)


# ------------------------------------------------------------------ the master
@dataclass
class _Component:
    name: str
    source: str
    connectors: dict[str, str]  # name -> kind
    element: ET.Element
    slave: Any = None
    vars: dict[str, Any] = field(default_factory=dict)
    outputs: dict[str, set[str] | None] = field(default_factory=dict)  # output -> inputs it depends on (None: all)
    step: float | None = None  # DefaultExperiment stepSize
    live: bool = False  # instantiated (to be freed)


@dataclass
class _Package:
    comps: dict[str, _Component]
    links: list[tuple[str, str, str, str]]
    params: list[tuple[str, str, str, str]]  # component, variable, type, literal
    start: float
    stop: float | None


def _find(el: ET.Element, path: str) -> list[ET.Element]:
    return el.findall(path, NS)


def _first(el: ET.Element, path: str) -> ET.Element | None:
    found = _find(el, path)
    return found[0] if found else None


def _parse_xml(zf: zipfile.ZipFile, member: str, ssp: Path) -> ET.Element:
    try:
        return ET.fromstring(zf.read(member))
    except KeyError:
        raise SspError(f"{ssp}: the package has no {member}") from None
    except ET.ParseError as exc:
        raise SspError(f"{ssp}: {member} is not valid XML: {exc}") from None


def _parameter_values(zf: zipfile.ZipFile, element: ET.Element, ssp: Path) -> list[tuple[str, str, str]]:
    """(name relative to ``element``, type, literal) of every parameter bound to ``element``."""
    out = []
    for b in _find(element, "ssd:ParameterBindings/ssd:ParameterBinding"):
        if b.get("type", "application/x-ssp-parameter-set") != "application/x-ssp-parameter-set":
            raise SspError(f"{ssp}: parameter binding of type {b.get('type')!r} is not supported")
        if _find(b, "ssd:ParameterMapping"):
            raise SspError(f"{ssp}: parameter mappings are not supported by this master")
        source = b.get("source")
        sets = ([_parse_xml(zf, source, ssp)] if source else []) + _find(b, "ssd:ParameterValues/ssv:ParameterSet")
        prefix = b.get("prefix", "")
        for pset in sets:
            for p in _find(pset, "ssv:Parameters/ssv:Parameter"):
                name = p.get("name", "")
                values = [v for v in p if v.tag.startswith("{" + NS["ssv"])]
                if not values:
                    raise SspError(f"{ssp}: parameter {name!r} has no value")
                if name.startswith(prefix):
                    out.append((name[len(prefix) :], values[0].tag.rsplit("}", 1)[1], values[0].get("value", "")))
    return out


def _read_package(path: Path, tmp: Path) -> _Package:
    """The system of ``SystemStructure.ssd`` (one level of components), its resources extracted into ``tmp``."""
    with zipfile.ZipFile(path) as zf:
        ssd = _parse_xml(zf, "SystemStructure.ssd", path)
        system = _first(ssd, "ssd:System")
        if system is None:
            raise SspError(f"{path}: SystemStructure.ssd has no System")
        if _find(system, "ssd:Elements/ssd:System"):
            raise SspError(f"{path}: nested systems are not supported by this master")
        comps = {}
        for e in _find(system, "ssd:Elements/ssd:Component"):
            kinds = {k.get("name", ""): k.get("kind", "") for k in _find(e, "ssd:Connectors/ssd:Connector")}
            comps[e.get("name", "")] = _Component(e.get("name", ""), e.get("source", ""), kinds, e)
        links = []
        for e in _find(system, "ssd:Connections/ssd:Connection"):
            a, b, ca, cb = (
                e.get("startElement", ""),
                e.get("endElement", ""),
                e.get("startConnector", ""),
                e.get("endConnector", ""),
            )
            if a not in comps or b not in comps:
                raise SspError(f"{path}: connection {a}.{ca} -> {b}.{cb}: only component-to-component connections")
            if len(e):
                raise SspError(f"{path}: connection transformations are not supported by this master")
            links.append((a, ca, b, cb))
        params = []
        for name, vtype, literal in _parameter_values(zf, system, path):
            comp, _, var = name.partition(".")
            if comp not in comps:
                raise SspError(f"{path}: parameter {name!r} names no component; valid: {', '.join(comps)}")
            params.append((comp, var, vtype, literal))
        for c in comps.values():
            params += [(c.name, n, t, v) for n, t, v in _parameter_values(zf, c.element, path)]
        exp = _first(ssd, "ssd:DefaultExperiment")
        start = float(exp.get("startTime", "0")) if exp is not None else 0.0
        stop = float(exp.get("stopTime", "nan")) if exp is not None and exp.get("stopTime") else None
        for c in comps.values():
            if c.source not in zf.namelist() or ".." in c.source.split("/"):
                raise SspError(f"{path}: component {c.name}: {c.source!r} is not in the package")
            zf.extract(c.source, tmp)
    return _Package(comps, links, params, start, stop)


def _load(c: _Component, fmu: Path, ssp: Path) -> None:
    """Read the component's model description and load its binary (not instantiated yet)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu), validate=False)
    if md.fmiVersion != "2.0" or md.coSimulation is None:
        raise SspError(f"{ssp}: component {c.name} is not an FMI 2.0 co-simulation FMU")
    c.vars = {v.name: v for v in md.modelVariables}
    c.outputs = {
        o.variable.name: None if o.dependencies is None else {d.name for d in o.dependencies} for o in md.outputs
    }
    if md.defaultExperiment is not None and md.defaultExperiment.stepSize is not None:
        c.step = float(md.defaultExperiment.stepSize)
    c.slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(str(fmu), unzipdir=str(fmu.with_suffix(""))),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=c.name,
    )


def _set(c: _Component, name: str, literal: str, ssp: Path) -> None:
    v = c.vars.get(name)
    if v is None:
        raise SspError(f"{ssp}: parameter {c.name}.{name} names no variable of {c.source}")
    vr = [v.valueReference]
    try:
        if v.type == "Real":
            c.slave.setReal(vr, [float(literal)])
        elif v.type in ("Integer", "Enumeration"):
            c.slave.setInteger(vr, [int(literal)])
        elif v.type == "Boolean":
            if literal not in ("true", "false", "1", "0"):
                raise ValueError(literal)
            c.slave.setBoolean(vr, [literal in ("true", "1")])
        else:
            c.slave.setString(vr, [literal])
    except ValueError:
        raise SspError(f"{ssp}: parameter {c.name}.{name} = {literal!r} is not a valid {v.type}") from None


def _order(comps: Mapping[str, _Component], links: Sequence[tuple[str, str, str, str]]) -> list[str]:
    """Components sorted so that each comes after the sources of its direct-feedthrough inputs."""
    after: dict[str, set[str]] = {n: set() for n in comps}
    for a, _ca, b, cb in links:
        if any(d is None or cb in d for d in comps[b].outputs.values()):
            after[b].add(a)
    order: list[str] = []
    while len(order) < len(comps):
        ready = [n for n in comps if n not in order and after[n] <= set(order)]
        if not ready:
            raise SspError(f"algebraic loop between the components {', '.join(n for n in comps if n not in order)}")
        order.append(ready[0])
    return order


def _grid(pkg: _Package, stop_time: float | None, step_size: float | None, ssp: Path) -> tuple[float, int]:
    steps = {c.step for c in pkg.comps.values() if c.step is not None}
    h = step_size if step_size is not None else (steps.pop() if len(steps) == 1 else None)
    t_end = stop_time if stop_time is not None else pkg.stop
    if h is None or not math.isfinite(h) or h <= 0:
        raise SspError(f"{ssp}: step size {h!r}: give a positive step_size (the components disagree or give none)")
    if t_end is None or not math.isfinite(t_end) or t_end <= pkg.start:
        raise SspError(f"{ssp}: stop time {t_end!r}: give a stop_time after the start time {pkg.start}")
    n = round((t_end - pkg.start) / h)
    if abs(n * h - (t_end - pkg.start)) > 1e-9 * max(1.0, abs(t_end)) or n > _MAX_STEPS:
        raise SspError(f"{ssp}: stop time {t_end} is not a multiple of the step {h} after {pkg.start} (or > 1e7 steps)")
    return h, n


def run_ssp(
    ssp: str | os.PathLike,
    stop_time: float | None = None,
    step_size: float | None = None,
    *,
    outputs: Sequence[str] | None = None,
) -> np.ndarray:
    """Co-simulate an SSP 1.0 package of FMI 2.0 co-simulation FMUs, with its parameter bindings.

    At every communication point t_k = t_0 + k h (an integer counter) the components are evaluated
    in direct-feedthrough order (each one's connected inputs set, then its outputs read), every
    connected input is set, and all components step by h. The ``.ssv`` parameter sets bound to the
    system or to a component are applied before initialisation; connected values are also
    propagated in initialisation mode (a controller that initialises from its inputs sees them).

    Parameters
    ----------
    ssp : str or PathLike
        The package.
    stop_time : float or None
        End of the run (None: the ``.ssd``'s ``DefaultExperiment``).
    step_size : float or None
        Communication step h (None: the components' common ``DefaultExperiment`` step size).
    outputs : sequence of str or None
        Columns ``<component>.<variable>`` (Real) to record (None: every Real output connector).

    Returns
    -------
    numpy.ndarray
        Structured array with ``time`` and the columns, one row per communication point t_0 … t_n.

    Raises
    ------
    SspError
        A package this master cannot run, a bad parameter, an algebraic loop, a bad time grid.

    Examples
    --------
    >>> r = run_ssp("build/fmu/sfjm_closed_loop.ssp", stop_time=1.0)  # doctest: +SKIP
    >>> r["plant.theta_l"][-1]  # doctest: +SKIP
    """
    path = Path(ssp)
    if not path.is_file() or not zipfile.is_zipfile(path):
        raise SspError(f"{path}: no such file, or not an SSP package (zip)")
    tmp = Path(tempfile.mkdtemp(prefix="sfjm-ssp-"))
    pkg = None
    try:
        pkg = _read_package(path, tmp)
        for c in pkg.comps.values():
            _load(c, tmp / c.source, path)
        for a, ca, b, cb in pkg.links:
            va, vb = pkg.comps[a].vars.get(ca), pkg.comps[b].vars.get(cb)
            if va is None or vb is None or va.type != "Real" or vb.type != "Real":
                raise SspError(f"{path}: connection {a}.{ca} -> {b}.{cb}: both ends must be Real variables of the FMUs")
        h, n = _grid(pkg, stop_time, step_size, path)
        real = [f"{c.name}.{k}" for c in pkg.comps.values() for k, kind in c.connectors.items() if kind == "output"]
        cols = list(outputs) if outputs is not None else real
        for col in cols:
            comp, _, var = col.partition(".")
            if getattr(pkg.comps[comp].vars.get(var) if comp in pkg.comps else None, "type", None) != "Real":
                raise SspError(f"{path}: output {col!r} names no Real variable of the package")
        if outputs is None:
            cols = [col for col in cols if pkg.comps[col.split(".")[0]].vars[col.split(".", 1)[1]].type == "Real"]
        return _master(pkg, _order(pkg.comps, pkg.links), cols, h, n, path)
    finally:
        for c in pkg.comps.values() if pkg is not None else ():
            if c.slave is not None:
                c.slave.freeInstance() if c.live else c.slave.freeLibrary()
        shutil.rmtree(tmp, ignore_errors=True)


def _master(pkg: _Package, order: list[str], cols: list[str], h: float, n: int, ssp: Path) -> np.ndarray:
    """The fixed-step loop of :func:`run_ssp` (components loaded, evaluation order known)."""
    comps, links = pkg.comps, pkg.links
    keys = [(col.split(".", 1)[0], col.split(".", 1)[1]) for col in cols]
    needed = {(a, ca) for a, ca, _, _ in links} | set(keys)
    reads = {c: sorted(k for a, k in needed if a == c) for c in comps}
    read_vr = {c: [comps[c].vars[k].valueReference for k in reads[c]] for c in comps}
    feeds = {c: [((a, ca), comps[c].vars[cb].valueReference) for a, ca, b, cb in links if b == c] for c in comps}
    values: dict[tuple[str, str], float] = {}

    rank = {c: i for i, c in enumerate(order)}
    early = {c: [(s, r) for s, r in feeds[c] if rank[s[0]] < rank[c]] for c in comps}

    def propagate() -> None:
        for c in order:  # direct feedthrough: each component after the sources that feed it
            if early[c]:
                comps[c].slave.setReal([r for _, r in early[c]], [values[s] for s, _ in early[c]])
            if reads[c]:
                values.update(zip(((c, k) for k in reads[c]), comps[c].slave.getReal(read_vr[c])))
        for c in comps:  # then every connected input (also those without feedthrough: the plant's u)
            if feeds[c]:
                comps[c].slave.setReal([r for _, r in feeds[c]], [values[s] for s, _ in feeds[c]])

    for c in comps.values():
        c.slave.instantiate()
        c.live = True
        c.slave.setupExperiment(startTime=pkg.start)
    for comp, name, _vtype, literal in pkg.params:
        _set(comps[comp], name, literal, ssp)
    for c in comps.values():
        c.slave.enterInitializationMode()
    propagate()
    for c in comps.values():
        c.slave.exitInitializationMode()
    rows = np.zeros((n + 1, len(cols)))
    for k in range(n + 1):
        propagate()
        rows[k] = [values[key] for key in keys]
        if k < n:
            for c in comps.values():
                c.slave.doStep(pkg.start + k * h, h)
    for c in comps.values():
        c.slave.terminate()
    out = np.zeros(n + 1, dtype=[("time", "f8")] + [(col, "f8") for col in cols])
    out["time"] = pkg.start + np.arange(n + 1) * h
    for i, col in enumerate(cols):
        out[col] = rows[:, i]
    return out
