"""Processor in the loop: the float SIL harness (main_sil.c, -DSFJM_SIL_F32 -DSFJM_PIL) with the single-precision
controller built for Cortex-M4F (arm-none-eabi-gcc, hard float) runs as a bare-metal image on QEMU's
mps2-an386 board (``make pil`` in generated/c; noise file and CSV through semihosting) and must follow the x86
float SIL within the issue's targets.  ``make pil_cost`` reruns it under ``-icount shift=10`` with the per-call
SysTick counts; the firmware itself checks there that _output + _update equal _step bit for bit.

Toolchains: scripts/install-toolchains.sh (missing: fail in CI, skip locally, tests/ci_policy.py).
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import make, noise_file, read_csv, require

#: PIL (Cortex-M4F, newlib) vs x86 float SIL (glibc): the libm's sinf/tanhf differ by an ulp here and there
PIL_TARGET = {"angles": 1e-6, "u": 1e-5}
#: SysTick ticks per guest instruction with -icount shift=10 (25 MHz SysTick, 2^10 ns per instruction)
TICKS_PER_INSN = 1024 / 40


@pytest.fixture(scope="module")
def pil(tmp_path_factory):
    for tool in ("make", "arm-none-eabi-gcc", "qemu-system-arm"):
        require(tool)
    build = tmp_path_factory.mktemp("pil")
    noise = noise_file(build)
    make(build, "pil", PIL_ARGS=f"--noise {noise}")
    return {"build": build, "noise": noise, "csv": read_csv(build / "pil_f32.csv")}


def test_pil_follows_the_x86_float_sil(pil, sil_x86):
    got, ref = pil["csv"], sil_x86["float"]
    assert got.shape == ref.shape, (got.shape, ref.shape)
    assert np.array_equal(got[:, 0], ref[:, 0])  # same samples
    assert np.array_equal(got[:, -1], ref[:, -1])  # same status column
    d = np.abs(got - ref)
    e = {"angles": float(d[:, 1:3].max()), "u": float(d[:, 5].max()), "all": float(d.max())}
    print(f"\nPIL (Cortex-M4F, QEMU mps2-an386) vs x86 float SIL: {e}")
    assert e["angles"] <= PIL_TARGET["angles"] and e["u"] <= PIL_TARGET["u"], e
    assert np.isfinite(got).all()


def test_pil_cost_run_counts_every_call(pil):
    build = pil["build"]
    make(build, "pil_cost", PIL_ARGS=f"--noise {pil['noise']}")  # exit 3 if output + update != step
    # -icount changes the timing of nothing the loop computes: the same CSV byte for byte
    assert (build / "pil_cost_run.csv").read_bytes() == (build / "pil_f32.csv").read_bytes()
    cost = np.loadtxt(build / "pil_cost.csv", delimiter=",", skiprows=1, ndmin=2)
    assert cost.shape == (len(pil["csv"]), 4)
    insn = cost[:, 1:] / TICKS_PER_INSN
    step, output, update = insn.mean(axis=0)
    print(f"\ninstructions per call (mean): step {step:.0f}, output {output:.0f}, update {update:.0f}")
    # deterministic sanity bounds (counts, not times): every call ran code; u alone is less work than the step
    assert (insn > 100).all() and (insn < 10000).all()
    assert output < step
