"""Checks of user-given numbers and arrays, written once: one clear line naming the value and what is valid.

Every function raises the project's error class (:class:`~sfjm_sym.core.errors.SfjmError`, or the
subclass passed as ``error``) with the message ``"<what>=<value> must be <expected>"`` (arrays: the
shape or finiteness that fails).  A bool is never a number (``True`` is not 1 here), a string never
a sequence of numbers.

Examples
--------
>>> finite_number(0.5, "decay", positive=True)
0.5
>>> finite_number(True, "decay", positive=True)
Traceback (most recent call last):
...
sfjm_sym.core.errors.SfjmError: decay=True must be a finite number > 0
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import TypeGuard

import numpy as np

from sfjm_sym.core.errors import SfjmError

__all__ = ["finite_array", "finite_number", "finite_numbers", "is_number"]


def is_number(value: object) -> TypeGuard[numbers.Real]:
    """Whether ``value`` is a real number (int, float, numpy scalar, ...); a bool is not.

    Parameters
    ----------
    value : object
        Anything.

    Returns
    -------
    bool
        True for ``numbers.Real`` values other than ``bool`` / ``numpy.bool_`` (finite or not).

    Examples
    --------
    >>> is_number(3), is_number(np.float32(0.5)), is_number(True), is_number("1")
    (True, True, False, False)
    """
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _bounds_text(positive: bool, nonnegative: bool, minimum: float | None, below: float | None) -> str:
    parts = []
    if positive:
        parts.append("> 0")
    elif nonnegative:
        parts.append(">= 0")
    if minimum is not None:
        parts.append(f">= {minimum:g}")
    if below is not None:
        parts.append(f"< {below:g}")
    return (" " + " and ".join(parts)) if parts else ""


def finite_number(
    value: object,
    what: str,
    *,
    positive: bool = False,
    nonnegative: bool = False,
    integer: bool = False,
    minimum: float | None = None,
    below: float | None = None,
    expected: str | None = None,
    error: type[SfjmError] = SfjmError,
) -> float:
    """``value`` as a float (an int if ``integer``), or ``error("<what>=<value!r> must be <expected>")``.

    Parameters
    ----------
    value : object
        The value to check.
    what : str
        Its name in the message, e.g. ``"decay"`` or ``"controller parameter k_a"``.
    positive, nonnegative : bool
        Require ``value > 0`` / ``value >= 0``.
    integer : bool
        Require an integer (``numbers.Integral``, not bool); the result is an ``int``.
    minimum : float, optional
        Require ``value >= minimum``.
    below : float, optional
        Require ``value < below``.
    expected : str, optional
        What is valid, as the message says it (default from the flags, e.g. ``"a finite number > 0"``).
    error : type
        The exception class (a subclass of :class:`SfjmError`).

    Returns
    -------
    float or int
        The checked value.

    Raises
    ------
    SfjmError
        (or ``error``) if ``value`` is not a finite number satisfying the flags.

    Examples
    --------
    >>> finite_number(3, "max_evals", integer=True, minimum=1)
    3
    >>> finite_number(float("nan"), "mu", positive=True)
    Traceback (most recent call last):
    ...
    sfjm_sym.core.errors.SfjmError: mu=nan must be a finite number > 0
    """
    v = float(value) if is_number(value) and (not integer or isinstance(value, numbers.Integral)) else math.nan
    ok = (
        math.isfinite(v)
        and (not positive or v > 0)
        and (not nonnegative or v >= 0)
        and (minimum is None or v >= minimum)
        and (below is None or v < below)
    )
    if not ok:
        if expected is None:
            expected = ("an integer" if integer else "a finite number") + _bounds_text(
                positive, nonnegative, minimum, below
            )
        raise error(f"{what}={value!r} must be {expected}")
    return int(value) if isinstance(value, numbers.Integral) and integer else v


def finite_numbers(
    value: object,
    what: str,
    n: int,
    *,
    positive: bool = False,
    expected: str | None = None,
    error: type[SfjmError] = SfjmError,
) -> tuple[float, ...]:
    """``value`` as ``n`` floats (from a sequence or an array), or ``error("<what>=<value!r> must be <expected>")``.

    Parameters
    ----------
    value : object
        A sequence of numbers (not a string) or a numpy array with ``n`` entries.
    what : str
        Its name in the message.
    n : int
        The number of entries required.
    positive : bool
        Require every entry > 0.
    expected : str, optional
        What is valid (default ``"<n> finite numbers"`` and ``" > 0"`` if ``positive``).
    error : type
        The exception class (a subclass of :class:`SfjmError`).

    Returns
    -------
    tuple of float
        The entries.

    Examples
    --------
    >>> finite_numbers((1, 2.5), "limits", 2, positive=True)
    (1.0, 2.5)
    >>> finite_numbers("ab", "limits", 2)
    Traceback (most recent call last):
    ...
    sfjm_sym.core.errors.SfjmError: limits='ab' must be 2 finite numbers
    """
    items: Sequence[object] = ()
    if isinstance(value, np.ndarray):
        items = list(value.ravel())
    elif isinstance(value, Sequence) and not isinstance(value, (str, bytes)):
        items = value
    floats = tuple(float(x) if is_number(x) else math.nan for x in items)
    if len(floats) != n or not all(math.isfinite(x) and (not positive or x > 0) for x in floats):
        raise error(f"{what}={value!r} must be {expected or f'{n} finite numbers' + (' > 0' if positive else '')}")
    return floats


def _shown(value: object, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def finite_array(
    value: object,
    what: str,
    shape: tuple[int, ...] | None = None,
    *,
    kind: str = "array",
    note: str = "",
    error: type[SfjmError] = SfjmError,
) -> np.ndarray:
    """``value`` as a finite float array (of ``shape`` if given), or ``error`` naming what fails.

    Parameters
    ----------
    value : object
        Anything ``numpy.asarray`` turns into an integer or float array (nested lists, arrays, CasADi
        DM); bool, string or object entries are refused.
    what : str
        Its name in the message.
    shape : tuple of int, optional
        The required shape.
    kind : str
        The word for it in the message (``"array"``, ``"matrix"``, ``"vector"``).
    note : str
        Appended to the shape message (e.g. ``" (E10)"``).
    error : type
        The exception class (a subclass of :class:`SfjmError`).

    Returns
    -------
    ndarray
        A float64 array.

    Raises
    ------
    SfjmError
        (or ``error``) ``"<what>=<value> must be a numeric <kind> [of shape S]"``,
        ``"<what> has shape A; expected S"`` or ``"<what> must be finite"``.

    Examples
    --------
    >>> finite_array([[1, 2]], "H1", (1, 2)).tolist()
    [[1.0, 2.0]]
    >>> finite_array([[1.0]], "L", (2, 1))
    Traceback (most recent call last):
    ...
    sfjm_sym.core.errors.SfjmError: L has shape (1, 1); expected (2, 1)
    """
    of = f" of shape {shape}" if shape is not None else ""
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        raw = np.asarray(None)
    if raw.dtype.kind not in "iuf":  # bool, strings, objects (None, dicts, mixed) are not numbers
        raise error(f"{what}={_shown(value)} must be a numeric {kind}{of}")
    arr = raw.astype(float)
    if shape is not None and arr.shape != tuple(shape):
        raise error(f"{what} has shape {arr.shape}; expected {tuple(shape)}{note}")
    if not np.all(np.isfinite(arr)):
        raise error(f"{what} must be finite")
    return arr
