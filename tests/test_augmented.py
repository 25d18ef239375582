"""Subsystems (18)-(19) and augmented systems (20)-(21)."""

import casadi as cs
import numpy as np

from sfjm_sym.model.params import preset
from sfjm_sym.structure.augmented import BLOCK_NAMES, augmented_system


def test_blocks_printed_by_hand():
    aug = augmented_system()
    m = aug.numeric(preset("printed").vector())
    a31, a33, b, a41 = 48.6, 1.25, 21.6, 1.95
    # hand-derived from phi A phi^-1 of Sec. IV: z = [w_l, theta_m, theta_l, w_m]
    np.testing.assert_array_equal(m["A_p"], [[0, 0], [1, 0]])
    np.testing.assert_array_equal(m["A_2p"], [[a41, -a41, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]])
    np.testing.assert_array_equal(m["E_p"], np.eye(2))
    np.testing.assert_array_equal(m["C_p"], [[0, 1]])
    A4 = np.array([[0, 0, 1], [0, 0, 0], [-a31, a31, -a33]])
    np.testing.assert_array_equal(m["A_q"], np.block([[A4, np.zeros((3, 3))], [np.eye(3), np.zeros((3, 3))]]))
    np.testing.assert_array_equal(m["A_1q"][:, 0], [0, 1, 0, 0, 0, 0])
    np.testing.assert_array_equal(m["B_q"].ravel(), [0, 0, b, 0, 0, 0])
    Bf = np.zeros((6, 3))
    Bf[2, 0] = 1
    Bf[2, 1] = b
    Bf[3:, 2] = [1, -2, 0.5]
    np.testing.assert_array_equal(m["B_f"], Bf)
    np.testing.assert_array_equal(m["C_q"], np.hstack([np.zeros((3, 3)), np.eye(3)]))


def test_jacobians_equal_formulas_for_all_parameters():
    aug = augmented_system()
    jac, form = aug.jacobians(), aug.formulas()
    fun = cs.Function("d", [aug.model.p], [jac[k] - form[k] for k in BLOCK_NAMES])
    rng = np.random.default_rng(0)
    for _ in range(10):
        for d in fun(rng.uniform(0.1, 50, size=8)):
            assert np.max(np.abs(np.array(d.full()))) == 0.0


def test_augmented_dynamics_match_integrated_outputs():
    """ξ̇ of the nonlinear augmented system = [ϕẋ; ψy] computed independently in numpy."""
    aug = augmented_system()
    m = aug.model
    fun = cs.Function("F", [aug.xi, m.u, m.w, m.p], [aug.f])
    phi, psi = (np.array(v.full()) for v in (aug.th.phi, aug.th.psi))
    rng = np.random.default_rng(2)
    p = preset("classic").vector()
    for _ in range(10):
        x, u, w = rng.normal(size=4), rng.normal(), rng.uniform(-0.2, 0.2, size=8)
        z = phi @ x
        xi = np.concatenate([z[:1], [rng.normal()], z[1:], rng.normal(size=3)])
        xdot = np.array(m.rhs_function(0, x, u, w, p).full()).ravel()
        y = np.array(m.output_function(0, x, u, w, p).full()).ravel()
        zd, s = phi @ xdot, psi @ y
        want = np.concatenate([zd[:1], s[:1], zd[1:], s[1:]])
        np.testing.assert_allclose(np.array(fun(xi, u, w, p).full()).ravel(), want, atol=1e-12)
