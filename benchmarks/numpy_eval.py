"""Evaluate a CasADi SX Function with numpy calls, one call per SX instruction (benchmark baseline).

The numpy program is generated from the Function's instruction list, so it computes exactly
the same expressions (nothing re-typed by hand); it is what "the same step through numpy"
means in the benchmarks.
"""

from __future__ import annotations

import casadi as cs
import numpy as np

ARITH = {
    "OP_ADD",
    "OP_SUB",
    "OP_MUL",
    "OP_DIV",
    "OP_NEG",
    "OP_TWICE",
    "OP_FABS",
    "OP_LT",
    "OP_LE",
    "OP_IF_ELSE_ZERO",
    "OP_SQ",
    "OP_FMIN",
    "OP_FMAX",
    "OP_AND",
    "OP_OR",
    "OP_NOT",
    "OP_EQ",
    "OP_NE",
}
TRANS = {"OP_SIN", "OP_COS", "OP_TANH", "OP_EXP", "OP_LOG", "OP_SQRT"}
_OPNAME = {getattr(cs, a): a for a in dir(cs) if a.startswith("OP_")}


def numpy_step(f: cs.Function):
    """Translate the SX instruction list of ``f`` into a Python function of numpy calls."""
    np_ops = {
        "OP_ADD": "np.add({0}, {1})",
        "OP_SUB": "np.subtract({0}, {1})",
        "OP_MUL": "np.multiply({0}, {1})",
        "OP_DIV": "np.divide({0}, {1})",
        "OP_NEG": "np.negative({0})",
        "OP_TWICE": "np.add({0}, {0})",
        "OP_FABS": "np.fabs({0})",
        "OP_LT": "np.less({0}, {1})",
        "OP_LE": "np.less_equal({0}, {1})",
        "OP_IF_ELSE_ZERO": "np.where({0}, {1}, 0.0)",
        "OP_SIN": "np.sin({0})",
        "OP_COS": "np.cos({0})",
        "OP_TANH": "np.tanh({0})",
        "OP_EXP": "np.exp({0})",
        "OP_SQRT": "np.sqrt({0})",
        "OP_AND": "np.logical_and({0}, {1})",
        "OP_SQ": "np.multiply({0}, {0})",
        "OP_OR": "np.logical_or({0}, {1})",
        "OP_NOT": "np.logical_not({0})",
        "OP_EQ": "np.equal({0}, {1})",
        "OP_NE": "np.not_equal({0}, {1})",
        "OP_FMIN": "np.fmin({0}, {1})",
        "OP_FMAX": "np.fmax({0}, {1})",
        "OP_SIGN": "np.sign({0})",
        "OP_POW": "np.power({0}, {1})",
        "OP_CONSTPOW": "np.power({0}, {1})",
        "OP_LOG": "np.log({0})",
        "OP_INV": "np.divide(1.0, {0})",
        "OP_FLOOR": "np.floor({0})",
        "OP_COPYSIGN": "np.copysign({0}, {1})",
    }
    lines = [f"def step({', '.join(f'i{k}' for k in range(f.n_in()))}):"]
    lines += [f"    o{k} = np.zeros({f.numel_out(k)})" for k in range(f.n_out())]
    for k in range(f.n_instructions()):
        op = _OPNAME[f.instruction_id(k)]
        out = f.instruction_output(k)
        ins = f.instruction_input(k)
        if op == "OP_CONST":
            lines.append(f"    w{out[0]} = np.float64({f.instruction_constant(k)!r})")
        elif op == "OP_INPUT":
            lines.append(f"    w{out[0]} = i{ins[0]}[{ins[1]}]")
        elif op == "OP_OUTPUT":
            lines.append(f"    o{out[0]}[{out[1]}] = w{ins[0]}")
        else:
            lines.append(f"    w{out[0]} = " + np_ops[op].format(*(f"w{i}" for i in ins)))
    lines.append(f"    return ({', '.join(f'o{k}' for k in range(f.n_out()))},)")
    ns: dict = {"np": np}
    exec("\n".join(lines), ns)
    return ns["step"]
