"""`sfjm verify`: the checks and their statuses."""

import pytest

from sfjm_sym.model.params import preset
from sfjm_sym.structure.verify import run_checks


@pytest.fixture(scope="module", params=["printed", "classic", "table1"])
def checks(request):
    return {c.id: c for c in run_checks(preset(request.param), include_design=False)}


def test_no_fails_and_enough(checks):
    assert len(checks) >= 15
    assert [c.id for c in checks.values() if c.status == "fails"] == []


def test_theorem1_claims_hold(checks):
    t1 = [c for c in checks.values() if c.id.startswith("T1.") or c.id.startswith("R6.") or c.id.startswith("AUG.")]
    assert len(t1) >= 12
    assert all(c.status == "holds" for c in t1)


def test_errata_confirmed(checks):
    for cid, eid in [
        ("E8.psi_C_phi_inv", "E8"),
        ("E8.eq17_sign", "E8"),
        ("E1.G", "E1"),
        ("E2.a41", "E2"),
        ("E3.c_g", "E3"),
        ("E4.delta_f_printed", "E4"),
        ("E5.delta_k", "E5"),
        ("E6.rank_B_a", "E6"),
        ("E7.invariant_zero", "E7"),
        ("E9.s3_derivative", "E9"),
    ]:
        assert checks[cid].status == "erratum-confirmed" and checks[cid].erratum == eid, cid
    assert checks["E4.delta_f_corrected"].status == "holds"


def test_every_printed_matrix_is_checked(checks):
    for name in (
        "phi",
        "psi",
        "phi_M",
        "phi_B",
        "psi_D_s",
        "phi_E_l",
        "psi_D_N",
        "phi_A_phi_inv",
        "A",
        "B",
        "B_a",
        "D_s",
        "D_N",
    ):
        assert checks[f"IV.{name}"].status == "holds"


def test_errata_documented():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "errata.md").read_text()
    ids = {c.erratum for c in run_checks(preset("printed"), include_design=False) if c.erratum}
    for eid in sorted(ids):
        assert f"## {eid} " in text, eid
