"""Example 6: the Case 1 comparison at reference frequencies the tuning did not see.

The zero dynamics of the sliding surface (docs/tuning.md) were tuned on Case 1, whose references
are sinusoids at π/2 rad/s. On inconsistent references (E17) the surface decides how the error is
split between θ_m and θ_l, and that split depends on the frequency. This example runs Case 1
(corrected) with every reference at 0.4π, 0.5π and 0.7π rad/s (`sfjm_sym.analysis.held_out.case1_at`) with
the implementable scheme and every baseline (LQR-I, SMC, the observer-LQR ablation, LQG, ADRC) on the
printed and classic presets, and writes the RMS
errors as CSV and as a plot (`sfjm reproduce` does the same in its report).

Run: ``python examples/06_held_out_references.py``; output goes to ``$SFJM_EXAMPLE_OUT``
(default ./out/example06).
"""

import math
import os
from pathlib import Path

from sfjm_sym.analysis.held_out import held_out_runs, held_out_verdicts, write_held_out


def main() -> None:
    out = Path(os.environ.get("SFJM_EXAMPLE_OUT", "out")) / "example06"
    rows = held_out_runs(progress=lambda line: print(line, flush=True))
    for v in held_out_verdicts(rows):
        words = [f"loses {a} to {v['best'][a][1]}" for a in v["lost"]]
        words += [f"ties {a} ({100 * d:+.2f} %)" for a, d in v["ties"].items()]
        print(
            f"{v['preset']:>8} {v['omega'] / math.pi:.1f}pi: implementable "
            + (", ".join(words) if words else "beats every baseline")
        )
    for f in write_held_out(rows, out):
        print("wrote", f)


if __name__ == "__main__":
    main()
