"""Fixtures shared by several test modules (the helpers they use are in tests/helpers.py)."""

from __future__ import annotations

from typing import Any

import pytest
from helpers import make, noise_file, read_csv, require


@pytest.fixture(scope="session")
def sil_x86(tmp_path_factory) -> dict[str, Any]:
    """The software-in-the-loop runs of the generated C on x86-64 (gcc) on the registry's scenario with its
    noise samples (``--noise``): ``double`` and ``float`` SIL columns; ``build`` the folder of the binaries."""
    build = tmp_path_factory.mktemp("sil")
    noise = noise_file(build)
    make(build, "sil", "sil_f32", CC=require("gcc"), SIL_ARGS=f"--noise {noise}")
    return {"double": read_csv(build / "sil.csv"), "float": read_csv(build / "sil_f32.csv"), "build": build}
