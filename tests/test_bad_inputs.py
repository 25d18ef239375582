"""Bad input to public functions: a clear sfjm error naming the value, never a numpy/casadi/cvxpy traceback."""

import numpy as np
import pytest

from sfjm_sym.analysis.held_out import case1_at
from sfjm_sym.control.sliding_mode import zero_dynamics_gains
from sfjm_sym.core.errors import SfjmError
from sfjm_sym.embedded.registry import embedded_set
from sfjm_sym.model.params import preset
from sfjm_sym.model.plant import SFJMModel, default_model
from sfjm_sym.observers.open_loop import open_loop_run
from sfjm_sym.structure.transform import theorem1
from sfjm_sym.synthesis.implementable import design_implementable
from sfjm_sym.synthesis.lmi import PRINTED_GAINS, observer_matrices, tau_bound_theorem3

P = preset("classic")
L = np.zeros((8, 4))

#: (call, text its error message must contain); the case id is the text
CASES = [
    (lambda: SFJMModel(D_s="abcd"), "D_s='abcd' must be 4 numbers"),
    (lambda: default_model().lipschitz_gravity(P, samples=0), "samples=0 must be an integer >= 3"),
    (lambda: theorem1(np.eye(4)[:, [3]], np.eye(4), tol="x"), "tol='x' must be a number in (0, 1)"),
    (lambda: observer_matrices(P).A_e("ab", [[1.0]]), "H1='ab' must be a numeric matrix"),
    (lambda: tau_bound_theorem3(P, PRINTED_GAINS["P_a"], mu=-1.0), "mu=-1.0 must be a finite number > 0"),
    (lambda: tau_bound_theorem3(P, -np.eye(6)), "P_a must be symmetric positive definite"),
    (lambda: open_loop_run(P, L, dt=0.0), "dt=0.0 must be a finite number > 0"),
    (lambda: open_loop_run(P, L, x0=(0.0, 0.0, 0.0)), "x0=(0.0, 0.0, 0.0) must be 4 finite numbers"),
    (lambda: open_loop_run(P, np.zeros((4, 4))), "observer gain L has shape (4, 4)"),
    (lambda: design_implementable(P, 1e6), "try a smaller decay"),
    (lambda: design_implementable(P, weights="abcdefgh"), "weights='abcdefgh' must be 8 finite numbers"),
    (lambda: preset(["classic"]), "unknown parameter preset ['classic']"),
    (lambda: zero_dynamics_gains(P, (1.0, 1.0, 10.0)), "(a1 a2 = 1 <= a0 = 10)"),
    (lambda: zero_dynamics_gains(P, np.array([1.0, 2.0])), "must be 3 numbers"),
    (lambda: embedded_set("classic", tuning={"k_a": 3.0}), "tuning must be a sfjm_sym.control.tuning.Tuning"),
    (lambda: case1_at(True), "omega=True must be a finite number > 0"),
]


@pytest.mark.parametrize(("call", "needle"), [pytest.param(c, n, id=n) for c, n in CASES])
def test_bad_input_is_a_clear_error(call, needle):
    with pytest.raises(SfjmError) as exc:
        call()
    assert needle in str(exc.value), str(exc.value)


def test_fmu_specs_reject_bad_registry():
    from sfjm_codegen.fmu.models import all_specs
    from sfjm_sym.embedded.registry import embedded_set

    with pytest.raises(SfjmError, match="es must be an EmbeddedSet"):
        all_specs("classic")  # type: ignore[arg-type]
    with pytest.raises(SfjmError, match="'case1-corrected' has no signal switch times"):
        all_specs(embedded_set(scenario="case1-corrected"))


def test_fmu_value_reference_blocks_checked():
    """The model C indexes blocks from their first value reference: a reordered variable list is refused."""
    from dataclasses import replace

    from sfjm_codegen.fmu.models import _check_contiguous, all_specs
    from sfjm_sym.core.layout import Z

    ctrl = next(s for s in all_specs() if s.identifier == "sfjm_controller")
    _check_contiguous(ctrl, [Z.fmu_names])  # as built: consecutive
    v = list(ctrl.variables)
    i, j = (next(k for k, x in enumerate(v) if x.name == n) for n in Z.fmu_names[:2])
    v[i], v[j] = v[j], v[i]
    with pytest.raises(SfjmError, match="must be consecutive value references in this order"):
        _check_contiguous(replace(ctrl, variables=v), [Z.fmu_names])
