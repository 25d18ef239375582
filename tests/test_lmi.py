"""LMI (31), its infeasibility certificate, the salvage design and the printed gains (Sec. III.C, IV)."""

import numpy as np
import pytest

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import preset
from sfjm_sym.synthesis.lmi import (
    LMI31_LABELS,
    PRINTED_GAINS,
    InfeasibleDesign,
    lmi31_certificate,
    lmi31_matrix,
    observer_matrices,
    printed_gains_check,
    salvage_design,
    salvage_lmi_matrix,
    tau_bound_theorem3,
)


@pytest.mark.parametrize("name", ["printed", "classic"])
def test_lmi31_certificate_negative(name):
    cert = lmi31_certificate(preset(name))
    assert cert.status == "optimal"
    assert cert.t_star < -0.5  # prototype: ≈ -0.86
    assert cert.t_star == pytest.approx(-0.86, abs=0.02)
    # independent numpy re-evaluation of (31) at the cvxpy optimizer: max eig = -t*
    sol = {k: np.asarray(v) for k, v in cert.solution.items()}
    worst = float(np.linalg.eigvalsh(lmi31_matrix(observer_matrices(preset(name)), **sol)).max())
    assert worst == pytest.approx(-cert.t_star, rel=1e-5)
    assert cert.lmi_max_eig_at_optimum == pytest.approx(worst, rel=1e-12)
    # the printed form (no P E_e) is structurally bounded by 0, never < 0
    assert -1e-6 <= cert.t_star_printed_form <= 1e-6
    assert cert.zero_entry_residual == 0.0
    assert "e_w[d_l]" in cert.forcing_block


def test_zero_diagonal_is_exact_dual_certificate():
    mats = observer_matrices(preset("printed"))
    k = LMI31_LABELS.index("e_w[d_l]")
    rng = np.random.default_rng(5)
    for _ in range(10):
        a, b, c = rng.normal(size=(2, 2)), rng.normal(size=(6, 6)), rng.normal(size=(2, 2))
        M = lmi31_matrix(
            mats,
            a @ a.T + np.eye(2),
            b @ b.T + np.eye(6),
            c @ c.T + np.eye(2),
            rng.normal(size=(2, 1)) * 10,
            rng.normal(size=(6, 3)) * 10,
            rng.normal(size=(2, 1)) * 10,
        )
        assert M[k, k] == 0.0
        # hence the LMI is never negative definite
        assert np.max(np.linalg.eigvalsh(M)) >= 0.0


def test_q_e_maps_lipschitz_bound():
    p = preset("printed")
    mats = observer_matrices(p)
    # e index of θ_l: z2 = [θ_m, θ_l, w_m] -> e[3]
    assert mats.Q_e[3, 3] == pytest.approx(p.c_g**2)
    assert np.count_nonzero(mats.Q_e) == 1
    # x̃ = T_x e reproduces ϕ⁻¹ z for a random error
    e = np.arange(1.0, 9.0)
    assert mats.T_x @ e == pytest.approx(np.array([e[2], e[3], e[4], e[0]]))


@pytest.mark.parametrize("name,expected", [("printed", -1.50), ("classic", -1.98)])
def test_printed_gains_findings(name, expected):
    r = printed_gains_check(preset(name))
    assert r["A_e_max_re"] == pytest.approx(expected, abs=0.01)
    assert r["Pa_Aq_max_eig"] == pytest.approx(1429, abs=1.0)
    assert r["lmi31_max_eig"] > 1000
    # independent: eigenvalues of A_e recomputed from the block formula
    b = observer_matrices(preset(name)).blocks
    g = PRINTED_GAINS
    Ae = np.block([[b["A_p"] - g["H1"] @ b["C_p"], b["A_2p"]], [b["A_1q"], b["A_q"] - g["H2"] @ b["C_q"]]])
    assert np.max(np.linalg.eigvals(Ae).real) == pytest.approx(r["A_e_max_re"], abs=1e-9)


@pytest.mark.parametrize("name", ["printed", "classic"])
@pytest.mark.parametrize("alpha", [0.5, 1.0, 2.0])
def test_salvage_design_rechecked(name, alpha):
    p = preset(name)
    d = salvage_design(p, alpha)
    mats = observer_matrices(p)
    M = salvage_lmi_matrix(mats, d.P, d.H1, d.H2, alpha)
    assert np.max(np.linalg.eigvalsh(M)) <= -d.margin
    assert np.min(np.linalg.eigvalsh(d.P)) >= 1 - 1e-4  # P ≽ I up to solver tolerance
    # decay rate achieved: the LMI implies Re eig(A_e) <= -alpha
    assert np.max(np.linalg.eigvals(d.A_e()).real) < -alpha
    # Lyapunov re-check independent of the LMI assembly
    Ae = d.A_e()
    X = d.P @ Ae + Ae.T @ d.P + 2 * alpha * d.P
    assert np.max(np.linalg.eigvalsh(X)) < 0
    # well posed: gains in the hundreds, cond(P) ~ 1e3
    assert np.linalg.norm(d.H2, 2) < 3e3
    assert np.linalg.cond(d.P) < 1e4


def test_salvage_errors():
    with pytest.raises(SfjmError, match="decay"):
        salvage_design(preset("printed"), -1.0)
    with pytest.raises(InfeasibleDesign):
        salvage_design(preset("printed"), 100.0)


def test_tau_bound_and_E14():
    tb = tau_bound_theorem3(preset("printed"), PRINTED_GAINS["P_a"])
    assert tb["rank_B_f"] == 2
    assert tb["cond_BfTBf"] == float("inf")
    assert tb["norm_eqT_Pa_Bf"] < 1e-10 < tb["norm_eqT_Pa_times_norm_Bf"]
    # recompute the bound by hand
    b = observer_matrices(preset("printed")).blocks
    Pa = PRINTED_GAINS["P_a"]
    Qa = np.zeros((6, 6))
    Qa[1, 1] = 3.33**2
    manual = (
        np.linalg.norm(b["A_1q"], 2)
        + 0.5 * np.linalg.norm(np.linalg.solve(Pa, Qa), 2)
        + 0.5 * np.linalg.norm(b["M1_bar"] @ b["M1_bar"].T @ Pa, 2)
        + 1
    ) / np.linalg.norm(b["B_f"], 2)
    assert tb["tau_bound"] == pytest.approx(manual)
    assert tb["tau_bound"] > 7  # the paper's tau = 7 does not satisfy its own bound with the printed P_a


def test_bad_gain_shape():
    mats = observer_matrices(preset("printed"))
    with pytest.raises(SfjmError, match="L has shape"):
        lmi31_matrix(mats, np.eye(2), np.eye(6), np.eye(2), np.zeros((2, 1)), np.zeros((6, 3)), np.array([[1.2]]))
