"""Example 6: the Case 1 comparison at reference frequencies the tuning did not see.

The zero dynamics of the sliding surface (docs/tuning.md) were tuned on Case 1, whose references
are sinusoids at π/2 rad/s. On inconsistent references (E17) the surface decides how the error is
split between θ_m and θ_l, and that split depends on the frequency. This example builds Case-1-like
scenarios (the same amplitudes, w_mr = θ̇_mr as in case1-corrected) at 0.4π, 0.5π and 0.7π rad/s as
data, runs the implementable scheme and both baselines on the printed and classic presets, and writes
the RMS errors as CSV and as a plot.

Run: ``python examples/06_held_out_references.py``; output goes to ``$SFJM_EXAMPLE_OUT``
(default ./out/example06).
"""

import csv
import math
import os
from pathlib import Path

import matplotlib.pyplot as plt

from sfjm_sym import preset
from sfjm_sym.scenarios import load_scenario
from sfjm_sym.schemes import make_scheme
from sfjm_sym.simulate import closed_loop, metrics, simulate

FREQUENCIES = (0.4 * math.pi, 0.5 * math.pi, 0.7 * math.pi)  #: rad/s; 0.5π is the paper's
SCHEMES = ("implementable", "lqr", "smc")


def case1_like(omega: float) -> dict:
    """Case 1 (corrected) with every reference at ``omega`` rad/s, as the data a scenario file holds."""
    def piece(kind: str, amp: float, t0: float = 0.0, t1: float = math.inf) -> dict:
        return {"t0": t0, "t1": t1, "terms": [{"kind": kind, "amplitude": amp, "omega": omega}]}

    return {
        "name": f"case1-at-{omega / math.pi:.1f}pi", "t_end": 20.0, "x0": [0.0, 0.0, 0.0, 0.0], "signals": {},
        "references": {
            "kind": "explicit",
            "theta_mr": [piece("sin", 0.5)],
            "theta_lr": [piece("sin", 0.6, t1=8.0), piece("sin", 0.4, t0=8.0)],
            "w_mr": [piece("cos", 0.5 * omega)],
            "w_lr": [piece("cos", 0.6 * omega, t1=8.0), piece("cos", 0.4 * omega, t0=8.0)],
        },
    }


def main() -> None:
    out = Path(os.environ.get("SFJM_EXAMPLE_OUT", "out")) / "example06"
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for pname in ("printed", "classic"):
        p = preset(pname)
        for omega in FREQUENCIES:
            sc = load_scenario(case1_like(omega))
            for scheme in SCHEMES:
                m = metrics(simulate(closed_loop(sc, p, make_scheme(scheme, p)), compiled=True))
                rows.append({"preset": pname, "omega": omega, "scheme": scheme,
                             "theta_m_rms": m["theta_m_rms"], "theta_l_rms": m["theta_l_rms"]})
                print(f"{pname:>8} {omega / math.pi:.1f}pi {scheme:>13}: theta_m RMS {m['theta_m_rms']:.4f}, "
                      f"theta_l RMS {m['theta_l_rms']:.4f} rad", flush=True)
    with open(out / "held_out.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True, constrained_layout=True)
    for i, pname in enumerate(("printed", "classic")):
        for j, angle in enumerate(("theta_m_rms", "theta_l_rms")):
            ax = axes[j, i]
            for scheme in SCHEMES:
                pts = [(r["omega"] / math.pi, r[angle]) for r in rows if r["preset"] == pname and r["scheme"] == scheme]
                ax.plot(*zip(*pts), marker="o", label=scheme)
            ax.axvline(0.5, color="0.7", lw=0.8)  # the frequency the tuning saw
            ax.set_title(f"{pname}: {angle.replace('_rms', '')} RMS [rad]")
            ax.set_xlabel("reference frequency / π [rad/s]")
            ax.legend()
    fig.savefig(out / "held_out.png", dpi=120)
    print("wrote", out / "held_out.csv", "and", out / "held_out.png")


if __name__ == "__main__":
    main()
