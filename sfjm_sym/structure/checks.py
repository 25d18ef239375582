"""The record that `sfjm verify` reports for each claim of the paper."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Literal

__all__ = ["STATUSES", "Check", "Status"]

Status = Literal["holds", "erratum-confirmed", "fails"]
STATUSES: tuple[str, ...] = ("holds", "erratum-confirmed", "fails")


@dataclass(frozen=True)
class Check:
    """One verified claim.

    Parameters
    ----------
    id : str
        Stable identifier (e.g. ``"T1.phi_E_l"``, ``"E8.psi_C_phi_inv"``).
    equation : str
        Where the claim is in the paper (e.g. ``"(14)"``, ``"Sec. IV"``).
    claim : str
        What the paper says, in words.
    status : {"holds", "erratum-confirmed", "fails"}
        ``holds``: verified; ``erratum-confirmed``: the paper is wrong as recorded in
        docs/errata.md (the id is in ``erratum``); ``fails``: a check expected to hold does not.
    detail : str
        Evidence (method, residual, numbers).
    erratum : str or None
        Erratum id for ``erratum-confirmed``.
    """

    id: str
    equation: str
    claim: str
    status: Status
    detail: str
    erratum: str | None = None

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status {self.status!r} not in {STATUSES}")
        if self.status == "erratum-confirmed" and not self.erratum:
            raise ValueError(f"check {self.id}: erratum-confirmed needs an erratum id")

    def as_dict(self) -> dict[str, object]:
        """JSON form: ``{"id", "equation", "claim", "status", "detail", "erratum"}``."""
        return asdict(self)
