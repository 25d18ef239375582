"""Theorem 1 (eqs 5-16): the coordinate transformations ϕ = ϕ2 ϕ1 and ψ.

Built for any E_l (n×q), C (p×n), D_s (p×r_s), D_N (p×r_N) that satisfy the
assumptions of Theorem 1, each of which is checked with an error naming it:

1. E_l has full column rank q < n, and p ≥ q;
2. rank(C E_l) = rank(E_l)                                   (proof of Th. 1, (7)-(9));
3. E_2, the last q rows of E_l, is nonsingular                (5);
4. C_22, the last q rows of C_2 (C ϕ1⁻¹ = [C_1 C_2]), is nonsingular   (10);
5. D_N = [C_21 C_22⁻¹ D_δ; D_δ]                              (15);
6. D_s = [D_s1; 0]                                            (16).

The construction uses CasADi matrix operations (``cs.DM``), so the same code
runs on exact 0/1 matrices (the paper's example) and on random instances
(the property tests).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import RankConditionError, ShapeError
from sfjm_sym.core.validation import finite_array, finite_number

__all__ = ["Theorem1", "TransformedBlocks", "theorem1"]


def _as_matrix(value: object, name: str) -> np.ndarray:
    arr = finite_array(value.full() if hasattr(value, "full") else value, name, kind="matrix", error=ShapeError)
    if arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    if arr.ndim != 2:
        raise ShapeError(f"{name} must be a 2-D matrix, got {arr.ndim} dimensions")
    return arr


def _rank(a: np.ndarray, tol: float) -> int:
    if a.size == 0:
        return 0
    s = np.linalg.svd(a, compute_uv=False)
    return int(np.sum(s > tol * max(1.0, s[0])))


def _maxabs(a: np.ndarray) -> float:
    return float(np.max(np.abs(a))) if a.size else 0.0


def _cond(a: np.ndarray) -> float:
    s = np.linalg.svd(a, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


@dataclass(frozen=True)
class TransformedBlocks:
    """Blocks of the transformed model (Theorem 1 and eq (17)), as SX or DM.

    ``A1..A4`` from ϕAϕ⁻¹ = [[A1, A2], [A3, A4]]; ``B_top, B1`` from ϕB;
    ``Ba_top, Ba1`` from ϕB_a; ``M2, M1`` from ϕM = [M2; M1] (the paper's order).
    """

    phiAphi_inv: cs.SX
    A1: cs.SX
    A2: cs.SX
    A3: cs.SX
    A4: cs.SX
    phiB: cs.SX
    B_top: cs.SX
    B1: cs.SX
    phiBa: cs.SX
    Ba_top: cs.SX
    Ba1: cs.SX
    phiM: cs.SX
    M2: cs.SX
    M1: cs.SX


@dataclass(frozen=True)
class Theorem1:
    """Result of Theorem 1 for one (E_l, C, D_s, D_N): ϕ1, ϕ2, ϕ, ψ and all partitions (DM)."""

    n: int
    q: int
    p: int
    E1: cs.DM
    E2: cs.DM
    C11: cs.DM
    C12: cs.DM
    C21: cs.DM
    C22: cs.DM
    C3: cs.DM
    phi1: cs.DM
    phi2: cs.DM
    phi2_inv: cs.DM
    phi: cs.DM
    phi_inv: cs.DM
    psi: cs.DM
    D_delta: cs.DM
    D_s1: cs.DM
    E_l: cs.DM
    C: cs.DM
    D_s: cs.DM
    D_N: cs.DM

    # ---------------------------------------------------------------- claims (6)-(16)
    @property
    def phi_E_l(self) -> cs.DM:
        """ϕ E_l, claimed = [E2; 0] (14)."""
        return self.phi @ self.E_l

    @property
    def psi_C_phi_inv(self) -> cs.DM:
        """ψ C ϕ⁻¹, claimed = blkdiag(C22, C3) (12)."""
        return self.psi @ self.C @ self.phi_inv

    @property
    def psi_D_N(self) -> cs.DM:
        """ψ D_N, claimed = [D_δ; 0] (15)."""
        return self.psi @ self.D_N

    @property
    def psi_D_s(self) -> cs.DM:
        """ψ D_s, claimed = [0; D_s1] (16)."""
        return self.psi @ self.D_s

    def expected(self) -> dict[str, cs.DM]:
        """The right-hand sides Theorem 1 claims for ϕE_l, ψCϕ⁻¹, ψD_N, ψD_s."""
        n, q, p = self.n, self.q, self.p
        return {
            "phi_E_l": cs.vertcat(self.E2, cs.DM.zeros(n - q, q)),
            "psi_C_phi_inv": cs.diagcat(self.C22, self.C3),
            "psi_D_N": cs.vertcat(self.D_delta, cs.DM.zeros(p - q, self.D_N.shape[1])),
            "psi_D_s": cs.vertcat(cs.DM.zeros(q, self.D_s.shape[1]), self.D_s1),
        }

    def residuals(self) -> dict[str, float]:
        """Max-abs residual of each claim of Theorem 1 (0 for exact inputs)."""
        got = {
            "phi_E_l": self.phi_E_l,
            "psi_C_phi_inv": self.psi_C_phi_inv,
            "psi_D_N": self.psi_D_N,
            "psi_D_s": self.psi_D_s,
        }
        out = {}
        for key, exp in self.expected().items():
            out[key] = _maxabs(np.array((got[key] - exp).full()))
        return out

    # ---------------------------------------------------------------- transformed model
    def blocks(self, A: cs.SX, B: cs.SX, M: cs.SX, B_a: cs.SX) -> TransformedBlocks:
        """Transform (A, B, M, B_a) of eq (4) and partition as in Theorem 1 / eq (17).

        The inputs may be symbolic (SX in the parameters); the outputs then are too.
        """
        A, B, M, B_a = (cs.SX(m) for m in (A, B, M, B_a))
        for name, mat, rows in (("A", A, self.n), ("B", B, self.n), ("M", M, self.n), ("B_a", B_a, self.n)):
            if mat.shape[0] != rows or (name == "A" and mat.shape[1] != self.n):
                raise ShapeError(
                    f"{name} has shape {mat.shape}; expected {rows} rows" + (" and columns" if name == "A" else "")
                )
        q = self.q
        T = self.phi @ A @ self.phi_inv
        phiB = self.phi @ B
        phiBa = self.phi @ B_a
        phiM = self.phi @ M
        return TransformedBlocks(
            phiAphi_inv=T,
            A1=T[:q, :q],
            A2=T[:q, q:],
            A3=T[q:, :q],
            A4=T[q:, q:],
            phiB=phiB,
            B_top=phiB[:q, :],
            B1=phiB[q:, :],
            phiBa=phiBa,
            Ba_top=phiBa[:q, :],
            Ba1=phiBa[q:, :],
            phiM=phiM,
            M2=phiM[:q, :],
            M1=phiM[q:, :],
        )

    def phi_Ba_printed_17(self, B_a: cs.DM) -> cs.DM:
        """ϕ B_a as eq (17) prints it (with "+C22⁻¹C12E1E2⁻¹", erratum E8); for comparison only."""
        n, q = self.n, self.q
        B_a = cs.DM(B_a)
        Ba1, Ba2 = B_a[: n - q, :], B_a[n - q :, :]
        K = cs.inv(self.C22) @ self.C12
        F = self.E1 @ cs.inv(self.E2)
        top = K @ Ba1 + (K @ F + cs.DM.eye(q)) @ Ba2
        return cs.vertcat(top, Ba1 - F @ Ba2)


def theorem1(
    E_l: object, C: object, D_s: object | None = None, D_N: object | None = None, *, tol: float = 1e-9
) -> Theorem1:
    """Construct ϕ1 (5), ψ (10), ϕ2 (13), ϕ = ϕ2ϕ1 for given E_l, C, D_s, D_N.

    Parameters
    ----------
    E_l : array (n, q)
        Unmatched-disturbance direction of eq (4).
    C : array (p, n)
        Output matrix of eq (4).
    D_s, D_N : array (p, r), optional
        Sensor-fault and output-disturbance directions; their structure (15)-(16) is checked.
    tol : float
        Relative tolerance of the rank and structure tests.

    Returns
    -------
    Theorem1

    Raises
    ------
    ShapeError, RankConditionError
        Naming the assumption of Theorem 1 that fails.

    Examples
    --------
    >>> import numpy as np
    >>> th = theorem1(np.eye(4)[:, [3]], np.eye(4))
    >>> np.array(th.phi).astype(int).tolist()[0]
    [0, 0, 0, 1]
    """
    tol = finite_number(
        tol, "tol", positive=True, below=1, expected="a number in (0, 1) (relative rank tolerance)", error=ShapeError
    )
    El = _as_matrix(E_l, "E_l")
    Cm = _as_matrix(C, "C")
    n, q = El.shape
    p = Cm.shape[0]
    if Cm.shape[1] != n:
        raise ShapeError(f"C has shape {Cm.shape}; it must have n = {n} columns (E_l has {n} rows)")
    if not 1 <= q < n:
        raise ShapeError(f"E_l has shape {El.shape}; Theorem 1 needs 1 <= q < n columns")
    if p < q:
        raise ShapeError(f"C has p = {p} rows; Theorem 1 needs p >= q = {q}")
    Ds = np.zeros((p, 0)) if D_s is None else _as_matrix(D_s, "D_s")
    DN = np.zeros((p, 0)) if D_N is None else _as_matrix(D_N, "D_N")
    for name, D in (("D_s", Ds), ("D_N", DN)):
        if D.shape[0] != p:
            raise ShapeError(f"{name} has shape {D.shape}; it must have p = {p} rows")

    rE = _rank(El, tol)
    if rE != q:
        raise RankConditionError(f"Theorem 1: E_l must have full column rank {q}, rank(E_l) = {rE}")
    rCE = _rank(Cm @ El, tol)
    if rCE != rE:
        raise RankConditionError(
            f"Theorem 1 assumption rank(C E_l) = rank(E_l) fails: rank(C E_l) = {rCE}, rank(E_l) = {rE}"
        )
    E1, E2 = El[: n - q, :], El[n - q :, :]
    if _rank(E2, tol) != q:
        raise RankConditionError(
            f"Theorem 1 (5): E_2 (last {q} row(s) of E_l) must be nonsingular, cond(E_2) = {_cond(E2):.3g}; "
            "reorder the states so that the disturbance enters the last rows"
        )
    E1d, E2d = cs.DM(E1), cs.DM(E2)
    F = E1d @ cs.inv(E2d)
    phi1 = cs.blockcat([[cs.DM.eye(n - q), -F], [cs.DM.zeros(q, n - q), cs.DM.eye(q)]])
    phi1_inv = cs.blockcat([[cs.DM.eye(n - q), F], [cs.DM.zeros(q, n - q), cs.DM.eye(q)]])
    Cphi1 = cs.DM(Cm) @ phi1_inv
    C1, C2 = Cphi1[:, : n - q], Cphi1[:, n - q :]
    C21, C22 = C2[: p - q, :], C2[p - q :, :]
    C11, C12 = C1[: p - q, :], C1[p - q :, :]
    if _rank(np.array(C22.full()), tol) != q:
        raise RankConditionError(
            f"Theorem 1 (10): C_22 (last {q} row(s) of C_2, C phi1^-1 = [C_1 C_2]) must be nonsingular, "
            f"cond(C_22) = {_cond(np.array(C22.full())):.3g}; reorder the outputs"
        )
    C22i = cs.inv(C22)
    K = C21 @ C22i
    psi = cs.blockcat([[cs.DM.zeros(q, p - q), cs.DM.eye(q)], [cs.DM.eye(p - q), -K]])
    C3 = C11 - K @ C12
    # ϕ2⁻¹ = [[0, I_{n-q}], [I_q, -C22⁻¹C12]] (before (12)) and its inverse ϕ2 (13):
    phi2_inv = cs.blockcat([[cs.DM.zeros(n - q, q), cs.DM.eye(n - q)], [cs.DM.eye(q), -C22i @ C12]])
    phi2 = cs.blockcat([[C22i @ C12, cs.DM.eye(q)], [cs.DM.eye(n - q), cs.DM.zeros(n - q, q)]])
    phi = phi2 @ phi1
    phi_inv = phi1_inv @ phi2_inv

    DNd, Dsd = cs.DM(DN), cs.DM(Ds)
    D_delta = DNd[p - q :, :]
    top_expected = K @ D_delta
    dev = _maxabs(np.array((DNd[: p - q, :] - top_expected).full()))
    if dev > tol * max(1.0, _maxabs(DN)):
        raise RankConditionError(
            f"Theorem 1 (15): D_N must have the structure [C_21 C_22^-1 D_delta; D_delta]; "
            f"its first {p - q} row(s) deviate by {dev:.3g}"
        )
    bottom = np.array(Dsd[p - q :, :].full())
    if _maxabs(bottom) > tol * max(1.0, _maxabs(Ds)):
        raise RankConditionError(
            f"Theorem 1 (16): D_s must have the structure [D_s1; 0]; its last {q} row(s) are "
            f"{bottom.ravel().tolist()}, not 0"
        )
    return Theorem1(
        n=n,
        q=q,
        p=p,
        E1=E1d,
        E2=E2d,
        C11=C11,
        C12=C12,
        C21=C21,
        C22=C22,
        C3=C3,
        phi1=phi1,
        phi2=phi2,
        phi2_inv=phi2_inv,
        phi=phi,
        phi_inv=phi_inv,
        psi=psi,
        D_delta=D_delta,
        D_s1=Dsd[: p - q, :],
        E_l=cs.DM(El),
        C=cs.DM(Cm),
        D_s=Dsd,
        D_N=DNd,
    )
