"""Public API hygiene (python-control style): every public callable is documented."""

import importlib
import inspect
import pkgutil

from ci_policy import in_ci

import sfjm_sym


def _public_modules():
    for info in pkgutil.iter_modules(sfjm_sym.__path__):
        if info.name.startswith("_"):
            continue
        try:
            yield importlib.import_module(f"sfjm_sym.{info.name}")
        except ImportError as exc:  # optional extras (cvxpy, fmpy) missing: nothing to check there, except in CI
            if "sfjm_sym" in str(exc) or in_ci():
                raise


def test_public_callables_have_docstrings():
    missing = []
    for mod in _public_modules():
        assert mod.__doc__, f"module {mod.__name__} has no docstring"
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj) or inspect.isclass(obj):
                if not inspect.getdoc(obj):
                    missing.append(f"{mod.__name__}.{name}")
                if inspect.isclass(obj):
                    for mname, meth in vars(obj).items():
                        if not mname.startswith("_") and inspect.isfunction(meth) and not inspect.getdoc(meth):
                            missing.append(f"{mod.__name__}.{name}.{mname}")
    assert missing == []
