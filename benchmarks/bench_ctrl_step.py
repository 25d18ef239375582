"""Benchmark of one controller sample ``sfjm_ctrl_step`` (generated/c), in one run:

* ns per step (median of batches), generated C at -O2 (gcc), called through its CasADi entry point;
* instructions per step from ``valgrind --tool=callgrind`` (difference of two run lengths);
* the same step evaluated through numpy: the CSE'd SX instruction list of the emitted Function,
  translated op for op into numpy calls on numpy float64 scalars (same operations, same order; checked
  equal to the C), and the CasADi VM (``Function.call``) as a second baseline;
* the ratios, and the scalar floating-point lower bound of the step on this machine: the op counts of the
  generated code times the measured cost of one scalar add (throughput and latency), one ``sin``, one
  ``tanh``, with the critical path of the graph as the latency bound.

Run: ``.venv/bin/python benchmarks/bench_ctrl_step.py`` (needs gcc; valgrind for the instruction count).
"""

from __future__ import annotations

import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import casadi as cs
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sfjm_codegen.build import default_out  # noqa: E402
from sfjm_codegen.c_emit import emitted_function, plan  # noqa: E402

GEN = default_out("c", "bench_ctrl_step")
from sfjm_codegen.options import FORCED_FLAGS, STRICT_FLAGS  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from numpy_eval import _OPNAME, ARITH, TRANS, numpy_step  # noqa: E402

BENCH_C = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "sfjm.h"
static double now(void) { struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec * 1e9 + ts.tv_nsec; }
int main(int argc, char **argv) {
  long n = argc > 1 ? atol(argv[1]) : 1000, batches = argc > 2 ? atol(argv[2]) : 1, b, k;
  int i;
  double t = 1.234, z[SFJM_NZ], y[SFJM_NY], r[SFJM_NR], u, z_next[SFJM_NZ], sink = 0;
  const double *arg[sfjm_ctrl_step_SZ_ARG];
  double *res[sfjm_ctrl_step_SZ_RES];
  for (i = 0; i < SFJM_NZ; ++i) z[i] = atof(argv[3 + i]);
  for (i = 0; i < SFJM_NY; ++i) y[i] = atof(argv[3 + SFJM_NZ + i]);
  for (i = 0; i < SFJM_NR; ++i) r[i] = atof(argv[3 + SFJM_NZ + SFJM_NY + i]);
  arg[0] = &t; arg[1] = z; arg[2] = y; arg[3] = r; res[0] = &u; res[1] = z_next;
  for (b = 0; b < batches; ++b) {
    double t0 = now();
    for (k = 0; k < n; ++k) { sfjm_ctrl_step(arg, res, 0, 0, 0); sink += u; }
    if (batches > 1) printf("%.3f\n", (now() - t0) / n);
  }
  if (batches == 1) printf("u=%.17g z1=%.17g sink=%g\n", u, z_next[1], sink);
  return 0;
}
"""

MICRO_C = r"""
#include <stdio.h>
#include <math.h>
#include <time.h>
static double now(void) { struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec * 1e9 + ts.tv_nsec; }
int main(void) {
  volatile double seed = 1e-9; double d = seed, a0 = 0, a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0, a6 = 0, a7 = 0, s = 0, t0;
  long k, n = 50000000;
  t0 = now(); for (k = 0; k < n; ++k) { a0 += d; } printf("lat %.4f\n", (now() - t0) / n); s += a0;
  t0 = now();
  for (k = 0; k < n; ++k) { a0 += d; a1 += d; a2 += d; a3 += d; a4 += d; a5 += d; a6 += d; a7 += d; }
  printf("tp %.4f\n", (now() - t0) / (8.0 * n)); s += a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;
  n = 5000000; a0 = 0.3;
  t0 = now(); for (k = 0; k < n; ++k) { s += sin(a0); a0 += 1e-7; } printf("sin %.4f\n", (now() - t0) / n);
  t0 = now(); for (k = 0; k < n; ++k) { s += tanh(a0); a0 += 1e-7; } printf("tanh %.4f\n", (now() - t0) / n);
  printf("sink %g\n", s);
  return 0;
}
"""


def op_counts(f: cs.Function) -> tuple[Counter, int]:
    """Operation counts of ``f`` and the critical path (arithmetic ops on the longest dependency chain)."""
    c = Counter()
    depth: dict[int, int] = {}
    longest = 0
    for k in range(f.n_instructions()):
        op = _OPNAME[f.instruction_id(k)]
        c[op] += 1
        if op in ("OP_CONST", "OP_INPUT"):
            depth[f.instruction_output(k)[0]] = 0
        elif op != "OP_OUTPUT":
            ins = [i for i in f.instruction_input(k) if i >= 0]
            d = max((depth.get(i, 0) for i in ins), default=0) + 1
            depth[f.instruction_output(k)[0]] = d
            longest = max(longest, d)
    return c, longest


def main() -> int:
    cc = shutil.which("gcc") or shutil.which("cc")
    if not cc:
        print("bench_ctrl_step: needs gcc", file=sys.stderr)
        return 2
    p = plan()
    f_reg = p.es.functions["sfjm_ctrl_step"]
    f = emitted_function(p, "sfjm_ctrl_step")  # exactly what generated/c holds
    # a representative operating point: sample 5000 (t = 5 s) of the Python closed loop
    from sfjm_sym.embedded.sil_reference import sampled_closed_loop

    run = sampled_closed_loop(p.es.scenario, p.es.params, p.es.scheme, p.es.dt, 5.001)
    k = 5000
    ref = np.array(p.es.functions["sfjm_sil_ref"](run.t[k]).full()).ravel()
    y = run.y[k]  # the measurement the controller got there (the scenario's sensor chain)
    z = run.z[k]
    args = [np.array([run.t[k]]), z, y, ref]
    cli = [repr(float(v)) for v in (*z, *y, *ref)]

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "bench.c").write_text(BENCH_C)
        (tmp / "micro.c").write_text(MICRO_C)
        flags = [*STRICT_FLAGS, *FORCED_FLAGS, "-O2"]
        subprocess.run(
            [
                cc,
                *flags,
                "-I",
                str(GEN),
                str(tmp / "bench.c"),
                str(GEN / "sfjm_ctrl_step.c"),
                "-o",
                str(tmp / "bench"),
                "-lm",
            ],
            check=True,
        )
        subprocess.run(
            [cc, "-O2", "-fno-tree-vectorize", str(tmp / "micro.c"), "-o", str(tmp / "micro"), "-lm"], check=True
        )
        out = subprocess.run([str(tmp / "bench"), "1", "1", *cli], capture_output=True, text=True, check=True).stdout
        u_c = float(out.split()[0].split("=")[1])
        times = [
            float(v)
            for v in subprocess.run(
                [str(tmp / "bench"), "20000", "200", *cli], capture_output=True, text=True, check=True
            ).stdout.split()
        ]
        ns_c = statistics.median(times)
        ir = None
        vg = shutil.which("valgrind")
        if vg:
            tot = []
            for n in (1000, 11000):
                subprocess.run(
                    [
                        vg,
                        "--tool=callgrind",
                        f"--callgrind-out-file={tmp}/cg.{n}",
                        str(tmp / "bench"),
                        str(n),
                        "1",
                        *cli,
                    ],
                    capture_output=True,
                    text=True,
                    check=True,
                )
                tot.append(
                    int(
                        next(
                            line.split()[1]
                            for line in (tmp / f"cg.{n}").read_text().splitlines()
                            if line.startswith(("summary:", "totals:"))
                        )
                    )
                )
            ir = (tot[1] - tot[0]) / 10000
        micro = dict(
            line.split()
            for line in subprocess.run(
                [str(tmp / "micro")], capture_output=True, text=True, check=True
            ).stdout.splitlines()
        )
    lat, tp, t_sin, t_tanh = (float(micro[k]) for k in ("lat", "tp", "sin", "tanh"))

    # numpy and CasADi-VM baselines
    step_np = numpy_step(f)
    u_np, _ = step_np(*args)
    u_vm = float(f_reg(*args)[0])
    reps = 30
    t_np = statistics.median(_timed(lambda: step_np(*args), reps))
    t_vm = statistics.median(_timed(lambda: f_reg(*args), 2000))

    # the bound counts the minimal work: the step's graph after CasADi's CSE (each distinct op once)
    f_min = cs.Function("min", f.sx_in(), f.call(f.sx_in()), {"cse": True})
    c, crit = op_counts(f_min)
    n_arith = sum(v for k, v in c.items() if k in ARITH)
    n_sin = c["OP_SIN"] + c["OP_COS"]
    n_tanh = c["OP_TANH"]
    n_other = sum(v for k, v in c.items() if k in TRANS) - n_sin - n_tanh
    bound_tp = n_arith * tp + n_sin * t_sin + n_tanh * t_tanh
    bound_lat = crit * lat
    bound = max(bound_tp, bound_lat)
    flops_c = _count_c_ops(GEN / "sfjm_ctrl_step.c")

    print("sfjm_ctrl_step benchmark (generated/c, gcc -O2, operating point t = 5 s of the SIL run)")
    print(f"  check: u(C) = {u_c:.17g}, u(numpy) = {float(u_np[0]):.17g}, u(CasADi VM) = {u_vm:.17g}")
    print(f"  C:            {ns_c:8.1f} ns/step (median of 200 batches x 20000)")
    print(
        f"  instructions: {ir:8.0f} per step (callgrind, 11000 - 1000 steps)"
        if ir is not None
        else "  instructions: valgrind not found (scripts/install-toolchains.sh)"
    )
    print(
        f"  numpy:        {t_np / 1e3:8.1f} us/step ({f.n_instructions()} SX ops as numpy calls)  "
        f"ratio numpy/C = {t_np / ns_c:,.0f}"
    )
    print(f"  CasADi VM:    {t_vm / 1e3:8.2f} us/step (Function.call)  ratio VM/C = {t_vm / ns_c:,.0f}")
    print(
        f"  emitted Function: {f.n_instructions()} SX ops (CSE {'on' if p.opts.cse else 'off'}: gcc -O2 merges "
        "the repeated arithmetic itself)"
    )
    print(
        f"  minimal work (after CSE): {n_arith} scalar arithmetic/compare/select ({dict(c)}), "
        f"{n_sin} sin, {n_tanh} tanh, {n_other} other transcendental; binary ops in the C text: {flops_c}; "
        f"critical path {crit} ops"
    )
    print(f"  machine: add {tp:.3f} ns throughput / {lat:.3f} ns latency, sin {t_sin:.1f} ns, tanh {t_tanh:.1f} ns")
    print(
        f"  scalar FP lower bound: {bound:.0f} ns (throughput {bound_tp:.0f} ns = {n_arith} x {tp:.3f} + "
        f"{n_sin} x {t_sin:.1f} + {n_tanh} x {t_tanh:.1f}; latency {bound_lat:.0f} ns = {crit} x {lat:.3f})"
    )
    print(
        f"  C / bound = {ns_c / bound:.2f}; targets: <= 250 ns ({'met' if ns_c <= 250 else 'MISSED'}), "
        f"<= 2500 instructions ({'met' if ir is not None and ir <= 2500 else 'MISSED or not measured'})"
    )
    return 0


def _timed(fn, n: int) -> list[float]:
    out = []
    for _ in range(n):
        t0 = time.perf_counter_ns()
        fn()
        out.append(time.perf_counter_ns() - t0)
    return out


def _count_c_ops(path: Path) -> int:
    import re

    return len(re.findall(r"=\(a\d+[-+*/]a\d+\)", path.read_text()))


if __name__ == "__main__":
    raise SystemExit(main())
