"""One policy for missing tools and optional modules in the tests: fail in CI, skip locally.

CI (``.ci/run`` exports ``CI=true``) must run every test, so a missing compiler, emulator or
extra is a failure there (scripts/install-toolchains.sh and ``./run test`` install them all);
on a developer machine the test is skipped with the reason.
"""

from __future__ import annotations

import importlib
import os
import shutil
from types import ModuleType

import pytest

INSTALL_HINT = "run scripts/install-toolchains.sh"


def in_ci() -> bool:
    """True when the environment says this is CI (``CI`` = 1/true/yes)."""
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


def missing(msg: str) -> None:
    """Something a test needs is missing: fail in CI, skip locally."""
    if in_ci():
        pytest.fail(msg)
    pytest.skip(msg)


def require_tool(tool: str) -> str:
    """Path of the executable ``tool``, or :func:`missing`."""
    path = shutil.which(tool)
    if path is None:
        missing(f"{tool} not found ({INSTALL_HINT})")
    return path  # type: ignore[return-value]


def require_module(name: str, why: str) -> ModuleType:
    """The imported module ``name``, or :func:`missing` (usable at module level)."""
    try:
        return importlib.import_module(name)
    except ImportError as exc:
        if in_ci():
            pytest.fail(f"{why}: {exc}", pytrace=False)
        pytest.skip(f"{why}: {exc}", allow_module_level=True)
