"""`fogmwd survey`: the sensor flags are the simulation's (record window, tuning to the tool)."""

import json
import pathlib

import pytest

LOG = pathlib.Path(__file__).resolve().parents[2] / "data" / "recorded-imu" / "lasergyro.imu"
SHORT = ("--method", "m3", "--duration-s", 400)


def survey(run_fogmwd, tmp_path, name, *args):
    out = tmp_path / f"{name}.json"
    run_fogmwd("survey", *SHORT, *args, "--json", out)
    return json.loads(out.read_text())["stations"]


@pytest.fixture(scope="module")
def record(run_fogmwd, tmp_path_factory):
    rec = tmp_path_factory.mktemp("survey") / "lasergyro.csv"
    run_fogmwd("convert-psins", "--input", LOG, "--out", rec)
    return rec


def test_the_record_window_is_replayed(run_fogmwd, tmp_path, record):
    noise = ("--noise", f"recorded:{record}")
    whole = survey(run_fogmwd, tmp_path, "whole", *noise)
    everything = survey(run_fogmwd, tmp_path, "all", *noise, "--record-from-s", 0)
    calm = survey(run_fogmwd, tmp_path, "calm", *noise, "--record-from-s", 540, "--record-to-s", 960)
    assert len(whole) >= 2
    # A window over the whole record is the record; the calm minutes are another noise.
    assert everything == whole
    assert calm != whole and len(calm) == len(whole)
    # A window without a record, and a record told the tool's vibration, are refused by name.
    proc = run_fogmwd("survey", *SHORT, "--record-to-s", 10, check=False)
    assert proc.returncode == 2 and "--record-from-s/--record-to-s need --noise recorded:FILE" in proc.stderr
    proc = run_fogmwd("survey", *SHORT, *noise, "--tune-to-tool", check=False)
    assert proc.returncode == 2 and "[flag --tune-to-tool]" in proc.stderr


def test_tuning_to_the_tool_changes_the_listed_uncertainty(run_fogmwd, tmp_path):
    vibration = ("--vibration-drilling-lateral-m-s", 0.004, "--vibration-rest-m-s", 0.002)
    shipped = survey(run_fogmwd, tmp_path, "shipped", *vibration)
    tuned = survey(run_fogmwd, tmp_path, "tuned", *vibration, "--tune-to-tool")
    again = survey(run_fogmwd, tmp_path, "again", *vibration, "--tune-to-tool")
    assert tuned == again  # deterministic
    # The tie-in's uncertainty is P₀ either way; the stations' follow the filter's NHC and ZUPT
    # noise (4 mm/s and 2 mm/s told, against the shipped 5 mm/s and 1 mm/s).
    assert tuned[0]["station"] == shipped[0]["station"]
    assert [s["station"]["covariance_nev_m2"] for s in tuned[1:]] != [
        s["station"]["covariance_nev_m2"] for s in shipped[1:]
    ]
