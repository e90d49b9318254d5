"""`fogmwd process`: a generated memory log and rig depth log back to the station listing — the
stations against `fogmwd survey`'s for the same well, the clock alignment, the fault matrix, the
LAS 2.0 round trip through lasio, and bad input refused with a clear message."""

import json
import math

import lasio
import pytest

FRAME = 58
POSITION = ("north_m", "east_m", "tvd_m")


def distance(a, b):
    return math.sqrt(sum((a[k] - b[k]) ** 2 for k in POSITION))


@pytest.fixture(scope="module")
def runs(run_fogmwd, tmp_path_factory):
    d = tmp_path_factory.mktemp("process")
    out = {"dir": d}
    for name, flags in [("aligned", []), ("offset", ["--clock-offset-s", 37.3, "--clock-drift-ppm", 20])]:
        run_fogmwd("frames", "--out", d / f"{name}.bin", "--depth-log", d / f"{name}.csv", *flags)
        run_fogmwd("process", "--frames", d / f"{name}.bin", "--depth", d / f"{name}.csv",
                   "--json", d / f"{name}.json", "--las", d / f"{name}.las", "--csv", d / f"{name}.stations.csv")
        out[name] = json.loads((d / f"{name}.json").read_text())
    run_fogmwd("survey", "--method", "m4", "--seed", 1, "--json", d / "survey.json")
    out["survey"] = json.loads((d / "survey.json").read_text())
    return out


def test_without_a_clock_offset_the_stations_are_the_surveys_to_the_frame_quantisation(runs):
    survey = [s["station"] for s in runs["survey"]["stations"]]
    processed = [s["station"] for s in runs["aligned"]["stations"]]
    assert len(processed) == len(survey) == 15
    worst = max(distance(a, b) for a, b in zip(survey, processed))
    # Measured 3.5 mm (frames' FOG and accelerometer counts, the depth log's millimetres).
    assert worst < 0.005, worst
    for a, b in zip(survey, processed):
        assert a["md_m"] == pytest.approx(b["md_m"], abs=1e-3)
        assert a["inclination_deg"] == pytest.approx(b["inclination_deg"], abs=1e-3)
        assert set(b) >= {"md_m", "inclination_deg", "azimuth_deg", "tvd_m", "north_m", "east_m",
                          "dls_deg_per_30m", "covariance_nev_m2", "covariance_hla_m2"}
    assert "error" not in runs["aligned"]["stations"][1]


def test_the_clock_is_recovered_and_the_offset_run_matches_the_aligned_one(runs):
    c = runs["offset"]["clock"]
    assert abs(c["offset_s"] - 37.3) < 0.020, c
    assert abs(c["drift_ppm"] - 20.0) < 2.0, c
    assert 0 < c["offset_sigma_s"] < 0.02 and 0 < c["drift_sigma_ppm"] < 2.0, c
    # The reported σ covers the error (a 4σ bound).
    assert abs(c["offset_s"] - 37.3) < 4 * c["offset_sigma_s"], c
    a0 = runs["aligned"]["clock"]
    assert abs(a0["offset_s"]) < 0.020 and abs(a0["drift_ppm"]) < 2.0, a0
    pairs = zip(runs["aligned"]["stations"], runs["offset"]["stations"])
    worst = max(distance(a["station"], b["station"]) for a, b in pairs)
    assert worst < 0.05, worst


def test_the_las_file_reads_back_through_lasio(runs):
    las = lasio.read(str(runs["dir"] / "offset.las"))
    assert las.version["VERS"].value == 2.0
    stations = [s["station"] for s in runs["offset"]["stations"]]
    assert list(las.curves.keys()) == ["DEPT", "INCL", "AZIM", "TVD", "NORTH", "EAST", "DLS",
                                       "SIGN", "SIGE", "SIGV"]
    assert len(las["DEPT"]) == len(stations)
    for k, s in enumerate(stations):
        assert las["DEPT"][k] == pytest.approx(s["md_m"], abs=1e-4)
        assert las["INCL"][k] == pytest.approx(s["inclination_deg"], abs=1e-6)
        assert las["AZIM"][k] == pytest.approx(s["azimuth_deg"], abs=1e-6)
        assert las["NORTH"][k] == pytest.approx(s["north_m"], abs=1e-4)
        assert las["TVD"][k] == pytest.approx(s["tvd_m"], abs=1e-4)
        assert las["SIGN"][k] == pytest.approx(math.sqrt(s["covariance_nev_m2"][0][0]), abs=1e-4)


def test_a_fault_matrix_is_reported_with_counts_and_the_survey_goes_on(run_fogmwd, runs, tmp_path):
    run_fogmwd("frames", "--out", tmp_path / "f.bin", "--depth-log", tmp_path / "d.csv",
               "--clock-offset-s", 37.3, "--clock-drift-ppm", 20, "--depth-spikes", 3,
               "--depth-rollbacks", 2, "--depth-missing-connection", 5, "--depth-start-mid-stand")
    raw = bytearray((tmp_path / "f.bin").read_bytes())
    for k in range(1000, 1005):  # five CRC failures
        raw[k * FRAME + 30] ^= 0x10
    frames = [bytes(raw[i:i + FRAME]) for i in range(0, len(raw), FRAME)]
    # Two duplicates of frame 19999, ten frames lost after frame 29999.
    frames = frames[:20000] + [frames[19999]] * 2 + frames[20000:30000] + frames[30010:]
    (tmp_path / "g.bin").write_bytes(b"".join(frames))
    run_fogmwd("process", "--frames", tmp_path / "g.bin", "--depth", tmp_path / "d.csv",
               "--json", tmp_path / "p.json", "--plot", tmp_path / "plots")
    p = json.loads((tmp_path / "p.json").read_text())
    q = p["qc"]
    assert q["frames"]["crc_failures"] == 5 and q["frames"]["duplicates"] == 2, q["frames"]
    # The lost frames: ten dropped, five behind the CRC failures, bridged in two repaired gaps.
    assert q["frames"]["missing_frames"] == 15 and q["frames"]["repaired"] == 2, q["frames"]
    assert q["frames"]["received"] == q["frames"]["accepted"] + q["frames"]["repaired"] + q["frames"]["rejected"]
    assert len(q["rejected_frame_times_s"]) == 7
    assert q["rejected_frame_times_s"][0] == pytest.approx(10.0, abs=0.02)
    assert q["rejected_frame_times_s"][-1] == pytest.approx(200.0, abs=0.02)
    assert len(q["depth"]["spikes"]) == 3 and len(q["depth"]["rollbacks"]) == 2, q["depth"]
    assert q["depth"]["starts_mid_stand"] and len(q["depth"]["gaps"]) == 1, q["depth"]
    # Stop 5 (nominal 1740 s tool time) is missing from the log: the tool's rest is used, no
    # connection is taken, the survey goes on.
    assert len(q["missing_connections_tool_s"]) == 1
    assert q["missing_connections_tool_s"][0] == pytest.approx(1741.0, abs=0.5)
    mds = [s["station"]["md_m"] for s in p["stations"]]
    assert mds == pytest.approx([0, 10, 20, 30, 40, 60, 70, 80, 90, 100, 110, 120, 130, 140], abs=1e-3)
    assert abs(p["clock"]["offset_s"] - 37.3) < 0.02 and abs(p["clock"]["drift_ppm"] - 20) < 2
    clean = {s["station"]["md_m"]: s["station"] for s in runs["offset"]["stations"]}
    worst = max(distance(s["station"], clean[s["station"]["md_m"]]) for s in p["stations"])
    assert worst < 0.05, worst
    for name in ("plan_view", "section_view", "qc_timeline"):
        assert (tmp_path / "plots" / f"{name}.png").stat().st_size > 10_000


def test_gyrocompassing_at_the_first_stop_ties_in_there(run_fogmwd, runs, tmp_path):
    d = runs["dir"]
    run_fogmwd("process", "--frames", d / "aligned.bin", "--depth", d / "aligned.csv",
               "--gyrocompass-at-first-stop", "--real-time", "--json", tmp_path / "g.json")
    p = json.loads((tmp_path / "g.json").read_text())
    g = p["tie_in"]["gyrocompass"]
    first = [s["station"] for s in runs["survey"]["stations"]][1]
    assert p["stations"][0]["station"]["md_m"] == pytest.approx(10.0, abs=1e-3)
    assert g["inclination_deg"] == pytest.approx(first["inclination_deg"], abs=0.02)
    # The heading error stays within 3σ of what the alignment reports.
    assert abs(g["azimuth_deg"] - 180.0) < 3 * g["heading_sigma_deg"] + 1e-3, g
    assert len(p["stations"]) == 14


def test_a_tally_gives_the_connection_depths(run_fogmwd, runs, tmp_path):
    d = runs["dir"]
    lengths = [10.0] * 14
    lengths[2] = 10.05  # the third stand measured 5 cm longer
    tally = tmp_path / "tally.csv"
    tally.write_text("stand,length_m\n" + "".join(f"{k + 1},{x}\n" for k, x in enumerate(lengths)))
    run_fogmwd("process", "--frames", d / "aligned.bin", "--depth", d / "aligned.csv",
               "--tally", tally, "--real-time", "--json", tmp_path / "t.json")
    mds = [s["station"]["md_m"] for s in json.loads((tmp_path / "t.json").read_text())["stations"]]
    expect = [0.0] + [sum(lengths[:k + 1]) for k in range(14)]
    assert mds == pytest.approx(expect, abs=1e-9)
    tally.write_text("stand,length_m\n1,10\n3,10\n")
    proc = run_fogmwd("process", "--frames", d / "aligned.bin", "--depth", d / "aligned.csv",
                      "--tally", tally, check=False)
    assert proc.returncode == 2 and "line 3, field stand" in proc.stderr, proc.stderr


def test_a_repeat_run_passes_the_in_run_out_run_tolerances_and_a_misaligned_one_fails(
        run_fogmwd, runs, tmp_path):
    # A second run over the same stations (seed 2, its own rig clock): a repeat run.
    run_fogmwd("frames", "--out", tmp_path / "r.bin", "--depth-log", tmp_path / "r.csv",
               "--seed", 2, "--clock-offset-s", -12)
    first = runs["dir"] / "offset.json"
    run_fogmwd("process", "--frames", tmp_path / "r.bin", "--depth", tmp_path / "r.csv",
               "--compare-with", first, "--json", tmp_path / "r.json")
    c = json.loads((tmp_path / "r.json").read_text())["in_out_run"]
    assert c["pass"] and c["failed"] == 0 and len(c["stations"]) == 15, c
    assert max(abs(s["azimuth_difference_deg"]) for s in c["stations"]) < 0.5
    # A tie-in azimuth 1.5° off turns every station, the tie-in too, past the 1° tolerance.
    run_fogmwd("process", "--frames", tmp_path / "r.bin", "--depth", tmp_path / "r.csv",
               "--compare-with", first, "--start-azimuth-deg", 181.5, "--json", tmp_path / "m.json")
    c = json.loads((tmp_path / "m.json").read_text())["in_out_run"]
    assert not c["pass"] and c["failed"] == 15, c
    assert all(1.0 < s["azimuth_difference_deg"] < 2.0 for s in c["stations"])


@pytest.mark.parametrize("case", ["missing", "malformed", "non_monotonic", "one_stop"])
def test_bad_input_is_refused_with_a_clear_message(run_fogmwd, runs, tmp_path, case):
    d = runs["dir"]
    text = (d / "aligned.csv").read_text().splitlines()
    depth = tmp_path / "d.csv"
    frames = d / "aligned.bin"
    if case == "missing":
        depth = tmp_path / "nothing.csv"
        expect = "cannot read"
    elif case == "malformed":
        text[10] = "12.000,abc,1.0,0"
        depth.write_text("\n".join(text) + "\n")
        expect = "line 11, field bit_depth_m"
    elif case == "non_monotonic":
        text[20] = text[18]
        depth.write_text("\n".join(text) + "\n")
        expect = "line 21, field rig_time_s"
    else:
        # The first 400 s only: one stop, too few to fit offset and drift.
        depth.write_text("\n".join(text[:402]) + "\n")
        expect = "at least 2 stops"
    proc = run_fogmwd("process", "--frames", frames, "--depth", depth, check=False)
    assert proc.returncode == 2, proc.stderr
    assert expect in proc.stderr, proc.stderr
    assert "panicked" not in proc.stderr


@pytest.fixture(scope="module")
def out_run(run_fogmwd, runs):
    """The standard well tripped out (10 m/min, its own rig clock), tied in to the offset run's
    definitive station at its first break-out and compared with it; also written as WITSML."""
    d = runs["dir"]
    run_fogmwd("frames", "--out", d / "out.bin", "--depth-log", d / "out.csv", "--trip", "out",
               "--clock-offset-s", -20, "--clock-drift-ppm", 15, "--seed", 3)
    inn = d / "offset.json"
    run_fogmwd("process", "--frames", d / "out.bin", "--depth", d / "out.csv", "--tie-in-from", inn,
               "--compare-with", inn, "--json", d / "out.json", "--witsml", d / "out.xml")
    return json.loads((d / "out.json").read_text())


def test_the_out_run_passes_the_in_run_out_run_qc_at_the_in_runs_stations(out_run, runs):
    assert out_run["trip"] == "out"
    mds = [s["station"]["md_m"] for s in out_run["stations"]]
    assert mds == pytest.approx([10.0 * k for k in range(14)], abs=1e-3)  # 0 … 130 m
    assert out_run["tie_in"]["station"]["md_m"] == pytest.approx(130.0)
    c = out_run["clock"]
    assert abs(c["offset_s"] + 20.0) < 0.02 and abs(c["drift_ppm"] - 15.0) < 2.0, c
    q = out_run["in_out_run"]
    assert q["pass"] and q["failed"] == 0 and len(q["stations"]) == 14, q
    for s in q["stations"]:
        assert abs(s["inclination_difference_deg"]) < 0.23 and abs(s["azimuth_difference_deg"]) < 1.0
        assert s["separation_sigma"] < 3.0, s
    # The last break-out is the in-run's tie-in: the out-run closes on it.
    top = out_run["stations"][0]["station"]
    assert math.hypot(top["north_m"], top["east_m"]) < 3 * math.sqrt(top["covariance_nev_m2"][0][0]
                                                                   + top["covariance_nev_m2"][1][1])


def test_an_out_run_tied_in_to_a_wrong_azimuth_fails_the_qc(run_fogmwd, runs, out_run, tmp_path):
    d = runs["dir"]
    inn = json.loads((d / "offset.json").read_text())
    for s in inn["stations"]:
        s["station"]["azimuth_deg"] += 1.5
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps(inn))
    run_fogmwd("process", "--frames", d / "out.bin", "--depth", d / "out.csv", "--tie-in-from", wrong,
               "--compare-with", d / "offset.json", "--json", tmp_path / "w.json")
    q = json.loads((tmp_path / "w.json").read_text())["in_out_run"]
    assert not q["pass"] and q["failed"] == 14, q
    assert all(1.0 < s["azimuth_difference_deg"] < 2.0 for s in q["stations"])


def test_the_witsml_trajectory_reads_back_as_the_json_listing(runs, out_run):
    import xml.etree.ElementTree as ET
    ns = {"w": "http://www.witsml.org/schemas/1series"}
    root = ET.parse(runs["dir"] / "out.xml").getroot()
    assert root.tag == "{http://www.witsml.org/schemas/1series}trajectorys"
    assert root.get("version") == "1.4.1.1"
    traj = root.find("w:trajectory", ns)
    assert traj.get("uidWell") and traj.get("uidWellbore") and traj.get("uid")
    stations = traj.findall("w:trajectoryStation", ns)
    listed = [s["station"] for s in out_run["stations"]]
    assert len(stations) == len(listed)
    keys = {"md": ("md_m", "m"), "tvd": ("tvd_m", "m"), "incl": ("inclination_deg", "dega"),
            "azi": ("azimuth_deg", "dega"), "dispNs": ("north_m", "m"), "dispEw": ("east_m", "m"),
            "dls": ("dls_deg_per_30m", "dega/30m")}
    for el, s in zip(stations, listed):
        for tag, (key, uom) in keys.items():
            e = el.find(f"w:{tag}", ns)
            assert e.get("uom") == uom, tag
            assert float(e.text) == s[key], (tag, e.text, s[key])
        cov = el.find("w:matrixCov", ns)
        c = s["covariance_nev_m2"]
        for tag, value in [("varianceNN", c[0][0]), ("varianceNE", c[0][1]), ("varianceNVert", c[0][2]),
                           ("varianceEE", c[1][1]), ("varianceEVert", c[1][2]),
                           ("varianceVertVert", c[2][2])]:
            e = cov.find(f"w:{tag}", ns)
            assert e.get("uom") == "m2" and float(e.text) == value, tag
    assert stations[0].find("w:typeTrajStation", ns).text == "tie in point"
    assert float(traj.find("w:mdMx", ns).text) == listed[-1]["md_m"]
