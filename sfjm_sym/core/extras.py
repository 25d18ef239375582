"""Optional dependencies and the pip extra that brings each one.

A missing optional package becomes one line naming the extra to install (exit 2 in the command
line, :class:`MissingExtraError` in the library), never a ``ModuleNotFoundError`` traceback.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import wraps
from typing import Any, TypeVar, cast

from sfjm_sym.core.errors import SfjmError

__all__ = ["EXTRAS", "MissingExtraError", "as_missing_extra", "names_extra"]

#: top-level module -> the pyproject extra that installs it
EXTRAS: dict[str, str] = {
    "cvxpy": "design",
    "clarabel": "design",
    "matplotlib": "plot",
    "fmpy": "fmu",
    "fmu_manipulation_toolbox": "fmu",
    "dask": "campaign",
    "distributed": "campaign",
    "pyarrow": "campaign",
    "SALib": "sensitivity",
}

F = TypeVar("F", bound=Callable[..., Any])


class MissingExtraError(SfjmError):
    """An optional package is not installed; the message names the extra to install."""


def as_missing_extra(exc: ModuleNotFoundError) -> MissingExtraError | None:
    """The :class:`MissingExtraError` for ``exc`` if it is an optional package, else None.

    Parameters
    ----------
    exc : ModuleNotFoundError
        The import error.

    Returns
    -------
    MissingExtraError or None
        With the message ``"<module> is not installed: pip install 'sfjm-sym[<extra>]'"``.

    Examples
    --------
    >>> str(as_missing_extra(ModuleNotFoundError("No module named 'cvxpy'", name="cvxpy")))
    "cvxpy is not installed (needed here): pip install 'sfjm-sym[design]' (or 'sfjm-sym[all]')"
    """
    top = (exc.name or "").split(".")[0]
    extra = EXTRAS.get(top)
    if extra is None:
        return None
    return MissingExtraError(
        f"{top} is not installed (needed here): pip install 'sfjm-sym[{extra}]' (or 'sfjm-sym[all]')"
    )


def names_extra(fn: F) -> F:
    """Decorator: a missing optional package inside ``fn`` raises :class:`MissingExtraError`.

    Parameters
    ----------
    fn : callable
        A public function that may import an optional package.

    Returns
    -------
    callable
        ``fn`` with the translation.

    Examples
    --------
    >>> @names_extra
    ... def f():
    ...     raise ModuleNotFoundError("No module named 'fmpy'", name="fmpy")
    >>> try:
    ...     f()
    ... except MissingExtraError as e:
    ...     print(e)
    fmpy is not installed (needed here): pip install 'sfjm-sym[fmu]' (or 'sfjm-sym[all]')
    """

    @wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except ModuleNotFoundError as exc:
            err = as_missing_extra(exc)
            if err is None:
                raise
            raise err from None

    return cast(F, wrapper)
