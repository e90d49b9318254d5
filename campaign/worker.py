"""One campaign run: a simulation of FogMwd.fmu through fmpy, on whichever Dask worker gets it.

An existing cluster gets this one file uploaded (runner.ship_code), so its scheduler and workers
need only fmpy and dask installed and the FMU's path readable, not this repository on their
Python path. It must therefore import nothing from the rest of `campaign`.

A run never raises for a problem of the run itself (a parameter the FMU refuses, a noise file it
cannot read, a step it discards): it returns a row with status "error" and the message the FMU
logged, so the campaign stores it instead of losing it. Only a lost worker makes the task fail,
and Dask reschedules that.
"""

import functools
import hashlib
import math
import os
import tempfile
import time

# `simulate --json` keys (src/evaluate.rs MaxErrors) and the FMU variable suffixes, in the
# table order of MaxErrors::values (the FMU's maxError.* outputs follow it). These are the
# store's columns; `check_outputs` holds them against the FMU's model description.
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
# The instantaneous errors the FMU outputs (error.*): final values and values at the stations.
ERRORS = {
    "inclination_deg": "inclination",
    "toolface_deg": "toolface",
    "azimuth_deg": "azimuth",
    "east_m": "east",
    "north_m": "north",
    "vertical_m": "vertical",
    "horizontal_m": "horizontal",
}
# The FMU output groups the columns come from: {prefix: the columns' table above}.
OUTPUT_GROUPS = {"maxError.": MAXIMA, "maxErrorAfterFirstConnection.": MAXIMA, "error.": ERRORS}


class FmuMismatch(ValueError):
    """The FMU is not one the campaign can run (no `method` enumeration, other outputs)."""


def methods(model_description):
    """{name: code} of the FMU's aiding methods: the items of its `method` variable's
    enumeration type, in code order (the FMU derives them from the core's method table)."""
    v = next((v for v in model_description.modelVariables if v.name == "method"), None)
    if v is None or v.type != "Enumeration" or v.declaredType is None:
        raise FmuMismatch("the FMU has no `method` enumeration variable (not a FogMwd FMU, "
                          "or one older than the Method type)")
    return {item.name: int(item.value) for item in v.declaredType.items}


def output_columns(model_description):
    """{prefix: {column key: variable suffix}} of the FMU's error outputs: the key is the
    suffix and the unit (`east` in m: `east_m`, `velocity` in m/s: `velocity_m_s`)."""
    out = {prefix: {} for prefix in OUTPUT_GROUPS}
    for v in model_description.modelVariables:
        for prefix in OUTPUT_GROUPS:
            suffix = v.name[len(prefix):]
            if v.causality == "output" and v.name.startswith(prefix) and "." not in suffix:
                out[prefix][f"{suffix}_{v.unit.replace('/', '_')}"] = suffix
    return out


def check_outputs(model_description):
    """Raises FmuMismatch unless the FMU's error outputs are the store's columns."""
    found = output_columns(model_description)
    for prefix, columns in OUTPUT_GROUPS.items():
        if found[prefix] != columns:
            missing = sorted(set(columns) - set(found[prefix]))
            extra = sorted(set(found[prefix]) - set(columns))
            raise FmuMismatch(f"the FMU's {prefix}* outputs are not the campaign's columns "
                              f"(missing: {missing or 'none'}, new: {extra or 'none'}; "
                              "campaign/worker.py MAXIMA and ERRORS are the store's columns)")


def _extracted(fmu_path):
    """The FMU unzipped once per machine and FMU content, and its model description.

    The extraction is keyed by the file's digest, so a rebuilt FMU is never confused with an old
    one, and survives worker restarts; it is made under a temporary name and renamed, so
    concurrent workers never see a half-extracted one. Within a process the result is cached by
    the file's identity (path, size, mtime): hashing 5 MB and parsing the description per run
    cost ~0.1 s of a ~0.7 s run.
    """
    st = os.stat(fmu_path)
    return _extracted_cached(os.path.abspath(fmu_path), st.st_size, st.st_mtime_ns)


@functools.lru_cache(maxsize=4)
def _extracted_cached(fmu_path, _size, _mtime_ns):
    import fmpy
    from fmpy import read_model_description

    with open(fmu_path, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()[:16]
    root = os.path.join(tempfile.gettempdir(), f"fogmwd-campaign-fmu-{digest}")
    if not os.path.isdir(root):
        tmp = tempfile.mkdtemp(prefix=f"fogmwd-campaign-fmu-{digest}-", dir=tempfile.gettempdir())
        fmpy.extract(fmu_path, tmp)
        try:
            os.rename(tmp, root)
        except OSError:
            # Another worker renamed its copy first: use that one.
            import shutil

            shutil.rmtree(tmp, ignore_errors=True)
    return root, read_model_description(os.path.join(root, "modelDescription.xml"))


def _nan_row():
    row = {}
    for key in MAXIMA:
        row[f"max_{key}"] = math.nan
        row[f"max_after_{key}"] = math.nan
    for key in ERRORS:
        row[f"final_{key}"] = math.nan
        row[f"station_{key}"] = []
    row["station_md_m"] = []
    row["station_time_s"] = []
    row["samples"] = 0
    return row


def run_one(spec, fmu_path):
    """Simulates one run and returns its result row (see docs/campaigns.md for the columns).

    `spec`: {"run_key", "grade", "profile", "method", "method_name", "seed", "step",
    "parameters": {name: value}}.
    """
    started = time.perf_counter()
    row = {
        "run_key": spec["run_key"],
        "grade": spec["grade"],
        "profile": spec["profile"],
        "method": int(spec["method"]),
        "method_name": spec["method_name"],
        "seed": int(spec["seed"]),
        "step_s": float(spec["step"]),
        "parameters": spec["parameters_json"],
        **_nan_row(),
        "status": "ok",
        "error": "",
        "worker": f"{os.uname().nodename}:{os.getpid()}",
    }
    log = []
    try:
        row.update(_simulate(spec, fmu_path, log))
    except Exception as e:  # noqa: BLE001 - every run problem becomes a stored error row
        # The FMU's own logged message names the variable and its range; fmpy's exception only
        # says which call failed.
        logged = [m for (status, m) in log if status >= 2]  # fmi2Discard and worse
        detail = "; ".join(logged) if logged else ""
        row["status"] = "error"
        row["error"] = f"{type(e).__name__}: {e}" + (f" [FMU: {detail}]" if detail else "")
    row["run_time_s"] = time.perf_counter() - started
    return row


def _simulate(spec, fmu_path, log):
    from fmpy import calloc, free
    from fmpy.fmi2 import (
        FMU2Slave,
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )

    unzipped, md = _extracted(fmu_path)
    variables = {v.name: v for v in md.modelVariables}

    def logger(_env, _name, status, _category, message):
        log.append((status, message.decode(errors="replace")))

    callbacks = fmi2CallbackFunctions()
    # Keep the ctypes callback objects referenced for the instance's lifetime.
    keep = fmi2CallbackLoggerTYPE(logger)
    callbacks.logger = keep
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=f"run-{spec['run_key']}",
    )
    fmu.instantiate(callbacks=callbacks, loggingOn=False)
    try:
        start_values = {
            "method": int(spec["method"]),
            "source": 1,  # the built-in trajectory: truth, errors and maxima outputs
            "sensor.seed": int(spec["seed"]),
            **spec["parameters"],
        }
        duration = float(
            start_values.get("plan.duration", variables["plan.duration"].start)
        )
        fmu.setupExperiment(startTime=0.0, stopTime=duration)
        fmu.enterInitializationMode()
        for name, value in start_values.items():
            v = variables[name]
            ref = [v.valueReference]
            if v.type == "Real":
                fmu.setReal(ref, [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                fmu.setInteger(ref, [int(value)])
            elif v.type == "Boolean":
                fmu.setBoolean(ref, [bool(value)])
            else:
                fmu.setString(ref, [str(value)])
        fmu.exitInitializationMode()

        vr = lambda name: variables[name].valueReference  # noqa: E731
        err_refs = [vr(f"error.{s}") for s in ERRORS.values()]
        md_ref, drilling_ref = vr("truth.md"), vr("truth.drilling")
        stations = {key: [] for key in ERRORS}
        station_md, station_t = [], []
        # Communication points k·step (the last one the end of the run). The FMU integrates
        # every 100 Hz sample whatever the step, so the maxima do not depend on it; the step
        # only sets where the station errors are read: at the first communication point after
        # each pipe connection (drilling → stopped), while the string is at rest.
        step = float(spec["step"])
        n = max(1, math.ceil(duration / step - 1e-9))
        t = 0.0
        was_drilling = True
        for k in range(1, n + 1):
            t_next = duration if k == n else k * step
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
            t = t_next
            drilling = fmu.getBoolean([drilling_ref])[0]
            if was_drilling and not drilling:
                errs = fmu.getReal(err_refs)
                for key, x in zip(ERRORS, errs):
                    stations[key].append(x)
                station_md.append(fmu.getReal([md_ref])[0])
                station_t.append(t)
            was_drilling = drilling

        out = {}
        whole = fmu.getReal([vr(f"maxError.{s}") for s in MAXIMA.values()])
        after = fmu.getReal([vr(f"maxErrorAfterFirstConnection.{s}") for s in MAXIMA.values()])
        final = fmu.getReal(err_refs)
        for key, w, a in zip(MAXIMA, whole, after):
            out[f"max_{key}"] = w
            out[f"max_after_{key}"] = a
        for key, x in zip(ERRORS, final):
            out[f"final_{key}"] = x
            out[f"station_{key}"] = stations[key]
        out["station_md_m"] = station_md
        out["station_time_s"] = station_t
        out["samples"] = fmu.getInteger([vr("samples")])[0]
        fmu.terminate()
        return out
    finally:
        fmu.freeInstance()
