"""The drilling-model FMU (target/fmu/DrillModel.fmu) and the co-simulation master of
examples/coupled/ driving FogMwd with it.

tests/run_all.sh packs both FMUs after the release build; the fixtures pack the already-built
libraries with --no-build if a file is missing.
"""

import importlib.util
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from conftest import REPO  # noqa: E402
from test_fmu import FMI2_FUNCTIONS, Logged, raw  # noqa: E402

DRILL = REPO / "target" / "fmu" / "DrillModel.fmu"
FOGMWD = REPO / "target" / "fmu" / "FogMwd.fmu"

# A short plan: 2 m stands at 2 m/min (60 s each) with 20 s connections, 300 s: three stations.
SHORT = {"plan.standLength": 2.0, "plan.connectionDuration": 20.0, "plan.duration": 300.0}


def load_master():
    spec = importlib.util.spec_from_file_location("master", REPO / "examples/coupled/master.py")
    master = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(master)
    return master


@pytest.fixture(scope="module")
def fmus(run_fogmwd):
    if not DRILL.exists():
        run_fogmwd("fmu", "--model", "DrillModel", "--no-build")
    if not FOGMWD.exists():
        run_fogmwd("fmu", "--no-build")
    return str(DRILL), str(FOGMWD)


@pytest.fixture(scope="module")
def master():
    return load_master()


@pytest.fixture(scope="module", params=["gauss-seidel", "jacobi"])
def short_run(fmus, master, request):
    """The short plan in each stepping order (the tests that take it run for both)."""
    return master.run(*fmus, plan=SHORT, method="M3", seed=1, order=request.param)


@pytest.fixture(scope="module")
def both_orders(fmus, master):
    return {order: master.run(*fmus, plan=SHORT, method="M3", seed=1, order=order)
            for order in ("gauss-seidel", "jacobi")}


def test_drill_model_fmu_validates_and_exports_only_the_34_functions(fmus):
    assert validate_fmu(fmus[0]) == []
    md = read_model_description(fmus[0])
    assert md.coSimulation.modelIdentifier == "DrillModel"
    assert md.guid != read_model_description(fmus[1]).guid
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm (binutils) not installed")
    tmp = tempfile.mkdtemp(prefix="drill_nm_")
    try:
        fmpy.extract(fmus[0], tmp)
        so = f"{tmp}/binaries/linux64/DrillModel.so"
        out = subprocess.run([nm, "-D", "--defined-only", so], capture_output=True, text=True,
                             check=True).stdout
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    exported = sorted(line.split()[-1] for line in out.splitlines() if " T " in line)
    assert exported == sorted(f"fmi2{f}" for f in FMI2_FUNCTIONS)


def test_the_wiring_and_the_shared_tie_in_agree_with_fogmwds_description(fmus, master):
    # The master connects by name: each wired output must be a FogMwd input of the same type and
    # unit, and the tie-in rows it sets on both FMUs must be the same rows (range, start value).
    drill, fog = ({v.name: v for v in read_model_description(p).modelVariables} for p in fmus)
    for d, f in master.CONNECTIONS + master.INITIAL:
        assert drill[d].causality == "output", d
        assert fog[f].causality in ("input", "parameter"), f
        assert (drill[d].type, drill[d].unit) == (fog[f].type, fog[f].unit), (d, f)
    for name in master.SHARED:
        a, b = drill[name], fog[name]
        assert (a.type, a.unit, a.min, a.max, a.start, a.causality) == (
            b.type, b.unit, b.min, b.max, b.start, b.causality), name


def test_stations_appear_at_the_planned_depths_and_times(short_run):
    stations = short_run["stations"]
    assert [s["md_m"] for s in stations] == pytest.approx([2.0, 4.0, 6.0], abs=1e-9)
    # Stop k starts at k·60 s + (k−1)·20 s; the tool is at rest half a ramp (1 s) later.
    assert [s["time_s"] for s in stations] == pytest.approx([61.0, 141.0, 221.0], abs=1e-9)
    for s in stations:
        assert s["true_md"] == pytest.approx(s["md_m"], abs=1e-9)
    assert short_run["summary"]["stations"] == 3
    assert short_run["summary"]["steps"] == 30_000


def test_errors_are_finite_and_bounded(short_run):
    # M3 with the paper's sensor noise: free-inertial drift until the first station, then the
    # MCM station fixes hold the position to centimetres (the paper's Table 6 pattern).
    s = short_run["summary"]
    for key, whole, after in [("inclination_deg", 0.05, 0.02), ("azimuth_deg", 0.2, 0.1),
                              ("toolface_deg", 0.2, 0.1), ("east_m", 3.0, 0.3),
                              ("north_m", 3.0, 0.3), ("vertical_m", 3.0, 0.3),
                              ("horizontal_m", 3.0, 0.3)]:
        assert np.all(np.isfinite(short_run["errors"][key])), key
        assert 0.0 < s["max"][key] < whole, (key, s["max"][key])
        assert s["max_after_first_connection"][key] < after, key
    # At the stations themselves the position is the minimum-curvature fix: millimetres.
    for st in short_run["stations"]:
        for key in ("east_m", "north_m", "vertical_m"):
            assert abs(st[f"err_{key}"]) < 0.01, (st["station"], key, st[f"err_{key}"])
    # The estimate moved with the tool: 6 m of hole plus the fourth stand's start.
    tvd = short_run["estimate"]["offset.tvd"][-1]
    assert 5.0 < tvd < 8.0


def test_the_coupled_run_is_deterministic(fmus, master, short_run):
    order = short_run["summary"]["order"]
    again = master.run(*fmus, plan=SHORT, method=3, seed=1, order=order)
    for key in ("max", "max_after_first_connection", "final"):
        assert again["summary"][key] == short_run["summary"][key]
    other = master.run(*fmus, plan=SHORT, method=3, seed=2, order=order)
    assert other["summary"]["max"] != short_run["summary"]["max"]


def test_every_parameter_both_fmus_have_is_the_same_row_in_both(fmus):
    # One spec per shared quantity (fogmwd::scenario::spec): same name, unit, range, start and
    # description in DrillModel and FogMwd, so a master sets one plan on both.
    drill, fog = ({v.name: v for v in read_model_description(p).modelVariables
                   if v.causality == "parameter"} for p in fmus)
    shared = sorted(set(drill) & set(fog))
    field = [n for n in fog if n.startswith("field.")]
    assert len(field) == 19
    assert shared == sorted(["sampleRate", "initial.latitude", "initial.longitude",
                             "initial.height", "initial.inclination", "initial.azimuth",
                             "initial.toolface", "initial.md", "plan.standLength",
                             "plan.duration", "scenario"] + field)
    for name in shared:
        a, b = drill[name], fog[name]
        assert (a.type, a.unit, a.min, a.max, a.start, a.description) == (
            b.type, b.unit, b.min, b.max, b.start, b.description), name
    # No name is both a variable and the parent of another (structured naming).
    for path in fmus:
        names = {v.name for v in read_model_description(path).modelVariables}
        assert not [n for n in names if any(m.startswith(n + ".") for m in names)], path


def _height_at(run, t, step=0.01):
    return run["estimate"]["height"][int(round(t / step)) - 1]


def test_jacobi_and_gauss_seidel_orders_agree_from_the_first_step(both_orders):
    # DrillModel's outputs at t = 0 are its first sample, so a Jacobi master (FogMwd's step
    # (t, t+h] fed the outputs at t) no longer integrates free fall in the first step (it did:
    # -0.097 m of height at 1 s, -0.92 m at 10 s). What remains is inherent to the order: the
    # outputs at t are the mean over the step before t, so every later sample reaches FogMwd
    # one step (10 ms) late, and the difference grows with the free-inertial drift
    # (docs/coupled.md gives the figures).
    gs, ja = both_orders["gauss-seidel"], both_orders["jacobi"]
    assert abs(_height_at(ja, 1.0) - _height_at(gs, 1.0)) < 1e-5
    assert abs(_height_at(ja, 10.0) - _height_at(gs, 10.0)) < 1e-3
    # Over the run the maxima and the final errors agree to millimetres (measured 3.6 mm and
    # 0.35 mm); the two runs differ more only at a station's step, which Jacobi takes one step
    # after the connection.
    for key in ("east_m", "north_m", "vertical_m", "horizontal_m"):
        for what in ("max", "max_after_first_connection", "final"):
            assert abs(ja["summary"][what][key] - gs["summary"][what][key]) < 0.01, (what, key)
    for key in ("inclination_deg", "azimuth_deg", "toolface_deg"):
        assert abs(ja["summary"]["max"][key] - gs["summary"]["max"][key]) < 1e-3, key
    # Same stations, same truth.
    assert [s["md_m"] for s in ja["stations"]] == [s["md_m"] for s in gs["stations"]]


def test_zero_start_inputs_integrate_free_fall_in_the_first_step(fmus, master, both_orders):
    # The coupling trap the t = 0 outputs remove, as an importer that starts its connectors at 0
    # has it (fmpy's SSP simulator does): 10 ms of zero specific force leave a vertical speed
    # error of g·h ≈ 0.098 m/s, so the height is off by g·h·t at t.
    zero = master.run(*fmus, plan={**SHORT, "plan.duration": 2.0}, method="M3", seed=1,
                      order="jacobi", start_inputs="zeros")
    gs = both_orders["gauss-seidel"]
    g_h = 9.79 * 0.01
    assert _height_at(zero, 1.0) - _height_at(gs, 1.0) == pytest.approx(-g_h * 1.0, rel=0.03)


@pytest.mark.parametrize("method", [3, 4])
def test_replaying_the_standard_well_reproduces_the_builtin_source(fmus, master, method):
    # The paper's well over its first stand and connection: DrillModel emits the core's own
    # samples, so FogMwd's solution and truth are bit-identical to its built-in source; the
    # errors differ only by the master's arithmetic on degree outputs (rounding).
    # M4 also takes the rig's rate of penetration (drilling.rop, wired like the rest).
    r = master.run(*fmus, plan={"plan.duration": 400.0}, method=method, seed=1,
                   compare_builtin=True)
    b = r["summary"]["builtin"]
    assert b["estimates_bit_identical"]
    assert b["truth_bit_identical"]
    assert b["largest_error_difference"] < 1e-9, b["largest_error_difference_at"]
    assert r["summary"]["stations"] == 1


def test_a_field_hole_replays_the_builtin_source(fmus, master):
    # A field hole on both FMUs: DrillModel's motion carries the depth errors, rotation and
    # shocks and its samples' vibration mean square; FogMwd adds its sensors' vibration response
    # (g-sensitivity, the shocks' rectification) and runs its field states. The solution is the
    # built-in source's, bit for bit, only if every part of that path is the same. Left out: the
    # effects that move the tool at t = 0 (misalignment, sag, tortuosity, the vibration's
    # displacement), since the master ties FogMwd in at the plan's start where the built-in
    # source starts at the tool's true state, and the depth stretch, whose prior takes the TD
    # (the trajectory's, or plan.totalDepth). Shocks every 6 s on average so the 300 s stand
    # has some.
    hole = {"field.misalignment.sigma": 0.0, "field.misalignment.sagSigma": 0.0,
            "field.tortuosity.curvature": 0.0, "field.vibration.lateral": 0.0,
            "field.vibration.rest": 0.0, "field.depth.stretchSigma": 0.0,
            "field.shocks.rate": 600.0}
    r = master.run(*fmus, plan={"plan.duration": 400.0}, method="M4", seed=3,
                   compare_builtin=True, scenario="Custom", field=hole)
    b = r["summary"]["builtin"]
    assert b["truth_bit_identical"]
    assert b["estimates_bit_identical"], b["largest_estimate_difference"]
    assert r["summary"]["stations"] == 1
    # Without FogMwd's part of the hole (its sensors' response, its field states) the same
    # motion gives another solution.
    ideal = master.run(*fmus, plan={"plan.duration": 400.0}, method="M4", seed=3,
                       scenario="Custom", field=hole, fogmwd_hole=False)
    assert not np.array_equal(ideal["estimate"]["azimuth"], r["estimate"]["azimuth"])


def test_toolface_indexing_turns_the_tool_between_stations(fmus, master):
    # 90 deg turned during every connection (10 s, inside the 18 s at rest): each station, at
    # the start of its stop, sees the turns of the stops before it; FogMwd follows the tool.
    plan = {**SHORT, "plan.toolfaceIndex": 90.0, "plan.toolfaceIndexDuration": 10.0}
    r = master.run(*fmus, plan=plan, method=3, seed=1)
    turned = [(s["true_toolface"] - 90.0 * j + 180.0) % 360.0 - 180.0
              for j, s in enumerate(r["stations"])]
    assert turned == pytest.approx([0.0, 0.0, 0.0], abs=1e-9)
    final = r["truth"]["truth.toolface"][-1]  # after the third turn
    assert (final - 270.0 + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-9)
    assert r["summary"]["max_after_first_connection"]["toolface_deg"] < 0.5


def test_a_bad_plan_is_refused_by_name_and_range(fmus):
    md = read_model_description(fmus[0])
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    tmp = tempfile.mkdtemp(prefix="drill_bad_")
    try:
        fmpy.extract(fmus[0], tmp)
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=tmp, modelIdentifier="DrillModel",
                        instanceName="d")
        log = Logged()
        fmu.instantiate(callbacks=log.callbacks)
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        # Out of the table's range: refused by fmi2SetReal, naming the variable.
        bad = (fmpy.fmi2.fmi2ValueReference * 1)(vrs["plan.standLength"])
        val = (fmpy.fmi2.fmi2Real * 1)(60.0)
        assert raw(fmu, "fmi2SetReal", fmu.component, bad, 1, val) == fmpy.fmi2.fmi2Error
        assert "plan.standLength" in log.last() and "accepted" in log.last()
        # In range alone, inconsistent with the plan: refused at initialization by the core's
        # check, named as the FMU variable.
        fmu.setReal([vrs["plan.rampDuration"]], [70.0])
        assert raw(fmu, "fmi2ExitInitializationMode", fmu.component) == fmpy.fmi2.fmi2Error
        assert log.last().startswith("fmi2ExitInitializationMode: invalid plan.rampDuration: 70")
        assert "accepted" in log.last()
        # Still usable: a good value initializes.
        fmu.setReal([vrs["plan.rampDuration"]], [2.0])
        fmu.exitInitializationMode()
        fmu.doStep(0.0, 0.01)
        fmu.terminate()
        fmu.freeInstance()
        fmu.freeLibrary()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_a_long_communication_step_holds_the_mean_and_stays_close(fmus, master, short_run):
    # 0.1 s steps (ten samples each): FogMwd holds the step's mean sample, so the solution is
    # no longer the one-sample run's, but it stays near it (the errors are of the same size).
    r = master.run(*fmus, plan=SHORT, method=3, seed=1, step=0.1,
                   order=short_run["summary"]["order"])
    assert [s["md_m"] for s in r["stations"]] == pytest.approx([2.0, 4.0, 6.0], abs=1e-9)
    assert r["summary"]["max"] != short_run["summary"]["max"]
    for key in ("east_m", "north_m", "vertical_m", "inclination_deg"):
        assert r["summary"]["max"][key] < 3 * short_run["summary"]["max"][key] + 0.05, key


def load_ssp():
    spec = importlib.util.spec_from_file_location("ssp", REPO / "examples/coupled/ssp.py")
    ssp = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ssp)
    return ssp


def test_the_ssp_sources_are_generated_from_the_master(fmus):
    ssp = load_ssp()
    assert ssp.SSD.read_text() == ssp.ssd_text(), "regenerate: examples/coupled/ssp.py --write-sources"
    assert ssp.SSV.read_text() == ssp.ssv_text(ssp.initial_velocity(fmus[0]))


def test_the_ssp_file_simulated_by_fmpy_is_the_masters_jacobi_run(fmus, master, tmp_path):
    # fmpy's SSP simulator (fmpy.ssp.simulation.simulate_ssp) steps every component from the
    # connector values (Jacobi order) and starts the connectors at 0: master.py's Jacobi run
    # with zero start inputs. 60 s of the short plan (6000 steps; the plan runs longer, so the
    # last step never ends it).
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd, read_ssv

    ssp = load_ssp()
    path = ssp.pack(tmp_path / "DrillingSystem.ssp", *fmus)
    ssd = read_ssd(str(path))  # validates against the SSP 1.0 schema
    assert [c.name for c in ssd.system.elements] == ["drill", "fogmwd"]
    params = read_ssv(str(path), resource=ssp.SSV_RESOURCE)
    # fmpy adds the step to its time at each step: stop half a step early for exactly 6000.
    n, step = 6000, 0.01
    result = simulate_ssp(str(path), stop_time=(n - 0.5) * step, step_size=step,
                          parameter_set=params)
    assert len(result) == n
    ref = master.run(*fmus, plan=ssp.PLAN, method="M3", seed=1, order="jacobi",
                     start_inputs="zeros")
    for name in ssp.FOGMWD_OUTPUTS:
        got = result[f"fogmwd.{name}"]
        want = ref["estimate"][name][:n]
        assert np.array_equal(got, want), (name, float(np.max(np.abs(got - want))))
    for name in ssp.DRILL_OUTPUTS:
        assert np.array_equal(result[f"drill.{name}"], ref["truth"][name][:n]), name
