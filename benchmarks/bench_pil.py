"""Cost of the single-precision controller on the emulated Cortex-M4F (QEMU mps2-an386): instructions per call of
sfjm_controller_step_f32, _output_f32 and _update_f32 over the Case 2 closed loop (``make pil_cost`` in
generated/c: ``-icount shift=10``, SysTick at 25 MHz = 25.6 ticks per guest instruction, exact counts; the window
includes ~5 instructions of call set-up), flash/RAM (arm-none-eabi-size) and stack (-fstack-usage).
QEMU counts instructions, not cycles (no cycle model; DWT CYCCNT is not emulated): see docs/embedded.md.

Usage: .venv/bin/python benchmarks/bench_pil.py [T_END]
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
GEN = ROOT / "generated" / "c"
TICKS_PER_INSN = 1024 / 40


def main() -> None:
    from helpers import noise_file

    t_end = sys.argv[1] if len(sys.argv) > 1 else ""
    with tempfile.TemporaryDirectory() as tmp:
        build = Path(tmp)
        noise = noise_file(build)
        args = f"{t_end} --noise {noise}".strip()
        r = subprocess.run(
            ["make", "-s", "-C", str(GEN), f"BUILD={build}", "pil_cost", f"PIL_ARGS={args}"],
            capture_output=True,
            text=True,
            check=True,
        )
        cost = np.loadtxt(build / "pil_cost.csv", delimiter=",", skiprows=1, ndmin=2)
        print(f"instructions per call on Cortex-M4F (QEMU -icount, {len(cost)} samples, incl. ~5 of call set-up):")
        for j, name in ((1, "step"), (2, "output"), (3, "update")):
            x = cost[:, j] / TICKS_PER_INSN
            print(f"  sfjm_controller_{name}_f32: mean {x.mean():.0f}, min {x.min():.0f}, max {x.max():.0f}")
        print("sizes (arm-none-eabi-size; sfjm_pil.elf includes newlib stdio and the soft-float plant):")
        for line in r.stdout.splitlines():
            if "filename" in line or "sfjm_ctrl" in line or "sfjm_pil.elf" in line:
                print("  " + line)
        print("stack (-fstack-usage, bytes; + libm's sinf/tanhf, not instrumented):")
        for su in sorted((build / "pil").glob("sfjm_ctrl*.su")):
            for line in su.read_text().splitlines():
                loc, n, kind = line.rsplit("\t", 2)
                print(f"  {loc.rsplit(':', 1)[-1]}: {n} ({kind})")


if __name__ == "__main__":
    main()
