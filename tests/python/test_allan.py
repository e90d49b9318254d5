"""`fogmwd noise` and `fogmwd allan` against allantools, and the real PSINS recording.

The Allan deviation of fogmwd must agree with allantools' overlapping Allan deviation (the
reference implementation of NIST SP 1065) on the same file at every averaging time.
"""

import json
import pathlib

import allantools
import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
LASERGYRO = REPO / "data" / "recorded-imu" / "lasergyro.imu"
COLUMNS = ["gyro_x_deg_h", "gyro_y_deg_h", "gyro_z_deg_h", "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2"]


@pytest.fixture(scope="module")
def two_hours(tmp_path_factory, run_fogmwd):
    out = tmp_path_factory.mktemp("noise") / "paper_2h.csv"
    # The 1σ of 30 s averages of a 2 h record scatters by about ±5 % from seed to seed (240
    # independent averages); tests/sensor_model.rs checks the mean over many seeds to ±3 %.
    run_fogmwd("noise", "--duration", 7200, "--seed", 1, "--out", out)
    return out


def load_recorded(path):
    with open(path) as f:
        assert f.readline().strip() == "# fogmwd recorded-noise v1"
        rate = None
        for line in f:
            if line.startswith("# sample_rate_hz:"):
                rate = float(line.split(":")[1])
            if not line.startswith("#"):
                header = line.strip().split(",")
                break
        data = np.loadtxt(f, delimiter=",")
    return rate, header, data


def test_allan_deviation_matches_allantools_at_every_tau(two_hours, run_fogmwd, tmp_path):
    png = tmp_path / "allan.png"
    result = json.loads(run_fogmwd("allan", "--input", two_hours, "--json", "--png", png).stdout)
    rate, header, data = load_recorded(two_hours)
    assert rate == 100.0 and len(data) == 720_000
    assert header[1:] == COLUMNS
    taus = np.array(result["tau_s"])
    assert len(taus) > 30 and taus[0] == pytest.approx(0.01) and 1.0 in list(taus)
    worst = 0.0
    for k, name in enumerate(COLUMNS):
        t2, ad, _, _ = allantools.oadev(data[:, 1 + k], rate=rate, data_type="freq", taus=taus)
        np.testing.assert_allclose(t2, taus, rtol=1e-12)
        ours = np.array(result["adev"][name])
        rel = np.abs(ours / ad - 1.0)
        worst = max(worst, rel.max())
        assert rel.max() < 0.01, f"{name}: worst relative difference {rel.max():.2e} at tau {taus[rel.argmax()]}"
    print(f"max relative difference to allantools over all taus and axes: {worst:.3e}")
    assert png.stat().st_size > 10_000
    assert (tmp_path / "allan_accel.png").stat().st_size > 10_000


def test_synthetic_noise_reproduces_table_3(two_hours, run_fogmwd):
    fig = json.loads(run_fogmwd("allan", "--input", two_hours, "--json").stdout)["figures"]
    for axis in "xyz":
        g = fig[f"gyro_{axis}"]
        assert g["arw_deg_per_sqrt_h"] == pytest.approx(g["table3_arw_deg_per_sqrt_h"], rel=0.05)
        assert g["bias_stability_1sigma_deg_per_h"] == pytest.approx(
            g["table3_bias_stability_1sigma_deg_per_h"], rel=0.10
        )
        a = fig[f"accel_{axis}"]
        # Table 3's accelerometer figure is the 1σ of the 100 Hz samples (sensor::params docs).
        assert a["noise_1sigma_m_s2"] == pytest.approx(a["table3_noise_1sigma_m_s2"], rel=0.05)


def test_same_seed_writes_the_same_file(run_fogmwd, tmp_path):
    a, b, c = (tmp_path / n for n in ("a.csv", "b.csv", "c.csv"))
    run_fogmwd("noise", "--duration", 20, "--seed", 9, "--out", a, "--model", "prototype")
    run_fogmwd("noise", "--duration", 20, "--seed", 9, "--out", b, "--model", "prototype")
    run_fogmwd("noise", "--duration", 20, "--seed", 10, "--out", c, "--model", "prototype")
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()


def test_bad_noise_arguments_name_the_parameter(run_fogmwd, tmp_path):
    proc = run_fogmwd("noise", "--duration", 10, "--seed", 1, "--rate-hz", 0, "--out", tmp_path / "x.csv", check=False)
    assert proc.returncode == 2 and "sample_rate_hz" in proc.stderr
    proc = run_fogmwd("noise", "--duration", "nan", "--seed", 1, "--out", tmp_path / "x.csv", check=False)
    assert proc.returncode == 2 and "--duration" in proc.stderr


def test_real_lasergyro_recording_goes_through_allan(run_fogmwd, tmp_path):
    converted = tmp_path / "lasergyro.csv"
    run_fogmwd("convert-psins", "--input", LASERGYRO, "--out", converted)
    rate, _, data = load_recorded(converted)
    assert rate == 100.0 and len(data) == 184_718
    direct = json.loads(run_fogmwd("allan", "--input", LASERGYRO, "--format", "psins", "--json").stdout)
    via_file = json.loads(run_fogmwd("allan", "--input", converted, "--json").stdout)
    np.testing.assert_allclose(direct["adev"]["gyro_z_deg_h"], via_file["adev"]["gyro_z_deg_h"], rtol=1e-9)
    # The level z accelerometer carries gravity: its mean is the header's g to a few mg.
    assert data[:, 6].mean() == pytest.approx(9.78, abs=0.05)
    # The calm stretch (minutes 9 to 16): every figure is read, and the stretch is quieter than the
    # whole record on the disturbed horizontal gyros.
    calm = json.loads(
        run_fogmwd("allan", "--input", LASERGYRO, "--format", "psins", "--json", "--from-s", 540, "--to-s", 960).stdout
    )
    print(json.dumps({"whole": direct["figures"], "minutes_9_to_16": calm["figures"]}, indent=1))
    assert calm["rows"] == 42_000
    for axis in "xyz":
        g = calm["figures"][f"gyro_{axis}"]
        assert g["arw_deg_per_sqrt_h"] > 0 and g["bias_stability_1sigma_deg_per_h"] > 0
        assert g["bias_instability_deg_per_h"] > 0
        assert calm["figures"][f"accel_{axis}"]["vrw_ug_per_sqrt_hz"] > 0
    for axis in "xy":
        assert (
            calm["figures"][f"gyro_{axis}"]["bias_stability_1sigma_deg_per_h"]
            < direct["figures"][f"gyro_{axis}"]["bias_stability_1sigma_deg_per_h"]
        )
