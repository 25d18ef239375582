"""Public API hygiene (python-control / numpydoc style): every public callable is documented, the API
functions have Parameters, Returns and Examples sections, and their examples run."""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil

import pytest

import sfjm_codegen
import sfjm_sym


def _modules():
    for pkg in (sfjm_sym, sfjm_codegen):
        yield pkg
        for info in pkgutil.walk_packages(pkg.__path__, prefix=f"{pkg.__name__}."):
            if not info.name.rsplit(".", 1)[-1].startswith("_"):
                yield importlib.import_module(info.name)


MODULES = list(_modules())


def _public(mod):
    for name, obj in vars(mod).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
            continue
        if inspect.isfunction(obj) or inspect.isclass(obj):
            yield name, obj


def test_every_module_and_public_callable_has_a_docstring():
    missing = []
    for mod in MODULES:
        if not mod.__doc__:
            missing.append(mod.__name__)
        for name, obj in _public(mod):
            if not inspect.getdoc(obj):
                missing.append(f"{mod.__name__}.{name}")
            if inspect.isclass(obj):
                for mname, meth in vars(obj).items():
                    if not mname.startswith("_") and inspect.isfunction(meth) and not inspect.getdoc(meth):
                        missing.append(f"{mod.__name__}.{name}.{mname}")
    assert missing == []


def _sections(doc: str) -> set[str]:
    lines = doc.splitlines()
    return {lines[i].strip() for i in range(len(lines) - 1) if set(lines[i + 1].strip()) == {"-"} and lines[i].strip()}


API = [(n, getattr(sfjm_sym, n)) for n in sfjm_sym.__all__ if inspect.isfunction(getattr(sfjm_sym, n))]


@pytest.mark.parametrize("name,fn", API, ids=[n for n, _ in API])
def test_api_functions_have_numpydoc_sections(name, fn):
    doc = inspect.getdoc(fn) or ""
    have = _sections(doc)
    needed = {"Returns", "Examples"}
    if inspect.signature(fn).parameters:
        needed.add("Parameters")
    assert needed <= have, f"sfjm_sym.{name} lacks {sorted(needed - have)}"
    documented = {
        p.split(":")[0].strip()
        for p in doc.split("Parameters\n----------\n", 1)[-1].split("\n\n")[0].splitlines()
        if p and not p.startswith(" ")
    }
    names = set()
    for d in documented:
        names |= {x.strip() for x in d.split(",")}
    params = {p for p in inspect.signature(fn).parameters if not p.startswith("*")}
    assert params <= names, f"sfjm_sym.{name}: parameters {sorted(params - names)} not documented"


def test_sections_parser_sees_a_missing_section():
    def f(x):
        """Do.

        Parameters
        ----------
        x : int
            A number.
        """

    assert _sections(inspect.getdoc(f)) == {"Parameters"}


DOCTESTED = [
    "sfjm_sym",
    "sfjm_sym.api",
    "sfjm_sym.core.layout",
    "sfjm_sym.core.extras",
    "sfjm_sym.core.integrators",
    "sfjm_sym.core.jit",
    "sfjm_sym.core.validation",
    "sfjm_sym.control.tuning",
    "sfjm_sym.scenarios.sensing",
    "sfjm_sym.simulation.sampled_loop",
    "sfjm_sym.model.params",
    "sfjm_codegen.build",
    "sfjm_codegen.fmu.platforms",
    "sfjm_codegen.fmu.ssp",
]


@pytest.mark.parametrize("modname", DOCTESTED)
def test_examples_run(modname):
    mod = importlib.import_module(modname)
    res = doctest.testmod(mod, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 0 and res.failed == 0, f"{modname}: {res}"
