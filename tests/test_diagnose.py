"""Solvability of the estimation problem (E6, E7)."""

import numpy as np
import pytest

from sfjm_sym.model.params import preset
from sfjm_sym.structure.diagnose import diagnose, invariant_zeros, unknown_input_system


@pytest.mark.parametrize("name", ["printed", "classic", "table1"])
def test_zero_at_plus_half(name):
    d = diagnose(preset(name))
    assert d["normal_rank"] == 4 and d["n_unknown_inputs"] == 5
    zs = d["invariant_zeros"]
    assert len(zs) == 1 and abs(zs[0]["re"] - 0.5) < 1e-9 and abs(zs[0]["im"]) < 1e-9
    assert d["minimum_phase"] is False
    assert any(s.startswith("v = d_m + ") for s in d["identifiable"])
    assert {"d_l", "u_s", "d_s"} <= set(d["identifiable"])
    assert d["not_separately_identifiable"] == ["d_m", "u_f"]
    assert d["rank_B_a"] == 1 and d["rank_B_f"] == 2
    assert d["virtual_fault"]["left_invertible"] is True


def test_zero_independent_check_det_and_direction():
    """det G(s) of the square virtual-fault system vanishes at 0.5 only; R(z)[x0; w0] = 0."""
    sysv = unknown_input_system(preset("printed"), virtual=True)
    dets = {s: abs(np.linalg.det(sysv.transfer(s))) for s in (0.3, 0.5, 0.7, -0.5)}
    assert dets[0.5] < 1e-12 * max(dets.values())
    assert min(dets[0.3], dets[0.7], dets[-0.5]) > 1e-6
    z = invariant_zeros(sysv)[0]
    vec = np.concatenate([z["x0"], [z["w0"][k] for k in sysv.inputs]])
    assert np.linalg.norm(sysv.rosenbrock(0.5) @ vec) < 1e-10 * np.linalg.norm(vec)
    # the zero direction has u_s = -d_s (rows 1-2 of A are kinematic: s x1 = x3 -> s = 0.5)
    assert z["w0"]["u_s"] == pytest.approx(-z["w0"]["d_s"], rel=1e-9)


def test_observability_facts():
    o = diagnose(preset("printed"))["observability"]
    assert o["(A_p, C_p)"]["observable"] and o["(A_q, C_q)"]["observable"]
    assert o["x with [v, d_l, u_s, d_s] as constant states"]["observable"]  # rank 8
    assert not o["(20) with d_p as constant states"]["observable"]  # E11: d_l, d_s both feed s3
