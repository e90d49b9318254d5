"""Both FMUs against a second, independent FMI 2.0 checker: fmutool's `-check` (FMU Manipulation
Toolbox: the XML schema of the standard, then its semantic rules — causality/variability
combinations, initial values, alias sets, unit references). fmpy's own `validate_fmu` runs in
test_fmu.py and test_coupled.py."""

import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
FMUTOOL = pathlib.Path(sys.executable).parent / "fmutool"


@pytest.mark.parametrize("model", ["FogMwd", "DrillModel"])
def test_fmutool_check_finds_nothing(run_fogmwd, model):
    fmu = REPO / "target" / "fmu" / f"{model}.fmu"
    if not fmu.exists():
        run_fogmwd("fmu", *(["--model", model] if model != "FogMwd" else []), "--no-build")
    proc = subprocess.run([str(FMUTOOL), "-input", str(fmu), "-check"], capture_output=True,
                          text=True)
    report = proc.stdout + proc.stderr
    assert proc.returncode == 0, report
    assert "seems to be compliant with FMI-2.0" in report, report
    assert "No semantic error against the FMI-2 standard" in report, report
    flagged = [line for line in report.splitlines()
               if any(level in line for level in ("CRITICAL", "ERROR", "WARNING"))]
    assert not flagged, report
