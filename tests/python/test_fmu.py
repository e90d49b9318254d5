"""The FMI 2.0 co-simulation FMU (target/fmu/FogMwd.fmu) driven by fmpy.

The FMU is packed by `fogmwd fmu` (tests/run_all.sh runs it after the release build; the fixture
packs the already-built library with --no-build if the file is missing).
"""

import ctypes
import json
import math
import pathlib
import shutil
import subprocess
import tempfile
import threading

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import calloc, free, read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import (  # noqa: E402
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Error,
    fmi2OK,
)
from fmpy.validation import validate_fmu  # noqa: E402

from conftest import REPO  # noqa: E402


# `simulate --json` keys → FMU running-maximum variables.
MAXIMA = {
    "inclination_deg": "inclination",
    "toolface_deg": "toolface",
    "azimuth_deg": "azimuth",
    "east_m": "east",
    "north_m": "north",
    "vertical_m": "vertical",
    "horizontal_m": "horizontal",
    "velocity_m_s": "velocity",
}


@pytest.fixture(scope="module")
def model(fmu_path):
    """The model description and an unzipped copy of the FMU for the low-level tests."""
    md = read_model_description(fmu_path)
    tmp = tempfile.mkdtemp(prefix="fogmwd_fmu_")
    fmpy.extract(fmu_path, tmp)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    yield md, tmp, vrs
    shutil.rmtree(tmp, ignore_errors=True)


class Logged:
    """Callbacks whose logger records (status, category, message)."""

    def __init__(self):
        self.messages = []

        def log(_env, _name, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self._logger = fmi2CallbackLoggerTYPE(log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    def last(self):
        return self.messages[-1][2] if self.messages else ""


def slave(model, name="fogmwd"):
    md, tmp, _ = model
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=tmp,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    log = Logged()
    fmu.instantiate(callbacks=log.callbacks)
    return fmu, log


def raw(fmu, name, *args):
    """Calls an FMI function and returns its status instead of raising."""
    return fmu._functions[name](*args)


def initialize(fmu, vrs, reals=None, integers=None):
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (reals or {}).items():
        fmu.setReal([vrs[name]], [value])
    for name, value in (integers or {}).items():
        fmu.setInteger([vrs[name]], [value])
    fmu.exitInitializationMode()


@pytest.fixture(scope="module")
def native_m3(run_fogmwd):
    out = run_fogmwd("simulate", "--method", "m3", "--json", "--runs", "1", "--seed", "1").stdout
    return json.loads(out)["methods"]["M3"]


def test_validate_fmu_reports_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


FMI2_FUNCTIONS = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance
SetupExperiment EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger
GetBoolean GetString SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate
SerializedFMUstateSize SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative
SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus
GetIntegerStatus GetBooleanStatus GetStringStatus""".split()


def test_the_library_exports_the_34_fmi2_functions_and_nothing_else(model):
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm (binutils) not installed")
    _, tmp, _ = model
    so = pathlib.Path(tmp) / "binaries" / "linux64" / "FogMwd.so"
    out = subprocess.run([nm, "-D", "--defined-only", so], capture_output=True, text=True, check=True)
    exported = sorted(line.split()[-1] for line in out.stdout.splitlines() if line.strip())
    assert exported == sorted("fmi2" + f for f in FMI2_FUNCTIONS)
    assert len(exported) == 34


def test_model_description_is_the_checked_in_one(fmu_path):
    md = read_model_description(fmu_path)
    assert md.coSimulation.modelIdentifier == "FogMwd"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert md.defaultExperiment.stopTime == "5100.0"
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type == "Real":
            assert v.unit, v.name


@pytest.mark.parametrize("step", [0.01, 1.0, 7.0])
def test_builtin_m3_running_maxima_equal_the_cli(fmu_path, native_m3, step):
    # 7 s is not a multiple of the 0.01 s sample period in binary floating point: the FMU takes
    # every whole sample ending at or before t + h and carries the remainder, so the run is the
    # same sample sequence and the maxima at 5100 s (a whole number of samples) are the native ones.
    names = [f"maxError.{v}" for v in MAXIMA.values()]
    names += [f"maxErrorAfterFirstConnection.{v}" for v in MAXIMA.values()]
    result = fmpy.simulate_fmu(
        fmu_path,
        step_size=step,
        output_interval=step,
        output=names + ["samples"],
        start_values={"method": 3, "sensor.seed": 1},
        validate=False,
    )
    last = result[-1]
    assert last["time"] == pytest.approx(5100.0)
    assert last["samples"] == 510_000
    # Bit for bit, not to a tolerance: the FMU and `simulate` run the same core code on the same
    # sample sequence (same epochs, sensor model, tuning and engine), and the JSON prints the
    # shortest decimal that reads back to the same f64.
    for key, var in MAXIMA.items():
        assert last[f"maxError.{var}"] == native_m3[key], key
        assert last[f"maxErrorAfterFirstConnection.{var}"] == (
            native_m3["after_first_connection"][key]
        ), key


def test_non_multiple_step_outputs_are_those_of_the_last_whole_sample(model):
    fmu, _ = slave(model)
    _, _, vrs = model
    try:
        initialize(fmu, vrs)
        fmu.doStep(0.0, 0.015)  # one whole sample (0.01 s); 0.005 s carried over
        assert fmu.getInteger([vrs["samples"]]) == [1]
        fmu.doStep(0.015, 0.015)  # reaches 0.03 s: samples 2 and 3
        assert fmu.getInteger([vrs["samples"]]) == [3]
    finally:
        fmu.terminate()
        fmu.freeInstance()


SOLUTION = ["latitude", "longitude", "height", "inclination", "azimuth", "toolface",
            "velocity[1]", "velocity[2]", "velocity[3]", "sigma.position[1]"]


def test_external_inputs_from_the_trajectory_csv_reproduce_the_builtin_run(fmu_path, run_fogmwd, tmp_path):
    # The built-in run equals `fogmwd simulate` (test above); the same well fed sample by sample
    # from `fogmwd trajectory` through fmpy's input must give the same solution. The row at t_k is
    # the sample over (t_{k-1}, t_k]: inputs are held over a step, so it is presented at t_{k-1}.
    duration = 400.0  # one pipe connection (301 s), drilling and stopped
    csv = tmp_path / "trajectory.csv"
    run_fogmwd("trajectory", "--duration-s", duration, "--out", csv)
    rows = np.genfromtxt(csv, delimiter=",", names=True)
    first, rows = rows[0], rows[1:]
    n = len(rows)
    tally = np.maximum.accumulate(np.where(rows["connection"] > 0, rows["md_m"], 0.0))
    signals = np.zeros(n, dtype=[("time", "f8")]
                       + [(f"imu.angularRate[{k}]", "f8") for k in (1, 2, 3)]
                       + [(f"imu.specificForce[{k}]", "f8") for k in (1, 2, 3)]
                       + [("tally.md", "f8"), ("drilling.active", "bool")])
    signals["time"] = np.arange(n) * 0.01
    for k, axis in zip((1, 2, 3), "xyz"):
        signals[f"imu.angularRate[{k}]"] = rows[f"gyro_{axis}_rad_s"]
        signals[f"imu.specificForce[{k}]"] = rows[f"accel_{axis}_m_s2"]
    signals["tally.md"] = tally
    signals["drilling.active"] = rows["moving"] > 0
    external = fmpy.simulate_fmu(
        fmu_path, stop_time=duration, step_size=0.01, output_interval=0.01, output=SOLUTION,
        input=signals, validate=False,
        start_values={"source": 0, "initial.velocity[1]": first["vel_east_m_s"],
                      "initial.velocity[2]": first["vel_north_m_s"],
                      "initial.velocity[3]": first["vel_up_m_s"]},
    )
    builtin = fmpy.simulate_fmu(
        fmu_path, stop_time=duration, step_size=1.0, output_interval=1.0, output=SOLUTION,
        validate=False, start_values={"plan.duration": duration},
    )
    ext = external[::100]
    assert len(ext) == len(builtin)
    assert np.allclose(ext["time"], builtin["time"])
    # The CSV's numbers round-trip exactly and fmpy's interpolation at the grid points returns
    # the rows, so the two runs are the same computation: bit-identical.
    for name in SOLUTION:
        assert np.array_equal(ext[name], builtin[name]), name


def test_builtin_trajectory_starts_at_any_start_time(fmu_path):
    result = fmpy.simulate_fmu(
        fmu_path, start_time=100.0, stop_time=110.0, step_size=0.5, validate=False,
        output=["samples", "events.samplesRejected", "truth.md"],
        start_values={"plan.duration": 20.0},
    )
    assert result[-1]["samples"] == 1000
    assert result[-1]["events.samplesRejected"] == 0
    assert result[-1]["truth.md"] == pytest.approx(10.0 * 2.0 / 60.0, rel=1e-3)


def test_recorded_noise_from_resources_and_from_a_users_file(fmu_path, run_fogmwd, tmp_path):
    common = dict(stop_time=60.0, step_size=1.0, validate=False, output=["reading.angularRate[1]", "latitude"])
    # The default: the FMU's own resources/noise_default.txt (made by `fogmwd fmu`).
    own = fmpy.simulate_fmu(fmu_path, start_values={"sensor.noise": 3, "plan.duration": 60.0},
                            **common)
    assert np.all(np.isfinite(own["latitude"]))
    # A user's recording, named by an absolute path: the repository's vehicle log, converted.
    log = REPO / "data" / "recorded-imu" / "lasergyro.imu"
    rec = tmp_path / "lasergyro.csv"
    run_fogmwd("convert-psins", "--input", log, "--out", rec)
    start = {"sensor.noise": 3, "sensor.noiseFile": str(rec.resolve()), "plan.duration": 60.0}
    theirs = fmpy.simulate_fmu(fmu_path, start_values=start, **common)
    again = fmpy.simulate_fmu(fmu_path, start_values=start, **common)
    assert np.all(np.isfinite(theirs["latitude"]))
    assert not np.array_equal(own["reading.angularRate[1]"], theirs["reading.angularRate[1]"])
    assert np.array_equal(theirs["latitude"], again["latitude"])


def test_builtin_m3_with_recorded_noise_equals_the_cli(fmu_path, model, run_fogmwd):
    # The FMU's default noise file, replayed by the FMU and by `simulate --noise recorded:`.
    _, tmp, _ = model
    noise = pathlib.Path(tmp) / "resources" / "noise_default.txt"
    out = run_fogmwd("simulate", "--method", "m3", "--json", "--noise", f"recorded:{noise}").stdout
    native = json.loads(out)["methods"]["M3"]
    names = [f"maxError.{v}" for v in MAXIMA.values()]
    last = fmpy.simulate_fmu(fmu_path, step_size=7.0, output_interval=7.0, output=names,
                             start_values={"sensor.noise": 3}, validate=False)[-1]
    for key, var in MAXIMA.items():
        assert last[f"maxError.{var}"] == native[key], key


def test_a_missing_noise_file_is_refused_by_name(model):
    fmu, log = slave(model)
    _, _, vrs = model
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setInteger([vrs["sensor.noise"]], [3])
        fmu.setString([vrs["sensor.noiseFile"]], ["/nonexistent/noise.txt"])
        expect_error(fmu, log, fmu.exitInitializationMode, "sensor.noiseFile", "/nonexistent/noise.txt")
        # Still in initialization mode: fix the parameter and go on.
        fmu.setString([vrs["sensor.noiseFile"]], ["noise_default.txt"])
        fmu.exitInitializationMode()
        fmu.doStep(0.0, 0.5)
    finally:
        fmu.terminate()
        fmu.freeInstance()


# ---------------------------------------------------------------- bad use


def expect_error(fmu, log, call, *words):
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status in (2, 3), e.value.status
    for w in words:
        assert w in log.last(), (w, log.last())


def test_bad_use_returns_error_with_a_logged_message_and_never_crashes(model):
    fmu, log = slave(model)
    _, _, vrs = model
    nan, inf = float("nan"), float("inf")
    try:
        # doStep before initialization: the state table refuses it.
        expect_error(fmu, log, lambda: fmu.doStep(0.0, 0.01), "fmi2DoStep: illegal call sequence")
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        # Out-of-range parameters name the variable and the accepted range.
        expect_error(fmu, log, lambda: fmu.setReal([vrs["sampleRate"]], [1e9]), "sampleRate", "1 to 10000")
        expect_error(fmu, log, lambda: fmu.setReal([vrs["initial.latitude"]], [nan]), "initial.latitude")
        expect_error(fmu, log, lambda: fmu.setInteger([vrs["method"]], [7]), "method", "0 to 4")
        # Unknown value references, and a reference of another type.
        expect_error(fmu, log, lambda: fmu.getReal([99999]), "unknown value reference 99999")
        expect_error(fmu, log, lambda: fmu.getReal([vrs["method"]]), "unknown value reference")
        expect_error(fmu, log, lambda: fmu.setReal([vrs["latitude"]], [1.0]), "latitude is an output")
        fmu.exitInitializationMode()
        # NaN and Inf inputs.
        for bad in (nan, inf, -inf):
            expect_error(
                fmu, log, lambda: fmu.setReal([vrs["imu.angularRate[1]"]], [bad]), "imu.angularRate[1]"
            )
        # Fixed parameters cannot change after initialization.
        expect_error(
            fmu, log, lambda: fmu.setInteger([vrs["method"]], [1]), "method is a fixed parameter"
        )
        # Zero, negative, NaN steps and a wrong communication point.
        for h in (0.0, -1.0, nan):
            expect_error(fmu, log, lambda: fmu.doStep(0.0, h), "communicationStepSize")
        expect_error(fmu, log, lambda: fmu.doStep(3.0, 0.01), "currentCommunicationPoint")
        # Null pointers.
        assert raw(fmu, "fmi2GetReal", fmu.component, None, 1, None) == fmi2Error
        assert "null" in log.last()
        assert raw(fmu, "fmi2SetDebugLogging", fmu.component, 1, 2, None) == fmi2Error
        assert raw(fmu, "fmi2DoStep", None, 0.0, 0.01, 1) == fmi2Error
        assert raw(fmu, "fmi2GetFMUstate", fmu.component, None) == fmi2Error
        # Unsupported functions say why.
        expect_error(fmu, log, lambda: fmu.cancelStep(), "fmi2CancelStep")
        expect_error(
            fmu, log, lambda: fmu.getDirectionalDerivative([0], [1], [1.0]), "not supported"
        )
        # After all of that the instance still works.
        fmu.doStep(0.0, 1.0)
        assert fmu.getInteger([vrs["samples"]]) == [100]
        lat = fmu.getReal([vrs["latitude"]])[0]
        assert math.isfinite(lat) and abs(lat - 35.0) < 0.01
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_instantiate_refuses_a_foreign_guid_and_null_callbacks(model):
    md, tmp, _ = model
    fmu = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=tmp,
                    modelIdentifier="FogMwd", instanceName="x")
    log = Logged()
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=log.callbacks)
    assert "GUID" in log.last()
    f = fmu._functions["fmi2Instantiate"]
    resources = (pathlib.Path(tmp) / "resources").as_uri().encode()
    assert f(b"x", 1, md.guid.encode(), resources, None, 0, 0) is None
    fmu.freeLibrary()


def test_stepping_past_the_builtin_trajectory_is_discarded(model):
    fmu, log = slave(model)
    _, _, vrs = model
    try:
        initialize(fmu, vrs, reals={"plan.duration": 10.0})
        status = raw(fmu, "fmi2DoStep", fmu.component, 0.0, 20.0, 1)
        assert status == 2, status
        assert "ends at 10" in log.last()
        assert fmu.getInteger([vrs["samples"]]) == [1000]
        assert fmu.getBooleanStatus(3)  # fmi2Terminated
        assert fmu.getRealStatus(2) == pytest.approx(10.0)  # fmi2LastSuccessfulTime
    finally:
        fmu.terminate()
        fmu.freeInstance()


# ---------------------------------------------------------------- state

OUTPUTS = ["latitude", "longitude", "height", "inclination", "azimuth", "toolface",
           "sigma.position[1]", "maxError.horizontal", "estimate.gyroBias[3]"]


def run_to(fmu, vrs, t, until, step=1.0):
    rows = []
    while t < until - 1e-9:
        fmu.doStep(t, step)
        t += step
        rows.append(fmu.getReal([vrs[n] for n in OUTPUTS]))
    return t, np.array(rows)


def test_saved_state_restores_bit_identical_outputs(model):
    fmu, _ = slave(model)
    _, _, vrs = model
    try:
        initialize(fmu, vrs, reals={"plan.duration": 1600.0})
        t, _ = run_to(fmu, vrs, 0.0, 1000.0, step=10.0)
        state = fmu.getFMUstate()
        _, first = run_to(fmu, vrs, t, 1600.0)
        fmu.setFMUstate(state)
        _, second = run_to(fmu, vrs, t, 1600.0)
        assert np.array_equal(first, second)
        fmu.freeFMUstate(state)
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_serialized_state_restores_in_a_fresh_instance_and_refuses_corrupted_bytes(model):
    fmu, _ = slave(model, name="a")
    _, _, vrs = model
    try:
        initialize(fmu, vrs, reals={"plan.duration": 1600.0})
        t, _ = run_to(fmu, vrs, 0.0, 1000.0, step=10.0)
        state = fmu.getFMUstate()
        blob = fmu.serializeFMUstate(state)
        fmu.freeFMUstate(state)
        _, first = run_to(fmu, vrs, t, 1600.0)
    finally:
        fmu.terminate()
        fmu.freeInstance()

    fresh, log = slave(model, name="b")
    try:
        # Corrupted or foreign bytes are refused with a reason; the instance stays usable.
        flipped = bytearray(blob)
        flipped[len(flipped) // 2] ^= 0x01
        for bad, why in [(bytes(flipped), "checksum"), (b"not a state at all" * 4, "magic"),
                         (blob[:-10], "truncated"), (b"", "truncated")]:
            expect_error(fresh, log, lambda: fresh.deSerializeFMUstate(bad), why)
        restored = fresh.deSerializeFMUstate(blob)
        fresh.setFMUstate(restored)
        fresh.freeFMUstate(restored)
        _, second = run_to(fresh, vrs, t, 1600.0)
        assert np.array_equal(first, second)
    finally:
        fresh.terminate()
        fresh.freeInstance()


def test_reset_returns_to_the_instantiated_state(model):
    fmu, _ = slave(model)
    _, _, vrs = model
    try:
        initialize(fmu, vrs, reals={"plan.duration": 100.0})
        _, first = run_to(fmu, vrs, 0.0, 50.0)
        fmu.reset()
        initialize(fmu, vrs, reals={"plan.duration": 100.0})
        _, second = run_to(fmu, vrs, 0.0, 50.0)
        assert np.array_equal(first, second)
    finally:
        fmu.terminate()
        fmu.freeInstance()


# ---------------------------------------------------------------- instances


def short_run(model, seed, results, key):
    fmu, _ = slave(model, name=f"run{key}")
    _, _, vrs = model
    try:
        initialize(fmu, vrs, reals={"plan.duration": 700.0}, integers={"sensor.seed": seed})
        _, rows = run_to(fmu, vrs, 0.0, 700.0, step=0.5)
        results[key] = rows
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_four_instances_in_four_threads_equal_one_at_a_time(model):
    seeds = [1, 2, 3, 4]
    alone = {}
    for k, s in enumerate(seeds):
        short_run(model, s, alone, k)
    together = {}
    threads = [threading.Thread(target=short_run, args=(model, s, together, k))
               for k, s in enumerate(seeds)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for k in range(len(seeds)):
        assert np.array_equal(alone[k], together[k]), k
    assert not np.array_equal(alone[0], alone[1])  # the seeds do differ


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * (4096 // 1024)


def test_instantiate_free_cycles_do_not_grow_resident_memory(model):
    md, tmp, vrs = model
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=tmp, modelIdentifier="FogMwd", instanceName="m")
    log = Logged()
    inst = fmu._functions["fmi2Instantiate"]
    uri = (pathlib.Path(tmp) / "resources").as_uri().encode()

    def cycle():
        c = inst(b"m", 1, md.guid.encode(), uri, ctypes.byref(log.callbacks), 0, 0)
        assert c
        assert raw(fmu, "fmi2SetupExperiment", c, 0, 0.0, 0.0, 0, 0.0) == fmi2OK
        assert raw(fmu, "fmi2EnterInitializationMode", c) == fmi2OK
        assert raw(fmu, "fmi2ExitInitializationMode", c) == fmi2OK
        assert raw(fmu, "fmi2DoStep", c, 0.0, 0.1, 1) == fmi2OK
        fmu._functions["fmi2FreeInstance"](c)

    for _ in range(100):
        cycle()
    before = rss_kib()
    for _ in range(1000):
        cycle()
    growth = rss_kib() - before
    fmu.freeLibrary()
    assert growth < 2048, f"resident memory grew by {growth} KiB over 1000 cycles"


def test_per_axis_sensor_parameters_change_the_run_and_bad_ones_are_refused(fmu_path):
    common = dict(stop_time=400.0, output_interval=100.0, validate=False,
                  output=["maxError.horizontal", "sigma.position[1]", "sigma.position[2]",
                          "sigma.position[3]"])
    base = {"plan.duration": 400.0, "method": 3}
    ref = fmpy.simulate_fmu(fmu_path, start_values=base, **common)[-1]
    noisy = fmpy.simulate_fmu(fmu_path, start_values={**base, "sensor.accel.vrw[2]": 1e-3}, **common)[-1]
    # A noisier tool-axis (y) accelerometer: the filter is retuned to it, axis by axis. On this
    # well (azimuth 180°, toolface 0) the tool axis is along the hole, south and down: the north
    # and up 1 sigma widen (0.19 -> 0.52 m, 0.26 -> 1.22 m), the lateral (east) one does not.
    assert noisy["sigma.position[2]"] > 2 * ref["sigma.position[2]"]
    assert noisy["sigma.position[3]"] > 2 * ref["sigma.position[3]"]
    assert abs(noisy["sigma.position[1]"] / ref["sigma.position[1]"] - 1) < 0.01
    assert noisy["maxError.horizontal"] != ref["maxError.horizontal"]
    lateral = fmpy.simulate_fmu(fmu_path, start_values={**base, "sensor.accel.vrw[1]": 1e-3},
                                **common)[-1]
    assert lateral["sigma.position[1]"] > 1.2 * ref["sigma.position[1]"]
    with pytest.raises(Exception):
        fmpy.simulate_fmu(fmu_path, start_values={**base, "sensor.gyro.arw[1]": -1.0}, **common)
