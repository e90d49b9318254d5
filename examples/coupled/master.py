#!/usr/bin/env python3
"""Co-simulation master: the DrillModel FMU drives the FogMwd FMU (FMI 2.0 co-simulation, fmpy).

DrillModel turns a drilling plan into the bottom-hole assembly's true motion; its outputs are
FogMwd's external-mode inputs (the ideal body rate and specific force over the step, the pipe
tally and the drilling flag), wired name for name by `CONNECTIONS`. FogMwd applies its sensor
model (seeded), runs the chosen aiding method and outputs the survey; this master compares it
with DrillModel's truth and writes the survey stations (one per pipe connection) and the errors.

Stepping (fixed communication step h, default 0.01 s = one 100 Hz sample), in one of two orders:

- "gauss-seidel" (the default): sequential, drilling model first, because FogMwd's sample over
  (t, t+h] needs the motion over that same interval and the drilling model needs nothing from
  FogMwd:

      DrillModel.doStep(t, h)  ->  outputs over (t, t+h]  --CONNECTIONS-->  FogMwd inputs
      FogMwd.doStep(t, h)      ->  the estimate at t+h, compared with DrillModel's truth at t+h

- "jacobi": both FMUs step from the outputs at t (the order of many system simulators, and of
  an SSP run): FogMwd's step (t, t+h] gets DrillModel's outputs at t. DrillModel's outputs at
  t = 0 are its first sample, so the first step is right; afterwards the outputs at t are the
  mean over the step before t, so FogMwd integrates every later sample one step late (see
  docs/coupled.md for what that costs).

With h = one sample the coupled run is the built-in run of FogMwd (source = 1) on the same plan,
bit for bit: DrillModel emits the core's samples, tally and drilling flag exactly as the built-in
source feeds them to the engine. A longer h holds the step's mean sample (see drillmodel/).

    python examples/coupled/master.py --duration 5100 --out out/coupled [--compare-builtin]
"""

import argparse
import ctypes
import json
import math
import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = pathlib.Path(__file__).resolve().parents[2]

# The wiring: (DrillModel output, FogMwd input), applied after every DrillModel step.
CONNECTIONS = [
    ("imu.angularRate[1]", "imu.angularRate[1]"),
    ("imu.angularRate[2]", "imu.angularRate[2]"),
    ("imu.angularRate[3]", "imu.angularRate[3]"),
    ("imu.specificForce[1]", "imu.specificForce[1]"),
    ("imu.specificForce[2]", "imu.specificForce[2]"),
    ("imu.specificForce[3]", "imu.specificForce[3]"),
    ("tally.md", "tally.md"),
    ("drilling.active", "drilling.active"),
    ("drilling.rop", "drilling.rop"),
    # The vibration's mean square, which FogMwd's accelerometers rectify in a field hole.
    ("imu.vibrationMeanSquare[1]", "imu.vibrationMeanSquare[1]"),
    ("imu.vibrationMeanSquare[2]", "imu.vibrationMeanSquare[2]"),
    ("imu.vibrationMeanSquare[3]", "imu.vibrationMeanSquare[3]"),
]
# Parameters of the tie-in that both FMUs take under the same name: set once, on both.
SHARED = ["sampleRate", "initial.latitude", "initial.longitude", "initial.height",
          "initial.inclination", "initial.azimuth", "initial.toolface", "initial.md"]
# Set once at initialization: FogMwd's INS starts at DrillModel's initial truth.
INITIAL = [("truth.velocity[1]", "initial.velocity[1]"),
           ("truth.velocity[2]", "initial.velocity[2]"),
           ("truth.velocity[3]", "initial.velocity[3]"),
           ("tally.md", "tally.md")]
# Recorded every step.
TRUTH = ["truth.latitude", "truth.longitude", "truth.height", "truth.inclination",
         "truth.azimuth", "truth.toolface", "truth.velocity[1]", "truth.velocity[2]",
         "truth.velocity[3]", "truth.md", "tally.md"]
ESTIMATE = ["latitude", "longitude", "height", "inclination", "azimuth", "toolface",
            "velocity[1]", "velocity[2]", "velocity[3]", "offset.east", "offset.north",
            "offset.tvd"]
# FogMwd's own truth outputs in built-in mode, for the replay check (same order as TRUTH[:6]).
BUILTIN_TRUTH = ["truth.latitude", "truth.longitude", "truth.height", "truth.inclination",
                 "truth.azimuth", "truth.toolface", "truth.md"]
ERRORS = ["inclination_deg", "toolface_deg", "azimuth_deg", "east_m", "north_m", "vertical_m",
          "horizontal_m", "velocity_m_s"]
MAX_OUTPUTS = ["inclination", "toolface", "azimuth", "east", "north", "vertical", "horizontal",
               "velocity"]
# The drilling plan's parameters (DrillModel) and the keys of --plan JSON.
PLAN = ["plan.buildRate", "plan.turnRate", "plan.rateOfPenetration", "plan.standLength",
        "plan.connectionDuration", "plan.rampDuration", "plan.stringRotation",
        "plan.toolfaceIndex", "plan.toolfaceIndexDuration", "plan.duration"]

# WGS-84 (as fogmwd::nav::earth): the errors are the core's NavError, computed here from the
# two FMUs' outputs: east/north on the truth's meridian and prime-vertical radii, to first order.
A = 6_378_137.0
F = 1.0 / 298.257_223_563
E2 = F * (2.0 - F)


def wrap180(x):
    return (np.asarray(x) + 180.0) % 360.0 - 180.0


def errors(est, truth):
    """Solution minus truth, arrays of shape (n,), as fogmwd::evaluate::NavError."""
    lat = np.radians(truth["truth.latitude"])
    h = truth["truth.height"]
    s2 = np.sin(lat) ** 2
    w2 = 1.0 - E2 * s2
    w = np.sqrt(w2)
    rmh = A * (1.0 - E2) / (w2 * w) + h
    rnh = A / w + h
    east = (np.radians(est["longitude"]) - np.radians(truth["truth.longitude"])) * rnh * np.cos(lat)
    north = (np.radians(est["latitude"]) - lat) * rmh
    dv = np.stack([est[f"velocity[{k}]"] - truth[f"truth.velocity[{k}]"] for k in (1, 2, 3)])
    return {
        "inclination_deg": est["inclination"] - truth["truth.inclination"],
        "toolface_deg": wrap180(est["toolface"] - truth["truth.toolface"]),
        "azimuth_deg": wrap180(est["azimuth"] - truth["truth.azimuth"]),
        "east_m": east,
        "north_m": north,
        "vertical_m": est["height"] - h,
        "horizontal_m": np.hypot(east, north),
        "velocity_m_s": np.abs(dv).max(axis=0),
    }


def check(function, status):
    if status != 0:
        raise RuntimeError(f"{function} returned status {status} (see the FMU's log above)")


class Slave:
    """One FMU instance with value references by name and preallocated ctypes buffers."""

    def __init__(self, path, name, workdir):
        self.md = read_model_description(path)
        unzipped = extract(path, unzipdir=str(pathlib.Path(workdir) / name))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=unzipped,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, values):
        for name, x in values.items():
            v = self.vars[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(x)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(x)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(x)])
            else:
                self.fmu.setString([v.valueReference], [str(x)])

    def get(self, names):
        out = {}
        for name in names:
            v = self.vars[name]
            get = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger,
                   "Boolean": self.fmu.getBoolean}[v.type]
            out[name] = get([v.valueReference])[0]
        return out

    def reals(self, names):
        """A fast reader of Real outputs into a numpy row: (function, buffer as array)."""
        n = len(names)
        vrs = (ctypes.c_uint * n)(*[self.vr(x) for x in names])
        buf = (ctypes.c_double * n)()
        f, c = self.raw("fmi2GetReal"), self.fmu.component

        def read():
            check("fmi2GetReal", f(c, vrs, n, buf))
            return buf

        return read, np.ctypeslib.as_array(buf)

    def raw(self, name):
        """The FMI function itself (fmpy's wrapper logs and checks on every call: too slow
        for 100 Hz over a 5100 s well); the caller checks the status with `check`."""
        return self.fmu._functions[name]

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        self.fmu.freeLibrary()


ORDERS = ("gauss-seidel", "jacobi")


def method_codes(model_description):
    """{name: code} of FogMwd's aiding methods: its `method` enumeration's items."""
    v = next(v for v in model_description.modelVariables if v.name == "method")
    return {item.name: int(item.value) for item in v.declaredType.items}


def scenario_codes(model_description):
    """{name: code} of the holes of FogMwd's `scenario` enumeration (Ideal, Field, Custom)."""
    v = next(v for v in model_description.modelVariables if v.name == "scenario")
    return {item.name: int(item.value) for item in v.declaredType.items}


def run(drill_fmu, fogmwd_fmu, plan=None, method="M3", seed=1, step=0.01, compare_builtin=False,
        order="gauss-seidel", start_inputs="outputs", scenario=None, field=None, total_depth=None,
        fogmwd_hole=True):
    """Runs the coupled simulation over the plan; returns the per-step arrays, the stations and
    the summary (maxima, final errors, and with `compare_builtin` the replay check). `method` is
    a name of FogMwd's `method` enumeration (INS, M1, …) or its code. In Jacobi order FogMwd's
    first step takes DrillModel's outputs after initialization (`start_inputs="outputs"`), or
    zeros (`"zeros"`, as fmpy's SSP simulator, whose connectors start at 0).

    `scenario` (a name of the `Scenario` enumeration, or its code) and `field` (`field.*`
    values) set the hole on both FMUs: DrillModel draws its effects from `field.seed` = `seed`,
    FogMwd its sensors' from `sensor.seed` = `seed`, so a field hole replays the built-in source
    too. `total_depth` is FogMwd's `plan.totalDepth` (its depth-stretch prior). With
    `fogmwd_hole=False` only DrillModel gets the hole: FogMwd runs as in the ideal hole on
    the field's motion (what its field states and sensor response change)."""
    if order not in ORDERS:
        raise ValueError(f"order {order!r} (accepted: {', '.join(ORDERS)})")
    if start_inputs not in ("outputs", "zeros"):
        raise ValueError(f"start_inputs {start_inputs!r} (accepted: outputs, zeros)")
    codes = method_codes(read_model_description(fogmwd_fmu))
    names = {c: n for n, c in codes.items()}
    if isinstance(method, str) and method.upper() in {n.upper() for n in codes}:
        method = next(c for n, c in codes.items() if n.upper() == method.upper())
    elif method not in names:
        raise ValueError(f"method {method!r} (accepted: {', '.join(codes)} or their codes)")
    plan = dict(plan or {})
    tie_in = {k: plan.pop(k) for k in list(plan) if k in SHARED}
    unknown = set(plan) - set(PLAN)
    if unknown:
        raise ValueError(f"unknown plan parameters {sorted(unknown)} (accepted: {PLAN + SHARED})")
    other = set(plan) - {"plan.standLength", "plan.duration"}
    if compare_builtin and other:
        raise ValueError(f"the built-in source has the paper's plan: {sorted(other)} cannot be "
                         "compared (accepted with compare_builtin: plan.standLength, plan.duration)")
    hole = dict(field or {})
    unknown = {k for k in hole if not k.startswith("field.")}
    if unknown:
        raise ValueError(f"field values {sorted(unknown)} (accepted: field.* parameters)")
    if scenario is not None:
        kinds = scenario_codes(read_model_description(fogmwd_fmu))
        if isinstance(scenario, str):
            by_name = {n.upper(): c for n, c in kinds.items()}
            if scenario.upper() not in by_name:
                raise ValueError(f"scenario {scenario!r} (accepted: {', '.join(kinds)})")
            scenario = by_name[scenario.upper()]
        elif scenario not in kinds.values():
            raise ValueError(f"scenario {scenario!r} (accepted: {', '.join(kinds)} or codes)")
        hole["scenario"] = scenario
    if not fogmwd_hole and compare_builtin:
        raise ValueError("compare_builtin needs the hole on FogMwd too (fogmwd_hole=True)")
    fog_hole = hole if fogmwd_hole else {}
    # The parameters each instance gets for the hole.
    holes = {
        "drill": {**hole, "field.seed": seed} if hole else {},
        "fogmwd": {**fog_hole, **({} if total_depth is None else {"plan.totalDepth": total_depth})},
        "builtin": fog_hole,
    }
    workdir = tempfile.mkdtemp(prefix="coupled-")
    try:
        return _run(drill_fmu, fogmwd_fmu, tie_in, plan, (method, names[method]), seed, step,
                    compare_builtin, (order, start_inputs), workdir, holes)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


def _run(drill_fmu, fogmwd_fmu, tie_in, plan, method, seed, step, compare_builtin, order,
         workdir, holes):
    started = time.perf_counter()
    method, method_name = method
    order, start_inputs = order
    drill = Slave(drill_fmu, "drill", workdir)
    drill.set({**tie_in, **plan, **holes["drill"]})
    drill.fmu.exitInitializationMode()
    duration = drill.get(["plan.duration"])["plan.duration"]
    start = drill.get([d for d, _ in INITIAL])

    fog = Slave(fogmwd_fmu, "fogmwd", workdir)
    fog.set({**tie_in, "source": 0, "method": method, "sensor.enabled": True, "sensor.seed": seed,
             **{f: start[d] for d, f in INITIAL}, **holes["fogmwd"]})
    fog.fmu.exitInitializationMode()

    builtin = None
    if compare_builtin:
        # FogMwd's own source over the same well: the tie-in, the plan's stand length and
        # duration (the built-in source's other parameters are the paper's; the plan must be too).
        builtin = Slave(fogmwd_fmu, "builtin", workdir)
        builtin.set({**tie_in, "source": 1, "method": method, "sensor.seed": seed,
                     "plan.standLength": plan.get("plan.standLength", 10.0),
                     "plan.duration": duration, **holes["builtin"]})
        builtin.fmu.exitInitializationMode()

    n = int(math.floor(duration / step + 1e-9))
    read_truth, truth_row = drill.reals(TRUTH)
    read_est, est_row = fog.reals(ESTIMATE)
    truth = np.empty((n, len(TRUTH)))
    est = np.empty((n, len(ESTIMATE)))
    if builtin is not None:
        read_bt, bt_row = builtin.reals(ESTIMATE + BUILTIN_TRUTH)
        bt = np.empty((n, len(ESTIMATE) + len(BUILTIN_TRUTH)))
    # The wiring, as value-reference arrays per base type.
    real_pairs = [(d, f) for d, f in CONNECTIONS if drill.vars[d].type == "Real"]
    bool_pairs = [(d, f) for d, f in CONNECTIONS if drill.vars[d].type == "Boolean"]
    read_links, _ = drill.reals([d for d, _ in real_pairs])
    link_vrs = (ctypes.c_uint * len(real_pairs))(*[fog.vr(f) for _, f in real_pairs])
    bool_out = (ctypes.c_uint * len(bool_pairs))(*[drill.vr(d) for d, _ in bool_pairs])
    bool_in = (ctypes.c_uint * len(bool_pairs))(*[fog.vr(f) for _, f in bool_pairs])
    bool_buf = (ctypes.c_int * len(bool_pairs))()
    conn_vr = (ctypes.c_uint * 1)(drill.vr("connection"))
    conn_buf = (ctypes.c_int * 1)()
    dc, fc = drill.fmu.component, fog.fmu.component
    drill_step, fog_step = drill.raw("fmi2DoStep"), fog.raw("fmi2DoStep")
    drill_bool, fog_set_bool = drill.raw("fmi2GetBoolean"), fog.raw("fmi2SetBoolean")
    fog_set_real = fog.raw("fmi2SetReal")
    nr, nb = len(real_pairs), len(bool_pairs)
    stations = []
    jacobi = order == "jacobi"

    def wire():
        check("fmi2SetReal", fog_set_real(fc, link_vrs, nr, read_links()))
        check("fmi2GetBoolean", drill_bool(dc, bool_out, nb, bool_buf))
        check("fmi2SetBoolean", fog_set_bool(fc, bool_in, nb, bool_buf))

    for k in range(n):
        t = k * step
        if jacobi and k == 0 and start_inputs == "zeros":
            zeros = (ctypes.c_double * nr)()
            check("fmi2SetReal", fog_set_real(fc, link_vrs, nr, zeros))
            check("fmi2SetBoolean", fog_set_bool(fc, bool_in, nb, (ctypes.c_int * nb)()))
        elif jacobi:
            wire()  # the outputs at t
        check("DrillModel fmi2DoStep", drill_step(dc, t, step, 1))
        if not jacobi:
            wire()  # the outputs at t + h
        check("FogMwd fmi2DoStep", fog_step(fc, t, step, 1))
        read_truth()
        read_est()
        truth[k] = truth_row
        est[k] = est_row
        if builtin is not None:
            check("FogMwd (built-in) fmi2DoStep", builtin.raw("fmi2DoStep")(
                builtin.fmu.component, t, step, 1))
            read_bt()
            bt[k] = bt_row
        check("fmi2GetBoolean", drill_bool(dc, conn_vr, 1, conn_buf))
        if conn_buf[0]:
            stations.append(k)
    elapsed = time.perf_counter() - started

    T = {name: truth[:, i] for i, name in enumerate(TRUTH)}
    E = {name: est[:, i] for i, name in enumerate(ESTIMATE)}
    err = errors(E, T)
    # In Jacobi order FogMwd takes each connection one step after DrillModel makes it.
    lag = 1 if jacobi else 0
    stations = [k for k in stations if k + lag < n]
    first = stations[0] + lag if stations else n
    summary = {
        "method": method_name,
        "order": order,
        "start_inputs": start_inputs,
        "seed": seed,
        "communication_step_s": step,
        "steps": n,
        "stations": len(stations),
        "run_time_s": elapsed,
        "max": {key: float(np.max(np.abs(err[key]))) for key in ERRORS},
        "max_after_first_connection": {
            key: float(np.max(np.abs(err[key][first:]))) if first < n else 0.0 for key in ERRORS},
        "final": {key: float(err[key][-1]) for key in ERRORS},
    }
    survey = []
    for j, k in enumerate(stations):
        survey.append({
            "station": j + 1, "time_s": (k + 1) * step, "md_m": T["tally.md"][k],
            **{f"est_{x}": E[x][k + lag] for x in ESTIMATE},
            **{f"true_{x[6:]}": T[x][k] for x in TRUTH[:10]},
            **{f"err_{x}": float(err[x][k + lag]) for x in ERRORS},
        })
    if builtin is not None:
        summary["builtin"] = compare(builtin, bt, est, truth, summary)
        builtin.free()
    drill.free()
    fog.free()
    return {"truth": T, "estimate": E, "errors": err, "stations": survey, "summary": summary}


def compare(builtin, bt, est, truth, summary):
    """The replay check against FogMwd's built-in source: estimates and truth step by step, and
    the running maxima FogMwd computes itself against the maxima computed here."""
    m = len(ESTIMATE)
    mx = builtin.get([f"maxError.{v}" for v in MAX_OUTPUTS]
                     + [f"maxErrorAfterFirstConnection.{v}" for v in MAX_OUTPUTS]
                     + [f"error.{v}" for v in MAX_OUTPUTS[:7]])
    diffs = {}
    for key, var in zip(ERRORS, MAX_OUTPUTS):
        diffs[f"max.{key}"] = abs(summary["max"][key] - mx[f"maxError.{var}"])
        diffs[f"max_after_first_connection.{key}"] = abs(
            summary["max_after_first_connection"][key] - mx[f"maxErrorAfterFirstConnection.{var}"])
        if var != "velocity":
            diffs[f"final.{key}"] = abs(summary["final"][key] - mx[f"error.{var}"])
    truth_cols = [TRUTH.index(x) for x in BUILTIN_TRUTH[:6]] + [TRUTH.index("truth.md")]
    return {
        # Bit identity of every step's solution and truth (the cause of any difference below).
        "estimates_bit_identical": bool(np.array_equal(bt[:, :m], est)),
        "truth_bit_identical": bool(np.array_equal(bt[:, m:], truth[:, truth_cols])),
        "largest_estimate_difference": float(np.max(np.abs(bt[:, :m] - est))),
        "builtin_maxima": {k: mx[f"maxError.{v}"] for k, v in zip(ERRORS, MAX_OUTPUTS)},
        "largest_error_difference": max(diffs.values()),
        "largest_error_difference_at": max(diffs, key=diffs.get),
        "error_differences": diffs,
    }


def write(result, out):
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stations = result["stations"]
    with open(out / "survey.csv", "w") as f:
        if stations:
            f.write(",".join(stations[0]) + "\n")
            for s in stations:
                f.write(",".join(repr(float(x)) if not isinstance(x, int) else str(x)
                                 for x in s.values()) + "\n")
    (out / "summary.json").write_text(json.dumps(result["summary"], indent=2) + "\n")
    step = result["summary"]["communication_step_s"]
    with open(out / "errors.csv", "w") as f:
        # Errors once per second (every 1/step steps): the full rate is in the arrays.
        stride = max(1, int(round(1.0 / step)))
        f.write("time_s," + ",".join(ERRORS) + "\n")
        errs = result["errors"]
        for k in range(stride - 1, len(errs[ERRORS[0]]), stride):
            f.write(f"{(k + 1) * step!r}," + ",".join(repr(float(errs[e][k])) for e in ERRORS)
                    + "\n")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--drill-fmu", default=str(REPO / "target/fmu/DrillModel.fmu"))
    p.add_argument("--fogmwd-fmu", default=str(REPO / "target/fmu/FogMwd.fmu"))
    p.add_argument("--plan", default="{}",
                   help='JSON object of DrillModel parameters, e.g. \'{"plan.standLength": 5}\'')
    p.add_argument("--duration", type=float, help="plan.duration (s)")
    p.add_argument("--method", default="M3",
                   help="a method of FogMwd's `method` enumeration: INS, M1, … (default M3)")
    p.add_argument("--order", choices=ORDERS, default="gauss-seidel",
                   help="the stepping order (default gauss-seidel; see the module docs)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--step", type=float, default=0.01, help="communication step (s)")
    p.add_argument("--compare-builtin", action="store_true",
                   help="also run FogMwd's built-in source on the same well and compare")
    p.add_argument("--scenario", help="the hole on both FMUs: Ideal, Field (the preset), Custom")
    p.add_argument("--field", default="{}",
                   help='JSON object of field.* values, e.g. \'{"field.shocks.rate": 60}\'')
    p.add_argument("--total-depth", type=float,
                   help="FogMwd's plan.totalDepth (m drilled; the depth stretch's prior)")
    p.add_argument("--out", default=str(REPO / "out" / "coupled"))
    a = p.parse_args(argv)
    plan = json.loads(a.plan)
    if a.duration is not None:
        plan["plan.duration"] = a.duration
    method = int(a.method) if a.method.isdigit() else a.method
    result = run(a.drill_fmu, a.fogmwd_fmu, plan, method, a.seed, a.step, a.compare_builtin,
                 a.order, scenario=a.scenario, field=json.loads(a.field),
                 total_depth=a.total_depth)
    write(result, a.out)
    json.dump(result["summary"], sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
