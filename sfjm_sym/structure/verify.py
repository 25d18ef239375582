"""`sfjm verify`: every printed matrix of Sec. IV and every structural claim, checked.

Printed numbers are compared with the expressions evaluated at the ``printed``
preset (the numbers they were printed for); structural claims (Theorem 1,
Remarks 3 and 6, eqs (17)-(21)) are checked on the symbolic model, i.e. for
every parameter value, and the rank conditions at the selected preset.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import casadi as cs
import numpy as np

from sfjm_sym.model.delta_f import delta_f_corrected, delta_f_printed, param_vector, physical_symbols
from sfjm_sym.model.params import TABLE1_PHYSICAL, Params, preset
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.model.printed import PRINTED, TABLE1_AS_PRINTED
from sfjm_sym.structure.augmented import BLOCK_NAMES, augmented_system
from sfjm_sym.structure.checks import Check
from sfjm_sym.structure.diagnose import UnknownInputSystem, invariant_zeros, unknown_input_system
from sfjm_sym.structure.symcheck import compare
from sfjm_sym.structure.transform import theorem1

__all__ = ["run_checks"]


def _num(expr: cs.SX, model: SFJMModel, params: Params) -> np.ndarray:
    return np.array(cs.Function("ev", [model.p], [cs.SX(expr)])(params.vector()).full())


def _fmt(a: np.ndarray) -> str:
    return np.array2string(np.asarray(a), precision=4, suppress_small=True, separator=",").replace("\n", "")


def _printed_checks(model: SFJMModel) -> Iterable[Check]:
    pr = preset("printed")
    mats = model.matrices_sym
    lf = model.linear_form(pr)
    th = theorem1(lf.E_l, lf.C, lf.D_s, lf.D_N)
    blk = th.blocks(mats["A"], mats["B"], mats["M"], mats["B_a"])
    derived = {
        "A": mats["A"],
        "B": mats["B"],
        "E_m": mats["E_m"],
        "E_l": mats["E_l"],
        "C": mats["C"],
        "M": mats["M"],
        "D_s": mats["D_s"],
        "D_N": mats["D_N"],
        "B_a": mats["B_a"],
        "phi": cs.SX(th.phi),
        "psi": cs.SX(th.psi),
        "phi_M": blk.phiM,
        "phi_B": blk.phiB,
        "psi_D_s": cs.SX(th.psi_D_s),
        "phi_A_phi_inv": blk.phiAphi_inv,
        "phi_E_l": cs.SX(th.phi_E_l),
        "psi_D_N": cs.SX(th.psi_D_N),
    }
    source = {
        "phi": "(5),(10),(13)",
        "psi": "(10)",
        "phi_A_phi_inv": "Th. 1",
        "phi_E_l": "(14)",
        "psi_D_N": "(15)",
        "psi_D_s": "(16)",
        "phi_M": "after (17)",
        "phi_B": "after (17)",
    }
    for name, expr in derived.items():
        got = _num(expr, model, pr)
        ok = got.shape == PRINTED[name].shape and np.allclose(got, PRINTED[name], atol=1e-12, rtol=0)
        yield Check(
            id=f"IV.{name}",
            equation=f"Sec. IV {source.get(name, '(3)')}",
            claim=f"the printed {name} equals the one derived from the model expressions",
            status="holds" if ok else "fails",
            detail=f"derived {_fmt(got)}" + ("" if ok else f" vs printed {_fmt(PRINTED[name])}"),
        )
    got = np.array(th.psi_C_phi_inv.full())
    is_identity = np.array_equal(got, np.eye(4))
    differs = not np.allclose(got, PRINTED["psi_C_phi_inv"])
    yield Check(
        id="E8.psi_C_phi_inv",
        equation="Sec. IV, (12)",
        claim="printed psi C phi^-1 has last row [2 2 0 1]",
        status="erratum-confirmed" if (is_identity and differs) else "fails",
        detail=f"derived psi C phi^-1 = {_fmt(got)} (identity: {is_identity}); printed last row "
        f"{PRINTED['psi_C_phi_inv'][3].tolist()}",
        erratum="E8",
    )


def _theorem1_checks(model: SFJMModel, params: Params) -> Iterable[Check]:
    lf = model.linear_form(params)
    th = theorem1(lf.E_l, lf.C, lf.D_s, lf.D_N)
    rank = np.linalg.matrix_rank
    yield Check(
        "T1.rank_CE",
        "Th. 1, (7)-(9)",
        "rank(C E_l) = rank(E_l) < n",
        "holds" if rank(lf.C @ lf.E_l) == rank(lf.E_l) < 4 else "fails",
        f"rank(C E_l) = {rank(lf.C @ lf.E_l)}, rank(E_l) = {rank(lf.E_l)}",
    )
    yield Check(
        "T1.E2_C22",
        "(5),(10)",
        "E_2 and C_22 are nonsingular",
        "holds" if abs(np.linalg.det(np.array(th.E2))) > 0 and abs(np.linalg.det(np.array(th.C22))) > 0 else "fails",
        f"E_2 = {_fmt(np.array(th.E2))}, C_22 = {_fmt(np.array(th.C22))}",
    )
    exp = th.expected()
    claims = {
        "phi1_E_l": ("(6)", "phi1 E_l = [0; E_2]", th.phi1 @ th.E_l, cs.vertcat(cs.DM.zeros(th.n - th.q, th.q), th.E2)),
        "phi2_inverse": (
            "(13)",
            "phi2 (13) is the inverse of the phi2^-1 before (12)",
            th.phi2 @ th.phi2_inv,
            cs.DM.eye(th.n),
        ),
        "phi_E_l": ("(14)", "phi E_l = [E_2; 0]", th.phi_E_l, exp["phi_E_l"]),
        "psi_C_phi_inv": ("(12)", "psi C phi^-1 = blkdiag(C_22, C_3)", th.psi_C_phi_inv, exp["psi_C_phi_inv"]),
        "psi_D_N": ("(15)", "psi D_N = [D_delta; 0]", th.psi_D_N, exp["psi_D_N"]),
        "psi_D_s": ("(16)", "psi D_s = [0; D_s1]", th.psi_D_s, exp["psi_D_s"]),
    }
    for key, (eq, claim, got, want) in claims.items():
        c = compare(got, want)
        yield Check(f"T1.{key}", eq, claim, "holds" if c.equal else "fails", f"{c.method}: {c.detail}")
    mats = model.matrices_sym
    blk = th.blocks(mats["A"], mats["B"], mats["M"], mats["B_a"])
    q = th.q
    struct: dict[str, tuple[str, str, Any, Any]] = {
        "phi_B_a": ("(17)", "phi B_a = [0; B_a1] (C_12 = 0, E_1 = 0, B_a2 = 0)", blk.Ba_top, cs.SX.zeros(q, 2)),
        "phi_B": (
            "after (17)",
            "phi B = [0; B_1], B_1 = [0 0 k_tau/J_m]^T",
            blk.phiB,
            cs.vertcat(0, 0, 0, model.par("b")),
        ),
        "phi_M": (
            "after (17)",
            "phi M = [M_2; M_1], M_2 = [0 0 0 1], M_1 = [I_3 0]",
            blk.phiM,
            cs.vertcat(cs.horzcat(cs.SX.zeros(1, 3), 1), cs.horzcat(cs.SX.eye(3), cs.SX.zeros(3, 1))),
        ),
        "phi_A_phi_inv": (
            "Th. 1",
            "phi A phi^-1 = [[0, a41, -a41, 0], [0,0,0,1], [1,0,0,0], [0, -a31, a31, -a33]]",
            blk.phiAphi_inv,
            cs.vertcat(
                cs.horzcat(0, model.par("a41"), -model.par("a41"), 0),
                cs.horzcat(0, 0, 0, 1),
                cs.horzcat(1, 0, 0, 0),
                cs.horzcat(0, -model.par("a31"), model.par("a31"), -model.par("a33")),
            ),
        ),
    }
    for key, (eq, claim, got, want) in struct.items():
        c = compare(got, want)
        yield Check(
            f"R6.{key}" if key != "phi_A_phi_inv" else "T1.phi_A_phi_inv_symbolic",
            eq,
            claim,
            "holds" if c.equal else "fails",
            f"symbolic in p, {c.method}: {c.detail}",
        )
    # (17) as printed has a sign error in its second term (E8); show it on an instance where it matters
    rng = np.random.default_rng(7)
    El_r, C_r = rng.normal(size=(4, 1)), rng.normal(size=(4, 4))
    th_r = theorem1(El_r, C_r)
    Ba_r = rng.normal(size=(4, 2))
    true_r = np.array((th_r.phi @ cs.DM(Ba_r)).full())
    printed_r = np.array(th_r.phi_Ba_printed_17(cs.DM(Ba_r)).full())
    paper_case = np.array(th.phi_Ba_printed_17(cs.DM(lf.B_a)).full())
    err = float(np.max(np.abs(true_r - printed_r)))
    harmless = np.allclose(paper_case, np.array((th.phi @ cs.DM(lf.B_a)).full()))
    yield Check(
        "E8.eq17_sign",
        "(17)",
        "phi B_a = [C22^-1 C12 B_a1 + (C22^-1 C12 E1 E2^-1 + I) B_a2; ...]",
        "erratum-confirmed" if err > 1e-6 and harmless else "fails",
        f"random (E_l, C, B_a): printed formula off by {err:.3g}; correct sign is "
        f"-C22^-1 C12 E1 E2^-1 (product of (13) and (5)); harmless for the SFJM (C_12 = 0, E_1 = 0): {harmless}",
        erratum="E8",
    )


def _remark_checks(model: SFJMModel, params: Params) -> Iterable[Check]:
    mats = model.matrices_sym
    fa = cs.vertcat(model.exo("d_m"), model.exo("u_f"))
    c = compare(mats["B_a"] @ fa, mats["E_m"] * (model.exo("d_m") + model.par("b") * model.exo("u_f")))
    yield Check(
        "R3.virtual_fault",
        "Remark 3",
        "B_a f_a = E_m (d_m + k_tau/J_m u_f)",
        "holds" if c.equal else "fails",
        f"{c.method}: {c.detail}",
    )
    lf = model.linear_form(params)
    aug = augmented_system(model)
    nb = aug.numeric(params.vector())
    rBa, rBf = np.linalg.matrix_rank(lf.B_a), np.linalg.matrix_rank(nb["B_f"])
    yield Check(
        "E6.rank_B_a",
        "(4), (21), (45)",
        "f_a = [d_m; u_f] and f_q are estimable; B_f^+ = (B_f^T B_f)^-1 B_f^T exists",
        "erratum-confirmed" if rBa == 1 and rBf < nb["B_f"].shape[1] else "fails",
        f"rank(B_a) = {rBa} of 2 columns, rank(B_f) = {rBf} of {nb['B_f'].shape[1]}: B_f^T B_f is singular; "
        "only v = d_m + b u_f is identifiable",
        erratum="E6",
    )
    jac, form = aug.jacobians(), aug.formulas()
    for key, eq, claim in (
        ("p_from_u", "(18), Remark 6", "(18)/(20) contain no input u"),
        ("p_from_f_q", "(18), Remark 6", "(18)/(20) are free of faults d_m, u_f, u_s"),
        ("q_from_d_p", "(19), Remark 6", "(19)/(21) are free of the disturbances d_l, d_s"),
    ):
        c = compare(jac[key], form[key])
        yield Check(f"R6.{key}", eq, claim, "holds" if c.equal else "fails", f"Jacobian {c.method}: {c.detail}")
    for group, names, eq in (("20", BLOCK_NAMES[:5], "(20)"), ("21", BLOCK_NAMES[5:], "(21)")):
        results = {n: compare(jac[n], form[n]) for n in names}
        ok = all(r.equal for r in results.values())
        yield Check(
            f"AUG.{group}",
            eq,
            f"matrices {', '.join(names)} of {eq} (derivative reading of s3, z3) equal the Jacobians of the "
            "transformed plant",
            "holds" if ok else "fails",
            "; ".join(f"{n}: {r.method}" + ("" if r.equal else f" ({r.detail})") for n, r in results.items()),
        )
    # E9: the algebraic reading s3 = C22 z1 + D_delta d_s gives d/dt s3 = C22 dz1/dt + D_delta d(d_s)/dt
    th = aug.th
    A1 = th.blocks(mats["A"], mats["B"], mats["M"], mats["B_a"]).A1
    alg_row = cs.SX(th.C22) @ A1  # ∂(d s3/dt)/∂z1 under the algebraic reading
    c_alg = compare(cs.horzcat(alg_row, cs.SX.zeros(th.q, th.q)), form["A_p"][th.q :, :])
    c_der = compare(jac["A_p"][th.q :, :], form["A_p"][th.q :, :])
    yield Check(
        "E9.s3_derivative",
        "(20), (21)",
        "s3 = C22 z1 + D_delta d_s and z3 = C3 z2 + D_s1 u_s (as printed)",
        "erratum-confirmed" if (not c_alg.equal) and c_der.equal else "fails",
        f"with ds3/dt = s1 the second row of A_p is [C22 0] ({c_der.method}); read algebraically it would be "
        f"[C22 A1, 0] = {_fmt(_num(alg_row, model, params))} and (20) would need d(d_s)/dt",
        erratum="E9",
    )


def _parameter_checks(model: SFJMModel, params: Params) -> Iterable[Check]:
    t = TABLE1_AS_PRINTED
    pr = PRINTED["A"]
    g_ratio = t["G"] / t["J_m"]
    yield Check(
        "E1.G",
        "Table 1 vs Sec. IV A",
        "G = 4.6e-2 N.m/V gives G/J_m = 1.25",
        "erratum-confirmed" if abs(g_ratio - 1.25) > 1 and abs(g_ratio / 10 - 1.25) < 0.02 else "fails",
        f"G/J_m = {g_ratio:.4g} with the printed G, {g_ratio / 10:.4g} with G = 4.6e-3 N.m.s/rad "
        f"(A prints {-pr[2, 2]:g})",
        erratum="E1",
    )
    kl = t["k"] / t["J_l"]
    yield Check(
        "E2.a41",
        "Table 1 vs Sec. IV A",
        "k/J_l from Table 1 equals A(4,1) = 1.95",
        "erratum-confirmed" if abs(kl - pr[3, 0]) > 1 else "fails",
        f"k/J_l = {kl:.4g}; A(4,1) = {pr[3, 0]:g} needs J_l = {t['k'] / pr[3, 0]:.4g}; "
        "the classic benchmark has 19.5 (preset classic)",
        erratum="E2",
    )
    yield Check(
        "E3.c_g",
        "(1), Table 1",
        "mgq/J_l can be computed from Table 1",
        "erratum-confirmed",
        f"q is not in Table 1; with q = b/2 it is {preset('table1').c_g:.4g} (preset table1), "
        f"the classic benchmark uses {preset('classic').c_g:g} (presets printed, classic)",
        erratum="E3",
    )
    s = physical_symbols()
    rem = cs.substitute(model.delta_f, model.p, param_vector(s))
    c_cor = compare(rem, delta_f_corrected(model.x, model.u, model.w, s), tol=1e-10)
    c_pr = compare(rem, delta_f_printed(model.x, model.u, model.w, s), tol=1e-10)
    yield Check(
        "E4.delta_f_corrected",
        "(3)",
        "the corrected closed form of Delta f equals the remainder of (2)",
        "holds" if c_cor.equal else "fails",
        f"{c_cor.method}: {c_cor.detail}",
    )
    yield Check(
        "E4.delta_f_printed",
        "(3)",
        "the printed Delta f_m, Delta f_l reproduce (2)",
        "erratum-confirmed" if not c_pr.equal and c_cor.equal else "fails",
        f"printed form: {c_pr.detail}; it has an extra 1/(J_m+dJ_m), misses -dJ'_m (k+dk)(x2-x1), "
        "has +k_tau for -k_tau and + for - in Delta f_l",
        erratum="E4",
    )
    from sfjm_sym.model.plant import EXO_NAMES
    from sfjm_sym.scenarios.scenario import load_scenario

    dk0 = (
        float(load_scenario("case2-printed").exo_values(np.array([0.0]))[0][EXO_NAMES.index("dk")]) / TABLE1_PHYSICAL.k
    )
    yield Check(
        "E5.delta_k",
        "Case 2",
        "Delta k(t) = 0.25 e^-t is a small fluctuation of k",
        "erratum-confirmed" if dk0 > 1 else "fails",
        f"Delta k(0)/k = {dk0:.3f} (+{100 * dk0:.0f} %)",
        erratum="E5",
    )
    lip = model.lipschitz_gravity(params)
    yield Check(
        "R4.lipschitz",
        "Remark 4",
        "the known nonlinearity is Lipschitz: dg^T R dg <= dx^T Q dx",
        "holds" if abs(float(lip["gamma"]) - params.c_g) <= 1e-12 * max(1, params.c_g) else "fails",
        f"gamma = {lip['gamma']:.6g} (= c_g = {params.c_g:g}) from the Jacobian, R = I, Q = gamma^2 e2 e2^T; "
        "Delta k, Delta J terms are unknown and not available to an observer",
    )


def _zero_checks(model: SFJMModel, params: Params) -> Iterable[Check]:
    lf = model.linear_form(params)
    plant = UnknownInputSystem(lf.A, lf.B, lf.C, np.zeros((lf.C.shape[0], lf.B.shape[1])), ["u"])  # (A, B, C, 0)
    # rank [λI − A, B; C, 0] = rank R(λ) of the Rosenbrock matrix [[A − λI, B], [C, 0]]
    ranks = [int(np.linalg.matrix_rank(plant.rosenbrock(lam))) for lam in (0.1, 0.5, 1.0, 10.0)]
    rb = int(np.linalg.matrix_rank(lf.B))
    yield Check(
        "R9.rank26",
        "(26)",
        "rank [lambda I - A, B; C, 0] = rank(B) + 4 for lambda > 0",
        "holds" if all(r == rb + 4 for r in ranks) else "fails",
        f"ranks {ranks} at lambda = 0.1, 0.5, 1, 10 (it tests (A, B, C), not the unknown-input system: E7)",
    )
    zs = invariant_zeros(unknown_input_system(params, virtual=True, model=model))
    rhp = [z for z in zs if z["re"] >= 0]
    yield Check(
        "E7.invariant_zero",
        "Remark 9, (22)-(25)",
        "the faults and disturbances can be estimated by a stable observer",
        "erratum-confirmed" if rhp else "fails",
        f"invariant zeros of (A, [E_m E_l 0 0], C, [0 0 D_s D_N]): {[round(z['re'], 12) for z in zs]}; "
        f"a zero in the closed right half plane blocks asymptotic reconstruction",
        erratum="E7",
    )


CheckGroup = Callable[[SFJMModel, Params], Iterable[Check]]


def _optional_design_checks(model: SFJMModel, params: Params) -> Iterable[Check]:
    try:
        from sfjm_sym.synthesis.checks import design_checks
    except ImportError:
        return []
    return design_checks(params)


def run_checks(params: Params, model: SFJMModel | None = None, *, include_design: bool = True) -> list[Check]:
    """Run every check; see the module docstring.  Returns the list of :class:`Check`."""
    model = model or default_model()
    out: list[Check] = list(_printed_checks(model))
    groups: list[CheckGroup] = [_theorem1_checks, _remark_checks, _parameter_checks, _zero_checks]
    if include_design:
        groups.append(_optional_design_checks)
    for group in groups:
        out.extend(group(model, params))
    return out
