"""Shared fixtures: where the fogmwd binary is, a helper to run it, and the HIL bench."""

import json
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fogmwd_bin():
    path = pathlib.Path(os.environ.get("FOGMWD_BIN", REPO / "target" / "release" / "fogmwd"))
    if not path.exists():
        pytest.fail(f"fogmwd binary not found at {path}: run `cargo build --release` first")
    return str(path)


@pytest.fixture(scope="session")
def run_fogmwd(fogmwd_bin):
    def run(*args, check=True):
        proc = subprocess.run([fogmwd_bin, *map(str, args)], capture_output=True, text=True)
        if check and proc.returncode != 0:
            raise AssertionError(f"fogmwd {' '.join(map(str, args))} failed: {proc.stderr}")
        return proc

    return run


@pytest.fixture(scope="session")
def fmu_path(run_fogmwd):
    """The packed FogMwd FMU, packed from the built library if it is not there yet."""
    fmu = REPO / "target" / "fmu" / "FogMwd.fmu"
    if not fmu.exists():
        run_fogmwd("fmu", "--no-build")
    return str(fmu)


@pytest.fixture(autouse=True)
def _start_in_the_repository():
    """Every test starts in the repository. fmpy's FMU loader changes into the library's folder
    and changes back only if loading succeeds (fmpy/fmi1.py, no try/finally), so one failed load
    of an FMU unzipped to a temporary folder leaves the process in a folder that is deleted a
    moment later; a full run once lost its working directory that way and every later test that
    asked for it failed."""
    os.chdir(REPO)
    yield


@pytest.fixture(scope="module")
def bench(fogmwd_bin, run_fogmwd, tmp_path_factory):
    """hil/bench.py against the packed FMU: `bench(*flags, expect=exit_code)` gives
    (the process, its JSON report or None)."""
    fmu = REPO / "target" / "fmu" / "FogMwd.fmu"
    if not fmu.exists():
        run_fogmwd("fmu", "--no-build")

    def run(*args, expect=None):
        out = tmp_path_factory.mktemp("bench") / "report.json"
        proc = subprocess.run([sys.executable, str(REPO / "hil" / "bench.py"), "--fogmwd", fogmwd_bin,
                               "--fmu", str(fmu), "--json", str(out), *map(str, args)],
                              capture_output=True, text=True)
        assert "Traceback" not in proc.stderr, proc.stderr
        if expect is not None:
            assert proc.returncode == expect, proc.stdout + proc.stderr
        return proc, (json.loads(out.read_text()) if out.exists() else None)

    return run
