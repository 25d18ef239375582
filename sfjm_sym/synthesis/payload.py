"""The gains-file payload of a design: run the design of a scheme and package gains + certificate.

:func:`design_payload` is the one design entry (used by :func:`sfjm_sym.api.design` and ``sfjm
reproduce``); for ``paper`` it also records the certificate of the corrected LMI (31).
"""

from __future__ import annotations

from typing import Any

from sfjm_sym.model.params import Params

__all__ = ["design_payload"]


def design_payload(scheme: str, params: Params, decay: float) -> tuple[Any, dict[str, Any]]:
    """Design the observer of ``scheme`` at decay rate ``decay``; return (design, gains-file payload).

    For ``paper``: the certificate of the corrected LMI (31) (infeasible, E11/E13) is computed
    first and recorded in the payload (``certificate.lmi31_corrected``), then the salvage design.

    Raises
    ------
    InfeasibleDesign
        If the design LMI has no solution (for ``paper`` its certificate carries ``lmi31_corrected``).
    """
    from sfjm_sym.synthesis.gains import impl_payload, paper_payload
    from sfjm_sym.synthesis.lmi import InfeasibleDesign, lmi31_certificate, salvage_design

    if scheme == "paper":
        cert = lmi31_certificate(params)
        lmi31 = {
            "feasible": False,
            "t_star": cert.t_star,
            "t_star_printed_form": cert.t_star_printed_form,
            "forcing_block": cert.forcing_block,
        }
        try:
            design = salvage_design(params, decay)
        except InfeasibleDesign as exc:
            exc.certificate["lmi31_corrected"] = lmi31
            raise
        payload = paper_payload(design)
        payload["certificate"]["lmi31_corrected"] = lmi31
        return design, payload
    from sfjm_sym.synthesis.implementable import design_implementable

    impl = design_implementable(params, decay)
    return impl, impl_payload(impl)
