"""Fixed-step explicit Runge-Kutta steps of an ODE ``ẋ = f(t, x)``, written once.

The same code builds CasADi expression graphs (``x`` an SX/MX, or ``f`` a ``cs.Function``) and runs
on numpy arrays: it only adds and scales ``x`` and the stages.  The operation order is fixed (the
emitted C is compared byte for byte with the committed sources, so a reordering would show):

* classical RK4:  ``x + dt/6*(k1 + 2*k2 + 2*k3 + k4)`` with k2, k3 at ``t + dt/2``, k4 at ``t + dt``;
* explicit midpoint rule (RK2):  ``x + dt*k2``, k2 = f(t + dt/2, x + dt/2*k1).

Inputs sampled at the stage times (the plant step's w at t, t + dt/2, t + dt; measured signals on a
half-step grid) are looked up with :func:`stage_sampled` in local time τ = t − t_k, i.e. with the
step started at ``t = 0.0``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

__all__ = [
    "INCREMENTS",
    "midpoint_increment",
    "midpoint_step",
    "rk4_increment",
    "rk4_step",
    "stage_sampled",
]

T = TypeVar("T")

#: the right-hand side ``f(t, x) -> ẋ`` of an ODE (SX/MX/DM expressions or numpy arrays)
Rhs = Callable[[Any, Any], Any]


def rk4_increment(f: Rhs, t: Any, x: Any, dt: float) -> Any:
    """The classical RK4 increment ``dt/6*(k1 + 2*k2 + 2*k3 + k4)`` of one step (x_next = x + increment).

    Parameters
    ----------
    f : callable
        Right-hand side ``f(t, x)``; called at t, t + dt/2 (twice) and t + dt.
    t : float or SX
        Time at the start of the step.
    x : ndarray or SX or MX
        State at the start of the step.
    dt : float
        Step length.

    Returns
    -------
    ndarray or SX or MX
        The increment, of the type ``f`` returns.

    Examples
    --------
    >>> import numpy as np
    >>> float(rk4_increment(lambda t, x: -x, 0.0, np.array([1.0]), 0.1)[0])  # doctest: +ELLIPSIS
    -0.0951625
    """
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    k3 = f(t + dt / 2, x + dt / 2 * k2)
    k4 = f(t + dt, x + dt * k3)
    return dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def rk4_step(f: Rhs, t: Any, x: Any, dt: float) -> Any:
    """One classical RK4 step: ``x + dt/6*(k1 + 2*k2 + 2*k3 + k4)``.

    Parameters
    ----------
    f : callable
        Right-hand side ``f(t, x)``.
    t : float or SX
        Time at the start of the step.
    x : ndarray or SX or MX
        State at the start of the step.
    dt : float
        Step length.

    Returns
    -------
    ndarray or SX or MX
        The state at ``t + dt``.

    Examples
    --------
    >>> import casadi as cs
    >>> x = cs.SX.sym("x")
    >>> cs.Function("step", [x], [rk4_step(lambda t, x: -x, 0.0, x, 0.1)])(1.0)  # doctest: +ELLIPSIS
    DM(0.904837...)
    """
    return x + rk4_increment(f, t, x, dt)


def midpoint_increment(f: Rhs, t: Any, x: Any, dt: float) -> Any:
    """The explicit midpoint (RK2) increment ``dt*f(t + dt/2, x + dt/2*f(t, x))``.

    Parameters
    ----------
    f : callable
        Right-hand side ``f(t, x)``; called at t and t + dt/2.
    t : float or SX
        Time at the start of the step.
    x : ndarray or SX or MX
        State at the start of the step.
    dt : float
        Step length.

    Returns
    -------
    ndarray or SX or MX
        The increment (x_next = x + increment).

    Examples
    --------
    >>> import numpy as np
    >>> float(midpoint_increment(lambda t, x: -x, 0.0, np.array([1.0]), 0.1)[0])
    -0.095
    """
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    return dt * k2


def midpoint_step(f: Rhs, t: Any, x: Any, dt: float) -> Any:
    """One explicit midpoint (RK2) step: ``x + dt*k2``.

    Parameters
    ----------
    f : callable
        Right-hand side ``f(t, x)``.
    t : float or SX
        Time at the start of the step.
    x : ndarray or SX or MX
        State at the start of the step.
    dt : float
        Step length.

    Returns
    -------
    ndarray or SX or MX
        The state at ``t + dt``.

    Examples
    --------
    >>> import numpy as np
    >>> float(midpoint_step(lambda t, x: -x, 0.0, np.array([1.0]), 0.1)[0])
    0.905
    """
    return x + midpoint_increment(f, t, x, dt)


#: increment of one step by method name: ``"rk2"`` (explicit midpoint) and ``"rk4"``
INCREMENTS: dict[str, Callable[[Rhs, Any, Any, float], Any]] = {"rk2": midpoint_increment, "rk4": rk4_increment}


def stage_sampled(dt: float, at_start: T, at_mid: T, at_end: T) -> Callable[[float], T]:
    """A value sampled at the stage times of a step, as a function of the local time τ ∈ {0, dt/2, dt}.

    Run the step from ``t = 0.0`` (local time): the integrators above then call ``f`` at exactly
    ``0.0``, ``0.0 + dt / 2`` and ``0.0 + dt``, the keys of this lookup.

    Parameters
    ----------
    dt : float
        Step length.
    at_start, at_mid, at_end
        The value at τ = 0, dt/2 and dt.

    Returns
    -------
    callable
        ``tau -> value``; a KeyError for any other τ.

    Examples
    --------
    >>> w = stage_sampled(0.1, "w0", "wh", "w1")
    >>> w(0.0), w(0.05), w(0.1)
    ('w0', 'wh', 'w1')
    """
    table = {0.0: at_start, 0.0 + dt / 2: at_mid, 0.0 + dt: at_end}

    def at(tau: float) -> T:
        return table[tau]

    return at
