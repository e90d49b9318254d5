"""The campaign runner (campaign/): Dask scheduling, Parquet results, resume, fault tolerance,
and bit-for-bit agreement with `fogmwd simulate --runs`.

The 200-run campaign is run once per module (two LocalCluster workers) and shared by the tests
that read it. It is campaign/grids/ci_m3.toml, the standard well's first five stands (1810 s): the
same code paths as the whole well (standard_m3.toml, which agrees bit for bit too) at 35 % of the
work, since the campaign and its `simulate --runs` reference were a third of the CI run.
"""

import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

from conftest import REPO

sys.path.insert(0, str(REPO))
from campaign import grid as grid_mod  # noqa: E402
from campaign.runner import close_client, open_client, pending, run_campaign  # noqa: E402
from campaign.store import Store  # noqa: E402
from campaign.summary import percentile, summarize  # noqa: E402
from campaign.worker import MAXIMA, run_one  # noqa: E402

FMU = REPO / "target" / "fmu" / "FogMwd.fmu"
CI_GRID = REPO / "campaign" / "grids" / "ci_m3.toml"
CI_DURATION_S = 1810


def campaign(*args, timeout=3600):
    return subprocess.run([sys.executable, "-m", "campaign", *map(str, args)], cwd=REPO,
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def model_description(fmu_path):
    from fmpy import read_model_description

    return read_model_description(fmu_path)


@pytest.fixture(scope="module")
def campaign_200(tmp_path_factory, fmu_path):
    """The 200-run M3 campaign (ci_m3.toml) on a 2-worker LocalCluster, through the command
    line."""
    out = tmp_path_factory.mktemp("campaign") / "ci_m3"
    started = time.monotonic()
    proc = campaign("run", CI_GRID, "--out", out, "--workers", 2, "--fmu", fmu_path)
    wall = time.monotonic() - started
    assert proc.returncode == 0, proc.stderr
    print(f"\n200-run campaign on 2 workers: {wall:.1f} s wall")
    return out, Store(out).read()


@pytest.fixture(scope="module")
def simulate_200(run_fogmwd):
    out = run_fogmwd("simulate", "--runs", 200, "--seed", 1, "--method", "m3",
                     "--duration-s", CI_DURATION_S, "--json").stdout
    return json.loads(out)["methods"]["M3"]


def test_200_runs_on_two_workers_equal_simulate_runs_bit_for_bit(campaign_200, simulate_200):
    out, table = campaign_200
    rows = table.to_pylist()
    assert len(rows) == 200
    assert [r["status"] for r in rows] == ["ok"] * 200, [r["error"] for r in rows][:3]
    assert sorted(r["seed"] for r in rows) == list(range(1, 201))
    assert all(r["samples"] == CI_DURATION_S * 100 for r in rows)  # 100 Hz
    # Both workers took runs.
    assert len({r["worker"] for r in rows}) == 2
    by_seed = {r["seed"]: r for r in rows}
    assert [p["seed"] for p in simulate_200["per_run"]] == list(range(1, 201))
    for p in simulate_200["per_run"]:
        r = by_seed[p["seed"]]
        for key in MAXIMA:
            assert r[f"max_{key}"] == p["maxima"][key], (p["seed"], key)
            assert r[f"max_after_{key}"] == p["maxima"]["after_first_connection"][key], (
                p["seed"], key)
        assert [r["final_east_m"], r["final_north_m"], r["final_vertical_m"]] == \
            p["final_error_m"], p["seed"]
    stats = summarize(table, ("method_name",))[("M3",)]
    assert stats["runs"] == 200 and stats["errors"] == 0
    for key in MAXIMA:
        assert stats[f"max_{key}"]["median"] == simulate_200[key], key
        assert stats[f"max_{key}"]["p95"] == simulate_200["p95"][key], key
        assert stats[f"max_after_{key}"]["median"] == \
            simulate_200["after_first_connection"][key], key
        assert stats[f"max_after_{key}"]["p95"] == \
            simulate_200["p95"]["after_first_connection"][key], key


def test_stations_are_sampled_at_each_pipe_connection(campaign_200):
    _, table = campaign_200
    row = table.to_pylist()[0]
    # 5 connections in the grid's 1810 s of the standard well, 10 m apart, read at the first
    # 10 s communication point after each (the string is at rest from 301 s to 359 s in the first
    # stop, the fifth connection is at 1741 s).
    assert row["station_md_m"] == pytest.approx([10.0 * k for k in range(1, 6)], abs=1e-9)
    assert row["station_time_s"][0] == pytest.approx(310.0)
    assert row["station_time_s"][-1] == pytest.approx(1750.0)
    assert len(row["station_horizontal_m"]) == 5
    assert all(abs(x) < row["max_horizontal_m"] + 1e-12 for x in row["station_horizontal_m"])


def test_a_rerun_skips_every_stored_run(campaign_200, fmu_path):
    out, _ = campaign_200
    parts = sorted(os.listdir(out))
    proc = campaign("run", CI_GRID, "--out", out, "--fmu", fmu_path)
    assert proc.returncode == 0, proc.stderr
    assert "200 runs in the grid, 200 already stored, 0 to run" in proc.stderr
    assert sorted(os.listdir(out)) == parts


def test_summary_prints_percentiles_and_plots_errors_versus_depth(campaign_200, simulate_200, tmp_path):
    out, _ = campaign_200
    proc = campaign("summary", out, "--plots", tmp_path / "plots")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    m3 = [line for line in lines if line.split()[:3] == ["M3", "paper", "first_five_stands"]]
    assert len(m3) == 1, proc.stdout
    assert " 200 " in m3[0]
    median = simulate_200["after_first_connection"]["horizontal_m"]
    assert f"{median:.4g}" in m3[0]
    for q in ("horizontal_m", "vertical_m", "inclination_deg", "toolface_deg", "azimuth_deg"):
        png = tmp_path / "plots" / f"error_md_{q}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert png.stat().st_size > 10_000
    js = json.loads(campaign("summary", out, "--by", "method_name", "--json").stdout)
    assert js[0]["method_name"] == "M3"
    assert js[0]["max_horizontal_m"]["max"] == max(
        p["maxima"]["horizontal_m"] for p in simulate_200["per_run"])


def test_killing_a_worker_mid_campaign_loses_no_run(campaign_200, fmu_path, model_description,
                                                     tmp_path):
    _, reference = campaign_200
    grid = grid_mod.load(CI_GRID, model_description)
    grid["seeds"] = list(range(1, 17))
    runs = grid_mod.expand(grid)
    store = Store(tmp_path / "killed")
    client = open_client(workers=2)
    killed = {}
    try:
        pids = client.run(os.getpid)

        def kill_one(row, done):
            if done == 2 and not killed:
                busy = {a: ks for a, ks in client.processing().items() if ks}
                assert busy, "no worker was running a task"
                addr = max(busy, key=lambda a: len(busy[a]))
                killed.update(pid=pids[addr], keys=[k.removeprefix("fogmwd-run-")
                                                    for k in busy[addr]])
                os.kill(pids[addr], signal.SIGKILL)

        written = run_campaign(runs, store, fmu_path, client, batch=4, progress=False,
                               on_result=kill_one)
        client.wait_for_workers(2, timeout=60)
        after = client.run(os.getpid)
    finally:
        close_client(client)
    assert killed, "the worker was not killed"
    with pytest.raises(ProcessLookupError):
        os.kill(killed["pid"], 0)
    assert killed["pid"] not in after.values()  # the nanny started a new worker process
    assert written == 16
    raw = store.read_raw().to_pylist()
    keys = [r["run_key"] for r in raw]
    assert sorted(keys) == sorted(r["run_key"] for r in runs)  # every run, each exactly once
    assert all(r["status"] == "ok" for r in raw), [r["error"] for r in raw]
    # The runs the killed worker held were completed by another worker process.
    worker_of = {r["run_key"]: r["worker"] for r in raw}
    assert killed["keys"]
    assert all(not worker_of[k].endswith(f":{killed['pid']}") for k in killed["keys"])
    # The same runs as in the 200-run campaign (same grid cell, same key): identical rows.
    ref = {r["run_key"]: r for r in reference.to_pylist()}
    for r in raw:
        for key in MAXIMA:
            assert r[f"max_{key}"] == ref[r["run_key"]][f"max_{key}"]
        assert r["station_horizontal_m"] == ref[r["run_key"]]["station_horizontal_m"]


def write_grid(path, text):
    path.write_text(text)
    return path


SHORT = """
seeds = [1]
methods = ["M3"]
step = 10.0
[grades.paper]
[grades.missing_file]
"sensor.noise" = 3
"sensor.noiseFile" = "no_such_noise.txt"
[profiles.short]
"plan.duration" = 60.0
"""


def test_a_run_the_fmu_refuses_is_stored_with_its_error_and_resumed(tmp_path, fmu_path):
    grid = write_grid(tmp_path / "grid.toml", SHORT)
    out = tmp_path / "out"
    proc = campaign("run", grid, "--out", out, "--workers", 1, "--fmu", fmu_path)
    assert proc.returncode == 0, proc.stderr
    rows = {r["grade"]: r for r in Store(out).read().to_pylist()}
    assert rows["paper"]["status"] == "ok" and rows["paper"]["samples"] == 6000
    bad = rows["missing_file"]
    assert bad["status"] == "error"
    # The FMU's logged message names the file; fmpy's exception the call that failed.
    assert "no_such_noise.txt" in bad["error"] and "fmi2ExitInitializationMode" in bad["error"]
    proc = campaign("run", grid, "--out", out, "--fmu", fmu_path)
    assert "2 already stored, 0 to run" in proc.stderr
    proc = campaign("run", grid, "--out", out, "--workers", 1, "--retry-errors", "--fmu", fmu_path)
    assert proc.returncode == 0 and "1 already stored, 1 to run" in proc.stderr
    store = Store(out)
    assert store.read_raw().num_rows == 3 and store.read().num_rows == 2
    summary = campaign("summary", out)
    assert "error: M3 seed 1 missing_file/short" in summary.stdout


def test_a_value_outside_the_fmus_range_is_refused_by_the_fmu_and_stored(fmu_path):
    # The grid checks ranges before any run; a run spec that bypasses it (e.g. built by a
    # script) still gives an error row carrying the FMU's own message, not an exception.
    spec = {"run_key": "x", "grade": "g", "profile": "p", "method": 3, "method_name": "M3",
            "seed": 1, "step": 10.0,
            "parameters": {"sensor.gyro.arw[1]": -1.0, "plan.duration": 30.0},
            "parameters_json": "{}"}
    row = run_one(spec, fmu_path)
    assert row["status"] == "error"
    assert "invalid sensor.gyro.arw[1]: -1" in row["error"] and "accepted" in row["error"]
    spec["parameters"]["sensor.gyro.arw[1]"] = 0.03
    assert run_one(spec, fmu_path)["status"] == "ok"


M3_M4 = """
seeds = [1, 2]
methods = ["M3", "M4"]
step = 10.0
[profiles.two_stands]
"plan.duration" = 700.0
"""


def test_every_method_of_the_fmu_runs_in_a_campaign_m4_included(tmp_path, fmu_path,
                                                               model_description, run_fogmwd):
    # The methods are the FMU's `method` enumeration items (from the core's method table).
    from campaign.worker import methods

    assert list(methods(model_description)) == ["INS", "M1", "M2", "M3", "M4"]
    grid = write_grid(tmp_path / "grid.toml", M3_M4)
    out = tmp_path / "out"
    proc = campaign("run", grid, "--out", out, "--workers", 1, "--fmu", fmu_path)
    assert proc.returncode == 0, proc.stderr
    rows = Store(out).read().to_pylist()
    assert sorted((r["method_name"], r["method"], r["seed"]) for r in rows) == [
        ("M3", 3, 1), ("M3", 3, 2), ("M4", 4, 1), ("M4", 4, 2)]
    assert all(r["status"] == "ok" and r["samples"] == 70000 for r in rows), rows
    # Two pipe connections in 700 s (five minutes of drilling, one of stop per stand).
    assert all(len(r["station_md_m"]) == 2 for r in rows)
    # The campaign's M4 is `fogmwd simulate`'s M4, bit for bit (as M3's in the 200-run test).
    for name in ("M3", "M4"):
        ref = json.loads(run_fogmwd("simulate", "--runs", 2, "--seed", 1, "--method", name,
                                    "--duration-s", 700, "--json").stdout)["methods"][name]
        by_seed = {r["seed"]: r for r in rows if r["method_name"] == name}
        for p in ref["per_run"]:
            for key in MAXIMA:
                assert by_seed[p["seed"]][f"max_{key}"] == p["maxima"][key], (name, key)
    # Sane: M3 navigates free-inertially until the first station (300 s: metres, the paper's
    # pattern) and the station fix pulls it back; M4's ZUPT in the stops and axial speed keep it
    # to centimetres throughout (docs/results.md), below M3 for every seed.
    by = {(r["method_name"], r["seed"]): r for r in rows}
    for seed in (1, 2):
        m3, m4 = by[("M3", seed)], by[("M4", seed)]
        assert m3["max_after_horizontal_m"] < m3["max_horizontal_m"], seed
        assert m4["max_horizontal_m"] < 0.1 and m4["max_vertical_m"] < 0.1, seed
        assert m4["max_horizontal_m"] < m3["max_horizontal_m"], seed


@pytest.mark.parametrize("text, message", [
    ("sedes = [1]\n", "unknown grid key(s) 'sedes' (accepted: grades, methods, parameters,"),
    ("seeds = [1]\n[profiles.deep]\n\"plan.standLength\" = 500.0\n",
     "[profiles.deep]: `plan.standLength` = 500.0 is out of range (accepted: 1 to 50)"),
    ("seeds = [1]\n[grades.g]\nsensor.gyro.noiseScale = -2.0\n",
     "`sensor.gyro.noiseScale` = -2.0 is out of range (accepted: 0 to 1000)"),
    ("seeds = [1]\n[grades.g]\n\"sensor.gyro.arw[4]\" = 0.1\n",
     "unknown FMU parameter `sensor.gyro.arw[4]`"),
    ("seeds = [1]\n[profiles.p]\n\"sensor.gyro.noiseScale\" = 2.0\n",
     "`sensor.gyro.noiseScale` does not belong here (accepted: initial.* or plan.*"),
    ("seeds = [1]\n[parameters]\n\"sensor.seed\" = 4\n", "`sensor.seed` is set by the grid's `seeds`"),
    ("seeds = [1]\nmethods = [\"M5\"]\n",
     "`methods`: 'M5' is not a method of the FMU (accepted: INS, M1, M2, M3, M4, their codes 0 to 4"),
    ("seeds = [1]\nmethods = [5]\n", "`methods`: 5 is not a method of the FMU"),
    ("seeds = { first = 1 }\n", "`seeds`: a table needs exactly `first` and `count`"),
])
def test_bad_grids_are_refused_by_name_without_a_traceback(tmp_path, fmu_path, text, message):
    grid = write_grid(tmp_path / "grid.toml", text)
    proc = campaign("run", grid, "--out", tmp_path / "out", "--fmu", fmu_path)
    assert proc.returncode == 2
    assert message in proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_missing_fmu_or_results_folder_is_refused_without_a_traceback(tmp_path):
    grid = write_grid(tmp_path / "grid.toml", "seeds = [1]\n")
    proc = campaign("run", grid, "--out", tmp_path / "out", "--fmu", tmp_path / "nope.fmu")
    assert proc.returncode == 2 and "FMU not found" in proc.stderr
    assert "Traceback" not in proc.stderr
    proc = campaign("summary", tmp_path / "nothing")
    assert proc.returncode == 2 and "results folder not found" in proc.stderr


def test_an_existing_cluster_by_scheduler_address_runs_a_grade_by_profile_grid(tmp_path, fmu_path):
    # `dask scheduler` and `dask worker` started outside the repository and without it on the
    # Python path: the client uploads campaign/worker.py to them.
    bindir = pathlib.Path(sys.executable).parent
    sched_file = tmp_path / "scheduler.json"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    common = dict(cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    scheduler = subprocess.Popen([bindir / "dask", "scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--no-dashboard",
                                  "--scheduler-file", sched_file], **common)
    worker = None
    try:
        for _ in range(300):
            if sched_file.exists() and sched_file.stat().st_size:
                break
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker = subprocess.Popen([bindir / "dask", "worker", address, "--nworkers", "1",
                                   "--nthreads", "1", "--no-dashboard"], **common)
        grid = write_grid(tmp_path / "grid.toml", """
seeds = [3, 4]
methods = ["M1", "M3"]
step = 20.0
[grades.paper]
[grades.noisy]
"sensor.gyro.noiseScale" = 5.0
[profiles.short]
"plan.duration" = 200.0
[profiles.short_pipes]
"plan.duration" = 200.0
"plan.standLength" = 2.0
""")
        out = tmp_path / "out"
        proc = campaign("run", grid, "--out", out, "--scheduler", address, "--fmu", fmu_path)
        assert proc.returncode == 0, proc.stderr
        assert f"scheduling on {address}" in proc.stderr
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.terminate()
                p.wait(timeout=30)
    table = Store(out).read()
    rows = table.to_pylist()
    assert len(rows) == 16 and all(r["status"] == "ok" for r in rows)
    stats = summarize(table, ("method_name", "grade", "profile"))
    assert len(stats) == 8 and all(s["runs"] == 2 for s in stats.values())
    # 2 m pipes: a minute of drilling per stand, connections at 61 s and 181 s; 10 m: none.
    pipes = {r["profile"]: len(r["station_md_m"]) for r in rows}
    assert pipes == {"short": 0, "short_pipes": 2}
    # The noisier grade is worse in inclination for each method, profile and seed.
    by = {(r["method_name"], r["grade"], r["profile"], r["seed"]): r for r in rows}
    noisier = sum(by[(m, "noisy", p, s)]["max_inclination_deg"]
                  > by[(m, "paper", p, s)]["max_inclination_deg"]
                  for (m, g, p, s) in by if g == "paper")
    assert noisier >= 6, noisier


def test_pending_and_percentile_follow_the_store_and_the_cli_formula(tmp_path, model_description):
    grid = grid_mod.parse({"seeds": [1, 2], "methods": "M3"}, model_description)
    runs = grid_mod.expand(grid)
    store = Store(tmp_path)
    assert pending(runs, store) == runs
    row = run_one({**runs[0], "parameters": {"plan.duration": 1.0}}, str(FMU))
    store.write([row])
    assert pending(runs, store) == runs[1:]
    # Keys are stable: the same grid gives the same keys, a changed parameter another.
    assert [r["run_key"] for r in grid_mod.expand(grid)] == [r["run_key"] for r in runs]
    other = grid_mod.parse({"seeds": [1, 2], "parameters": {"filter.gateScale": 2.0}},
                           model_description)
    assert not {r["run_key"] for r in grid_mod.expand(other)} & {r["run_key"] for r in runs}
    assert percentile([5.0, 1.0, 3.0, 2.0, 4.0], 0.5) == 3.0
    assert percentile([1.0, 2.0], 0.5) == 1.5
