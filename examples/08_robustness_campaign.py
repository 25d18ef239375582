"""Example 8: a robustness campaign: how often does each controller keep the link on track?

The built-in spec ``robustness-classic`` (``sfjm_sym/campaign/data/robustness-classic.toml``) draws,
for every run, ±20 % on the physical parameters, one fault from its library (actuator bias or loss of
effectiveness, sensor bias, drift, stuck value or dropout, matched or unmatched disturbance,
stiffness change) at a random time, and the rig's noise; every scheme runs each draw, designed for
the nominal plant. This example runs a short version (40 runs, two schemes) on an embedded Dask
cluster, prints the pass probability of each scheme with its 95 % Wilson interval and the faults
that break it, and replays the worst run of the implementable scheme with ``sj.simulate`` to show
that the exported files reproduce its metrics.

Shell equivalent::

    sfjm campaign robustness-classic --runs 40 --workers 2 --out campaign --json

Run: ``python examples/08_robustness_campaign.py``; output goes to ``$SFJM_EXAMPLE_OUT``
(default ./out/example08).
"""

import json
import os
from pathlib import Path

import sfjm_sym as sj
from sfjm_sym.campaign.spec import load_spec


def main() -> None:
    out = Path(os.environ.get("SFJM_EXAMPLE_OUT", "out")) / "example08"
    spec = {**load_spec("robustness-classic").data, "schemes": ["implementable", "lqr"]}
    summary = sj.run_campaign(spec, runs=40, out=out / "campaign", workers=2, progress=False, worst=1)
    for name, s in summary["schemes"].items():
        lo, hi = s["wilson"]
        breaking = ", ".join(s["breaking_faults"]) or "none stands out"
        print(f"{name:>14}: pass probability {s['pass_probability']:.2f} [{lo:.2f}, {hi:.2f}]; breaking: {breaking}")

    index = json.loads((out / "campaign" / "worst" / "index.json").read_text())
    entry = next(e for e in index if e["scheme"] == "implementable")
    replay = sj.simulate(entry["scenario"], "classic", scheme="implementable", plant=entry["plant"], compiled=True)
    got, want = replay.metrics, entry["expected"]
    print(f"worst implementable run {entry['run']} ({entry['fault']}): replayed status {got['status']}", end="")
    if want["status"] == "ok":
        print(f", theta_l RMS {got['theta_l_rms']:.12g} rad", end="")
        print(f" (campaign table: {want['theta_l_rms']:.12g})")
    else:
        print(f" (campaign table: {want['reason']})")
    print("replay command:", entry["command"])
    print("report:", out / "campaign" / "report.md")


if __name__ == "__main__":
    main()
