"""Exceptions raised by sfjm-sym.

Every error a user can cause (bad parameters, a rank condition of Theorem 1
that fails, a malformed file) is an :class:`SfjmError`.  The CLI turns it into
one line on stderr and exit status 2; nothing from inside CasADi reaches the
user.
"""

from __future__ import annotations

__all__ = ["ParameterError", "RankConditionError", "SfjmError", "ShapeError"]


class SfjmError(ValueError):
    """Base class of all user-facing errors of sfjm-sym."""


class ParameterError(SfjmError):
    """A physical or normalized parameter is invalid (non-finite, ≤ 0, unknown preset)."""


class ShapeError(SfjmError):
    """A matrix or vector has the wrong shape for the equation it enters."""


class RankConditionError(SfjmError):
    """An assumption of Theorem 1 (rank or nonsingularity condition) fails."""
