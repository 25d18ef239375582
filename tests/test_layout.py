"""One table of signal names (issue 11, item 4): every spelling of a signal is generated from
:mod:`sfjm_sym.core.layout`.

Each test reads a product (the committed C header and SIL harness, the committed FMU model
descriptions, the simulation's result keys, the figures) and compares it with the table entry by
entry; the expected spellings are built here from the table's entries and the documented rules
(``SFJM_<V>_<NAME>``, ``z_<name>``, ``y_<name>``), never read back from the module that wrote them.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from sfjm_sym.core import layout
from sfjm_sym.core.layout import P, R, Signal, SignalVector, U, W, X, Y, Z

ROOT = Path(__file__).resolve().parents[1]
GEN_C = ROOT / "generated" / "c"
GEN_FMU = ROOT / "generated" / "fmu"
FMUS = tuple(sorted(d.name for d in GEN_FMU.iterdir() if (d / "modelDescription.xml").is_file()))

#: the FMUs' non-signal variables by the documented rules of docs/fmu.md ("Parameters"), written out here:
#: the controller gains (the scalar fields of ControllerConfig), the surface's design parameters, flags
GAIN_NAMES = ("beta1", "beta2", "beta3", "k_a", "eta", "gamma", "rho", "eps", "u_max")
SURFACE_NAMES = ("zero_dynamics_a2", "zero_dynamics_a1", "zero_dynamics_a0", "surface_offset_rate")
FLAG_NAMES = ("scenario", "init_from_y", "input_status", "exact_switches")
_W_ALT = "|".join(W.names)
NON_SIGNAL_RULES = (
    re.compile(rf"switch_({_W_ALT})_\d+"),  # switch times
    re.compile(rf"({_W_ALT})_\d+_(sin|cos|exp|constant|polynomial_scale)\d*"),  # amplitudes of the segment terms
    re.compile(rf"({_W_ALT})_in"),  # the closed loop's fault inputs
    re.compile(r"L_\d+_\d+"),  # the observer gain, 1-based row-major
)

#: the FMU/CSV name rule of each vector (docs/fmu.md): the measured output y_<name>, the controller state z_<name>
FMU_PREFIX = {"x": "", "y": "y_", "u": "", "w": "", "p": "", "r": "", "z": "z_"}


def _expected_macros() -> dict[str, int]:
    return {
        f"SFJM_{vec.letter.upper()}_{s.name.upper()}": i for vec in (X, Y, W, Z, R) for i, s in enumerate(vec.signals)
    }


# ------------------------------------------------------------------ the table itself
def test_table_is_consistent():
    for vec in layout.VECTORS.values():
        assert len(set(vec.names)) == len(vec), vec.letter
        assert all(re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", n) for n in vec.names), vec.letter
        assert vec.fmu_names == tuple(FMU_PREFIX[vec.letter] + n for n in vec.names)
        for s in vec:
            assert s.unit and s.description and s.symbol, (vec.letter, s)
    every = [n for vec in layout.VECTORS.values() for n in vec.fmu_names]
    assert len(every) == len(set(every)), "two vectors share an FMU name"
    # the ordering contracts other code relies on (eq (2), (48); the registry's z)
    assert X.names == ("theta_m", "theta_l", "w_m", "w_l") and Y.names == X.names
    assert Z.names[:4] == tuple(n + "_hat" for n in X.names)
    assert R.names == tuple(n + "_ref" for n in X.names) + tuple(n + "_ref_dot" for n in X.names)
    with pytest.raises(KeyError, match="valid: theta_m_hat"):
        Z.index("vhat")


def test_model_aliases_are_the_table():
    from sfjm_sym.model import params, plant

    assert plant.STATE_NAMES == X.names and plant.STATE_UNITS == X.units
    assert plant.OUTPUT_NAMES == tuple("y_" + n for n in Y.names)
    assert plant.EXO_NAMES == W.names and plant.EXO_UNITS == W.units
    assert params.PARAM_NAMES == P.names
    assert params.PARAM_UNITS == {s.name: s.unit for s in P}
    m = plant.default_model()
    assert (m.nx, m.ny, m.nu, m.nw, m.np_) == (len(X), len(Y), len(U), len(W), len(P))


# ------------------------------------------------------------------ C
def test_c_index_macros_are_the_table():
    """Every SFJM_<V>_* index macro of the committed sfjm_config.h, and nothing else, at its table index."""
    h = (GEN_C / "sfjm_config.h").read_text()
    # integer-valued: the index macros (the plausibility ranges SFJM_Y_ANGLE_MAX 50.0 ... are floating)
    got = {m: int(i) for m, i in re.findall(r"#define (SFJM_[XYWZRP]_\w+) (\d+)\s", h)}
    assert got == _expected_macros()
    for vec in (X, Y, W, Z, R):
        for i, s in enumerate(vec):
            assert s.c_macro(vec.letter) in got and got[s.c_macro(vec.letter)] == i
            line = re.search(rf"#define {s.c_macro(vec.letter)} {i}  /\* (.*) \*/", h)
            assert line and line.group(1) == f"[{s.unit}] {s.description}", s.name
    dims = dict(re.findall(r"#define SFJM_N([XYUWZR]) (\d+)", h))
    assert {k: int(v) for k, v in dims.items()} == {
        "X": len(X),
        "Y": len(Y),
        "U": len(U),
        "W": len(W),
        "Z": len(Z),
        "R": len(R),
    }
    assert "SFJM_Z_V_HAT 4" in h and "SFJM_Z_THETA_M_HAT 0" in h  # the spelling of the issue


def test_c_emitter_names_are_the_table():
    from sfjm_codegen import c_emit

    assert c_emit.Z_NAMES == Z.names and c_emit.R_NAMES == R.names
    expected = ("t", *X.names, "u", *("z_" + n for n in Z.names), *(n + "_ref" for n in X.names), "status")
    assert c_emit.SIL_COLUMNS == expected
    assert "theta_m_ref" in expected and "z_k_xi_hat" in expected  # what the other tests parse by name


def test_sil_csv_header_is_the_table():
    """The header main_sil.c writes (the CSV columns) is t, x, u, z_<name>, x_ref, from the table, and status."""
    src = (GEN_C / "main_sil.c").read_text()
    (header,) = re.findall(r'fprintf\(out, "(t,[^"]*)\\n"\);', src)
    expected = ["t", *X.names, *U.names, *("z_" + n for n in Z.names), *R.names[: len(X)], "status"]
    assert header.split(",") == expected


# ------------------------------------------------------------------ FMUs
def _variables(fmu: str) -> list[ET.Element]:
    root = ET.parse(GEN_FMU / fmu / "modelDescription.xml").getroot()
    mv = root.find("ModelVariables")
    assert mv is not None
    return list(mv)


def _unit(v: ET.Element) -> str | None:
    if "unit" in v.attrib:  # FMI 3.0
        return v.attrib["unit"]
    inner = v.find("Real")
    return None if inner is None else inner.attrib.get("unit")


def _table_by_fmu_name() -> dict[str, tuple[SignalVector, Signal]]:
    return {FMU_PREFIX[vec.letter] + s.name: (vec, s) for vec in layout.VECTORS.values() for s in vec}


def test_controller_fmu_state_is_z_names_with_table_units_and_descriptions():
    vs = {v.attrib["name"]: v for v in _variables("sfjm_controller")}
    vrs = []
    for s in Z:
        v = vs.get("z_" + s.name)
        assert v is not None, f"sfjm_controller has no z_{s.name}"
        assert _unit(v) == s.unit and v.attrib["description"] == s.description, s.name
        assert v.attrib["causality"] == "output"
        start = vs.get(f"z_{s.name}_start")
        assert start is not None and _unit(start) == s.unit and s.description in start.attrib["description"]
        vrs.append(int(v.attrib["valueReference"]))
    assert vrs == list(range(vrs[0], vrs[0] + len(Z)))  # in the table's order (the model C indexes from z_0)
    for s in Y:
        assert _unit(vs["y_" + s.name]) == s.unit and vs["y_" + s.name].attrib["causality"] == "input"
    for s in R:
        assert _unit(vs[s.name]) == s.unit and vs[s.name].attrib["causality"] == "input"
    assert {"z_v_hat", "z_theta_m_hat", "z_int_s", "z_k_xi_hat", "z_phi"} <= set(vs)


@pytest.mark.parametrize("fmu", FMUS)
def test_fmu_signal_variables_have_table_units_and_descriptions(fmu):
    """Every variable named like a table entry has its unit and starts with its description; every other
    variable is a known non-signal (switch times, flags, start values, derivatives)."""
    table = _table_by_fmu_name()
    seen = set()
    for v in _variables(fmu):
        name = v.attrib["name"]
        if name == "time":
            continue
        if name in table:
            vec, s = table[name]
            assert _unit(v) == s.unit, name
            d = v.attrib["description"]
            assert d == s.description or d.startswith(s.description + "; "), (name, d)
            seen.add(vec.letter)
        else:
            base = name.removesuffix("_start")
            der = re.fullmatch(r"der\((\w+)\)", name)
            assert (
                name in GAIN_NAMES + SURFACE_NAMES + FLAG_NAMES
                or any(rule.fullmatch(name) for rule in NON_SIGNAL_RULES)
                or (name.endswith("_start") and base in Z.fmu_names)
                or (der is not None and der.group(1) in X.names)
            ), f"{fmu}: {name} is neither a table entry nor a known parameter"
    assert "x" in seen or fmu.startswith(("sfjm_controller", "sfjm_reference"))
    assert "r" in seen or not fmu.startswith(("sfjm_controller", "sfjm_reference"))
    if fmu.startswith("sfjm_plant"):
        assert "p" in seen


def test_no_old_fmu_spellings_left():
    old = ("xhat_", "vhat", "dhat_", "uhat_")
    for fmu in FMUS:
        names = [v.attrib["name"] for v in _variables(fmu)]
        assert not [n for n in names if n.startswith(old)], fmu
        text = (GEN_FMU / fmu / "sources" / "model.c").read_text()
        assert not any(o in text for o in old), fmu


def test_fmu_model_c_indexes_existing_value_references():
    """The model C addresses blocks by VR_ macros; each must be defined in config.h (from the table's names)."""
    for fmu in FMUS:
        src = GEN_FMU / fmu / "sources"
        defined = set(re.findall(r"#define (VR_\w+) \d+", (src / "config.h").read_text()))
        used = set(re.findall(r"\bVR_\w+", (src / "model.c").read_text()))
        assert used <= defined, (fmu, used - defined)
    used_ctrl = (GEN_FMU / "sfjm_controller" / "sources" / "model.c").read_text()
    assert f"VR_z_{Z.names[0]}" in used_ctrl and f"VR_z_{Z.names[0]}_start" in used_ctrl


# ------------------------------------------------------------------ simulation and figures
def test_closed_loop_keys_are_the_table():
    from sfjm_sym.model.params import preset
    from sfjm_sym.scenarios.scenario import load_scenario
    from sfjm_sym.simulation.schemes import make_scheme
    from sfjm_sym.simulation.simulate import closed_loop

    p = preset("classic")
    names = closed_loop(load_scenario("case2-consistent"), p, make_scheme("implementable", p)).names
    estimates = [n for n in names if n.endswith("_hat")]
    assert estimates and set(estimates) <= set(Z.names), estimates
    assert set(Z.names[:8]) <= set(names)  # x̂, v̂, d̂_l, û_s, d̂_s as in the controller state z
    assert {"v_hat", "d_l_hat", "u_s_hat", "d_s_hat", "theta_m_hat"} <= set(names)
    assert set(X.names) | set(Y.fmu_names) | set(W.names) | set(R.names[: len(X)]) | set(U.names) <= set(names)


def _fake_run():
    import numpy as np

    from sfjm_sym.simulation.simulate import Trajectory

    t = np.linspace(0.0, 1.0, 11)
    keys = [*X.names, *R.names[: len(X)], *Z.names[:8], *W.names, *U.names, "v"]
    return Trajectory(t, {k: np.sin(t + i) for i, k in enumerate(keys)}, "implementable", "case2-consistent", "classic")


def _plotted(monkeypatch, tmp_path, case: int = 2) -> dict[str, object]:
    """plot_case's figures by file name (matplotlib's close is intercepted to keep them)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sfjm_sym.report.figures import plot_case

    kept: list = []
    real_close = plt.close
    monkeypatch.setattr(plt, "close", lambda fig=None: kept.append(fig))
    try:
        paths = plot_case([_fake_run()], tmp_path, case)
    finally:
        monkeypatch.setattr(plt, "close", real_close)
    out = {p.name: fig for p, fig in zip(paths, kept)}
    for fig in kept:
        real_close(fig)
    return out


def test_figure_labels_are_the_table(monkeypatch, tmp_path):
    figs = _plotted(monkeypatch, tmp_path)
    for k, s in enumerate(X):
        ax = figs[f"fig{6 + k:02d}_{s.name}.png"].axes[0]
        assert ax.get_ylabel() == f"x_{k + 1} = {s.symbol} [{s.unit}]"
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert any(Z[s.name + "_hat"].symbol in t for t in legend), legend
        assert any(R[s.name + "_ref"].symbol in t for t in legend), legend
    for j, true in enumerate(("u_f", "u_s", "d_l", "d_s", "d_m")):
        ax = figs[f"fig{10 + j:02d}_{true}.png"].axes[0]
        assert ax.get_ylabel() == f"{W[true].symbol} [{W[true].unit}]"
    assert figs["fig_v.png"].axes[0].get_ylabel() == f"{Z['v_hat'].symbol} [{Z['v_hat'].unit}]"
    assert figs["fig15_u.png"].axes[0].get_ylabel() == f"{U['u'].symbol} [{U['u'].unit}]"


def test_figure_labels_follow_a_changed_table(monkeypatch, tmp_path):
    """With another unit and symbol in the table the figures change: the labels are not typed in figures.py."""
    changed = SignalVector("u", U.description, (Signal("u", "mV", U["u"].description, "u_cmd"),))
    monkeypatch.setitem(layout.VECTORS, "u", changed)
    figs = _plotted(monkeypatch, tmp_path)
    assert figs["fig15_u.png"].axes[0].get_ylabel() == "u_cmd [mV]"
