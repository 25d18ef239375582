"""Fixtures shared by several test modules (the helpers they use are in tests/helpers.py)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import make, read_csv, require


@pytest.fixture(scope="session")
def sil_x86(tmp_path_factory) -> dict[str, np.ndarray]:
    """The software-in-the-loop runs of the generated C on x86-64 (gcc): ``double`` and ``float`` SIL columns."""
    build = tmp_path_factory.mktemp("sil")
    make(build, "sil", "sil_f32", CC=require("gcc"))
    return {"double": read_csv(build / "sil.csv"), "float": read_csv(build / "sil_f32.csv")}
