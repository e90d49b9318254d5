"""`fogmwd simulate`: the JSON schema of docs/cli.md, determinism, and clear errors."""

import json

KEYS = {"inclination_deg", "toolface_deg", "azimuth_deg", "east_m", "north_m", "vertical_m",
        "horizontal_m"}


def simulate(run_fogmwd, *args):
    return json.loads(run_fogmwd("simulate", "--json", "--duration-s", 700, *args).stdout)


def test_json_has_the_design_schema_for_every_method(run_fogmwd):
    out = simulate(run_fogmwd, "--method", "all")
    assert set(out["methods"]) == {"INS", "M1", "M2", "M3", "M4"}
    for name, m in out["methods"].items():
        assert KEYS <= set(m), name
        assert KEYS <= set(m["after_first_connection"]), name
        assert m["runs"] == 1


def test_smooth_adds_a_smoothed_row_per_aided_method(run_fogmwd):
    out = simulate(run_fogmwd, "--method", "m4", "--smooth")
    assert set(out["methods"]) == {"M4", "M4+smoother"}
    m4, smoothed = out["methods"]["M4"], out["methods"]["M4+smoother"]
    assert KEYS <= set(smoothed) and len(smoothed["station_nees"]) == len(m4["station_nees"]) == 2
    # The definitive survey beats the real-time one on this run's horizontal maximum.
    assert smoothed["horizontal_m"] < m4["horizontal_m"]


def test_same_seed_gives_identical_json_and_another_seed_does_not(run_fogmwd):
    a = simulate(run_fogmwd, "--method", "m3", "--runs", 3, "--seed", 11)
    b = simulate(run_fogmwd, "--method", "m3", "--runs", 3, "--seed", 11)
    c = simulate(run_fogmwd, "--method", "m3", "--runs", 3, "--seed", 12)
    assert a == b
    assert a["methods"]["M3"] != c["methods"]["M3"]
    # The Monte Carlo median is the median of the per-run maxima (numpy's definition).
    import numpy as np
    per_run = [r["maxima"]["horizontal_m"] for r in a["methods"]["M3"]["per_run"]]
    assert a["methods"]["M3"]["horizontal_m"] == float(np.median(per_run))
    assert a["methods"]["M3"]["p95"]["horizontal_m"] == float(np.percentile(per_run, 95))


def test_portable_kernels_give_the_avx_builds_results_to_the_bit(fogmwd_bin):
    # src/cpu.rs: FOGMWD_PORTABLE_KERNELS=1 runs the portable builds of the hot kernels; a field
    # run (string rotation, vibration, the field states, the smoother) goes through all of them.
    import os
    import subprocess

    args = [fogmwd_bin, "simulate", "--method", "m3,m4", "--smooth", "--scenario", "field",
            "--field-states", "on", "--json"]
    env = {k: v for k, v in os.environ.items() if k != "FOGMWD_PORTABLE_KERNELS"}
    native = subprocess.run(args, capture_output=True, env=env, check=True).stdout
    portable = subprocess.run(args, capture_output=True, env={**env, "FOGMWD_PORTABLE_KERNELS": "1"},
                              check=True).stdout
    assert json.loads(native)["methods"]["M4+smoother"]["horizontal_m"] > 0
    assert native == portable


def test_bad_method_and_noise_are_refused_by_name(run_fogmwd):
    proc = run_fogmwd("simulate", "--method", "m9", check=False)
    assert proc.returncode != 0 and "method" in proc.stderr and "M3" in proc.stderr
    proc = run_fogmwd("simulate", "--noise", "loud", check=False)
    assert proc.returncode != 0 and "recorded:FILE" in proc.stderr
    proc = run_fogmwd("simulate", "--noise", "recorded:/nonexistent.csv", check=False)
    assert proc.returncode != 0 and "nonexistent" in proc.stderr


def test_recorded_noise_from_the_vehicle_log_drives_the_simulation(run_fogmwd, tmp_path):
    """The paper's recipe with a real recording: mean removed, fixed biases added (§4.2)."""
    import pathlib

    log = pathlib.Path(__file__).resolve().parents[2] / "data" / "recorded-imu" / "lasergyro.imu"
    rec = tmp_path / "lasergyro.csv"
    run_fogmwd("convert-psins", "--input", log, "--out", rec)
    # Minutes 9-16 are the calmest stretch of the vehicle log (its README); the whole log holds
    # platform motion that no survey filter should be asked to treat as sensor noise.
    window = ("--record-from-s", 540, "--record-to-s", 960)
    out = simulate(run_fogmwd, "--method", "m1,m3", "--noise", f"recorded:{rec}", *window)
    m1, m3 = out["methods"]["M1"], out["methods"]["M3"]
    assert "recorded noise" in out["noise"]
    # The filter is tuned to the recording's own noise (FilterTuning::for_recording).
    assert out["tuning"]["process"]["accel_vrw"] > 1e-3
    after = m3["after_first_connection"]["horizontal_m"]
    assert 0.0 < after < 30.0 and after < m1["after_first_connection"]["horizontal_m"]
    # Replaying a recording is deterministic: the seed does not enter.
    again = simulate(run_fogmwd, "--method", "m1,m3", "--noise", f"recorded:{rec}", *window, "--seed", 99)
    assert again["methods"]["M3"]["horizontal_m"] == m3["horizontal_m"]
    # The recording's tuning has no bias-instability states (zero variance): the smoother copes.
    smoothed = simulate(run_fogmwd, "--method", "m4", "--smooth", "--noise", f"recorded:{rec}", *window)
    assert smoothed["tuning"]["process"]["gyro_gm_sigma"] == [0.0, 0.0, 0.0]
    s_h = smoothed["methods"]["M4+smoother"]["horizontal_m"]
    assert 0.0 < s_h < 1.0, s_h
    # A window outside the record is refused by name.
    proc = run_fogmwd("simulate", "--noise", f"recorded:{rec}", "--record-from-s", 5000, check=False)
    assert proc.returncode != 0 and "record" in proc.stderr


def test_consistency_setup_and_tuning_to_the_tool_change_the_run_and_are_recorded(run_fogmwd):
    paper = simulate(run_fogmwd, "--method", "m4", "--runs", 2)
    drawn = simulate(run_fogmwd, "--method", "m4", "--runs", 2, "--consistency")
    tuned = simulate(run_fogmwd, "--method", "m4", "--runs", 2, "--consistency", "--tune-to-tool")
    assert drawn["consistency_setup"] and not paper["consistency_setup"]
    assert drawn["methods"]["M4"]["per_run"] != paper["methods"]["M4"]["per_run"]
    # The shipped tuning assumes a vibrating tool; tuned to this one (it does not vibrate), the
    # NHC and ZUPT noise fall to the floors of FilterTuning::for_tool.
    assert drawn["tuning"]["nhc_sigma_m_s"] == 5e-3 and drawn["tuning"]["zupt_sigma_m_s"] == 1e-3
    assert tuned["tuning"]["nhc_sigma_m_s"] == 1e-4 and tuned["tuning"]["zupt_sigma_m_s"] == 1e-4
    vib = simulate(run_fogmwd, "--method", "m4", "--tune-to-tool",
                   "--vibration-drilling-lateral-m-s", 0.004, "--vibration-rest-m-s", 0.002)
    assert vib["tuning"]["nhc_sigma_m_s"] == 0.004 and vib["tuning"]["zupt_sigma_m_s"] == 0.002


def test_bad_vibration_and_consistency_flags_are_refused_by_name(run_fogmwd):
    proc = run_fogmwd("simulate", "--vibration-band-high-hz", 60, check=False)
    assert proc.returncode != 0 and "--vibration-band-high-hz" in proc.stderr
    assert "20 Hz" in proc.stderr
    proc = run_fogmwd("simulate", "--vibration-drilling-lateral-m-s", -1, check=False)
    assert proc.returncode != 0 and "--vibration-drilling-lateral-m-s" in proc.stderr
    proc = run_fogmwd("simulate", "--consistency", "--noise", "bias", check=False)
    assert proc.returncode != 0 and "--consistency needs --noise synthetic" in proc.stderr
