"""The generated C on ARM: the float controller for Cortex-M4F (arm-none-eabi-gcc; code size, stack, no
double arithmetic) and the SIL harness on emulated ARM (arm-linux-gnueabihf-gcc + qemu-arm) matching x86.

The toolchains are Debian packages installed by scripts/install-toolchains.sh; missing, the tests fail in
CI (``CI=true``) and skip with the reason locally.
"""

from __future__ import annotations

import re

import pytest
from helpers import (
    FLOAT_TARGET,
    GEN,
    make,
    noise_file,
    python_reference,
    read_csv,
    require,
    run,
    sil_errors,
    stack_usage,
    worst_step_stack,
)

from sfjm_codegen.options import FLOAT_FLAGS, FORCED_FLAGS, STRICT_FLAGS

M4 = ("-mcpu=cortex-m4", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard", "-mthumb")
F32_SOURCES = ("sfjm_ctrl_delta_f32.c", "sfjm_ctrl_init_f32.c", "sfjm_ctrl_f32.c")


@pytest.mark.parametrize("opt", ["-O2", "-Os"])
def test_cortex_m4f_float_controller(opt, tmp_path):
    cc = require("arm-none-eabi-gcc")
    nm, size = require("arm-none-eabi-nm"), require("arm-none-eabi-size")
    objs = []
    for src in F32_SOURCES:
        o = tmp_path / src.replace(".c", ".o")
        run(
            [
                cc,
                *STRICT_FLAGS,
                *FORCED_FLAGS,
                *FLOAT_FLAGS,
                *M4,
                opt,
                "-fstack-usage",
                "-c",
                str(GEN / src),
                "-o",
                str(o),
            ]
        )
        objs.append(o)
    text = 0
    for o in objs:
        sec = dict(re.findall(r"^(\.\S+)\s+(\d+)", run([size, "-A", str(o)]).stdout, re.M))
        assert not any(int(v) for k, v in sec.items() if k.startswith((".data", ".bss"))), (o.name, sec)
        text += sum(int(v) for k, v in sec.items() if k.startswith((".text", ".rodata")))
        syms = run([nm, "-P", str(o)]).stdout.split("\n")
        undefined = {line.split()[0] for line in syms if line.split()[1:2] == ["U"]}
        # no software double arithmetic (__aeabi_d*), no double math, no heap
        assert not {u for u in undefined if u.startswith("__aeabi_d") or u in ("sin", "tanh", "fabs", "cos")}, (
            o.name,
            undefined,
        )
        assert not undefined & {"malloc", "calloc", "realloc", "free"}
    stack = worst_step_stack(stack_usage(tmp_path), "_f32")
    print(
        f"\nCortex-M4F float controller {opt}: code+rodata {text} B, worst step stack {stack} B "
        "(without libm's sinf/tanhf)"
    )
    assert 0 < stack <= 1024


@pytest.fixture(scope="module")
def sil_arm(tmp_path_factory):
    cc = require("arm-linux-gnueabihf-gcc")
    qemu = require("qemu-arm")
    build = tmp_path_factory.mktemp("sil_arm")
    make(
        build,
        str(build / "sfjm_sil"),
        str(build / "sfjm_sil_f32"),
        CC=cc,
        AR="arm-linux-gnueabihf-ar",
        OPT="-O2 -static",
    )
    out = {}
    noise = noise_file(build)
    for v, exe in (("double", "sfjm_sil"), ("float", "sfjm_sil_f32")):
        run([qemu, str(build / exe), str(build / f"{v}.csv"), "--noise", str(noise)])
        out[v] = read_csv(build / f"{v}.csv")
    return out


def test_qemu_arm_sil_double(sil_arm, sil_x86):
    """Same C, other libm (ARM glibc's sin can differ from x86's in the last bit): the double SIL on
    ARM stays within 1e-12 of the Python reference and of the x86 SIL, for every column."""
    e_py = sil_errors(sil_arm["double"], python_reference())
    e_x86 = sil_errors(sil_arm["double"], sil_x86["double"])
    print(f"\nARM (qemu) double SIL: vs Python {e_py}; vs x86 {e_x86}")
    assert max(e_py.values()) <= 1e-12, e_py
    assert max(e_x86.values()) <= 1e-12, e_x86


def test_qemu_arm_sil_float(sil_arm, sil_x86):
    e_py = sil_errors(sil_arm["float"], python_reference())
    e_x86 = sil_errors(sil_arm["float"], sil_x86["float"])
    print(f"\nARM (qemu) float SIL: vs Python {e_py}; vs x86 float {e_x86}")
    assert e_py["angles"] <= FLOAT_TARGET["angles"] and e_py["u"] <= FLOAT_TARGET["u"]
    assert e_x86["angles"] <= 1e-6 and e_x86["u"] <= 1e-5
