"""The FMU runs method M4 (issue 7) exactly as `fogmwd simulate --method m4` does."""

import json

import pytest

fmpy = pytest.importorskip("fmpy")

KEYS = {
    "horizontal_m": "horizontal",
    "vertical_m": "vertical",
    "inclination_deg": "inclination",
    "azimuth_deg": "azimuth",
}


def test_builtin_m4_maxima_equal_the_cli(run_fogmwd, fmu_path):
    native = json.loads(
        run_fogmwd("simulate", "--method", "m4", "--json", "--seed", "3", "--duration-s", 800).stdout
    )["methods"]["M4"]
    result = fmpy.simulate_fmu(
        fmu_path,
        stop_time=800.0,
        step_size=1.0,
        output_interval=1.0,
        output=[f"maxError.{v}" for v in KEYS.values()],
        start_values={"method": 4, "sensor.seed": 3, "plan.duration": 800.0},
        validate=False,
    )
    last = result[-1]
    for key, var in KEYS.items():
        assert last[f"maxError.{var}"] == native[key], key
    # M4 holds the along-hole position through the first stand (M3 cannot: docs/discussion.md).
    assert native["horizontal_m"] < 1.0

