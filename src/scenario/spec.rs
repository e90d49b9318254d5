//! One spec per drilling-plan parameter: its FMU name, unit, accepted range, description and
//! default. [`TrajectoryParams::validate`](super::TrajectoryParams::validate) checks the ranges
//! here (the CLI's well flags go through it), [`TrajectoryParams::default`] takes the defaults,
//! and both FMUs (FogMwd's built-in source, DrillModel's plan) declare their variables from
//! them, so a quantity has one name, one unit and one range everywhere.
//!
//! A range here is the static envelope; the checks that depend on other parameters (ramps at
//! least two samples and shorter than a stop, indexing inside the stop, a reachable inclination)
//! stay in `validate`.

use crate::error::{check_range, ParamError};

/// One parameter of the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// The core's name: the `TrajectoryParams` field and the CLI flag (`--start-latitude-deg`).
    pub field: &'static str,
    /// The FMU variable's name (FMI 2.0 structured naming), the same in both FMUs.
    pub name: &'static str,
    /// The unit of the value (FMI unit name; the field's name carries the same).
    pub unit: &'static str,
    /// The accepted range, inclusive.
    pub min: f64,
    pub max: f64,
    pub default: f64,
    pub description: &'static str,
}

impl ParamSpec {
    /// The value in range, or the error naming the core field and the range.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        check_range(self.field, value, self.min, self.max, self.unit)
    }
}

const fn spec(
    field: &'static str,
    name: &'static str,
    unit: &'static str,
    [min, max]: [f64; 2],
    default: f64,
    description: &'static str,
) -> ParamSpec {
    ParamSpec {
        field,
        name,
        unit,
        min,
        max,
        default,
        description,
    }
}

pub const SAMPLE_RATE: ParamSpec = spec(
    "sample_rate_hz",
    "sampleRate",
    "Hz",
    [1.0, 10_000.0],
    100.0,
    "IMU sample rate: the FMU works in whole samples at this rate whatever the communication step (set the same on both FMUs)",
);
pub const START_LATITUDE: ParamSpec = spec(
    "start_latitude_deg",
    "initial.latitude",
    "deg",
    [-89.0, 89.0],
    35.0,
    "Latitude of the tie-in",
);
pub const START_LONGITUDE: ParamSpec = spec(
    "start_longitude_deg",
    "initial.longitude",
    "deg",
    [-180.0, 360.0],
    116.0,
    "Longitude of the tie-in",
);
pub const START_HEIGHT: ParamSpec = spec(
    "start_height_m",
    "initial.height",
    "m",
    [-12_000.0, 9_000.0],
    -1000.0,
    "Height of the tie-in above the WGS-84 ellipsoid",
);
pub const START_INCLINATION: ParamSpec = spec(
    "start_inclination_deg",
    "initial.inclination",
    "deg",
    [0.0, 180.0],
    20.0,
    "Inclination at the tie-in (0 = straight down)",
);
pub const START_AZIMUTH: ParamSpec = spec(
    "start_azimuth_deg",
    "initial.azimuth",
    "deg",
    [0.0, 360.0],
    180.0,
    "Azimuth at the tie-in (from true north, clockwise)",
);
pub const START_TOOLFACE: ParamSpec = spec(
    "start_toolface_deg",
    "initial.toolface",
    "deg",
    [-360.0, 360.0],
    0.0,
    "Toolface at the tie-in (from the high side)",
);
/// Not a `TrajectoryParams` field (the trajectory counts depth from 0): where the tally starts.
pub const TIE_IN_MD: ParamSpec = spec(
    "tie_in_md_m",
    "initial.md",
    "m",
    [0.0, 20_000.0],
    0.0,
    "Measured depth of the tie-in: the tally and the measured depths count from it",
);
pub const BUILD_RATE: ParamSpec = spec(
    "build_rate_deg_per_30m",
    "plan.buildRate",
    "deg/30m",
    [-30.0, 30.0],
    30.0 / 142.0 * 30.0,
    "Inclination change per 30 m of measured depth (default: the paper's 20 to 50 deg over 142 m)",
);
pub const TURN_RATE: ParamSpec = spec(
    "turn_rate_deg_per_30m",
    "plan.turnRate",
    "deg/30m",
    [-30.0, 30.0],
    0.0,
    "Azimuth change per 30 m of measured depth",
);
pub const RATE_OF_PENETRATION: ParamSpec = spec(
    "speed_m_per_min",
    "plan.rateOfPenetration",
    "m/min",
    [0.001, 10.0],
    2.0,
    "Rate of penetration: speed along the hole while drilling a stand",
);
pub const STAND_LENGTH: ParamSpec = spec(
    "pipe_length_m",
    "plan.standLength",
    "m",
    [1.0, 50.0],
    10.0,
    "Length drilled between connections; a pipe connection (survey station) at the start of each stop",
);
pub const CONNECTION_DURATION: ParamSpec = spec(
    "stop_duration_s",
    "plan.connectionDuration",
    "s",
    [0.0, 86_400.0],
    60.0,
    "Duration of each stop for a connection (at least two sample periods, more than plan.rampDuration)",
);
pub const RAMP_DURATION: ParamSpec = spec(
    "ramp_duration_s",
    "plan.rampDuration",
    "s",
    [0.0, 86_400.0],
    2.0,
    "Duration of each start and stop of the string, a quintic ramp (at least two sample periods, less than the stop and the drilling time per stand)",
);
pub const STRING_ROTATION: ParamSpec = spec(
    "toolface_rate_deg_per_s",
    "plan.stringRotation",
    "deg/s",
    [-720.0, 720.0],
    0.0,
    "Rotation of the tool about its axis, constant",
);
pub const TOOLFACE_INDEX: ParamSpec = spec(
    "toolface_index_deg",
    "plan.toolfaceIndex",
    "deg",
    [-360.0, 360.0],
    0.0,
    "Toolface indexing: the string is turned by this angle during every connection, 0 = none",
);
pub const TOOLFACE_INDEX_DURATION: ParamSpec = spec(
    "toolface_index_duration_s",
    "plan.toolfaceIndexDuration",
    "s",
    [0.0, 86_400.0],
    20.0,
    "Duration of each indexing turn, centred in the stop's zero-speed part (at least two sample periods, at most plan.connectionDuration - plan.rampDuration)",
);
pub const DURATION: ParamSpec = spec(
    "duration_s",
    "plan.duration",
    "s",
    [1.0, 1.0e7],
    5100.0,
    "Length of the plan; stepping past it returns fmi2Discard",
);

/// Every spec, in the order of `TrajectoryParams`'s fields (and the tie-in depth).
pub const ALL: [ParamSpec; 18] = [
    SAMPLE_RATE,
    START_LATITUDE,
    START_LONGITUDE,
    START_HEIGHT,
    START_INCLINATION,
    START_AZIMUTH,
    START_TOOLFACE,
    TIE_IN_MD,
    BUILD_RATE,
    TURN_RATE,
    RATE_OF_PENETRATION,
    STAND_LENGTH,
    CONNECTION_DURATION,
    RAMP_DURATION,
    STRING_ROTATION,
    TOOLFACE_INDEX,
    TOOLFACE_INDEX_DURATION,
    DURATION,
];

/// The spec of a core field, for renaming its errors to FMU variables.
pub fn by_field(field: &str) -> Option<&'static ParamSpec> {
    ALL.iter().find(|s| s.field == field)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_defaults_in_range() {
        for (i, s) in ALL.iter().enumerate() {
            assert!(s.min <= s.default && s.default <= s.max, "{}", s.field);
            assert!(s.check(s.default).is_ok());
            for t in &ALL[i + 1..] {
                assert!(s.field != t.field && s.name != t.name, "{}", s.field);
            }
        }
    }

    #[test]
    fn a_value_out_of_range_names_the_field_and_the_range() {
        let e = STAND_LENGTH.check(0.5).unwrap_err();
        assert_eq!(e.name, "pipe_length_m");
        assert!(e.accepted.contains("1 to 50 m"), "{e}");
        assert!(STAND_LENGTH.check(f64::NAN).is_err());
    }
}
