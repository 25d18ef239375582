"""Comparison of CasADi expressions: exact (structural zero) where possible, else at random points."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as cs
import numpy as np

__all__ = ["Comparison", "compare"]


@dataclass(frozen=True)
class Comparison:
    """Outcome of :func:`compare`.

    ``equal`` is the verdict; ``method`` is ``"exact"`` (the simplified difference is
    structurally zero), ``"random-points"`` (evaluated at ``points`` random values of
    the free symbols) or ``"shape"`` (shapes differ); ``max_abs`` is the largest
    difference seen.
    """

    equal: bool
    method: str
    max_abs: float
    detail: str


def compare(
    a: Any, b: Any, *, tol: float = 1e-12, points: int = 16, seed: int = 0, low: float = 0.5, high: float = 2.0
) -> Comparison:
    """Compare two SX/DM matrices (or numbers) element by element.

    Free symbols (parameters, states) are drawn uniformly from [low, high] for the
    random-point test, so denominators such as J_m + ΔJ_m stay away from zero.
    """
    A, B = (
        cs.SX(cs.DM(a) if isinstance(a, (int, float, list, np.ndarray)) else a),
        cs.SX(cs.DM(b) if isinstance(b, (int, float, list, np.ndarray)) else b),
    )
    if A.shape != B.shape:
        return Comparison(False, "shape", float("inf"), f"shapes differ: {A.shape} vs {B.shape}")
    d = cs.simplify(cs.densify(A - B))
    elems = [d[i] for i in range(d.numel())]
    if all(e.is_zero() for e in elems):
        return Comparison(True, "exact", 0.0, "difference is identically zero")
    syms = cs.symvar(cs.vertcat(cs.vec(d), cs.vec(B)))
    if not syms:
        val = np.array(cs.evalf(d).full(), dtype=float)
        m = float(np.max(np.abs(val))) if val.size else 0.0
        scale = max(1.0, float(np.max(np.abs(np.array(cs.evalf(B).full())))))
        return Comparison(m <= tol * scale, "numeric", m, f"max |difference| = {m:.3g}")
    fun = cs.Function("cmp", syms, [d, B])
    rng = np.random.default_rng(seed)
    worst, scale = 0.0, 1.0
    for _ in range(points):
        vals = [rng.uniform(low, high, size=s.shape) for s in syms]
        dv, bv = fun(*vals)
        worst = max(worst, float(np.max(np.abs(dv.full()))))
        scale = max(scale, float(np.max(np.abs(bv.full()))))
    ok = worst <= tol * scale
    return Comparison(
        ok, "random-points", worst, f"max |difference| = {worst:.3g} at {points} random points of {len(syms)} symbol(s)"
    )
