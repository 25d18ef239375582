"""Sliding surface (48)-(49), controller (51)-(53), (57), zero-dynamics design (E15, E16)."""

import casadi as cs
import numpy as np
import pytest

from sfjm_sym.control.sliding_mode import (
    ControllerConfig,
    controller_state0,
    sliding_mode_law,
    surface_weights,
    zero_dynamics_check,
    zero_dynamics_gains,
)
from sfjm_sym.core.errors import ParameterError
from sfjm_sym.model.params import preset


@pytest.mark.parametrize("name", ["printed", "classic", "table1"])
def test_zero_dynamics_placed_and_robust(name):
    p = preset(name)
    omega = max(5.0, 1.5 * np.sqrt(3 * p.c_g))
    lam = zero_dynamics_gains(p, omega)
    # at cos(theta_l) = 0 the characteristic polynomial is (s + omega)^3
    M = np.array([[-lam[0], -lam[1], -lam[3]], [0, 0, 1], [p.a41, -p.a41, 0]])
    np.testing.assert_allclose(np.poly(M), np.poly([-omega] * 3), rtol=1e-10)
    chk = zero_dynamics_check(p, lam)
    assert chk["max_real"] < -0.05 * omega


def test_unstable_zero_dynamics_rejected():
    p = preset("classic")  # c_g = 3.33: omega must exceed sqrt(9.99) = 3.16
    with pytest.raises(ParameterError, match=r"omega\^2 > 3 c_g = 9.99"):
        zero_dynamics_gains(p, 2.0)
    # and the reason is real: a slightly detuned surface at omega = 2 has an unstable zero dynamics
    lam = np.array([6.0, (8 - 6 * p.a41) / p.a41, 1.0, (12 - p.a41) / p.a41])
    assert zero_dynamics_check(p, lam)["max_real"] > 0


@pytest.mark.parametrize("name", ["printed", "classic", "table1"])
def test_general_zero_dynamics_placed_and_robust_iff_routh(name):
    """A general cubic s³ + a2 s² + a1 s + a0 (complex poles too) is placed at cos θ_l = 0, and the closed-form
    robustness condition (a0 > a2 c_g, a1 a2 > a0) agrees with an eigenvalue scan over cos θ_l on both sides."""
    p = preset(name)
    poles = [-20.0, -1.0 + 2.5j, -1.0 - 2.5j] if name != "table1" else [-40.0, -6.0 + 8j, -6.0 - 8j]
    coeffs = tuple(float(c) for c in np.poly(poles).real[1:])
    lam = zero_dynamics_gains(p, coeffs)
    M = np.array([[-lam[0], -lam[1], -lam[3]], [0, 0, 1], [p.a41, -p.a41, 0]])
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(M)), np.sort_complex(np.array(poles)), rtol=1e-9)
    assert zero_dynamics_check(p, lam)["max_real"] < 0
    np.testing.assert_array_equal(surface_weights(p, ControllerConfig(zero_dynamics=coeffs)), lam)
    np.testing.assert_array_equal(surface_weights(p, ControllerConfig(omega=12.0)), zero_dynamics_gains(p, 12.0))
    np.testing.assert_array_equal(zero_dynamics_gains(p, np.poly(poles).real[1:]), lam)  # numpy input accepted
    a2, a1, _ = coeffs
    a41 = p.a41
    # each condition 2 % on either side of its boundary: rejected outside (and really unstable there, by an
    # eigenvalue scan of weights built by hand), accepted inside (and really stable there)
    for a0, which in ((0.98 * a2 * p.c_g, "a0 = .* <= a2 c_g"), (1.02 * a1 * a2, "a1 a2 = .* <= a0")):
        with pytest.raises(ParameterError, match=r"unstable for some k = c_g cos\(theta_l\).*\(" + which):
            zero_dynamics_gains(p, (a2, a1, a0))
        bad = np.array([a2, (a0 - a2 * a41) / a41, 1.0, (a1 - a41) / a41])
        assert zero_dynamics_check(p, bad)["max_real"] > 0
    for a0 in (1.02 * a2 * p.c_g, 0.98 * a1 * a2):
        lam_in = zero_dynamics_gains(p, (a2, a1, a0))
        assert zero_dynamics_check(p, lam_in, n=2001)["max_real"] < 0


@pytest.mark.parametrize(
    "bad,msg",
    [
        ("abc", "must be 3 numbers"),
        ([1.0, 2.0], "must be 3 numbers"),
        ([1.0, -2.0, 3.0], "finite numbers > 0"),
        ([1.0, float("nan"), 3.0], "finite"),
    ],
)
def test_zero_dynamics_validation(bad, msg):
    with pytest.raises(ParameterError, match=msg):
        ControllerConfig(zero_dynamics=bad)


def test_omega_and_zero_dynamics_are_exclusive_and_tuning_files_switch_between_them(tmp_path):
    """ω ((s + ω)³) and zero_dynamics give the same surface two ways: both at once is an error, and a tuning
    file that sets one replaces the base tuning's other (so ``omega = 12`` is never silently ignored)."""
    from dataclasses import replace

    from sfjm_sym.control.tuning import load_tuning, tuning_for

    with pytest.raises(ParameterError, match=r"give omega=12.0 .* or zero_dynamics=\[21.6, 74.05, 166.5\].*not both"):
        ControllerConfig(omega=12.0, zero_dynamics=(21.6, 74.05, 166.5))
    base = tuning_for(preset("printed"))
    assert base.controller.zero_dynamics is not None and base.controller.omega is None
    with pytest.raises(ParameterError, match="not both"):
        replace(base.controller, omega=12.0)
    f = tmp_path / "t.toml"
    f.write_text("[controller]\nomega = 12.0\n")
    t = load_tuning(f, base)
    assert t.controller.omega == 12.0 and t.controller.zero_dynamics is None
    np.testing.assert_array_equal(
        surface_weights(preset("printed"), t.controller), zero_dynamics_gains(preset("printed"), 12.0)
    )
    f.write_text("[controller]\nzero_dynamics = [30, 300, 1000]\n")
    t = load_tuning(f, t)
    assert t.controller.zero_dynamics == (30.0, 300.0, 1000.0) and t.controller.omega is None
    np.testing.assert_allclose(
        surface_weights(preset("classic"), t.controller), zero_dynamics_gains(preset("classic"), 10.0), rtol=1e-14
    )  # (s + 10)³ given as coefficients
    f.write_text("[controller]\nzero_dynamics = [1, 1, 10]\n")  # a1 a2 < a0: reported with the file's name
    with pytest.raises(ParameterError, match=r"t.toml: zero_dynamics=\(1, 1, 10\).*\(a1 a2 = 1 <= a0 = 10\)"):
        load_tuning(f, base, params=preset("classic"))
    f.write_text("[controller]\nzero_dynamics = [1, 2]\n")
    with pytest.raises(ParameterError, match=r"t.toml: zero_dynamics=\[1, 2\] must be 3 numbers"):
        load_tuning(f, base)
    np.testing.assert_array_equal(
        surface_weights(preset("classic"), ControllerConfig()), zero_dynamics_gains(preset("classic"), 5.0)
    )  # neither: (s + 5)³


def test_config_validation():
    with pytest.raises(ParameterError, match="switching='bang'"):
        ControllerConfig(switching="bang")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="beta2=0"):
        ControllerConfig(beta2=0)
    with pytest.raises(ParameterError, match="gamma=-1"):
        ControllerConfig(gamma=-1)


@pytest.mark.parametrize("switching,offset", [("sign", 0.0), ("sat", 0.0), ("tanh", 0.0), ("tanh", 6.0)])
def test_sigma_equals_u_n_plus_injection(switching, offset):
    """(55): with u of (51), σ = u_n + β2 λ·(injection), for any state; also with the E21 offset φ."""
    cfg = ControllerConfig(switching=switching, surface_offset_rate=offset)
    lam = zero_dynamics_gains(preset("classic"), 5.0)
    e, a, b, inj, cst = (cs.SX.sym(n, k) for n, k in (("e", 4), ("a", 4), ("b", 4), ("inj", 4), ("c", 4)))
    law = sliding_mode_law(lam, cfg, e=e, edot_model0=a, edot_u=b, injection=inj, cstate=cst)
    f = cs.Function("f", [e, a, b, inj, cst], [law.u, law.sigma, law.s, law.dstate])
    sw = {"sign": np.sign, "sat": lambda x: np.clip(x / cfg.eps, -1, 1), "tanh": lambda x: np.tanh(x / cfg.eps)}
    rng = np.random.default_rng(0)
    inside = 0
    for k in range(40):
        ev, av, injv, cv = rng.normal(size=4), rng.normal(size=4), rng.normal(size=4), rng.normal(size=4)
        cv[2] = abs(cv[2])  # k̂_ξ ≥ 0
        if offset == 0:
            cv[3] = 0.0  # φ ≡ 0 when the offset is off (φ(0) = 0, dφ/dt = 0)
        if k % 2:  # put σ = u_n + β2 λ·inj inside the deadzone |σ| ≤ ρ: u_n := −β2 λ·inj + small
            cv[1] = -cfg.beta2 * lam @ injv + 0.5 * cfg.rho * rng.uniform(-1, 1)
        bv = np.array([0, 0, 21.6, 0])
        u, sigma, s, ds = (np.array(v.full()).ravel() for v in f(ev, av, bv, injv, cv))
        sig = cv[1] + cfg.beta2 * lam @ injv
        assert sigma[0] == pytest.approx(sig, abs=1e-10)
        assert s[0] == pytest.approx(lam @ ev - cv[3], abs=1e-12)  # (48); s̃ = λ·e − φ (E21)
        assert ds[0] == pytest.approx(s[0], abs=1e-12)  # d/dt ∫s̃ = s̃
        # (52) with the chosen switching function, evaluated in numpy
        assert ds[1] == pytest.approx(-(cv[2] + cfg.eta) * sw[switching](sig) - cfg.k_a * sig, rel=1e-9, abs=1e-9)
        # (53), (57): k̂ grows as γ|σ| outside the deadzone, frozen inside
        if abs(sig) <= cfg.rho:
            inside += 1
            assert ds[2] == 0.0
        else:
            assert ds[2] == pytest.approx(cfg.gamma * abs(sig), rel=1e-12)
        assert ds[3] == pytest.approx(-offset * cv[3], abs=1e-14)
        # independent evaluation of (51) (with dφ/dt = −cφ in ṡ̃)
        u_ref = (
            cv[1] - cfg.beta1 * (lam @ ev - cv[3]) - cfg.beta3 * cv[0] - cfg.beta2 * (lam @ av + offset * cv[3])
        ) / (cfg.beta2 * lam @ bv)
        assert u[0] == pytest.approx(u_ref, rel=1e-12)
    assert 10 <= inside <= 30  # both branches of the deadzone were exercised


def test_surface_offset_initial_state():
    """E21: φ(0) = λ·e(0) makes s̃(0) = 0; with the offset off, φ(0) = 0 (the printed surface (48))."""
    lam = zero_dynamics_gains(preset("classic"), 10.0)
    e0 = np.array([0.1, -0.2, -0.785, -0.94])
    on, off = ControllerConfig(surface_offset_rate=6.0), ControllerConfig()
    z_on, z_off = controller_state0(lam, on, e0), controller_state0(lam, off, e0)
    assert lam @ e0 - z_on[3] == pytest.approx(0.0, abs=1e-14) and z_off[3] == 0.0
    np.testing.assert_array_equal(z_on[:3], [0.0, on.u_n0, on.k_xi0])
    e = cs.SX.sym("e", 4)
    sym = cs.Function("z0", [e], [controller_state0(lam, on, e)])
    np.testing.assert_allclose(np.array(sym(e0).full()).ravel(), z_on, rtol=0, atol=1e-14)
    with pytest.raises(ParameterError, match="surface_offset_rate=-1"):
        ControllerConfig(surface_offset_rate=-1)


def test_documented_tuning_file_loads(tmp_path):
    """The TOML example of docs/tuning.md is a valid tuning file; it restates classic's tuning, so it changes
    nothing."""
    import re
    from pathlib import Path

    from sfjm_sym.control.tuning import load_tuning, tuning_for

    text = (Path(__file__).resolve().parents[1] / "docs" / "tuning.md").read_text()
    blocks = re.findall(r"```toml\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1
    f = tmp_path / "my.toml"
    f.write_text(blocks[0])
    base = tuning_for(preset("classic"))
    assert load_tuning(f, base, params=preset("classic")) == base


def test_integer_and_float_gains_are_the_same_controller():
    """k_a = 3 and k_a = 3.0 (as a TOML file may write them) give equal configs, dicts and gains hashes."""
    import json

    a, b = ControllerConfig(k_a=3, omega=12), ControllerConfig(k_a=3.0, omega=12.0)
    assert a == b and json.dumps(a.as_dict(), sort_keys=True) == json.dumps(b.as_dict(), sort_keys=True)
    assert isinstance(a.k_a, float) and isinstance(a.omega, float)


@pytest.mark.parametrize("n", [2, 4])
def test_symbolic_surface_needs_three_coefficients(n):
    """A tunable (SX) surface of the wrong length is a one-line error, not a CasADi slice assertion."""
    import casadi as cs

    from sfjm_sym.control.sliding_mode import zero_dynamics_gains
    from sfjm_sym.core.errors import ParameterError
    from sfjm_sym.model.params import preset

    with pytest.raises(ParameterError, match=f"give 3 coefficients .*; got {n}"):
        zero_dynamics_gains(preset("classic"), cs.SX.sym("q", n))
