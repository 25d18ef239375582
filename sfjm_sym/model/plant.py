"""The SFJM plant, eqs (1)-(4), as CasADi SX expressions: the single source of truth.

Conventions (README, CONVENTIONS; names, units and order from :mod:`sfjm_sym.core.layout`):

* state ``x = [θ_m, θ_l, w_m, w_l]`` (rad, rad, rad/s, rad/s; :data:`STATE_NAMES` = ``layout.X.names``);
* input ``u`` (V, motor command);
* exogenous signals ``w = [u_f, d_m, d_l, u_s, d_s, Δk, ΔJ_m, ΔJ_l]`` (:data:`EXO_NAMES` = ``layout.W.names``);
* parameters ``p`` in the order :data:`sfjm_sym.model.params.PARAM_NAMES` (``layout.P.names``);
* every function takes its arguments in the order ``(t, x, u, w, p)``.

Everything numeric about the linear form (3)/(4) is *derived* from the
expression of eq (2): A, B, E_m, E_l, B_a are Jacobians of the right-hand
side at zero uncertainty and zero gravity; C, D_s, D_N are Jacobians of the
output; Δf(x, t) is the remainder (with M = I, as printed).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import ShapeError
from sfjm_sym.core.layout import U, W, X, Y
from sfjm_sym.model.params import PARAM_NAMES, Params

__all__ = [
    "EXO_NAMES",
    "EXO_UNITS",
    "OUTPUT_NAMES",
    "PAPER_D_N",
    "PAPER_D_S",
    "STATE_NAMES",
    "STATE_UNITS",
    "LinearForm",
    "SFJMModel",
    "default_model",
]

# Aliases of the signal table (sfjm_sym.core.layout), kept for the code that imports them from here.
STATE_NAMES: tuple[str, ...] = X.names
STATE_UNITS: tuple[str, ...] = X.units
#: ``y_<state>``: the measured output's names as logged keys and FMU variables (``layout.Y.fmu_names``)
OUTPUT_NAMES: tuple[str, ...] = Y.fmu_names
EXO_NAMES: tuple[str, ...] = W.names
EXO_UNITS: tuple[str, ...] = W.units

#: Output fault and disturbance directions of Sec. IV (y = Cx + D_s u_s + D_N d_s).
PAPER_D_S: tuple[float, ...] = (1.0, -2.0, 0.5, 0.0)
PAPER_D_N: tuple[float, ...] = (0.0, 0.0, 0.0, 1.0)


def _column(values: Sequence[float], name: str, n: int) -> cs.DM:
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ShapeError(f"{name}={values!r} must be {n} numbers (one per output)") from None
    if arr.shape not in ((n,), (n, 1)):
        raise ShapeError(f"{name} must have {n} entries (one per output), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ShapeError(f"{name} must be finite, got {arr.ravel().tolist()}")
    return cs.DM(arr.reshape(n, 1))


@dataclass(frozen=True)
class LinearForm:
    """Numeric matrices of eqs (3)/(4) for one parameter set (all numpy arrays).

    ``A, B, E_m, E_l, C, M, B_a, D_s, D_N`` as in eq (3)/(4); ``B_a = [E_m B]``.
    """

    A: np.ndarray
    B: np.ndarray
    E_m: np.ndarray
    E_l: np.ndarray
    C: np.ndarray
    M: np.ndarray
    B_a: np.ndarray
    D_s: np.ndarray
    D_N: np.ndarray


class SFJMModel:
    """Symbolic SFJM model: eq (2) (uncertain, faulty plant), its output, and form (3)/(4).

    Parameters
    ----------
    D_s, D_N : sequence of float, length 4
        Output directions of the sensor fault u_s and output disturbance d_s
        (eq (3)); defaults are those of Sec. IV.

    Notes
    -----
    The uncertainties act on the normalized coefficients exactly as in eq (2)
    with physical parameters: with ``r_k = 1 + Δk/k``, ``r_m = J_m/(J_m+ΔJ_m)``,
    ``r_l = J_l/(J_l+ΔJ_l)``::

        ẇ_m =  r_k r_m a31 (θ_l − θ_m) − r_m a33 w_m + r_m b (u + u_f) + d_m
        ẇ_l = −r_k r_l a41 (θ_l − θ_m) − r_l c_g sin θ_l + d_l
    """

    nx = len(X)
    ny = len(Y)
    nu = len(U)
    nw = len(EXO_NAMES)
    np_ = len(PARAM_NAMES)

    def __init__(self, D_s: Sequence[float] = PAPER_D_S, D_N: Sequence[float] = PAPER_D_N) -> None:
        self._D_s = _column(D_s, "D_s", self.ny)
        self._D_N = _column(D_N, "D_N", self.ny)
        self.t = cs.SX.sym("t")
        self.x = cs.SX.sym("x", self.nx)
        self.u = cs.SX.sym("u", self.nu)
        self.w = cs.SX.sym("w", self.nw)
        self.p = cs.SX.sym("p", self.np_)

    # ------------------------------------------------------------------ named parts
    def par(self, name: str) -> cs.SX:
        """The symbolic parameter ``name`` (an element of ``p``)."""
        return self.p[PARAM_NAMES.index(name)]

    def exo(self, name: str) -> cs.SX:
        """The symbolic exogenous signal ``name`` (an element of ``w``)."""
        return self.w[EXO_NAMES.index(name)]

    # ------------------------------------------------------------------ eq (2)
    def rhs_expr(self, x: cs.SX, u: cs.SX, w: cs.SX, p: cs.SX | cs.DM) -> cs.SX:
        """Right-hand side of the uncertain, faulty plant, eq (2) (normalized form)."""
        a31, a33, b, a41, c_g, k, J_m, J_l = (p[i] for i in range(self.np_))
        u_f, d_m, d_l, _u_s, _d_s, dk, dJ_m, dJ_l = (w[i] for i in range(self.nw))
        r_k = 1 + dk / k
        r_m = J_m / (J_m + dJ_m)
        r_l = J_l / (J_l + dJ_l)
        spring = x[1] - x[0]
        return cs.vertcat(
            x[2],
            x[3],
            r_k * r_m * a31 * spring - r_m * a33 * x[2] + r_m * b * (u[0] + u_f) + d_m,
            -r_k * r_l * a41 * spring - r_l * c_g * cs.sin(x[1]) + d_l,
        )

    def output_expr(self, x: cs.SX, w: cs.SX) -> cs.SX:
        """Measured output, eq (3): y = C x + D_s u_s + D_N d_s with C = I."""
        return x + self._D_s * w[EXO_NAMES.index("u_s")] + self._D_N * w[EXO_NAMES.index("d_s")]

    @cached_property
    def f(self) -> cs.SX:
        """eq (2) in the model's own symbols."""
        return self.rhs_expr(self.x, self.u, self.w, self.p)

    @cached_property
    def y(self) -> cs.SX:
        """Output of eq (3) in the model's own symbols."""
        return self.output_expr(self.x, self.w)

    @cached_property
    def f_nominal(self) -> cs.SX:
        """eq (1): the plant without faults, disturbances and uncertainty."""
        return cs.substitute(self.f, self.w, cs.DM.zeros(self.nw))

    @cached_property
    def gravity(self) -> cs.SX:
        """Known nonlinearity of Δf: [0, 0, 0, −c_g sin θ_l] (the only part an observer may use).

        Derived from eq (1), which is linear in c_g: c_g · ∂f_nominal/∂c_g (no second copy of the term).
        """
        c_g = self.par("c_g")
        return cs.simplify(c_g * cs.jacobian(self.f_nominal, c_g))

    # ------------------------------------------------------------------ Remark 3
    def virtual_fault_expr(self, w: cs.SX, p: cs.SX | cs.DM) -> cs.SX:
        """v = d_m + (k_τ/J_m) u_f (Remark 3): the only identifiable combination of d_m and u_f (E6)."""
        return w[EXO_NAMES.index("d_m")] + p[PARAM_NAMES.index("b")] * w[EXO_NAMES.index("u_f")]

    def exo_from_virtual(self, w4: cs.SX) -> cs.SX:
        """w of eq (2) for the unknown inputs [v, d_l, u_s, d_s]: v in the d_m slot (it enters like d_m,
        Remark 3), u_f = 0 and no parameter uncertainty (what a y/u-only observer can model)."""
        vals = {"d_m": w4[0], "d_l": w4[1], "u_s": w4[2], "d_s": w4[3]}
        return cs.vertcat(*(vals.get(n, 0) for n in EXO_NAMES))

    # ------------------------------------------------------------------ eq (3)/(4)
    @cached_property
    def f_linear(self) -> cs.SX:
        """eq (2) at zero uncertainty (Δk = ΔJ_m = ΔJ_l = 0) and zero gravity (c_g = 0): f − M Δf."""
        linear_exo = ("u_f", "d_m", "d_l", "u_s", "d_s")
        w_lin = cs.vertcat(*(self.w[i] if n in linear_exo else 0 for i, n in enumerate(EXO_NAMES)))
        p_lin = cs.vertcat(*(0 if n == "c_g" else self.p[i] for i, n in enumerate(PARAM_NAMES)))
        return self.rhs_expr(self.x, self.u, w_lin, p_lin)

    @cached_property
    def matrices_sym(self) -> dict[str, cs.SX]:
        """A, B, E_m, E_l, C, M, B_a, D_s, D_N as SX matrices of ``p`` (Jacobians, eq (3)/(4))."""
        lin = self.f_linear
        A = cs.jacobian(lin, self.x)
        if cs.depends_on(A, cs.vertcat(self.x, self.u, self.w)):
            raise AssertionError("A depends on (x, u, w): the linear part of eq (2) is not linear")
        B = cs.jacobian(lin, self.u)
        E_m = cs.jacobian(lin, self.exo("d_m"))
        E_l = cs.jacobian(lin, self.exo("d_l"))
        B_f = cs.jacobian(lin, self.exo("u_f"))
        C = cs.jacobian(self.y, self.x)
        D_s = cs.jacobian(self.y, self.exo("u_s"))
        D_N = cs.jacobian(self.y, self.exo("d_s"))
        return {
            "A": A,
            "B": B,
            "B_uf": B_f,
            "E_m": E_m,
            "E_l": E_l,
            "C": C,
            "M": cs.SX.eye(self.nx),
            "B_a": cs.horzcat(E_m, B_f),
            "D_s": D_s,
            "D_N": D_N,
        }

    @cached_property
    def delta_f(self) -> cs.SX:
        """Δf(x, t) of eq (3): the remainder f − (A x + B u + E_m d_m + E_l d_l + B u_f), M = I."""
        m = self.matrices_sym
        lin = (
            m["A"] @ self.x
            + m["B"] @ self.u
            + m["E_m"] * self.exo("d_m")
            + m["E_l"] * self.exo("d_l")
            + m["B_uf"] * self.exo("u_f")
        )
        return self.f - lin

    @cached_property
    def delta_f_unknown(self) -> cs.SX:
        """The part of Δf an observer may not use (depends on Δk, ΔJ_m, ΔJ_l): Δf − gravity."""
        return self.delta_f - self.gravity

    def linear_form(self, params: Params) -> LinearForm:
        """Evaluate the Jacobian-derived matrices of eq (3)/(4) for ``params``."""
        m = self.matrices_sym
        names = ["A", "B", "E_m", "E_l", "C", "M", "B_a", "D_s", "D_N"]
        fun = cs.Function("sfjm_linear_form", [self.p], [m[n] for n in names])
        vals = fun(params.vector())
        return LinearForm(**{n: np.array(v.full(), dtype=float) for n, v in zip(names, vals)})

    # ------------------------------------------------------------------ functions
    @cached_property
    def rhs_function(self) -> cs.Function:
        """``sfjm_plant_rhs(t, x, u, w, p) -> xdot`` (eq (2))."""
        return cs.Function(
            "sfjm_plant_rhs",
            [self.t, self.x, self.u, self.w, self.p],
            [self.f],
            ["t", "x", "u", "w", "p"],
            ["xdot"],
        )

    @cached_property
    def output_function(self) -> cs.Function:
        """``sfjm_plant_output(t, x, u, w, p) -> y`` (eq (3))."""
        return cs.Function(
            "sfjm_plant_output",
            [self.t, self.x, self.u, self.w, self.p],
            [self.y],
            ["t", "x", "u", "w", "p"],
            ["y"],
        )

    # ------------------------------------------------------------------ Remark 4
    def lipschitz_gravity(self, params: Params, samples: int = 2049) -> dict[str, Any]:
        """Lipschitz bound of the known nonlinearity (Remark 4), from its Jacobian.

        The Jacobian of :attr:`gravity` depends only on θ_l and is 2π-periodic, so its
        spectral norm is maximised over a grid of [−π, π] that contains 0 and ±π.
        Returns γ with ‖Δg̃‖ ≤ γ‖x̃‖ and the matrices of Remark 4 with R = I:
        ``Δg̃ᵀ R Δg̃ ≤ x̃ᵀ Q x̃`` for ``Q = γ² Σ e_i e_iᵀ`` over the states the Jacobian depends on.
        """
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 3:
            raise ShapeError(f"samples={samples!r} must be an integer >= 3 (a grid of [-pi, pi] with 0 and ±pi)")
        J = cs.jacobian(self.gravity, self.x)
        dep = [i for i in range(self.nx) if cs.depends_on(J, self.x[i])]
        if dep != [1]:
            raise AssertionError(f"gravity Jacobian depends on states {dep}; expected only theta_l")
        jfun = cs.Function("jac_gravity", [self.x, self.p], [J])
        grid = np.linspace(-np.pi, np.pi, samples)
        pv = params.vector()
        norms = [np.linalg.norm(np.array(jfun([0.0, th, 0.0, 0.0], pv).full()), 2) for th in grid]
        gamma = float(max(norms))
        Q = np.zeros((self.nx, self.nx))
        for i in dep:
            Q[i, i] = gamma**2
        return {
            "gamma": gamma,
            "argmax_theta_l": float(grid[int(np.argmax(norms))]),
            "depends_on": [STATE_NAMES[i] for i in dep],
            "R": np.eye(self.nx),
            "Q": Q,
        }


_DEFAULT: SFJMModel | None = None


def default_model() -> SFJMModel:
    """The model with the output directions of Sec. IV (cached)."""
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = SFJMModel()
    return _DEFAULT
