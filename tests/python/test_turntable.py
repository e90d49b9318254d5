"""`fogmwd turntable`: a static program written as frames, then analysed like a real log."""

import json

import pytest


def test_six_position_program_passes_and_a_tighter_limit_fails_by_name(run_fogmwd, tmp_path):
    log = tmp_path / "tt.bin"
    run_fogmwd("turntable", "--out", log, "--dwell-s", 60, "--seed", 4)
    report = json.loads(run_fogmwd("turntable", "--analyse", log, "--json").stdout)
    assert report["pass"] is True
    assert report["timing"]["received"] == report["timing"]["accepted"] == 6 * 6000
    checked = [p for p in report["positions"] if p["checked"]]
    assert len(checked) == 5  # the up-pointing position (180°) has no toolface
    assert all(abs(p["inclination_error_deg"]) < 0.05 and abs(p["toolface_error_deg"]) < 0.1 for p in checked)
    assert report["calibration"] is not None
    # The description written beside the log carries the injected values (the paper's biases).
    assert report["description"]["injected"]["accel_bias_m_s2"] == [1e-3, 1e-3, 1e-3]
    assert report["calibration"]["errors"]["accel_bias_ug"][0] == pytest.approx(0, abs=20)
    # A limit exceeded: exit code 1 and the limit named; bad input: exit code 2.
    proc = run_fogmwd("turntable", "--analyse", log, "--max-inclination-error-deg", 1e-6, check=False)
    assert proc.returncode == 1 and "inclination error" in proc.stderr
    assert "--max-inclination-error-deg 0.000001" in proc.stderr
    proc = run_fogmwd("turntable", "--analyse", log, "--max-jitter-us", "nan", check=False)
    assert proc.returncode == 2 and "invalid max_jitter_us: NaN" in proc.stderr and "[flag --max-jitter-us]" in proc.stderr


def test_a_truncated_log_is_refused_with_the_expected_size(run_fogmwd, tmp_path):
    log = tmp_path / "tt.bin"
    run_fogmwd("turntable", "--out", log, "--dwell-s", 1, "--positions", "30,0,0")
    data = log.read_bytes()
    log.write_bytes(data[:-10])
    proc = run_fogmwd("turntable", "--analyse", log, "--inputs", f"{log}.csv", check=False)
    assert proc.returncode != 0 and "expected 100 frames" in proc.stderr
