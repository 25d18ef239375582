"""MISRA C:2012 on the generated controller C: cppcheck's misra addon (Debian cppcheck 2.10, no rule texts) on the
six controller files; every finding must be covered by the committed deviation record generated/c/MISRA_DEVIATIONS.md
(rule and file), and every rule of the record must still occur (the record stays short and current)."""

from __future__ import annotations

import re
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

from helpers import GEN, require

CONTROLLER_FILES = (
    "sfjm_ctrl_step.c",
    "sfjm_ctrl_init.c",
    "sfjm_ctrl.c",
    "sfjm_ctrl_delta_f32.c",
    "sfjm_ctrl_init_f32.c",
    "sfjm_ctrl_f32.c",
)


def _record() -> dict[str, set[str]]:
    rows = re.findall(r"^\| (\d+\.\d+) \| ([^|]+) \|", (GEN / "MISRA_DEVIATIONS.md").read_text(), re.M)
    return {rule: set(files.split()) for rule, files in rows}


def test_misra_findings_are_all_in_the_deviation_record(tmp_path):
    cppcheck = require("cppcheck")
    cmd = [
        cppcheck,
        "--addon=misra",
        "--enable=style",
        "--std=c99",
        "--platform=arm32-wchar_t4",
        "-D__GNUC__=12",
        "-D__STDC_VERSION__=199901L",
        "-USFJM_CASADI_EXTERNAL",
        "-I.",
        "--xml",
        "--xml-version=2",
        *CONTROLLER_FILES,
    ]
    r = subprocess.run(cmd, cwd=GEN, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    errors = ET.fromstring(r.stderr).find("errors")
    assert errors is not None
    findings: dict[str, set[str]] = {}
    other = []
    for e in errors:
        loc = e.find("location")
        f = Path(loc.get("file")).name if loc is not None else "?"
        m = re.fullmatch(r"misra-c2012-(\d+\.\d+)", e.get("id", ""))
        if m:
            findings.setdefault(m[1], set()).add(f)
        elif e.get("id") not in ("missingIncludeSystem", "checkersReport"):
            other.append((e.get("id"), f, e.get("msg")))
    record = _record()
    n = len(errors)
    print(f"\nMISRA: {n} findings in rules {sorted(findings)}; record {sorted(record)}")
    assert not other, other
    unrecorded = {rule: files - record.get(rule, set()) for rule, files in findings.items()}
    assert not any(unrecorded.values()), unrecorded
    assert set(record) == set(findings), "the record lists rules that no longer occur: keep it current"
