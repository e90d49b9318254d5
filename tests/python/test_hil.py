"""The HIL bench (hil/bench.py): frames from the core streamed into the FMU with faults injected;
every fault counted by kind and named in the report and the exit code; recorded noise, the
calibration and a real-time paced run."""

import json
import os
import pathlib
import subprocess
import sys
import time

import pytest

from conftest import REPO

pytest.importorskip("fmpy")

BENCH = REPO / "hil" / "bench.py"
FMU = REPO / "target" / "fmu" / "FogMwd.fmu"
RECORDING = REPO / "data" / "recorded-imu" / "lasergyro.imu"
# Two static positions, 20 s each (4000 frames): enough for every fault kind, fast in CI.
SHORT = ["--positions", "30,0,0;60,90,45", "--dwell-s", "20", "--seed", "3"]


def adds_up(report):
    c = report["fmu"]["counts"]
    assert c["received"] == report["frames_streamed"]
    assert c["received"] == c["accepted"] + c["repaired"] + c["rejected"]
    assert c["rejected"] == sum(c[k] for k in ("crcFailures", "duplicates", "reordered", "timestampFaults",
                                              "muxSkew", "malformed", "gapsTooLong"))
    # The FMU and the core's check of the delivered stream agree counter for counter.
    core = report["analysis"]["timing"]
    assert (c["received"], c["accepted"], c["repaired"], c["rejected"], c["missing"], c["crcFailures"]) == (
        core["received"], core["accepted"], core["repaired"], core["rejected"], core["missing_frames"],
        core["crc_failures"])
    expected = report["expected_counts"]
    assert all(c[k] == expected[k] for k in c), (c, expected)


def test_a_clean_program_passes_with_every_frame_accepted(bench):
    proc, r = bench(*SHORT, expect=0)
    adds_up(r)
    assert r["fmu"]["counts"]["accepted"] == r["frames_in_log"] == 4000
    assert r["pass"] and "PASS" in proc.stdout
    for p in r["analysis"]["positions"]:
        assert abs(p["inclination_error_deg"]) < 0.05 and abs(p["toolface_error_deg"]) < 0.1


FAULTS = [
    # flags, the counter that must show them, its value, words the report must name
    (["--drop-fraction", "0.005"], "repaired", 20, "repaired 20 frames (gaps: 20 frames missing)"),
    (["--duplicate", "5"], "duplicates", 5, "5 frames rejected (duplicate 5)"),
    (["--reorder", "4"], "reordered", 4, "reordered 4"),
    (["--corrupt-crc", "6"], "crcFailures", 6, "6 frames rejected (crc 6)"),
]


@pytest.mark.parametrize("flags,counter,value,named", FAULTS, ids=[f[0][0] for f in FAULTS])
def test_each_timing_fault_is_counted_and_named_and_fails_the_run(bench, flags, counter, value, named):
    proc, r = bench(*SHORT, *flags, expect=1)
    adds_up(r)
    assert r["fmu"]["counts"][counter] == value
    assert named in proc.stderr, proc.stderr
    assert any(named in v for v in r["violations"])


def test_limits_let_a_bridged_gap_pass_and_the_same_seed_drops_the_same_frames(bench):
    _, a = bench(*SHORT, "--drop-fraction", "0.005", "--max-repaired-frames", 20, expect=0)
    _, b = bench(*SHORT, "--drop-fraction", "0.005", "--max-repaired-frames", 20, expect=0)
    _, c = bench(*SHORT, "--drop-fraction", "0.005", "--max-repaired-frames", 20, "--fault-seed", 2, expect=0)
    assert a["faults"]["drop"] == b["faults"]["drop"] != c["faults"]["drop"]
    assert a["analysis"]["positions"] == b["analysis"]["positions"]


def test_timestamp_jitter_shows_in_the_jitter_statistics_and_is_named(bench):
    proc, r = bench(*SHORT, "--jitter-us", 400, expect=1)
    adds_up(r)
    j = r["fmu"]["jitter_max_us"]
    assert 400 < j <= 800  # two neighbours each up to ±400 µs
    assert j == pytest.approx(r["analysis"]["jitter"]["max_abs_us"])
    assert "timing: jitter" in proc.stderr and "--max-jitter-us 100" in proc.stderr


def test_a_saturated_accelerometer_is_flagged_excluded_and_named(bench):
    proc, r = bench(*SHORT, "--saturate", "y:5:6", expect=1)
    adds_up(r)
    n = r["faults"]["saturated_frames"]
    assert n == 101  # 5.00 s … 6.00 s inclusive
    assert r["fmu"]["saturated_frames_seen"] == n == r["analysis"]["saturated_frames"]["y"]
    # The FMU held the last good accelerometer reading over each of them.
    assert r["fmu"]["flagged_frames_held"] == n
    assert "accelerometer saturated in 101 frames (y 101" in proc.stderr
    # Excluded from the means: levelling is unaffected.
    assert all(abs(p["inclination_error_deg"]) < 0.05 for p in r["analysis"]["positions"])


def test_bad_input_is_refused_by_name_with_exit_code_2(bench, tmp_path, fogmwd_bin):
    for flags, named in [
        (["--dwell-s", "nan"], "--dwell-s nan"),
        (["--drop-fraction", "-0.1"], "--drop-fraction -0.1"),
        (["--jitter-us", "6000"], "--jitter-us 6000"),
        (["--saturate", "w:1:2"], "--saturate"),
        (["--log", tmp_path / "missing.bin"], "no such file"),
        (["--positions", "30,0"], "--positions"),
        (["--duplicate", "3000"], "isolated faults"),
    ]:
        proc, _ = bench(*([] if "--log" in flags else SHORT[:2]), *flags, expect=2)
        assert named in proc.stderr, (flags, proc.stderr)
    # A truncated frame log.
    log = tmp_path / "tt.bin"
    subprocess.run([fogmwd_bin, "turntable", "--out", log, "--positions", "30,0,0", "--dwell-s", "1"], check=True,
                   capture_output=True)
    log.write_bytes(log.read_bytes()[:-7])
    proc, _ = bench("--log", log, expect=2)
    assert "not a whole number of 58-byte frames" in proc.stderr


def test_a_recorded_frame_log_is_streamed_with_its_csv_and_description(bench, fogmwd_bin, tmp_path):
    log = tmp_path / "real.bin"
    subprocess.run([fogmwd_bin, "turntable", "--out", log, *SHORT], check=True, capture_output=True)
    _, r = bench("--log", log, "--corrupt-crc", 2, expect=1)
    assert r["fmu"]["counts"]["crcFailures"] == 2
    assert r["analysis"]["description"]["injected"]["gyro_bias_deg_h"] == [0.2, 0.2, 0.2]


def test_a_rate_program_checks_the_gyro_scale_factor(bench):
    ppm = [150.0, -80.0, 250.0]
    _, r = bench("--positions", "six-position", "--dwell-s", 10,
                 "--rates", "x,20,18,0,0,0;y,-10,36;z,15,24,90,0,0",
                 "--gyro-scale-factor-ppm", ",".join(map(str, ppm)), "--seed", 5, expect=0)
    adds_up(r)
    rates = r["analysis"]["rates"]
    assert [q["axis"] for q in rates] == ["x", "y", "z"]
    for q in rates:
        k = "xyz".index(q["axis"])
        # Noise and the calibrated bias (10 s dwells) leave ~10 ppm at 10-20 °/s.
        assert abs(q["scale_factor_ppm"] - ppm[k]) < 30, q
        assert q["injected_scale_factor_ppm"] == ppm[k]


def test_recorded_noise_levels_within_the_limits_and_reports_the_gyrocompass_limit(bench):
    # The vehicle log is calm from 600 s to 960 s: per-minute means of all six channels agree
    # there (x gyro within 0.3 deg/h, accelerometers within 0.5 mg). The minute before (540-600 s)
    # follows a 0.6 deg platform tilt at 480-540 s and its x gyro mean is 1.2 deg/h off (docs/hil.md);
    # from 960 s the platform moves again. Six 60 s dwells replay the 360 s once, without wrapping.
    positions = "5,0,0;30,60,45;45,120,90;60,180,-45;90,240,180;120,300,-90"
    proc, r = bench("--positions", positions, "--dwell-s", 60, "--noise", f"recorded:{RECORDING}",
                    "--noise-format", "psins", "--record-from-s", 600, "--record-to-s", 960, expect=0)
    adds_up(r)
    d = r["analysis"]["description"]
    assert d["recorded_wraps"] == 1 and d["record_window_s"] == [600.0, 960.0]  # once round, exactly
    assert d["frames"] == 36000
    for p in r["analysis"]["positions"]:
        assert p["commanded_deg"][0] >= 5
        assert abs(p["inclination_error_deg"]) < 0.05, p
        assert abs(p["toolface_error_deg"]) < 0.1, p
        # Beside the gyrocompass error: the limit of the injected 0.2 deg/h bias and the noise term;
        # the error is what they explain (within the limit plus 3 sigma of the noise).
        assert p["azimuth_limit_source"] == "injected"
        assert 0 < p["azimuth_limit_deg"] < 2 and p["azimuth_noise_deg"] > 0
        assert abs(p["azimuth_error_deg"]) < p["azimuth_limit_deg"] + 3 * p["azimuth_noise_deg"], p
        print(f"I {p['commanded_deg'][0]:5.1f}: dI {p['inclination_error_deg']:+.4f} dT {p['toolface_error_deg']:+.4f} "
              f"dA {p['azimuth_error_deg']:+.3f} (limit {p['azimuth_limit_deg']:.3f}, noise {p['azimuth_noise_deg']:.3f})")


def test_the_recorded_replay_removes_the_mean_and_adds_the_fixed_biases(fogmwd_bin, tmp_path):
    # A program exactly as long as the window replays each row once: the mean of the errors put
    # on the ideal signals is then the injected bias alone.
    log = tmp_path / "rec.bin"
    cmd = ["turntable", "--out", log, "--dwell-s", 10, "--noise", f"recorded:{RECORDING}",
           "--noise-format", "psins", "--record-from-s", 540, "--record-to-s", 600, "--gyro-bias-deg-h", "0.3,-0.2,0.1"]
    subprocess.run([fogmwd_bin, *map(str, cmd)], check=True, capture_output=True)
    d = json.loads(pathlib.Path(f"{log}.json").read_text())
    assert d["frames"] == 6000 and d["recorded_wraps"] == 1  # exactly once round: back at the start
    assert max(map(abs, d["residual_mean_gyro_deg_h"])) < 1e-9
    assert max(map(abs, d["residual_mean_accel_m_s2"])) < 1e-12
    assert d["injected"]["gyro_bias_deg_h"] == [0.3, -0.2, 0.1]


def test_calibration_through_the_bench_recovers_the_injected_values(bench):
    # Six positions x 5 min (30 min of frames) of synthetic prototype output: the CI length. The
    # gyro-bias estimate averages 1800 s of Table 3 noise (ARW 1.2-1.4 deg/h*sqrt(s), a 30 s
    # Gauss-Markov bias of 0.22-0.29 deg/h): its 1 sigma is 0.05-0.06 deg/h, so 0.05 deg/h needs the
    # 6 x 30 min program (1 sigma 0.02 deg/h; run and reported in docs/hil.md); here 3 sigma.
    _, r = bench("--positions", "six-position", "--dwell-s", 300, "--seed", 11,
                 "--accel-bias-m-s2", "1e-3,-5e-4,2e-3", "--accel-scale-factor-ppm", "50,-40,60",
                 "--gyro-bias-deg-h", "0.2,-0.1,0.3",
                 "--max-accel-bias-error-ug", 20, "--max-accel-scale-factor-error-ppm", 50,
                 "--max-gyro-bias-error-deg-h", 0.18, expect=0)
    adds_up(r)
    cal = r["analysis"]["calibration"]
    assert cal["injected"]["accel_scale_factor_ppm"] == [50, -40, 60]
    e = cal["errors"]
    print("calibration errors, 6 x 300 s:", e)
    assert max(map(abs, e["accel_bias_ug"])) < 20
    assert max(map(abs, e["accel_scale_factor_ppm"])) < 50
    assert max(map(abs, e["gyro_bias_deg_h"])) < 0.18
    # A tighter gyro limit than the program can reach fails by name.
    proc, _ = bench("--positions", "six-position", "--dwell-s", 30, "--seed", 11,
                    "--gyro-bias-deg-h", "0.2,-0.1,0.3", "--max-gyro-bias-error-deg-h", 0.001, expect=1)
    assert "calibration: gyro bias" in proc.stderr and "--max-gyro-bias-error-deg-h 0.001" in proc.stderr


def fifo_allowed():
    """Whether this process may use SCHED_FIFO (root or CAP_SYS_NICE), as a real bench would."""
    if not hasattr(os, "sched_setscheduler"):
        return False
    old = (os.sched_getscheduler(0), os.sched_getparam(0))
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
    except OSError:
        return False
    os.sched_setscheduler(0, *old)
    return True


def test_a_real_time_run_paces_each_step_and_reports_its_latency(bench):
    # 300 steps (3 s). CI machines are shared: up to 5 % of the steps may miss the 10 ms budget
    # here; the 10-minute run and its figures are in docs/hil.md.
    priority = ["--rt-priority", 50] if fifo_allowed() else []
    t0 = time.monotonic()
    proc, r = bench(*SHORT, "--realtime", "--max-frames", 300, "--max-deadline-misses", 15, *priority)
    wall = time.monotonic() - t0
    lat = r["latency"]
    assert lat["mode"] == "realtime" and lat["steps"] == 300
    assert wall >= 300 * 0.01  # paced: 3 s of frames take at least 3 s
    assert 0 < lat["compute_mean_ms"] <= lat["mean_ms"] <= lat["p99_9_ms"] <= lat["max_ms"]
    assert lat["mean_ms"] < 2.0, lat  # the FMU's step is a small part of the 10 ms budget
    assert lat["deadline_misses"] <= 15, lat
    assert proc.returncode == 0, proc.stderr
    adds_up(r)
