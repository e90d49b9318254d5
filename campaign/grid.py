"""The campaign grid: a small TOML file expanded into runs (seeds × methods × grades × profiles).

The methods are the FMU's own (the items of its `method` enumeration), and every FMU parameter
a grid sets is checked against the FMU's own modelDescription.xml (name,
type, min/max), so the grid and the FMU cannot disagree on what is accepted; a bad grid is a
`GridError` whose message names the key or variable and what is accepted.
"""

import hashlib
import json
import math
import tomllib

from .worker import FmuMismatch, check_outputs, methods

TOP_KEYS = {"seeds", "methods", "step", "parameters", "grades", "profiles"}
# Set by the runner itself for every run: a grid may not set them.
RESERVED = {"method": "the grid's `methods`", "sensor.seed": "the grid's `seeds`",
            "source": "the campaign (always 1, the built-in trajectory)"}
# What each section may set: a sensor grade sets the sensor model, a well profile the built-in
# trajectory; `parameters` (applied to every run) anything else, e.g. the filter tuning.
SECTION_PREFIXES = {
    "grades": ("sensor.",),
    "profiles": ("initial.", "plan."),
    "parameters": ("",),
}
DEFAULT_STEP_S = 10.0
# FMU parameters renamed in version 0.2.0 (the same quantity has the same name in FogMwd and
# DrillModel): a grid may still use the old names until the next release. FMI 2.0 allows no
# second settable variable on one value reference, so the FMU itself knows only the new names.
RENAMED = {"trajectory.pipeLength": "plan.standLength", "trajectory.duration": "plan.duration"}


class GridError(ValueError):
    """A grid the campaign refuses; the message says what and what is accepted."""


def flatten(table, prefix=""):
    """TOML dotted keys (`sensor.gyro.noiseScale = 2`) arrive as nested tables: flatten them
    back into the FMU's structured names. Quoted keys (`"sensor.gyro.arw[1]" = …`) pass as is."""
    out = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, f"{name}."))
        else:
            out[RENAMED.get(name, name)] = value
    return out


def fmu_parameters(model_description):
    """{name: (type, min, max)} of the FMU's settable parameters."""
    params = {}
    for v in model_description.modelVariables:
        if v.causality != "parameter":
            continue
        lo = float(v.min) if v.min is not None else -math.inf
        hi = float(v.max) if v.max is not None else math.inf
        params[v.name] = (v.type, lo, hi)
    return params


def check_value(name, value, params, where):
    """The value converted to the parameter's type, or a GridError naming the accepted range."""
    if name in RESERVED:
        raise GridError(f"{where}: `{name}` is set by {RESERVED[name]}, not in the grid")
    if name not in params:
        raise GridError(
            f"{where}: unknown FMU parameter `{name}` (accepted: the FMU's parameters, "
            f"e.g. {', '.join(sorted(n for n in params if n not in RESERVED)[:6])}, …; "
            "see fmu/src/variables.rs)"
        )
    ty, lo, hi = params[name]
    rng = f"{lo:g} to {hi:g}"
    if ty == "Real":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise GridError(f"{where}: `{name}` = {value!r} is not a number (accepted: {rng})")
        value = float(value)
        if not (math.isfinite(value) and lo <= value <= hi):
            raise GridError(f"{where}: `{name}` = {value!r} is out of range (accepted: {rng})")
    elif ty in ("Integer", "Enumeration"):
        # An Enumeration (e.g. `scenario`) is set by its item's value, as fmi2SetInteger does.
        if isinstance(value, bool) or not isinstance(value, int):
            raise GridError(f"{where}: `{name}` = {value!r} is not an integer (accepted: {rng})")
        if not lo <= value <= hi:
            raise GridError(f"{where}: `{name}` = {value!r} is out of range (accepted: {rng})")
    elif ty == "Boolean":
        if not isinstance(value, bool):
            raise GridError(f"{where}: `{name}` = {value!r} is not true or false")
    elif not isinstance(value, str):
        raise GridError(f"{where}: `{name}` = {value!r} is not a string")
    return value


def _seeds(raw):
    if isinstance(raw, dict):
        unknown = set(raw) - {"first", "count"}
        if unknown or not {"first", "count"} <= set(raw):
            raise GridError("`seeds`: a table needs exactly `first` and `count` "
                            "(e.g. seeds = { first = 1, count = 200 })")
        first, count = raw["first"], raw["count"]
        if not all(isinstance(x, int) and not isinstance(x, bool) for x in (first, count)) \
                or count < 1 or first < 0 or first + count - 1 > 2**31 - 1:
            raise GridError("`seeds`: first ≥ 0 and count ≥ 1 integers with "
                            "first + count − 1 ≤ 2147483647 (sensor.seed's range)")
        return list(range(first, first + count))
    if isinstance(raw, list) and raw and all(
            isinstance(x, int) and not isinstance(x, bool) and 0 <= x <= 2**31 - 1 for x in raw):
        if len(set(raw)) != len(raw):
            raise GridError("`seeds`: a seed is listed twice")
        return list(raw)
    raise GridError("`seeds`: a list of integers 0 to 2147483647, or { first = N, count = N }")


def _methods(raw, known):
    """The method codes of a grid's `methods`; `known` is the FMU's {name: code}."""
    items = raw if isinstance(raw, list) else [raw]
    by_name = {name.upper(): code for name, code in known.items()}
    codes_known = sorted(known.values())
    out = []
    for m in items:
        if isinstance(m, str) and m.lower() == "all":
            codes = codes_known
        elif isinstance(m, str) and m.upper() in by_name:
            codes = [by_name[m.upper()]]
        elif isinstance(m, int) and not isinstance(m, bool) and m in codes_known:
            codes = [m]
        else:
            raise GridError(f"`methods`: {m!r} is not a method of the FMU (accepted: "
                            f"{', '.join(known)}, their codes {codes_known[0]} to "
                            f"{codes_known[-1]}, or \"all\")")
        out += [c for c in codes if c not in out]
    if not out:
        raise GridError("`methods`: at least one method")
    return out


def _section(grid, section, params):
    raw = grid.get(section)
    if raw is None:
        return {"default" if section == "grades" else "standard": {}}
    if not isinstance(raw, dict) or not raw or not all(isinstance(v, dict) for v in raw.values()):
        raise GridError(f"`{section}`: one table per entry, e.g. [{section}.NAME] "
                        "followed by FMU parameters (an empty table keeps the FMU's defaults)")
    out = {}
    for name, table in raw.items():
        values = {}
        for key, value in flatten(table).items():
            where = f"[{section}.{name}]"
            if not key.startswith(SECTION_PREFIXES[section]):
                raise GridError(f"{where}: `{key}` does not belong here (accepted: "
                                f"{' or '.join(p + '*' for p in SECTION_PREFIXES[section])} "
                                "parameters; others go in [parameters])")
            values[key] = check_value(key, value, params, where)
        out[name] = values
    return out


def load(path, model_description):
    """Reads and checks a grid file."""
    try:
        with open(path, "rb") as f:
            grid = tomllib.load(f)
    except FileNotFoundError:
        raise GridError(f"grid file {path} not found") from None
    except tomllib.TOMLDecodeError as e:
        raise GridError(f"grid file {path}: not valid TOML ({e})") from None
    return parse(grid, model_description)


def parse(grid, model_description):
    """Checks a grid (the parsed TOML) and returns its normalised form."""
    unknown = set(grid) - TOP_KEYS
    if unknown:
        raise GridError(f"unknown grid key(s) {', '.join(sorted(map(repr, unknown)))} "
                        f"(accepted: {', '.join(sorted(TOP_KEYS))})")
    params = fmu_parameters(model_description)
    try:
        known = methods(model_description)
        check_outputs(model_description)
    except FmuMismatch as e:
        raise GridError(str(e)) from None
    if "seeds" not in grid:
        raise GridError("`seeds` is required (e.g. seeds = { first = 1, count = 200 })")
    step = grid.get("step", DEFAULT_STEP_S)
    if isinstance(step, bool) or not isinstance(step, (int, float)) \
            or not (math.isfinite(step) and 0.01 <= step <= 1.0e7):
        raise GridError(f"`step` = {step!r}: the communication step in seconds "
                        "(accepted: 0.01 to 1e7)")
    common = grid.get("parameters", {})
    if not isinstance(common, dict):
        raise GridError("`parameters`: a table of FMU parameters applied to every run")
    common = {k: check_value(k, v, params, "[parameters]") for k, v in flatten(common).items()}
    return {
        "seeds": _seeds(grid["seeds"]),
        "methods": _methods(grid.get("methods", "M3"), known),
        "method_names": {code: name for name, code in known.items()},
        "step": float(step),
        "parameters": common,
        "grades": _section(grid, "grades", params),
        "profiles": _section(grid, "profiles", params),
        "guid": model_description.guid,
    }


def run_key(guid, grade, profile, method, seed, step, parameters):
    """A stable key for one run: the hash of everything that defines it, the FMU's GUID included
    (it hashes the variable table with its start values, so a changed default is a new run)."""
    text = json.dumps(
        {"guid": guid, "grade": grade, "profile": profile, "method": method, "seed": seed,
         "step": step, "parameters": parameters},
        sort_keys=True, separators=(",", ":"),
    )
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def expand(grid):
    """The runs of a checked grid, in a fixed order (grade, profile, method, seed)."""
    runs = []
    for grade, gvalues in grid["grades"].items():
        for profile, pvalues in grid["profiles"].items():
            parameters = {**grid["parameters"], **gvalues, **pvalues}
            pjson = json.dumps(parameters, sort_keys=True, separators=(",", ":"))
            for method in grid["methods"]:
                for seed in grid["seeds"]:
                    runs.append({
                        "run_key": run_key(grid["guid"], grade, profile, method, seed,
                                           grid["step"], parameters),
                        "grade": grade,
                        "profile": profile,
                        "method": method,
                        "method_name": grid["method_names"][method],
                        "seed": seed,
                        "step": grid["step"],
                        "parameters": parameters,
                        "parameters_json": pjson,
                    })
    return runs
