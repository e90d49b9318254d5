"""The FMU's field hole (the `scenario` and `field.*` parameters, docs/field.md) against
`fogmwd simulate --scenario field`: the same core code on the same draws, so bit for bit."""

import json
import sys

import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import read_model_description  # noqa: E402

from conftest import REPO  # noqa: E402

sys.path.insert(0, str(REPO))

DRILL = REPO / "target" / "fmu" / "DrillModel.fmu"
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
NAMES = [f"maxError.{v}" for v in MAXIMA.values()]
DURATION = 700.0


def run(fmu_path, **start):
    return fmpy.simulate_fmu(
        fmu_path,
        stop_time=DURATION,
        step_size=1.0,
        output_interval=1.0,
        output=NAMES + ["truth.md"],
        start_values={"plan.duration": DURATION, **start},
        validate=False,
    )[-1]


@pytest.mark.parametrize("method,code", [("m3", 3), ("m4", 4)])
def test_field_scenario_equals_the_cli_bit_for_bit(fmu_path, run_fogmwd, method, code):
    out = run_fogmwd("simulate", "--method", method, "--json", "--seed", "7", "--scenario",
                     "field", "--duration-s", DURATION).stdout
    native = json.loads(out)
    # The CLI ran the field hole: its parameters are in the output.
    assert native["field"]["shock_rate_per_h"] == 30.0
    native = native["methods"][method.upper()]
    last = run(fmu_path, method=code, **{"sensor.seed": 7, "scenario": 1})
    for key, var in MAXIMA.items():
        assert last[f"maxError.{var}"] == native[key], key
    ideal = run(fmu_path, method=code, **{"sensor.seed": 7})
    assert ideal["maxError.horizontal"] != last["maxError.horizontal"]


def test_custom_starts_at_the_preset_and_each_value_counts(fmu_path, run_fogmwd):
    field = run(fmu_path, method=3, scenario=1)
    custom = run(fmu_path, method=3, scenario=2)
    for name in NAMES:
        assert custom[name] == field[name], name
    depth_only = {f"field.{n}": 0.0 for n in (
        "misalignment.sigma", "misalignment.sagSigma", "tortuosity.curvature",
        "tortuosity.wavelength", "rotation.slidingFraction", "vibration.lateral", "vibration.rest", "shocks.rate", "rotation.rpm",
        "sensor.accelVre", "sensor.gyroG", "sensor.gyroGQuadrature")}
    custom = run(fmu_path, method=3, scenario=2, **depth_only)
    out = run_fogmwd("simulate", "--method", "m3", "--json", "--scenario", "field",
                     "--field-effects", "depth", "--duration-s", DURATION).stdout
    native = json.loads(out)["methods"]["M3"]
    for key, var in MAXIMA.items():
        assert custom[f"maxError.{var}"] == native[key], key
    assert custom["maxError.horizontal"] != field["maxError.horizontal"]


def test_every_field_parameter_is_declared_from_the_specs(fmu_path):
    md = read_model_description(fmu_path)
    by_name = {v.name: v for v in md.modelVariables}
    field = [v for v in md.modelVariables if v.name.startswith("field.")]
    assert len(field) == 19
    for v in field:
        assert v.causality == "parameter" and v.variability == "fixed", v.name
        assert v.unit and v.min is not None and v.max is not None, v.name
    assert float(by_name["field.depth.scaleSigma"].start) == 5.6e-4
    assert by_name["scenario"].declaredType.name == "Scenario"
    assert [i.name for i in by_name["scenario"].declaredType.items] == ["Ideal", "Field", "Custom"]


def test_a_bad_field_value_is_refused_naming_the_variable_and_its_range(fmu_path):
    messages = []

    def logger(_component, _instance, _status, _category, message):
        messages.append(message.decode())

    with pytest.raises(Exception):
        fmpy.simulate_fmu(fmu_path, stop_time=10.0, validate=False, logger=logger,
                          start_values={"scenario": 2, "field.shocks.rate": -1.0})
    assert any("field.shocks.rate" in m and "3600" in m for m in messages), messages


def test_the_drill_model_draws_the_same_depth_errors(run_fogmwd):
    if not DRILL.exists():
        run_fogmwd("fmu", "--model", "DrillModel", "--no-build")
    common = dict(stop_time=DURATION, step_size=1.0, output_interval=1.0, validate=False,
                  output=["tally.md", "truth.md", "connections"])
    ideal = fmpy.simulate_fmu(str(DRILL), start_values={"plan.duration": DURATION}, **common)[-1]
    field = fmpy.simulate_fmu(str(DRILL), start_values={"plan.duration": DURATION, "scenario": 1,
                                                        "field.seed": 7}, **common)[-1]
    assert ideal["connections"] == field["connections"] == 2
    assert abs(ideal["tally.md"] - ideal["truth.md"]) < 1e-9
    assert ideal["truth.md"] == field["truth.md"]
    # The depth errors: reference 0.35 m, scale 5.6e-4, stands 1 cm (1 sigma), so a few cm
    # to a metre, and not zero.
    assert 1e-4 < abs(field["tally.md"] - field["truth.md"]) < 2.0


def test_campaign_grids_take_the_scenario_and_field_parameters(fmu_path):
    import tomllib

    from campaign import grid

    md = read_model_description(fmu_path)
    head = 'seeds = { first = 1, count = 2 }\n[parameters]\n'
    parsed = grid.parse(tomllib.loads(head + 'scenario = 2\n"field.shocks.rate" = 60.0\n'), md)
    assert parsed["parameters"] == {"scenario": 2, "field.shocks.rate": 60.0}
    for bad, words in [('"field.shocks.rate" = -1.0', "0 to 3600"), ("scenario = 3", "0 to 2")]:
        with pytest.raises(grid.GridError, match=words):
            grid.parse(tomllib.loads(head + bad + "\n"), md)
