"""LMI (31) of Theorem 2, its infeasibility certificate, the salvage design and the printed gains.

Everything here works on the numeric matrices of the augmented systems (20)-(21)
(:meth:`sfjm_sym.structure.augmented.AugmentedSystem.numeric`, i.e. Jacobians of the CasADi
plant expression) for one parameter set.

Corrected (31) (errata E10, E13)
--------------------------------
With e = [e_p; e_q] ∈ R⁸, e_w = d_p − d̂_p ∈ R², P = blkdiag(P_m, P_a) and the
linearising variables Y1 = P_m H1 (2×1), Y2 = P_a H2 (6×3), W = P_w L (2×1),
the matrix whose negativity Theorem 2 needs is (Schur complement of (38))::

    [ Ξ1          −Γᵀ P_w + P E_e   P M_e   0               ]
    [ *           Ξ_w1              0       P_w L C_p M̄2    ]  ≺ 0          (31)
    [ *           *                 −R      0               ]
    [ *           *                 *       −R1             ]

    Ξ1   = P A_e + A_eᵀ P + Q + Q1,   Γ = L [C_p A_p, C_p A_2p],
    Ξ_w1 = −P_w L C_p E_p − E_pᵀ C_pᵀ Lᵀ P_w.

Differences from the print: L ∈ R^{2×1}, P_w ∈ R^{2×2}, M̄1 → M̄2 (E10; C_p M̄2 = 0,
so the last block row is decoupled); the P E_e term of (38) is restored (E13);
Q = Q1 and R = R1 = I are *fixed* by the Lipschitz bound of the known gravity
nonlinearity (Remark 4, :meth:`sfjm_sym.model.plant.SFJMModel.lipschitz_gravity`),
mapped to e-coordinates by x̃ = ϕ⁻¹ [e_z1; e_z2]: Q_e = Tᵀ Q_x T.

Infeasibility (E11, E13): C_p E_p = [0, D_δ], so the (1,1) entry of Ξ_w1 is
identically 0 for every P_w, L: Z = e_k e_kᵀ (k the first e_w row) is an exact
dual certificate (⟨LMI(x), Z⟩ = 0 for all decision variables x), so (31) ≺ 0 is
infeasible.  :func:`lmi31_certificate` also reports the margin t* of
``max t s.t. LMI ≼ −t I, P ≽ I, P_w ≽ I`` (t* ≈ −0.86 for printed and classic).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, cast

import casadi as cs
import numpy as np

from sfjm_sym.control.tuning import tuning_for
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.validation import finite_array, finite_number
from sfjm_sym.model.params import Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.structure.augmented import augmented_system

__all__ = [
    "PRINTED_GAINS",
    "InfeasibleDesign",
    "Lmi31Certificate",
    "ObserverMatrices",
    "PaperDesign",
    "lmi31_blocks",
    "lmi31_certificate",
    "lmi31_matrix",
    "observer_matrices",
    "printed_gains_check",
    "salvage_design",
    "salvage_lmi_matrix",
    "solver_info",
    "tau_bound_theorem3",
]


class InfeasibleDesign(SfjmError):  # noqa: N818  (a public name: sfjm_sym.synthesis.lmi.InfeasibleDesign)
    """An observer LMI has no solution; ``certificate`` holds the evidence (JSON-serializable)."""

    def __init__(self, message: str, certificate: dict[str, Any] | None = None) -> None:
        super().__init__(message)
        self.certificate = certificate or {}


#: Printed gains of Sec. IV ("by solving (31)"), typed as data. L and P_w are printed as
#: scalars (1.2 and 9.5154); with d_p ∈ R² they are read as 1.2·[1; 1] and 9.5154·I₂ (E10).
PRINTED_GAINS: dict[str, np.ndarray] = {
    "P_a": np.array(
        [
            [1.7679, 0.0411, -0.4405, -0.9936, -0.0487, -0.8086],
            [0.0411, 0.0418, -0.0418, 0.0561, -0.5110, -0.0305],
            [-0.4405, -0.0418, 1.8637, -0.7566, -1.0038, -0.9244],
            [-0.9936, 0.0561, -0.7566, 3.8561, 0.2808, 1.0039],
            [-0.0487, -0.5110, -1.0038, 0.2808, 8.4776, 1.1102],
            [-0.8086, -0.0305, -0.9244, 1.0039, 1.1102, 3.8593],
        ]
    ),
    "H1": np.array([[6.7407], [3.4757]]),
    "P_m": np.array([[1.5463, -1.8281], [-1.8281, 4.8055]]),
    "H2": np.array(
        [
            [8.8956, 3.2595, -56.3453, 3.3579, 0.9777, -2.2376],
            [5.5479, 5.0979, 26.1486, 1.2821, 3.0946, 0.7931],
            [-13.3484, 8.2420, 459.1866, 3.0946, 3.6586, 17.7683],
        ]
    ).T,
    "L": 1.2 * np.ones((2, 1)),
    "P_w": 9.5154 * np.eye(2),
}


def solver_info() -> dict[str, str]:
    """Name and versions of the conic solver stack used for every design."""
    import clarabel
    import cvxpy

    return {"name": "CLARABEL", "clarabel": str(clarabel.__version__), "cvxpy": str(cvxpy.__version__)}


@dataclass(frozen=True)
class ObserverMatrices:
    """Numeric matrices of (20)-(21), (30) and the Remark 4 bound in e-coordinates.

    Attributes
    ----------
    blocks : dict
        A_p, A_2p, E_p, C_p, M2_bar, A_q, A_1q, B_q, B_f, C_q, M1_bar (numpy).
    A_aug, C_aug : ndarray
        [[A_p, A_2p], [A_1q, A_q]] (8×8) and blkdiag(C_p, C_q) (4×8).
    E_e, B_e, M_e : ndarray
        Input matrices of (30): [E_p; 0], [0; B_f], [M̄2; M̄1].
    Q_e : ndarray
        Lipschitz matrix of Remark 4 in e-coordinates (8×8), R = I₄.
    gamma : float
        Lipschitz constant of the gravity term (= c_g).
    T_x : ndarray
        x̃ = T_x e (4×8).
    """

    params: Params
    blocks: dict[str, np.ndarray]
    A_aug: np.ndarray
    C_aug: np.ndarray
    E_e: np.ndarray
    B_e: np.ndarray
    M_e: np.ndarray
    Q_e: np.ndarray
    R: np.ndarray
    gamma: float
    T_x: np.ndarray

    def A_e(self, H1: np.ndarray, H2: np.ndarray) -> np.ndarray:
        """A_e of (30) for gains H1 (2×1), H2 (6×3)."""
        b = self.blocks
        H1, H2 = _gain(H1, (2, 1), "H1"), _gain(H2, (6, 3), "H2")
        return np.block([[b["A_p"] - H1 @ b["C_p"], b["A_2p"]], [b["A_1q"], b["A_q"] - H2 @ b["C_q"]]])


def _gain(value: Any, shape: tuple[int, int], name: str) -> np.ndarray:
    return finite_array(value, name, shape, kind="matrix")


_CACHE: dict[tuple[float, ...], ObserverMatrices] = {}


def observer_matrices(params: Params) -> ObserverMatrices:
    """Matrices of (20)-(21), (30) and Q_e of Remark 4 for ``params`` (cached per parameter vector)."""
    key = tuple(params.vector())
    if key in _CACHE:
        return _CACHE[key]
    aug = augmented_system()
    b = aug.numeric(params.vector())
    A_aug, C_aug = aug.numeric_pair(params.vector())
    E_e = np.vstack([b["E_p"], np.zeros((6, 2))])
    B_e = np.vstack([np.zeros((2, 3)), b["B_f"]])
    M_e = np.vstack([b["M2_bar"], b["M1_bar"]])
    lip = default_model().lipschitz_gravity(params)
    # e = [e_z1, e_s3, e_z2(3), e_z3(3)];  x̃ = ϕ⁻¹ [e_z1; e_z2] = T_x e (the map of sfjm_sym.structure.augmented)
    T_x = np.array(cs.evalf(cs.jacobian(aug.x_of_xi(aug.xi), aug.xi)).full())
    Q_e = T_x.T @ np.asarray(lip["Q"]) @ T_x
    out = ObserverMatrices(params, b, A_aug, C_aug, E_e, B_e, M_e, Q_e, np.asarray(lip["R"]), float(lip["gamma"]), T_x)
    _CACHE[key] = out
    return out


# ----------------------------------------------------------------------------- (31), numpy
#: Row/column labels of the corrected (31): 8 e rows, 2 e_w rows, 4 Δf̃ rows (R), 4 (R1).
LMI31_LABELS: tuple[str, ...] = (
    tuple(f"e[{i}]" for i in range(8))
    + ("e_w[d_l]", "e_w[d_s]")
    + tuple(f"R[{i}]" for i in range(4))
    + tuple(f"R1[{i}]" for i in range(4))
)


def lmi31_blocks(
    mats: ObserverMatrices,
    P_m: np.ndarray,
    P_a: np.ndarray,
    P_w: np.ndarray,
    H1: np.ndarray,
    H2: np.ndarray,
    L: np.ndarray,
    *,
    restore_PEe: bool = True,
) -> dict[str, np.ndarray]:
    """The blocks of corrected (31) evaluated in numpy (independent of cvxpy).

    Parameters
    ----------
    mats : ObserverMatrices
    P_m, P_a, P_w, H1, H2, L : ndarray
        2×2, 6×6, 2×2, 2×1, 6×3, 2×1 (E10 dimensions).
    restore_PEe : bool
        Include the P E_e term of (38) (True, the corrected form) or not (as printed).

    Returns
    -------
    dict
        ``Xi1, off, Xi_w1, PM_e, W_M2`` and the assembled symmetric ``lmi``.
    """
    b = mats.blocks
    P_m, P_a, P_w = _gain(P_m, (2, 2), "P_m"), _gain(P_a, (6, 6), "P_a"), _gain(P_w, (2, 2), "P_w")
    L = _gain(L, (2, 1), "L")
    P = np.block([[P_m, np.zeros((2, 6))], [np.zeros((6, 2)), P_a]])
    Ae = mats.A_e(H1, H2)
    Q = mats.Q_e
    Xi1 = P @ Ae + Ae.T @ P + Q + Q  # Q + Q1, both fixed by Remark 4
    Gam = L @ np.hstack([b["C_p"] @ b["A_p"], b["C_p"] @ b["A_2p"]])
    off = -Gam.T @ P_w + (P @ mats.E_e if restore_PEe else 0.0)
    LCE = L @ b["C_p"] @ b["E_p"]
    Xi_w1 = -P_w @ LCE - LCE.T @ P_w.T
    PM = P @ mats.M_e
    WM2 = P_w @ L @ b["C_p"] @ b["M2_bar"]
    R = mats.R
    Z = np.zeros
    lmi = np.block(
        [
            [Xi1, off, PM, Z((8, 4))],
            [off.T, Xi_w1, Z((2, 4)), WM2],
            [PM.T, Z((4, 2)), -R, Z((4, 4))],
            [Z((4, 8)), WM2.T, Z((4, 4)), -R],
        ]
    )
    return {"Xi1": Xi1, "off": off, "Xi_w1": Xi_w1, "PM_e": PM, "W_M2": WM2, "lmi": 0.5 * (lmi + lmi.T)}


def lmi31_matrix(
    mats: ObserverMatrices,
    P_m: np.ndarray,
    P_a: np.ndarray,
    P_w: np.ndarray,
    H1: np.ndarray,
    H2: np.ndarray,
    L: np.ndarray,
    *,
    restore_PEe: bool = True,
) -> np.ndarray:
    """The assembled corrected (31) (18×18, symmetric) for given matrices; see :func:`lmi31_blocks`."""
    return lmi31_blocks(mats, P_m, P_a, P_w, H1, H2, L, restore_PEe=restore_PEe)["lmi"]


# ----------------------------------------------------------------------------- (31), cvxpy
def _lmi31_cvx(mats: ObserverMatrices, restore_PEe: bool):
    import cvxpy as cp

    b = mats.blocks
    Pm = cp.Variable((2, 2), symmetric=True, name="P_m")
    Pa = cp.Variable((6, 6), symmetric=True, name="P_a")
    Pw = cp.Variable((2, 2), symmetric=True, name="P_w")
    Y1 = cp.Variable((2, 1), name="Y1")
    Y2 = cp.Variable((6, 3), name="Y2")
    W = cp.Variable((2, 1), name="W")
    Z = np.zeros
    PAe = cp.bmat([[Pm @ b["A_p"] - Y1 @ b["C_p"], Pm @ b["A_2p"]], [Pa @ b["A_1q"], Pa @ b["A_q"] - Y2 @ b["C_q"]]])
    P = cp.bmat([[Pm, Z((2, 6))], [Z((6, 2)), Pa]])
    Xi1 = PAe + PAe.T + 2 * mats.Q_e
    G = np.hstack([b["C_p"] @ b["A_p"], b["C_p"] @ b["A_2p"]])  # Γ = L G, Γᵀ P_w = Gᵀ Wᵀ
    off = -G.T @ W.T
    if restore_PEe:
        off = off + cp.bmat([[Pm @ b["E_p"]], [Z((6, 2))]])
    CE = b["C_p"] @ b["E_p"]
    Xiw = -W @ CE - (W @ CE).T
    WM2 = W @ (b["C_p"] @ b["M2_bar"])
    PM = P @ mats.M_e
    R = mats.R
    lmi = cp.bmat(
        [
            [Xi1, off, PM, Z((8, 4))],
            [off.T, Xiw, Z((2, 4)), WM2],
            [PM.T, Z((4, 2)), -R, Z((4, 4))],
            [Z((4, 8)), WM2.T, Z((4, 4)), -R],
        ]
    )
    return {"P_m": Pm, "P_a": Pa, "P_w": Pw, "Y1": Y1, "Y2": Y2, "W": W, "P": P, "lmi": lmi}


@dataclass
class Lmi31Certificate:
    """Result of :func:`lmi31_certificate` (see the module docstring).

    Attributes
    ----------
    t_star : float
        max t s.t. (31) ≼ −t I, P ≽ I, P_w ≽ I (< 0: (31) ≺ 0 has no solution in that normalization).
    t_star_printed_form : float
        The same for (31) as printed (no P E_e term): structurally ≤ 0.
    forcing_block : str
        The block that forces infeasibility, with the reason.
    zero_entry_residual : float
        max |⟨LMI(x), Z⟩| over random decision variables x for the dual certificate Z = e_k e_kᵀ
        (numpy; 0 means the diagonal entry is identically zero).
    lmi_max_eig_at_optimum : float
        Largest eigenvalue of (31) re-evaluated in numpy at the optimizer (should be ≈ −t*).
    """

    params: str
    feasible: bool
    t_star: float
    t_star_printed_form: float
    status: str
    solver: dict[str, str]
    forcing_block: str
    zero_entry_index: int
    zero_entry_residual: float
    lmi_max_eig_at_optimum: float
    solution: dict[str, list] = field(default_factory=dict)
    solve_time_s: float = 0.0

    def summary(self) -> str:
        """One paragraph for the CLI."""
        return (
            f"LMI (31) corrected (E10, E13) for params={self.params}: infeasible. "
            f"max t s.t. LMI <= -t I, P >= I, P_w >= I: t* = {self.t_star:.4f} "
            f"(as printed, without P E_e: {self.t_star_printed_form:.4f}); solver {self.status}. "
            f"Forcing block: {self.forcing_block}"
        )

    def as_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _solve(prob, what: str) -> float:
    import warnings

    import cvxpy as cp

    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "inaccurate": every result is re-checked in numpy
            prob.solve(solver=cp.CLARABEL)
    except cp.error.SolverError as exc:
        raise InfeasibleDesign(f"{what}: solver CLARABEL failed: {exc}") from None
    return time.perf_counter() - t0


def lmi31_certificate(params: Params, *, seed: int = 0) -> Lmi31Certificate:
    """Solve ``max t s.t. (31) ≼ −t I, P ≽ I, P_w ≽ I`` (Clarabel) and analyse the blocks.

    Parameters
    ----------
    params : Params
    seed : int
        Seed of the random decision variables used to confirm, in numpy, that the (e_w[d_l], e_w[d_l])
        entry of (31) is identically zero (dual certificate Z = e_k e_kᵀ).

    Returns
    -------
    Lmi31Certificate
    """
    import cvxpy as cp

    mats = observer_matrices(params)
    out: dict[str, float] = {}
    sol: dict[str, Any] = {}
    status = ""
    elapsed = 0.0
    for restore in (False, True):
        v = _lmi31_cvx(mats, restore)
        t = cp.Variable(name="t")
        lmi = v["lmi"]
        n = lmi.shape[0]
        cons = [0.5 * (lmi + lmi.T) << -t * np.eye(n), v["P"] >> np.eye(8), v["P_w"] >> np.eye(2), t <= 10.0]
        prob = cp.Problem(cp.Maximize(t), cons)
        elapsed += _solve(prob, "LMI (31) certificate")
        if prob.status not in ("optimal", "optimal_inaccurate"):
            raise InfeasibleDesign(f"LMI (31) certificate problem ended with status {prob.status}")
        out["restored" if restore else "printed"] = float(cast(float, t.value))
        if restore:
            status = str(prob.status)
            Pm, Pa, Pw = v["P_m"].value, v["P_a"].value, v["P_w"].value
            H1 = np.linalg.solve(Pm, v["Y1"].value)
            H2 = np.linalg.solve(Pa, v["Y2"].value)
            L = np.linalg.solve(Pw, v["W"].value)
            sol = {"P_m": Pm, "P_a": Pa, "P_w": Pw, "H1": H1, "H2": H2, "L": L}
    lmi_np = lmi31_matrix(mats, **{k: sol[k] for k in ("P_m", "P_a", "P_w", "H1", "H2", "L")})
    k = LMI31_LABELS.index("e_w[d_l]")
    rng = np.random.default_rng(seed)
    resid = 0.0
    for _ in range(5):
        A = rng.normal(size=(2, 2))
        B = rng.normal(size=(6, 6))
        C = rng.normal(size=(2, 2))
        M = lmi31_matrix(
            mats,
            A @ A.T + np.eye(2),
            B @ B.T + np.eye(6),
            C @ C.T + np.eye(2),
            rng.normal(size=(2, 1)),
            rng.normal(size=(6, 3)),
            rng.normal(size=(2, 1)),
        )
        resid = max(resid, abs(M[k, k]))
    CE = mats.blocks["C_p"] @ mats.blocks["E_p"]
    forcing = (
        f"Xi_w1 = -P_w L C_p E_p - (.)^T with C_p E_p = {CE.ravel().tolist()}: its (1,1) entry "
        f"(row e_w[d_l]) is identically 0 for every P_w, L (max |entry| over random P_w, L: {resid:.1e}), "
        "so Z = e_k e_k^T is a dual certificate and (31) < 0 is infeasible (E11); with the P E_e term "
        f"restored (E13) that row also carries (P E_e)_(z1,d_l) = P_m[0,0] >= 1, which forces t* < 0."
    )
    return Lmi31Certificate(
        params=params.name,
        feasible=False,
        t_star=out["restored"],
        t_star_printed_form=out["printed"],
        status=status,
        solver=solver_info(),
        forcing_block=forcing,
        zero_entry_index=k,
        zero_entry_residual=resid,
        lmi_max_eig_at_optimum=float(np.max(np.linalg.eigvalsh(lmi_np))),
        solution={kk: np.asarray(vv).tolist() for kk, vv in sol.items()},
        solve_time_s=elapsed,
    )


# ----------------------------------------------------------------------------- salvage design
@dataclass
class PaperDesign:
    """Salvage design for the paper scheme (see :func:`salvage_design`).

    Attributes
    ----------
    H1, H2 : ndarray
        Gains of (22)-(23) (2×1, 6×3).
    L, P_w : ndarray
        Gains of the d̂_p loop (2×1, 2×2), chosen (not certified) as documented in docs/observer.md.
    P_m, P_a : ndarray
        Blocks of the certified P = blkdiag(P_m, P_a).
    decay, margin : float
        Certified decay rate α and LMI margin.
    """

    params: Params
    H1: np.ndarray
    H2: np.ndarray
    P_m: np.ndarray
    P_a: np.ndarray
    L: np.ndarray
    P_w: np.ndarray
    decay: float
    margin: float
    status: str
    solver: dict[str, str]
    solve_time_s: float

    @property
    def P(self) -> np.ndarray:
        """blkdiag(P_m, P_a)."""
        return np.block([[self.P_m, np.zeros((2, 6))], [np.zeros((6, 2)), self.P_a]])

    def A_e(self) -> np.ndarray:
        """A_e of (30) with these gains."""
        return observer_matrices(self.params).A_e(self.H1, self.H2)


def salvage_lmi_matrix(
    mats: ObserverMatrices, P: np.ndarray, H1: np.ndarray, H2: np.ndarray, decay: float
) -> np.ndarray:
    """Salvage LMI in numpy: [[He(P A_e) + 2αP + Q_e, P M_e], [*, −R]] (12×12, symmetric).

    This is the (e, Δf̃) part of (38) with Q fixed by Remark 4; the e_w block is dropped
    (e_w enters (30) as a bounded input E_e e_w).  ≼ −margin·I certifies
    V̇ ≤ −2α V − margin‖e‖² for V = eᵀPe, e_w = 0, f_q − f̂_q = 0.
    """
    Ae = mats.A_e(H1, H2)
    PAe = P @ Ae
    top = PAe + PAe.T + 2.0 * decay * P + mats.Q_e
    PM = P @ mats.M_e
    M = np.block([[top, PM], [PM.T, -mats.R]])
    return 0.5 * (M + M.T)


def salvage_design(
    params: Params,
    decay: float = 1.0,
    *,
    margin: float = 1e-3,
    L: np.ndarray | None = None,
    P_w: np.ndarray | None = None,
) -> PaperDesign:
    """Salvage design of the paper scheme: (31) without the disturbance-error block.

    Solves (Clarabel)::

        min κ1 + κ2  s.t.  [[He(P A_e) + 2αP + Q_e, P M_e], [*, −R]] ≼ −margin·I,
                           P = blkdiag(P_m, P_a) ≽ I,
                           [[κ1 I, Y1ᵀ], [Y1, I]] ≽ 0,  [[κ2 I, Y2ᵀ], [Y2, I]] ≽ 0,

    with Y1 = P_m H1, Y2 = P_a H2 (so ‖H_i‖ ≤ ‖Y_i‖ ≤ √κ_i since P ≽ I): the minimum-gain-norm
    observer (22)-(23) whose error e decays at rate ≥ α under the Lipschitz gravity error
    (Remark 4) when e_w and f_q − f̂_q vanish.  Maximising α instead drives the gains to 1e4.

    Parameters
    ----------
    params : Params
    decay : float
        Decay rate α > 0 (1/s).
    margin : float
        Strictness margin (> 0) of the LMI.
    L, P_w : ndarray, optional
        Gains of the d̂_p loop (not certifiable, E11); default L = ``tuning_for(params).paper_L``, P_w = I₂.

    Raises
    ------
    SfjmError
        For a non-positive or non-finite ``decay`` / ``margin``.
    InfeasibleDesign
        If the LMI has no solution (e.g. α too large for the gain bound).
    """
    import cvxpy as cp

    decay = finite_number(decay, "decay", positive=True)
    margin = finite_number(margin, "margin", positive=True)
    mats = observer_matrices(params)
    b = mats.blocks
    Pm = cp.Variable((2, 2), symmetric=True)
    Pa = cp.Variable((6, 6), symmetric=True)
    Y1 = cp.Variable((2, 1))
    Y2 = cp.Variable((6, 3))
    k1, k2 = cp.Variable(), cp.Variable()
    Z = np.zeros
    P = cp.bmat([[Pm, Z((2, 6))], [Z((6, 2)), Pa]])
    PAe = cp.bmat([[Pm @ b["A_p"] - Y1 @ b["C_p"], Pm @ b["A_2p"]], [Pa @ b["A_1q"], Pa @ b["A_q"] - Y2 @ b["C_q"]]])
    top = PAe + PAe.T + 2.0 * float(decay) * P + mats.Q_e
    PM = P @ mats.M_e
    M = cp.bmat([[top, PM], [PM.T, -mats.R]])
    # solve with 1.5× the margin so that solver tolerances cannot eat the certified margin
    cons = [
        0.5 * (M + M.T) << -1.5 * float(margin) * np.eye(12),
        Pm >> np.eye(2),
        Pa >> np.eye(6),
        cp.bmat([[k1 * np.eye(1), Y1.T], [Y1, np.eye(2)]]) >> 0,
        cp.bmat([[k2 * np.eye(3), Y2.T], [Y2, np.eye(6)]]) >> 0,
    ]
    prob = cp.Problem(cp.Minimize(k1 + k2), cons)
    elapsed = _solve(prob, "salvage design")
    tried = [f"min-gain: {prob.status}"]
    if prob.status in ("infeasible", "infeasible_inaccurate"):
        raise InfeasibleDesign(
            f"salvage LMI (paper scheme, decay={decay}) is {prob.status}",
            {"scheme": "paper", "decay": decay, "status": prob.status},
        )
    if prob.status not in ("optimal", "optimal_inaccurate"):
        # Large Lipschitz bounds (table1: c_g = 34.3, γ² = 1179) make the min-gain problem stall
        # (Clarabel: iteration limit).  Fall back to the largest LMI margin under a gain bound G,
        # for growing G; the result is re-checked in numpy below like any other.
        t = cp.Variable()
        for G in (1e3, 1e4, 1e5, 1e6):
            fb = cp.Problem(
                cp.Maximize(t),
                [
                    0.5 * (M + M.T) << -t * np.eye(12),
                    Pm >> np.eye(2),
                    Pa >> np.eye(6),
                    t <= 1.0,
                    cp.norm(Y1, "fro") <= G,
                    cp.norm(Y2, "fro") <= G,
                ],
            )
            elapsed += _solve(fb, "salvage design (bounded gain)")
            tried.append(f"gain bound {G:g}: {fb.status}, t = {t.value}")
            if fb.status in ("optimal", "optimal_inaccurate") and t.value is not None and t.value >= 1.5 * margin:
                prob = fb
                break
        else:
            raise InfeasibleDesign(
                f"salvage LMI (paper scheme, decay={decay}) not solved: " + "; ".join(tried),
                {"scheme": "paper", "decay": decay, "status": prob.status, "tried": tried},
            )
    Pm_s, Pa_s, Y1_s, Y2_s = (cast(np.ndarray, v.value) for v in (Pm, Pa, Y1, Y2))  # set: a solution was found
    Pm_v, Pa_v = 0.5 * (Pm_s + Pm_s.T), 0.5 * (Pa_s + Pa_s.T)
    H1 = np.linalg.solve(Pm_v, Y1_s)
    H2 = np.linalg.solve(Pa_v, Y2_s)
    P_v = np.block([[Pm_v, np.zeros((2, 6))], [np.zeros((6, 2)), Pa_v]])
    worst = float(np.max(np.linalg.eigvalsh(salvage_lmi_matrix(mats, P_v, H1, H2, float(decay)))))
    if worst > -float(margin) or np.min(np.linalg.eigvalsh(P_v)) <= 0:
        raise InfeasibleDesign(
            f"salvage LMI (paper scheme, decay={decay}): solver status {prob.status} but the numpy re-check "
            f"gives max eigenvalue {worst:.3g} > -margin = {-margin:.3g}",
            {"scheme": "paper", "decay": decay, "status": prob.status, "lmi_max_eig": worst},
        )
    if L is None:
        L = np.array(tuning_for(params).paper_L, dtype=float).reshape(2, 1)
    else:
        L = _gain(L, (2, 1), "L")
    P_w = np.eye(2) if P_w is None else _gain(P_w, (2, 2), "P_w")
    return PaperDesign(
        params, H1, H2, Pm_v, Pa_v, L, P_w, float(decay), float(margin), str(prob.status), solver_info(), elapsed
    )


# ----------------------------------------------------------------------------- Theorem 3
def tau_bound_theorem3(
    params: Params, P_a: np.ndarray, *, mu: float = 1.0, Q_a: np.ndarray | None = None, R_a: np.ndarray | None = None
) -> dict[str, Any]:
    """Theorem 3's bound τ > ‖B_f‖⁻¹(‖A_1q‖ + ½‖P_a⁻¹Q_a‖μ + ½‖M̄1 R_a⁻¹ M̄1ᵀ P_a‖μ + 1), computed.

    Q_a defaults to the Remark 4 matrix restricted to e_q (γ² on θ_l), R_a to I₄, μ to the
    paper's 1.  The proof's step ‖e_qᵀP_aB_f‖ ≥ ‖e_qᵀP_a‖‖B_f‖ is false (E14): B_f has rank 2,
    so e_qᵀP_aB_f = 0 on a 4-dimensional subspace of e_q ≠ 0, where no τ gives reaching; the
    returned ``counterexample_e_q`` is such a vector.

    Returns
    -------
    dict
        ``tau_bound`` (2-norms), the terms, ``rank_B_f``, ``cond_BfTBf`` (inf: B_f† of (45)
        does not exist), ``counterexample_e_q`` and ``|e_q^T P_a B_f|`` for it.
    """
    mats = observer_matrices(params)
    b = mats.blocks
    P_a = _gain(P_a, (6, 6), "P_a")
    Q_a = mats.Q_e[2:, 2:] if Q_a is None else _gain(Q_a, (6, 6), "Q_a")
    R_a = mats.R if R_a is None else _gain(R_a, (4, 4), "R_a")
    mu = finite_number(mu, "mu", positive=True)
    for name, M in (("P_a", P_a), ("R_a", R_a)):
        if np.min(np.linalg.eigvalsh(0.5 * (M + M.T))) <= 0:
            raise SfjmError(
                f"{name} must be symmetric positive definite (Theorem 3); its smallest eigenvalue is "
                f"{np.min(np.linalg.eigvalsh(0.5 * (M + M.T))):.3g}"
            )
    nB = np.linalg.norm(b["B_f"], 2)
    t1 = np.linalg.norm(b["A_1q"], 2)
    t2 = 0.5 * np.linalg.norm(np.linalg.solve(P_a, Q_a), 2) * mu
    t3 = 0.5 * np.linalg.norm(b["M1_bar"] @ np.linalg.solve(R_a, b["M1_bar"].T) @ P_a, 2) * mu
    tau = (t1 + t2 + t3 + 1.0) / nB
    K = (P_a @ b["B_f"]).T  # e_qᵀ P_a B_f = 0  <=>  e_q ∈ ker(B_fᵀ P_a)
    _, _, vh = np.linalg.svd(K)
    e_q = vh[-1]
    sv = np.linalg.svd(b["B_f"].T @ b["B_f"], compute_uv=False)
    return {
        "tau_bound": float(tau),
        "mu": mu,
        "norm_B_f": float(nB),
        "norm_A_1q": float(t1),
        "half_norm_Pa_inv_Qa_mu": float(t2),
        "half_norm_M1_Ra_M1_Pa_mu": float(t3),
        "rank_B_f": int(np.sum(np.linalg.svd(b["B_f"], compute_uv=False) > 1e-9)),
        "cond_BfTBf": float(sv[0] / sv[-1]) if sv[-1] > 1e-12 * sv[0] else float("inf"),
        "counterexample_e_q": e_q.tolist(),
        "norm_eqT_Pa_Bf": float(np.linalg.norm(e_q @ P_a @ b["B_f"])),
        "norm_eqT_Pa_times_norm_Bf": float(np.linalg.norm(e_q @ P_a) * nB),
    }


# ----------------------------------------------------------------------------- printed gains
def printed_gains_check(params: Params) -> dict[str, Any]:
    """Evaluate the printed P_a, P_m, H1, H2, L, P_w against corrected (31) and (30), in numpy.

    Returns
    -------
    dict
        ``A_e_max_re`` (max Re eig of A_e), ``A_e_eigs``, ``Pa_Aq_max_eig`` (largest eigenvalue of
        P_a(A_q − H2C_q) + (·)ᵀ, a diagonal block of Ξ1 − Q − Q1), ``Pm_Ap_max_eig``,
        ``lmi31_max_eig`` (corrected (31) at the printed values), ``lmi31_printed_form_max_eig``,
        ``P_a_min_eig``, ``P_m_min_eig``.
    """
    g = PRINTED_GAINS
    mats = observer_matrices(params)
    b = mats.blocks
    Ae = mats.A_e(g["H1"], g["H2"])
    eigs = np.linalg.eigvals(Ae)
    X = g["P_a"] @ (b["A_q"] - g["H2"] @ b["C_q"])
    Y = g["P_m"] @ (b["A_p"] - g["H1"] @ b["C_p"])
    args = [g[k] for k in ("P_m", "P_a", "P_w", "H1", "H2", "L")]
    lmi = lmi31_matrix(mats, *args)
    lmi_pr = lmi31_matrix(mats, *args, restore_PEe=False)
    return {
        "params": params.name,
        "A_e_max_re": float(np.max(eigs.real)),
        "A_e_eigs": [[float(e.real), float(e.imag)] for e in sorted(eigs, key=lambda z: (z.real, z.imag))],
        "Pa_Aq_max_eig": float(np.max(np.linalg.eigvalsh(X + X.T))),
        "Pm_Ap_max_eig": float(np.max(np.linalg.eigvalsh(Y + Y.T))),
        "lmi31_max_eig": float(np.max(np.linalg.eigvalsh(lmi))),
        "lmi31_printed_form_max_eig": float(np.max(np.linalg.eigvalsh(lmi_pr))),
        "P_a_min_eig": float(np.min(np.linalg.eigvalsh(g["P_a"]))),
        "P_m_min_eig": float(np.min(np.linalg.eigvalsh(g["P_m"]))),
    }
