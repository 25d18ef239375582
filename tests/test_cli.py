"""The CLI as a user runs it (subprocess): JSON shapes, exit codes, one-line errors."""

import json
import subprocess
import sys

import pytest


def sfjm(*args, check=False):
    return subprocess.run([sys.executable, "-m", "sfjm_sym", *args], capture_output=True, text=True, check=check)


def test_verify_json():
    r = sfjm("verify", "--json")
    assert r.returncode == 0, r.stderr
    checks = json.loads(r.stdout)
    assert len(checks) >= 15
    assert all(set(c) >= {"id", "equation", "claim", "status", "detail"} for c in checks)
    assert all(c["status"] in ("holds", "erratum-confirmed", "fails") for c in checks)
    byid = {c["id"]: c for c in checks}
    assert byid["E8.psi_C_phi_inv"]["status"] == "erratum-confirmed"
    assert not [c for c in checks if c["status"] == "fails"]


def test_diagnose_json_printed():
    r = sfjm("diagnose", "--json", "--params", "printed")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["normal_rank"] == 4 and d["n_unknown_inputs"] == 5
    assert any(abs(z["re"] - 0.5) < 1e-9 and abs(z["im"]) < 1e-9 for z in d["invariant_zeros"])
    assert d["minimum_phase"] is False
    assert "d_m" not in d["identifiable"] and "u_f" not in d["identifiable"]
    assert any(s.startswith("v = ") for s in d["identifiable"])


@pytest.mark.parametrize(
    "args,needle",
    [
        (("verify", "--params", "nope"), "unknown parameter preset 'nope'"),
        (("diagnose", "--params", "missing.toml"), "does not exist"),
    ],
)
def test_bad_input_one_line_exit_2(args, needle):
    r = sfjm(*args)
    assert r.returncode == 2
    assert needle in r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_bad_param_file(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text('base = "printed"\nJ_m = 0\n')
    r = sfjm("diagnose", "--params", str(f))
    assert r.returncode == 2 and "J_m=0 must be > 0" in r.stderr and "Traceback" not in r.stderr


def test_scenarios_listed():
    r = sfjm("scenarios", "--json")
    assert r.returncode == 0, r.stderr
    names = {s["name"] for s in json.loads(r.stdout)}
    assert {"case1-printed", "case1-corrected", "case2-printed", "case2-consistent"} <= names


def test_simulate_json_and_tuning_file(tmp_path):
    t = tmp_path / "t.toml"
    t.write_text("[controller]\nomega = 12.0\n")
    r = sfjm("simulate", "case1-corrected", "--scheme", "implementable", "--tuning", str(t), "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert set(d) >= {"scenario", "scheme", "params", "metrics", "wall_s"}
    assert set(d["metrics"]) >= {
        "theta_m_rms",
        "theta_m_max",
        "theta_l_rms",
        "theta_l_max",
        "w_m_rms",
        "w_l_rms",
        "u_max",
        "estimation_rms",
    }
    r0 = json.loads(sfjm("simulate", "case1-corrected", "--scheme", "implementable", "--json").stdout)
    assert d["metrics"]["theta_l_rms"] != r0["metrics"]["theta_l_rms"]  # the tuning file took effect
    t.write_text("[controller]\nomega = 1.0\n")
    r = sfjm("simulate", "case1-corrected", "--tuning", str(t))
    assert r.returncode == 2 and "omega^2 > 3 c_g" in r.stderr and "Traceback" not in r.stderr
    t.write_text("bogus = 1\n")
    r = sfjm("simulate", "case1-corrected", "--tuning", str(t))
    assert r.returncode == 2 and "unknown key(s) ['bogus']" in r.stderr


def test_simulate_with_gains_file_and_bad_options(tmp_path):
    """--gains of the implementable scheme reproduces the default design; baselines reject --gains/--tuning;
    a params file in a subfolder still gives flat output names; a horizon below one step is a clear error."""
    g = tmp_path / "gi.json"
    assert sfjm("design", "--scheme", "implementable", "--params", "classic", "-o", str(g)).returncode == 0
    r = sfjm("simulate", "case1-corrected", "--gains", str(g), "--json")
    assert r.returncode == 0, r.stderr
    r0 = sfjm("simulate", "case1-corrected", "--json")
    assert json.loads(r.stdout)["metrics"]["theta_l_rms"] == pytest.approx(
        json.loads(r0.stdout)["metrics"]["theta_l_rms"], rel=1e-6
    )
    r = sfjm("simulate", "case1-corrected", "--scheme", "lqr", "--gains", str(g))
    assert r.returncode == 2 and "--gains applies to the schemes" in r.stderr and "Traceback" not in r.stderr
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "p.toml").write_text('base = "classic"\n')
    out = tmp_path / "o"
    r = sfjm("simulate", "case1-corrected", "--scheme", "lqr", "--params", str(sub / "p.toml"), "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert (out / "case1-corrected_lqr_p.csv").is_file()
    (sub / "q.toml").write_text('base = ["classic"]\n')
    r = sfjm("simulate", "case1-corrected", "--params", str(sub / "q.toml"))
    assert r.returncode == 2 and "key 'base'" in r.stderr and "Traceback" not in r.stderr
    sc = tmp_path / "tiny.toml"
    sc.write_text(
        'name = "tiny"\nt_end = 1e-5\nx0 = [0.0, 0.0, 0.0, 0.0]\n[signals]\n[references]\nkind = "explicit"\n'
        "theta_mr = []\ntheta_lr = []\nw_mr = []\nw_lr = []\n"
    )
    r = sfjm("simulate", str(sc), "--scheme", "lqr")
    assert r.returncode == 2 and "shorter than one step" in r.stderr, r.stderr


@pytest.mark.parametrize(
    "text,needle",
    [
        ("observer_weights = 5\n", "observer_weights=5 must be"),
        ('paper_L = ["a", "b"]\n', "paper_L=['a', 'b'] must be"),
        ("observer_decay = 1e6\n", "try a smaller decay"),
    ],
)
def test_bad_tuning_files_are_clear(tmp_path, text, needle):
    t = tmp_path / "t.toml"
    t.write_text(text)
    r = sfjm("simulate", "case1-corrected", "--tuning", str(t))
    assert r.returncode != 0 and needle in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_codegen_and_fmu_out_checked(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    for cmd in (
        ("codegen", "--out", str(f)),
        ("codegen", "--out", ""),
        ("fmu", "--out", str(f / "sub")),
        ("fmu", "--out", ""),
    ):
        r = sfjm(*cmd)
        assert r.returncode == 2 and ("--out" in r.stderr or "cannot create" in r.stderr), (cmd, r.stderr)
        assert "Traceback" not in r.stderr


def test_help_is_plain_text_and_names_every_command():
    r = sfjm("--help")
    assert r.returncode == 0
    assert "``" not in r.stdout and ":mod:" not in r.stdout and ":func:" not in r.stdout
    for cmd in ("verify", "diagnose", "design", "scenarios", "simulate", "codegen", "fmu", "tune-surface", "reproduce"):
        assert f"\n    {cmd}" in r.stdout, cmd
    assert '"classic"' in r.stdout  # the one default parameter set, and why
    import sfjm_sym

    v = sfjm("--version")
    assert v.returncode == 0 and v.stdout.strip() == f"sfjm-sym {sfjm_sym.__version__}"


@pytest.mark.parametrize(
    "args,needle",
    [
        (("design", "--scheme", "nosuch"), "invalid choice: 'nosuch'"),
        (("simulate", "case1-printed", "--scheme", "nosuch"), "invalid choice: 'nosuch'"),
        ((), "required: COMMAND"),
        (("nosuch",), "invalid choice: 'nosuch'"),
        (("simulate",), "required: scenario"),
        (("verify", "--bogus"), "unrecognized arguments: --bogus"),
        (("design", "--decay", "x"), "invalid float value: 'x'"),
    ],
)
def test_every_usage_error_is_one_line_exit_2(args, needle):
    r = sfjm(*args)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sfjm: error:") and needle in lines[0], r.stderr


def test_one_default_parameter_set_for_every_command():
    from sfjm_sym.cli import DEFAULT_PARAMS, build_parser

    ap = build_parser()
    sub = next(a for a in ap._actions if a.dest == "command")
    defaults = {
        name: p.get_default("params") for name, p in sub.choices.items() if "params" in {a.dest for a in p._actions}
    }
    assert defaults and {v for k, v in defaults.items() if k not in ("codegen", "fmu")} == {DEFAULT_PARAMS}
    assert defaults["codegen"] is None and defaults["fmu"] is None  # None: the registry's build, itself classic
    from sfjm_sym.embedded.registry import EMBEDDED_PRESET

    assert EMBEDDED_PRESET == DEFAULT_PARAMS


def test_verify_tags_read_as_what_they_are():
    r = sfjm("verify")
    assert r.returncode == 0
    tags = {line.split()[0] for line in r.stdout.splitlines()[:-1]}
    assert tags == {"holds", "erratum"}  # no ERR / FAIL for a confirmed erratum
    assert "FAILS" not in r.stdout and "0 fail" in r.stdout.splitlines()[-1]


def test_a_closed_pipe_ends_quietly():
    """`sfjm verify | head`: the reader is gone before sfjm writes (its end is closed at once)."""
    p = subprocess.Popen(
        [sys.executable, "-m", "sfjm_sym", "verify", "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    p.stdout.close()  # the reader is gone
    err = p.stderr.read().decode()
    rc = p.wait(timeout=300)
    assert rc == 1 and err == "", err  # EPIPE: quiet, status 1 (as Python's own tools)


def test_simulate_says_where_its_files_went(tmp_path):
    r = sfjm("simulate", "case1-printed", "--scheme", "lqr", "--no-compile", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    csv = tmp_path / "case1-printed_lqr_classic.csv"
    assert csv.is_file() and str(csv) in r.stdout
    r = sfjm("simulate", "case1-printed", "--scheme", "lqr", "--no-compile")
    assert "no files written" in r.stdout
