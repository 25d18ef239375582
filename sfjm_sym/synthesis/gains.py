"""Gains files of ``sfjm design``: writer and numpy-only checker.

Format (JSON, ``"format": "sfjm-gains", "version": 1``)::

    scheme        "paper" | "implementable"
    params        Params.as_dict()               (the parameters the design used)
    param_vector  p in PARAM_NAMES order
    model_hash    sha256, see :func:`model_hash`
    gains         paper: H1 (2×1), H2 (6×3), L (2×1), P_w (2×2);  implementable: L (8×4)
    certified     paper: P_m (2×2), P_a (6×6), decay, margin;  implementable: X (8×8), decay, margin
    certificate   lmi_max_eig, margin, P_min_eig, error_max_re, decay, solver {name, versions}, status

:func:`check_gains_file` re-verifies a file with numpy only (no cvxpy import): the model
hash, the LMI eigenvalues (salvage LMI of :mod:`sfjm_sym.synthesis.lmi` for ``paper``, the
normalized decay LMI of :mod:`sfjm_sym.synthesis.implementable` for ``implementable``), P ≻ 0
and Hurwitz error dynamics with the certified decay rate.

Model hash
----------
sha256 over, in this order, each item as UTF-8 text or float64 little-endian bytes:
``"sfjm-model-v1"``; the scheme; ``str()`` of the CasADi SX plant right-hand side
(eq (2)) and output (eq (3)) of :func:`sfjm_sym.model.plant.default_model`; the parameter
vector; and the derived numeric matrices of the scheme in sorted-name order
(``paper``: the blocks of (20)-(21) and Q_e; ``implementable``: A_X, B_X, C_X, G, M_g).
It changes when the model expressions, the derivation or the parameters change.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.validation import finite_array, finite_number, finite_numbers
from sfjm_sym.model.params import PARAM_NAMES, Params
from sfjm_sym.model.plant import default_model
from sfjm_sym.observers.implementable import impl_matrices
from sfjm_sym.synthesis.implementable import decay_lmi_normalized_max_eig
from sfjm_sym.synthesis.lmi import observer_matrices, salvage_lmi_matrix

__all__ = [
    "SCHEMES",
    "GainsFileError",
    "check_gains_file",
    "impl_payload",
    "model_hash",
    "paper_payload",
    "read_gains",
    "write_gains",
]

SCHEMES: tuple[str, ...] = ("paper", "implementable")
FORMAT = "sfjm-gains"
VERSION = 1


class GainsFileError(SfjmError):
    """A gains file is malformed (the message names the field)."""


def _scheme_matrices(scheme: str, params: Params) -> dict[str, np.ndarray]:
    if scheme == "paper":
        om = observer_matrices(params)
        out = dict(om.blocks)
        out["Q_e"] = om.Q_e
        return out
    if scheme == "implementable":
        im = impl_matrices(params)
        return {"A_X": im.A, "B_X": im.B, "C_X": im.C, "G": im.G, "M_g": im.M_g}
    raise SfjmError(f"unknown scheme {scheme!r}; valid: {', '.join(SCHEMES)}")


def model_hash(scheme: str, params: Params) -> str:
    """The model hash defined in the module docstring (hex sha256)."""
    model = default_model()
    h = hashlib.sha256()
    for text in ("sfjm-model-v1", scheme, str(model.f), str(model.y)):
        h.update(text.encode("utf-8"))
        h.update(b"\0")
    h.update(np.asarray(params.vector(), dtype="<f8").tobytes())
    for name, mat in sorted(_scheme_matrices(scheme, params).items()):
        h.update(name.encode("utf-8"))
        h.update(np.ascontiguousarray(np.asarray(mat, dtype="<f8")).tobytes())
    return h.hexdigest()


def _lst(a: np.ndarray) -> list:
    return np.asarray(a, dtype=float).tolist()


def paper_payload(design: Any) -> dict[str, Any]:
    """Gains-file dict for a :class:`sfjm_sym.synthesis.lmi.PaperDesign` (certificate recomputed in numpy)."""
    mats = observer_matrices(design.params)
    lmi = salvage_lmi_matrix(mats, design.P, design.H1, design.H2, design.decay)
    Ae = design.A_e()
    return {
        "format": FORMAT,
        "version": VERSION,
        "scheme": "paper",
        "params": design.params.as_dict(),
        "param_vector": design.params.vector(),
        "model_hash": model_hash("paper", design.params),
        "gains": {"H1": _lst(design.H1), "H2": _lst(design.H2), "L": _lst(design.L), "P_w": _lst(design.P_w)},
        "certified": {"P_m": _lst(design.P_m), "P_a": _lst(design.P_a), "decay": design.decay, "margin": design.margin},
        "certificate": {
            "lmi": "salvage LMI (31) without the e_w block: [[He(P A_e)+2aP+Q_e, P M_e],[*,-R]] <= -margin I",
            "lmi_max_eig": float(np.max(np.linalg.eigvalsh(lmi))),
            "margin": design.margin,
            "P_min_eig": float(np.min(np.linalg.eigvalsh(design.P))),
            "cond_P": float(np.linalg.cond(design.P)),
            "error_max_re": float(np.max(np.linalg.eigvals(Ae).real)),
            "decay": design.decay,
            "solver": design.solver,
            "status": design.status,
            "not_certified": "L, P_w (d_p loop): -L C_p E_p has an eigenvalue 0 for every L (E11)",
        },
    }


def impl_payload(design: Any) -> dict[str, Any]:
    """Gains-file dict for a :class:`sfjm_sym.synthesis.implementable.ImplDesign`."""
    m = impl_matrices(design.params)
    worst = decay_lmi_normalized_max_eig(m, design.X, design.L, design.decay, 0.0)
    return {
        "format": FORMAT,
        "version": VERSION,
        "scheme": "implementable",
        "params": design.params.as_dict(),
        "param_vector": design.params.vector(),
        "model_hash": model_hash("implementable", design.params),
        "gains": {"L": _lst(design.L)},
        "certified": {
            "X": _lst(design.X),
            "decay": design.decay,
            "margin": design.margin,
            "weights": list(design.weights),
        },
        "certificate": {
            "lmi": "X^-1/2 (X(A-LC)+(.)^T + 2aX) X^-1/2 <= -margin I (linear error dynamics)",
            "lmi_max_eig": worst,
            "margin": design.margin,
            "P_min_eig": float(np.min(np.linalg.eigvalsh(design.X))),
            "cond_P": float(np.linalg.cond(design.X)),
            "error_max_re": float(np.max(np.linalg.eigvals(design.error_matrix()).real)),
            "decay": design.decay,
            "solver": design.solver,
            "status": design.status,
        },
    }


def write_gains(payload: dict[str, Any], path: str | Path) -> Path:
    """Write a gains payload as JSON (indent 2); returns the path."""
    p = Path(path)
    try:
        p.write_text(json.dumps(payload, indent=2, allow_nan=False) + "\n")
    except OSError as exc:
        raise GainsFileError(f"cannot write gains file {str(p)!r}: {exc.strerror}") from None
    return p


def read_gains(path: str | Path) -> dict[str, Any]:
    """Read and structurally validate a gains file; raise :class:`GainsFileError` naming the field."""
    p = Path(path)
    if not p.is_file():
        raise GainsFileError(f"gains file {str(p)!r} does not exist")
    try:
        data = json.loads(p.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise GainsFileError(f"{p}: not valid JSON: {exc}") from None
    return parse_gains(data, str(p))


def parse_gains(payload: Any, source: str = "gains") -> dict[str, Any]:
    """Structurally validate a gains payload (a gains file's content; the file is not needed).

    Parameters
    ----------
    payload : mapping
        The JSON content of a gains file (e.g. ``Gains.payload``); not modified.
    source : str
        Named in the messages.

    Returns
    -------
    dict
        A validated copy: matrices as arrays, ``params`` as :class:`~sfjm_sym.model.params.Params`.

    Raises
    ------
    GainsFileError
        Naming the missing or malformed field.
    """
    p = source
    data = json.loads(json.dumps(payload)) if isinstance(payload, dict) else payload
    if not isinstance(data, dict):
        raise GainsFileError(f"{p}: top level must be an object, got {type(data).__name__}")
    for key in ("format", "version", "scheme", "params", "param_vector", "model_hash", "gains", "certified"):
        if key not in data:
            raise GainsFileError(f"{p}: missing field {key!r}")
    if data["format"] != FORMAT:
        raise GainsFileError(f"{p}: field 'format' is {data['format']!r}, expected {FORMAT!r}")
    if data["version"] != VERSION:
        raise GainsFileError(f"{p}: field 'version' is {data['version']!r}, expected {VERSION}")
    if data["scheme"] not in SCHEMES:
        raise GainsFileError(f"{p}: field 'scheme' is {data['scheme']!r}; valid: {', '.join(SCHEMES)}")
    shapes = {
        "paper": ({"H1": (2, 1), "H2": (6, 3), "L": (2, 1), "P_w": (2, 2)}, {"P_m": (2, 2), "P_a": (6, 6)}),
        "implementable": ({"L": (8, 4)}, {"X": (8, 8)}),
    }[data["scheme"]]
    for section, spec in zip(("gains", "certified"), shapes):
        sec = data[section]
        if not isinstance(sec, dict):
            raise GainsFileError(f"{p}: field {section!r} must be an object")
        for name, shape in spec.items():
            if name not in sec:
                raise GainsFileError(f"{p}: missing field '{section}.{name}'")
            sec[name] = finite_array(
                sec[name], f"{p}: field '{section}.{name}'", shape, kind="matrix", error=GainsFileError
            )
    for name in ("decay", "margin"):
        finite_number(
            data["certified"].get(name), f"{p}: field 'certified.{name}'", positive=True, error=GainsFileError
        )
    n = len(PARAM_NAMES)
    finite_numbers(
        data["param_vector"], f"{p}: field 'param_vector'", n, expected=f"a list of {n} numbers", error=GainsFileError
    )
    if not isinstance(data["params"], dict):
        raise GainsFileError(f"{p}: field 'params' must be an object")
    try:
        data["params"] = Params(**data["params"])
    except (TypeError, SfjmError) as exc:
        raise GainsFileError(f"{p}: field 'params' is invalid: {exc}") from None
    if not isinstance(data["model_hash"], str):
        raise GainsFileError(f"{p}: field 'model_hash' must be a string")
    return data


def check_gains_file(path: str | Path | Mapping[str, Any]) -> list[str]:
    """Re-verify a gains file (or its payload, a mapping) in numpy; return the problems found (empty: it holds).

    Raises
    ------
    GainsFileError
        If the file is malformed (missing field, wrong shape, bad JSON): the message names the field.
    """
    d = parse_gains(dict(path)) if isinstance(path, Mapping) else read_gains(path)
    params: Params = d["params"]
    problems: list[str] = []
    if not np.allclose(params.vector(), d["param_vector"], rtol=0, atol=0):
        problems.append(f"param_vector {d['param_vector']} does not match params {params.vector()}")
    h = model_hash(d["scheme"], params)
    if h != d["model_hash"]:
        problems.append(
            f"model_hash mismatch: file {d['model_hash'][:16]}..., model {h[:16]}... "
            "(model, derivation or parameters changed)"
        )
    decay, margin = float(d["certified"]["decay"]), float(d["certified"]["margin"])
    g, c = d["gains"], d["certified"]
    if d["scheme"] == "paper":
        P = np.block([[c["P_m"], np.zeros((2, 6))], [np.zeros((6, 2)), c["P_a"]]])
        if np.max(np.abs(P - P.T)) > 1e-9 * max(1.0, np.max(np.abs(P))):
            problems.append("certified.P_m / certified.P_a are not symmetric")
        mats = observer_matrices(params)
        lmi = salvage_lmi_matrix(mats, P, g["H1"], g["H2"], decay)
        Ae = mats.A_e(g["H1"], g["H2"])
    else:
        P = c["X"]
        if np.max(np.abs(P - P.T)) > 1e-9 * max(1.0, np.max(np.abs(P))):
            problems.append("certified.X is not symmetric")
        m = impl_matrices(params)
        P = 0.5 * (P + P.T)
        lmi_max = decay_lmi_normalized_max_eig(m, P, g["L"], decay, 0.0)
        lmi = np.array([[lmi_max]])
        Ae = m.A - g["L"] @ m.C
    pmin = float(np.min(np.linalg.eigvalsh(0.5 * (P + P.T))))
    if pmin <= 0:
        problems.append(f"certified P is not positive definite (min eigenvalue {pmin:.3g})")
    lmax = float(np.max(np.linalg.eigvalsh(lmi)))
    if not lmax <= -margin:
        problems.append(f"LMI max eigenvalue {lmax:.4g} > -margin = {-margin:.4g}")
    re = float(np.max(np.linalg.eigvals(Ae).real))
    if not re < -decay:
        problems.append(f"error dynamics max Re eig {re:.4g} is not < -decay = {-decay:.4g}")
    return problems
