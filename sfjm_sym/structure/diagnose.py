"""Solvability of the fault/disturbance estimation problem (`sfjm diagnose`, errata E6, E7, E11).

The unknown-input system is the linear part of eq (3)/(4),

    ẋ = A x + B_w w,   y = C x + D_w w,

with w = (d_m, u_f, d_l, u_s, d_s) (the "full" problem) or w = (v, d_l, u_s, d_s)
with the virtual fault v = d_m + (k_τ/J_m) u_f of Remark 3 (the "virtual" problem).
Everything here is computed from the Jacobian-derived matrices of
:mod:`sfjm_sym.model.plant`; nothing is typed.

Invariant zeros are the finite generalized eigenvalues of the Rosenbrock pencil
after compressing redundant input columns; non-square pencils are squared by two
random output (or input) projections whose common zeros are kept and then
confirmed by the rank drop of the unprojected Rosenbrock matrix.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla

from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.structure.augmented import augmented_system

__all__ = [
    "UnknownInputSystem",
    "diagnose",
    "invariant_zeros",
    "normal_rank",
    "pbh_observability",
    "unknown_input_system",
]

_TOL = 1e-9


@dataclass
class UnknownInputSystem:
    """(A, B_w, C, D_w) with named unknown inputs."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    inputs: list[str]

    def extended(self) -> tuple[np.ndarray, np.ndarray]:
        """(A_ext, C_ext) of the state augmented by the unknown inputs as constants (ẇ = 0):
        [[A, B], [0, 0]] and [C, D] (what an unknown-input observer estimates)."""
        n_w = self.B.shape[1]
        A_ext = np.block([[self.A, self.B], [np.zeros((n_w, self.A.shape[0] + n_w))]])
        return A_ext, np.hstack([self.C, self.D])

    def transfer(self, s: complex) -> np.ndarray:
        """G(s) = C (sI − A)⁻¹ B + D."""
        n = self.A.shape[0]
        return self.C @ np.linalg.solve(s * np.eye(n) - self.A, self.B) + self.D

    def rosenbrock(self, s: complex) -> np.ndarray:
        """R(s) = [[A − sI, B], [C, D]]."""
        n = self.A.shape[0]
        return np.block([[self.A - s * np.eye(n), self.B], [self.C, self.D]])


def unknown_input_system(params: Params, *, virtual: bool, model: SFJMModel | None = None) -> UnknownInputSystem:
    """Build the unknown-input system of eq (3) for ``params``.

    Parameters
    ----------
    virtual : bool
        False: inputs (d_m, u_f, d_l, u_s, d_s); True: (v, d_l, u_s, d_s) with v = d_m + b u_f.
    """
    lf = (model or default_model()).linear_form(params)
    z = np.zeros((lf.C.shape[0], 1))
    zx = np.zeros((lf.A.shape[0], 1))
    if virtual:
        B = np.hstack([lf.E_m, lf.E_l, zx, zx])
        D = np.hstack([z, z, lf.D_s, lf.D_N])
        names = ["v", "d_l", "u_s", "d_s"]
    else:
        B = np.hstack([lf.E_m, lf.B_a[:, [1]], lf.E_l, zx, zx])
        D = np.hstack([z, z, z, lf.D_s, lf.D_N])
        names = ["d_m", "u_f", "d_l", "u_s", "d_s"]
    return UnknownInputSystem(lf.A, B, lf.C, D, names)


def _rank(M: np.ndarray, tol: float = _TOL) -> int:
    s = np.linalg.svd(M, compute_uv=False)
    return int(np.sum(s > tol * max(1.0, s[0]))) if s.size else 0


def normal_rank(sys: UnknownInputSystem, samples: int = 5, seed: int = 1) -> int:
    """Normal rank of G(s): its rank at random complex s (the maximum over ``samples``)."""
    rng = np.random.default_rng(seed)
    return max(_rank(sys.transfer(complex(rng.normal(), rng.normal()))) for _ in range(samples))


def _kernel(M: np.ndarray, tol: float = _TOL) -> np.ndarray:
    _, s, vh = np.linalg.svd(M)
    r = int(np.sum(s > tol * max(1.0, s[0]))) if s.size else 0
    return vh[r:].conj().T


def _finite_pencil_eigs(Mn: np.ndarray, N: np.ndarray) -> np.ndarray:
    w = sla.eig(Mn, N, right=False, homogeneous_eigvals=True)
    alpha, beta = w
    keep = np.abs(beta) > 1e-10 * np.maximum(1.0, np.abs(alpha))
    return alpha[keep] / beta[keep]


def invariant_zeros(sys: UnknownInputSystem, seed: int = 2) -> list[dict[str, Any]]:
    """Invariant zeros of (A, B, C, D) with state and input directions.

    Returns a list of ``{"re", "im", "x0", "w0"}``: R(z) [x0; w0] = 0, normalized so the
    entry of largest modulus is 1.  Where inputs are redundant (d_m and u_f act through the
    same column), ``w0`` is the minimum-norm representative.
    """
    n = sys.A.shape[0]
    BD = np.vstack([sys.B, sys.D])
    # compress redundant input columns: [B; D] V = [B'; D'] with full column rank
    _, s, vh = np.linalg.svd(BD, full_matrices=False)
    r = int(np.sum(s > _TOL * max(1.0, s[0])))
    V = vh[:r].T  # original inputs = V @ compressed inputs
    Bc, Dc = sys.B @ V, sys.D @ V
    p, m = sys.C.shape[0], r
    rng = np.random.default_rng(seed)

    def pencil_zeros(W: np.ndarray | None, U: np.ndarray | None) -> np.ndarray:
        C, D, B = sys.C, Dc, Bc
        if W is not None:
            C, D = W @ C, W @ D
        if U is not None:
            B, D = B @ U, D @ U
        k = D.shape[1]
        Mn = np.block([[sys.A, B], [C, D]])
        N = np.block([[np.eye(n), np.zeros((n, k))], [np.zeros((C.shape[0], n + k))]])
        return _finite_pencil_eigs(Mn, N)

    if p == m:
        cands = list(pencil_zeros(None, None))
    else:
        sets = []
        for _ in range(2):
            if p > m:
                sets.append(pencil_zeros(rng.normal(size=(m, p)), None))
            else:
                sets.append(pencil_zeros(None, rng.normal(size=(m, p))))
        cands = [z for z in sets[0] if np.min(np.abs(sets[1] - z), initial=np.inf) < 1e-6 * max(1, abs(z))]
    generic = n + normal_rank(sys)
    out = []
    for z in cands:
        R = sys.rosenbrock(z)
        Rc = np.block([[sys.A - z * np.eye(n), Bc], [sys.C, Dc]])
        if _rank(R, 1e-7) >= generic:
            continue
        null = _kernel(Rc, 1e-7)
        vec = null[:, -1]
        full_vec = np.concatenate([vec[:n], V @ vec[n:]])
        full_vec = full_vec / full_vec[np.argmax(np.abs(full_vec))]
        x0, w0 = full_vec[:n], full_vec[n:]
        z = complex(z)
        out.append(
            {
                "re": float(z.real),
                "im": float(z.imag),
                "x0": [float(v.real) for v in x0],
                "w0": dict(zip(sys.inputs, (float(v.real) for v in w0))),
            }
        )
    out.sort(key=lambda d: (d["re"], d["im"]))
    return out


def identifiable(sys: UnknownInputSystem, b: float, seed: int = 3) -> tuple[list[str], list[str]]:
    """Which inputs (or combinations) are determined by y: orthogonal to ker G(s) for generic s."""
    rng = np.random.default_rng(seed)
    K = _kernel(sys.transfer(complex(rng.normal(), rng.normal())))
    ident: list[str] = []
    not_ident: list[str] = []
    for i, name in enumerate(sys.inputs):
        (ident if K.shape[1] == 0 or np.max(np.abs(K[i])) < 1e-9 else not_ident).append(name)
    if not_ident:
        idx = [sys.inputs.index(n) for n in not_ident]
        comb = _kernel(K[idx].T)  # combinations orthogonal to the kernel within those signals
        for c in comb.T:
            c = np.real(c / c[np.argmax(np.abs(c) > 1e-9)])
            terms = " + ".join(f"{v:.6g}*{n}" if abs(v - 1) > 1e-12 else n for v, n in zip(c, not_ident))
            is_v = len(c) == 2 and not_ident == ["d_m", "u_f"] and abs(c[1] - b) < 1e-9 * max(1, b)
            ident.append(("v = " if is_v else "") + terms)
    return ident, not_ident


def pbh_observability(A: np.ndarray, C: np.ndarray) -> dict[str, Any]:
    """PBH test: rank [A − λI; C] = n at every eigenvalue λ of A; unobservable modes listed."""
    n = A.shape[0]
    bad = []
    for lam in np.linalg.eigvals(A):
        if _rank(np.vstack([A - lam * np.eye(n), C]), 1e-9) < n:
            bad.append({"re": float(lam.real), "im": float(lam.imag)})
    # deduplicate repeated eigenvalues
    uniq: list[dict[str, float]] = []
    for e in bad:
        if not any(abs(e["re"] - u["re"]) < 1e-8 and abs(e["im"] - u["im"]) < 1e-8 for u in uniq):
            uniq.append(e)
    return {"n": n, "observable": not uniq, "unobservable_modes": uniq}


def diagnose(params: Params, model: SFJMModel | None = None) -> dict[str, Any]:
    """Everything `sfjm diagnose` reports (JSON-serializable)."""
    model = model or default_model()
    full = unknown_input_system(params, virtual=False, model=model)
    virt = unknown_input_system(params, virtual=True, model=model)
    zeros_full = invariant_zeros(full)
    zeros_virt = invariant_zeros(virt)
    ident, not_ident = identifiable(full, params.b)
    aug = augmented_system(model)
    mats = aug.numeric(params.vector())
    lf = model.linear_form(params)
    A_xi, C_xi = aug.numeric_pair(params.vector())
    A_ext, C_ext = virt.extended()
    ndp, nfq = mats["E_p"].shape[1], mats["B_f"].shape[1]
    A_pd = np.block([[mats["A_p"], mats["E_p"]], [np.zeros((ndp, mats["A_p"].shape[0] + ndp))]])
    C_pd = np.hstack([mats["C_p"], np.zeros((mats["C_p"].shape[0], ndp))])
    A_qf = np.block([[mats["A_q"], mats["B_f"]], [np.zeros((nfq, mats["A_q"].shape[0] + nfq))]])
    C_qf = np.hstack([mats["C_q"], np.zeros((mats["C_q"].shape[0], nfq))])
    return {
        "params": params.name,
        "n_unknown_inputs": len(full.inputs),
        "unknown_inputs": full.inputs,
        "normal_rank": normal_rank(full),
        "invariant_zeros": zeros_full,
        "identifiable": ident,
        "not_separately_identifiable": not_ident,
        "minimum_phase": all(z["re"] < 0 for z in zeros_virt),
        "virtual_fault": {
            "definition": f"v = d_m + {params.b:g}*u_f (Remark 3)",
            "unknown_inputs": virt.inputs,
            "n_unknown_inputs": len(virt.inputs),
            "normal_rank": normal_rank(virt),
            "left_invertible": normal_rank(virt) == len(virt.inputs),
            "invariant_zeros": zeros_virt,
        },
        "rank_B_a": _rank(lf.B_a),
        "rank_B_f": _rank(mats["B_f"]),
        "cols_B_f": int(mats["B_f"].shape[1]),
        "observability": {
            "(A_p, C_p)": pbh_observability(mats["A_p"], mats["C_p"]),
            "(A_q, C_q)": pbh_observability(mats["A_q"], mats["C_q"]),
            "augmented (20)-(21)": pbh_observability(A_xi, C_xi),
            "(20) with d_p as constant states": pbh_observability(A_pd, C_pd),
            "(21) with f_q as constant states": pbh_observability(A_qf, C_qf),
            "x with [v, d_l, u_s, d_s] as constant states": pbh_observability(A_ext, C_ext),
        },
        "notes": [
            "Linear part of eq (3) (gravity excluded); the zero at +0.5 depends only on C, D_s, D_N "
            "(rows 1-2 of A are kinematic), so it holds for every preset.",
            "A non-minimum-phase invariant zero means no stable observer reconstructs all unknown "
            "inputs asymptotically (erratum E7).",
        ],
    }
