"""Parameters: presets, physics mapping, validation, files (data only)."""

import json
import math

import pytest

from sfjm_sym.core.errors import ParameterError
from sfjm_sym.model.params import PARAM_NAMES, PRESETS, Params, PhysicalParams, load_params, preset


def test_presets_values():
    p = preset("printed")
    assert (p.a31, p.a33, p.b, p.a41, p.c_g) == (48.6, 1.25, 21.6, 1.95, 3.33)
    c = preset("classic")
    assert c.a41 == 19.5 and c.replace(a41=1.95, name="printed", tuning_base="printed") == p
    assert (p.tuning_base, c.tuning_base, preset("table1").tuning_base) == ("printed", "classic", "table1")
    t = preset("table1")
    # Table 1 physics by hand: J_m = 3.7e-3, J_l = 9.3e-3, m = 0.21, q = 0.155, k = 0.18, G = 4.6e-3, k_tau = 0.08
    assert t.a31 == pytest.approx(0.18 / 3.7e-3, rel=1e-15)
    assert t.a33 == pytest.approx(4.6e-3 / 3.7e-3, rel=1e-15)
    assert t.b == pytest.approx(0.08 / 3.7e-3, rel=1e-15)
    assert t.a41 == pytest.approx(19.35, abs=0.005)
    assert t.c_g == pytest.approx(0.21 * 9.81 * 0.155 / 9.3e-3, rel=1e-15)
    assert t.c_g == pytest.approx(34.3, abs=0.05)


def test_vector_order():
    p = preset("classic")
    assert p.vector() == [getattr(p, n) for n in PARAM_NAMES]


@pytest.mark.parametrize("field,value", [("J_m", 0.0), ("J_l", -1e-3), ("k", math.nan), ("k_tau", math.inf)])
def test_physical_rejects(field, value):
    kw = dict(J_m=3.7e-3, J_l=9.3e-3, m=0.21, q=0.155, k=0.18, G=4.6e-3, k_tau=0.08)
    kw[field] = value
    with pytest.raises(ParameterError, match=field):
        PhysicalParams(**kw)


@pytest.mark.parametrize("field,value", [("a31", 0.0), ("b", -2.0), ("a33", -0.1), ("c_g", math.nan), ("a41", "x")])
def test_params_reject(field, value):
    with pytest.raises(ParameterError, match=field):
        preset("printed").replace(**{field: value})


def test_unknown_preset_and_field():
    with pytest.raises(ParameterError, match="valid presets: printed, classic, table1"):
        preset("nope")
    with pytest.raises(ParameterError, match="unknown parameter"):
        preset("printed").replace(stiffness=1.0)


def test_files(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text('base = "classic"\nc_g = 5.0\n')
    p = load_params(f)
    assert p.a41 == 19.5 and p.c_g == 5.0
    g = tmp_path / "phys.json"
    g.write_text(json.dumps({"physical": dict(J_m=3.7e-3, J_l=9.3e-3, m=0.21, q=0.155, k=0.18, G=4.6e-3, k_tau=0.08)}))
    assert load_params(g).a41 == pytest.approx(preset("table1").a41)
    bad = tmp_path / "bad.toml"
    bad.write_text("a31 = [1, 2\n")
    with pytest.raises(ParameterError, match="not valid TOML"):
        load_params(bad)
    bad.write_text('base = "printed"\nJ_m = -1.0\n')
    with pytest.raises(ParameterError, match=r"bad.toml: parameter J_m=-1.0 must be > 0"):
        load_params(bad)
    bad.write_text("a31 = 1.0\n")
    with pytest.raises(ParameterError, match="missing key"):
        load_params(bad)
    bad.write_text("[physical]\nJ_m = 1.0\n")
    with pytest.raises(ParameterError, match=r"missing key\(s\) \['J_l'"):
        load_params(bad)
    with pytest.raises(ParameterError, match="does not exist"):
        load_params(tmp_path / "missing.toml")
    # a Python file is never evaluated
    py = tmp_path / "evil.py"
    py.write_text("raise SystemExit(99)\n")
    with pytest.raises(ParameterError, match="unknown parameter preset"):
        load_params(py)


def test_frozen():
    p = preset("printed")
    with pytest.raises(AttributeError):
        p.a31 = 1.0  # type: ignore[misc]
    assert isinstance(p, Params)


def test_parameter_files_keep_their_base_tuning_and_a_path_free_name(tmp_path):
    """A file with base = "printed" uses printed's tuning (not classic's, which would diverge on a soft
    spring); a [physical] file may name one; the default name is the file's stem, however the path is spelled."""
    from sfjm_sym.control.tuning import TUNINGS, tuning_for
    from sfjm_sym.model.params import PRESET_NAMES

    assert set(PRESET_NAMES) == set(PRESETS) == set(TUNINGS)
    f = tmp_path / "soft.toml"
    f.write_text('base = "printed"\na41 = 2.5\n')
    p = load_params(f)
    assert p.name == "soft" and p.tuning_base == "printed" and p.a41 == 2.5
    assert tuning_for(p) is TUNINGS["printed"] and tuning_for(p) != TUNINGS["classic"]
    assert load_params(str(tmp_path / "." / "soft.toml")) == p  # spelling of the path does not matter
    g = tmp_path / "heavy.toml"
    g.write_text(
        'tuning_base = "table1"\n[physical]\nJ_m = 3.7e-3\nJ_l = 9.3e-3\nm = 0.21\nq = 0.155\nk = 0.18\n'
        "G = 4.6e-3\nk_tau = 0.08\n"
    )
    assert tuning_for(load_params(g)) is TUNINGS["table1"]
    g.write_text('base = "classic"\ntuning_base = "stiff"\n')
    with pytest.raises(ParameterError, match=r"tuning_base='stiff'; valid: printed, classic, table1"):
        load_params(g)
    assert tuning_for(preset("classic").replace(name="mine")) is TUNINGS["classic"]  # no base: classic's
