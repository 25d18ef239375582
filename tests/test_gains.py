"""Gains files: write, numpy-only --check round trip, malformed and mismatched files, `sfjm design`."""

import json
import subprocess
import sys

import numpy as np
import pytest

from sfjm_sym.cli import main
from sfjm_sym.model.params import preset
from sfjm_sym.synthesis.checks import design_checks
from sfjm_sym.synthesis.gains import (
    GainsFileError,
    check_gains_file,
    impl_payload,
    model_hash,
    paper_payload,
    write_gains,
)
from sfjm_sym.synthesis.implementable import design_implementable
from sfjm_sym.synthesis.lmi import salvage_design


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("gains")
    p = preset("classic")
    fp = write_gains(paper_payload(salvage_design(p, 1.0)), d / "paper.json")
    fi = write_gains(impl_payload(design_implementable(p, 0.05)), d / "impl.json")
    return fp, fi


def test_round_trip_holds(files):
    for f in files:
        assert check_gains_file(f) == []


def test_check_is_numpy_only(files):
    code = (
        "import sys; from sfjm_sym.synthesis.gains import check_gains_file; "
        f"assert check_gains_file({str(files[0])!r}) == []; assert check_gains_file({str(files[1])!r}) == []; "
        "assert 'cvxpy' not in sys.modules, 'cvxpy imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=str(files[0].parent.parent))


def _edit(path, tmp_path, fn, name="edited.json"):
    data = json.loads(path.read_text())
    fn(data)
    out = tmp_path / name
    out.write_text(json.dumps(data))
    return out


def test_tampered_gain_detected(files, tmp_path):
    def bump(d):
        d["gains"]["H2"][5][2] *= -1.0

    problems = check_gains_file(_edit(files[0], tmp_path, bump))
    assert any("LMI max eigenvalue" in p for p in problems)


def test_model_hash_mismatch(files, tmp_path):
    def other(d):
        d["params"]["a41"] = 1.95

    problems = check_gains_file(_edit(files[1], tmp_path, other))
    assert any("model_hash" in p for p in problems)
    assert any("param_vector" in p for p in problems)
    assert model_hash("paper", preset("printed")) != model_hash("paper", preset("classic"))
    from dataclasses import replace

    rebuilt = replace(preset("classic"), name="classic")  # an equal, separately built Params
    assert rebuilt is not preset("classic")
    assert model_hash("paper", rebuilt) == model_hash("paper", preset("classic"))
    assert model_hash("paper", preset("classic")) != model_hash("implementable", preset("classic"))


@pytest.mark.parametrize(
    "edit,field",
    [
        (lambda d: d.pop("gains"), "gains"),
        (lambda d: d["gains"].pop("H1"), "gains.H1"),
        (lambda d: d["gains"].__setitem__("L", [[1.2]]), "gains.L"),
        (lambda d: d["certified"].__setitem__("decay", -1), "certified.decay"),
        (lambda d: d.__setitem__("scheme", "magic"), "scheme"),
        (lambda d: d["params"].__setitem__("a31", "x"), "params"),
        (lambda d: d["certified"]["P_a"][0].__setitem__(0, "nan"), "certified.P_a"),
    ],
)
def test_malformed_names_field(files, tmp_path, edit, field):
    bad = _edit(files[0], tmp_path, edit)
    with pytest.raises(GainsFileError, match=field.replace(".", r"\.")):
        check_gains_file(bad)


def test_not_json(tmp_path):
    f = tmp_path / "x.json"
    f.write_text("{nope")
    with pytest.raises(GainsFileError, match="not valid JSON"):
        check_gains_file(f)
    with pytest.raises(GainsFileError, match="does not exist"):
        check_gains_file(tmp_path / "missing.json")


def test_design_command_exit_codes(tmp_path, capsys):
    out = tmp_path / "g.json"
    assert main(["design", "--scheme", "paper", "--params", "printed", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "t* = -0.85" in text and "infeasible" in text
    assert main(["design", "--check", str(out)]) == 0
    assert main(["design", "--scheme", "paper", "--params", "printed", "--decay", "100", "--json"]) == 3
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["feasible"] is False
    assert main(["design", "--json"]) == 0
    with pytest.raises(SystemExit) as exc:
        main(["design", "--scheme", "magic"])
    assert exc.value.code == 2 and "invalid choice: 'magic'" in capsys.readouterr().err
    assert main(["design", "--scheme", "paper", "--decay", "-2"]) == 2
    assert "decay" in capsys.readouterr().err


def test_design_check_failing_file(files, tmp_path, capsys):
    def bump(d):
        d["gains"]["L"][0][0] = 0.0

    bad = _edit(files[1], tmp_path, bump)
    assert main(["design", "--check", str(bad)]) == 1
    assert "DOES NOT HOLD" in capsys.readouterr().out


def test_design_checks_statuses():
    checks = {c.id: c for c in design_checks(preset("printed"))}
    for cid, err in [
        ("E10.dimensions", "E10"),
        ("E11.e_w_zero_eigenvalue", "E11"),
        ("E13.lmi31_infeasible", "E13"),
        ("E13.printed_gains_lmi31", "E13"),
        ("E14.theorem3_4", "E14"),
    ]:
        assert checks[cid].status == "erratum-confirmed" and checks[cid].erratum == err
    assert checks["T2.printed_gains_hurwitz"].status == "holds"
    assert checks["T2.salvage_design"].status == "holds"
    assert "1429" in checks["E13.printed_gains_lmi31"].detail
    assert np.isfinite(float(checks["E13.lmi31_infeasible"].detail.split("t* = ")[1].split()[0]))
