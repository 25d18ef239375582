"""The built wheel, installed (not editable) in a fresh venv outside the checkout, gives every command.

The wheel is built from the files git tracks (as in a clean clone), installed with ``--no-deps``
into a new virtual environment; that environment finds the dependencies (casadi, numpy, ...) of
the test environment through one ``.pth`` line, so what is tested is our package and its data,
not PyPI.  Each command runs from an empty folder; nothing may be written into site-packages.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

import sfjm_sym

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _run(cmd: list[str], cwd: Path, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=900, **kw)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    for rel in filter(None, files.decode().split("\0")):
        if (ROOT / rel).is_file():
            (src / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / rel, src / rel)
    dist = tmp / "dist"
    r = _run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(dist), "."], src
    )
    assert r.returncode == 0, r.stderr
    (wheel,) = dist.glob("sfjm_sym-*.whl")
    venv = tmp / "venv"
    r = _run([sys.executable, "-m", "venv", str(venv)], tmp)
    assert r.returncode == 0, r.stderr
    py = venv / "bin" / "python"
    site = Path(_run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], tmp).stdout.strip())
    (site / "zz_test_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")  # dependencies only
    r = _run([str(py), "-m", "pip", "install", "--no-deps", "--no-index", "-q", str(wheel)], tmp)
    assert r.returncode == 0, r.stderr
    work = tmp / "empty"
    work.mkdir()
    return {"wheel": wheel, "venv": venv, "site": site, "work": work}


def _listing(site: Path) -> set[str]:
    return {str(p.relative_to(site)) for p in site.rglob("*") if "__pycache__" not in p.parts}


def test_wheel_holds_the_data_and_no_foreign_top_level(installed):
    names = zipfile.ZipFile(installed["wheel"]).namelist()
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith((".dist-info", ".data"))}
    assert tops == {"sfjm_sym", "sfjm_codegen"}  # no top-level 'codegen' (another package owns that name)
    for needed in (
        "sfjm_sym/scenarios/data/case2-consistent.toml",
        "sfjm_sym/py.typed",
        "sfjm_codegen/fmu/templates/fmi2.c",
        "sfjm_codegen/fmu/templates/fmi3.c",
        "sfjm_codegen/fmu/templates/fmi3Functions.h",
    ):
        assert needed in names


def test_every_command_from_an_empty_folder(installed):
    sfjm = str(installed["venv"] / "bin" / "sfjm")
    work, site = installed["work"], installed["site"]
    before = _listing(site)

    r = _run([sfjm, "--version"], work)
    assert r.returncode == 0 and r.stdout.strip() == f"sfjm-sym {sfjm_sym.__version__}"
    where = _run([str(installed["venv"] / "bin" / "python"), "-c", "import sfjm_sym; print(sfjm_sym.__file__)"], work)
    assert where.stdout.strip().startswith(str(site)), where.stdout  # the wheel, not the checkout

    r = _run([sfjm, "verify"], work)
    assert r.returncode == 0, r.stderr
    assert "0 fail" in r.stdout.splitlines()[-1]

    r = _run([sfjm, "simulate", "case2-consistent", "--json"], work)
    assert r.returncode == 0, r.stderr
    m = json.loads(r.stdout)["metrics"]
    assert 0 < m["theta_m_rms"] < 0.06 and 0 < m["theta_l_rms"] < 0.12

    r = _run([sfjm, "codegen", "--out", "c"], work)
    assert r.returncode == 0, r.stderr
    assert (work / "c" / "sfjm.h").is_file()
    committed = {p.name: p.read_bytes() for p in (ROOT / "generated" / "c").iterdir() if p.is_file()}
    fresh = {p.name: p.read_bytes() for p in (work / "c").iterdir() if p.is_file()}
    assert fresh == committed  # the installed copy emits the committed default build byte for byte

    r = _run([sfjm, "fmu", "--out", "fmu", "--platforms", "x86_64-linux"], work)  # one zig cross build
    assert r.returncode == 0, r.stderr
    expected = [f"sfjm_{m}{v}.fmu" for m in ("closed_loop", "controller", "plant", "reference") for v in ("", "_fmi3")]
    expected += ["sfjm_plant_me.fmu", "sfjm_plant_me_fmi2.fmu"]
    assert sorted(p.name for p in (work / "fmu").glob("*.fmu")) == sorted(expected)
    assert (work / "fmu" / "sfjm_closed_loop.ssp").is_file()
    with zipfile.ZipFile(work / "fmu" / "sfjm_plant.fmu") as z:
        assert [n for n in z.namelist() if n.startswith("binaries/")] == ["binaries/linux64/sfjm_plant.so"]

    r = _run([sfjm, "codegen"], work)  # no --out in an installed copy: refused, nothing written
    assert r.returncode == 2 and r.stderr.startswith("sfjm: error:") and "--out" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1

    assert _listing(site) == before, "a command wrote into site-packages"
