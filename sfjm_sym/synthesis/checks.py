"""The observer/LMI claims of Sec. III.B-D as :class:`~sfjm_sym.structure.checks.Check` records.

:func:`design_checks` is part of ``sfjm verify`` (Theorem 2, (31), the printed gains, errata E10,
E11, E13, E14); it needs the ``design`` extra (cvxpy, clarabel).
"""

from __future__ import annotations

import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.model.params import Params
from sfjm_sym.structure.checks import Check, Status

__all__ = ["design_checks"]


def _confirmed(evidence: bool) -> Status:
    """Status of a check of a printed claim that an erratum says is false: confirmed only by the evidence."""
    return "erratum-confirmed" if evidence else "fails"


def design_checks(params: Params) -> list[Check]:
    """Observer/LMI claims of Sec. III.B-D for ``sfjm verify`` (evidence in ``detail``)."""
    from sfjm_sym.synthesis.lmi import (
        PRINTED_GAINS,
        lmi31_certificate,
        observer_matrices,
        printed_gains_check,
        salvage_design,
        salvage_lmi_matrix,
        tau_bound_theorem3,
    )

    out: list[Check] = []
    mats = observer_matrices(params)
    b = mats.blocks
    pg = printed_gains_check(params)
    # E10: dimensions
    dims = (
        f"d_p in R^{b['E_p'].shape[1]}, s_p in R^{b['C_p'].shape[0]} => L is {b['E_p'].shape[1]}x"
        f"{b['C_p'].shape[0]}, P_w is {b['E_p'].shape[1]}x{b['E_p'].shape[1]}; C_p is {b['C_p'].shape}, "
        f"M1_bar is {b['M1_bar'].shape} (C_p M1_bar undefined), C_p M2_bar = "
        f"{(b['C_p'] @ b['M2_bar']).ravel().tolist()}"
    )
    e10 = (b["E_p"].shape[1], b["C_p"].shape[0]) != (1, 1) and b["C_p"].shape[1] != b["M1_bar"].shape[0]
    out.append(
        Check(
            "E10.dimensions",
            "(22)-(25), (29), (31)",
            "L = 1.2 and P_w = 9.5154 are scalars; C_p M1_bar appears in (23), (29), (31)",
            _confirmed(e10),
            dims,
            "E10",
        )
    )
    # E11: zero eigenvalue of -L C_p E_p
    rng = np.random.default_rng(0)
    eigs = []
    for _ in range(5):
        L = rng.normal(size=(2, 1))
        eigs.append(np.min(np.abs(np.linalg.eigvals(-L @ b["C_p"] @ b["E_p"]))))
    cert = lmi31_certificate(params)
    out.append(
        Check(
            "E11.e_w_zero_eigenvalue",
            "(29)",
            "the disturbance-error dynamics -L C_p E_p can be made Hurwitz",
            _confirmed(max(eigs) < 1e-12 and cert.zero_entry_residual == 0.0),
            f"C_p E_p = {(b['C_p'] @ b['E_p']).ravel().tolist()}: min |eig(-L C_p E_p)| over 5 random L "
            f"= {max(eigs):.1e} (exact 0); (31)'s (e_w[d_l], e_w[d_l]) entry identically 0 "
            f"(residual {cert.zero_entry_residual:.1e})",
            "E11",
        )
    )
    # E13: infeasibility of corrected (31), printed gains
    out.append(
        Check(
            "E13.lmi31_infeasible",
            "(31), (38)",
            "(31) is feasible (the printed gains were obtained by solving it)",
            _confirmed(cert.t_star < 0),
            f"corrected (31) (P E_e restored, Q = Q1 = Q_e, R = R1 = I from Remark 4): max t s.t. "
            f"LMI <= -tI, P >= I, P_w >= I gives t* = {cert.t_star:.4f} (as printed without P E_e: "
            f"{cert.t_star_printed_form:.2e}), numpy max eig at optimum {cert.lmi_max_eig_at_optimum:.4f}; "
            f"{cert.solver['name']} {cert.status}",
            "E13",
        )
    )
    out.append(
        Check(
            "E13.printed_gains_lmi31",
            "(31), Sec. IV",
            "the printed P_a, P_m, H1, H2, L, P_w satisfy (31)",
            _confirmed(pg["lmi31_max_eig"] > 0),
            f"largest eigenvalue of P_a(A_q - H2 C_q) + (.)^T = {pg['Pa_Aq_max_eig']:.2f} (> 0); corrected "
            f"(31) at the printed values: max eig {pg['lmi31_max_eig']:.2f}; P_a min eig "
            f"{pg['P_a_min_eig']:.4f}",
            "E13",
        )
    )
    out.append(
        Check(
            "T2.printed_gains_hurwitz",
            "(30), Sec. IV",
            "the printed H1, H2 make A_e Hurwitz",
            "holds" if pg["A_e_max_re"] < 0 else "fails",
            f"max Re eig(A_e) = {pg['A_e_max_re']:.4f} (params {params.name})",
        )
    )
    # salvage design
    try:
        d = salvage_design(params, 1.0)
        M = salvage_lmi_matrix(mats, d.P, d.H1, d.H2, 1.0)
        lmax = float(np.max(np.linalg.eigvalsh(M)))
        ok = lmax <= -d.margin and np.max(np.linalg.eigvals(d.A_e()).real) < -1.0
        out.append(
            Check(
                "T2.salvage_design",
                "(31) without the e_w block",
                "a decay-rate observer (22)-(23) with the Remark 4 bound exists (project's design)",
                "holds" if ok else "fails",
                f"alpha = 1: LMI max eig {lmax:.3g} (numpy), |H1| = {np.linalg.norm(d.H1, 2):.4g}, "
                f"|H2| = {np.linalg.norm(d.H2, 2):.4g}, cond(P) = {np.linalg.cond(d.P):.3g}, "
                f"max Re eig(A_e) = {np.max(np.linalg.eigvals(d.A_e()).real):.3f}",
            )
        )
    except SfjmError as exc:
        out.append(
            Check(
                "T2.salvage_design",
                "(31) without the e_w block",
                "a decay-rate observer (22)-(23) with the Remark 4 bound exists",
                "fails",
                str(exc),
            )
        )
    # E14
    tb = tau_bound_theorem3(params, PRINTED_GAINS["P_a"])
    out.append(
        Check(
            "E14.theorem3_4",
            "(41)-(46)",
            "||e_q^T P_a B_f|| >= ||e_q^T P_a|| ||B_f|| and B_f^+ = (B_f^T B_f)^-1 B_f^T exists",
            _confirmed(tb["rank_B_f"] < 3 and tb["norm_eqT_Pa_Bf"] < tb["norm_eqT_Pa_times_norm_Bf"]),
            f"rank B_f = {tb['rank_B_f']} of 3 columns, cond(B_f^T B_f) = {tb['cond_BfTBf']}; e_q with "
            f"||e_q^T P_a B_f|| = {tb['norm_eqT_Pa_Bf']:.1e} but ||e_q^T P_a|| ||B_f|| = "
            f"{tb['norm_eqT_Pa_times_norm_Bf']:.3g}; Theorem 3's bound with printed P_a, mu = 1: "
            f"tau > {tb['tau_bound']:.2f} (paper uses tau = 7)",
            "E14",
        )
    )
    return out
