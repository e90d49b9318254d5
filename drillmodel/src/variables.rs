//! DrillModel's variable table (the one source of truth; `drillmodel/modelDescription.xml` is
//! generated from it and a test compares the checked-in file).
//!
//! The parameters are a drilling plan, each one a field of the core's
//! `fogmwd::scenario::TrajectoryParams` (named in the description); the tie-in parameters have
//! the names FogMwd uses for its own (`initial.*`, `sampleRate`), so a master sets one plan on
//! both. The outputs named as FogMwd's external-mode inputs (`imu.*`, `tally.md`, `drilling`)
//! wire to them name for name.

use fmi2::{variables, Start, Unit};

const INF: f64 = f64::INFINITY;

use Start::{None as NO, Real as R};

variables! {
    // ---- parameters: the tie-in (as FogMwd's initial.*) ----
    SAMPLE_RATE = "sampleRate", Real, Parameter, Fixed, "Hz", R(100.0), [1.0, 10000.0],
        "Sample rate of the ideal IMU signals (sample_rate_hz); set FogMwd's sampleRate to the same";
    INITIAL_LATITUDE = "initial.latitude", Real, Parameter, Fixed, "deg", R(35.0), [-89.0, 89.0],
        "Latitude of the tie-in (start_latitude_deg)";
    INITIAL_LONGITUDE = "initial.longitude", Real, Parameter, Fixed, "deg", R(116.0), [-180.0, 360.0],
        "Longitude of the tie-in (start_longitude_deg)";
    INITIAL_HEIGHT = "initial.height", Real, Parameter, Fixed, "m", R(-1000.0), [-12000.0, 9000.0],
        "Height of the tie-in above the WGS-84 ellipsoid (start_height_m)";
    INITIAL_INCLINATION = "initial.inclination", Real, Parameter, Fixed, "deg", R(20.0), [0.0, 180.0],
        "Inclination at the tie-in, 0 = straight down (start_inclination_deg)";
    INITIAL_AZIMUTH = "initial.azimuth", Real, Parameter, Fixed, "deg", R(180.0), [0.0, 360.0],
        "Azimuth at the tie-in, from true north clockwise (start_azimuth_deg)";
    INITIAL_TOOLFACE = "initial.toolface", Real, Parameter, Fixed, "deg", R(0.0), [-360.0, 360.0],
        "Toolface at the tie-in, from the high side (start_toolface_deg)";
    INITIAL_MD = "initial.md", Real, Parameter, Fixed, "m", R(0.0), [0.0, 20000.0],
        "Measured depth of the tie-in: tally.md and truth.md count from it";

    // ---- parameters: the plan ----
    BUILD_RATE = "plan.buildRate", Real, Parameter, Fixed, "deg/30m", R(30.0 / 142.0 * 30.0), [-30.0, 30.0],
        "Inclination change per 30 m of measured depth (build_rate_deg_per_30m; default: the paper's 20 to 50 deg over 142 m)";
    TURN_RATE = "plan.turnRate", Real, Parameter, Fixed, "deg/30m", R(0.0), [-30.0, 30.0],
        "Azimuth change per 30 m of measured depth (turn_rate_deg_per_30m)";
    RATE_OF_PENETRATION = "plan.rateOfPenetration", Real, Parameter, Fixed, "m/min", R(2.0), [0.001, 10.0],
        "Rate of penetration: speed along the hole while drilling a stand (speed_m_per_min)";
    STAND_LENGTH = "plan.standLength", Real, Parameter, Fixed, "m", R(10.0), [1.0, 50.0],
        "Length drilled between connections; a pipe connection (survey station) at the start of each stop (pipe_length_m)";
    CONNECTION_DURATION = "plan.connectionDuration", Real, Parameter, Fixed, "s", R(60.0), [0.0, 86400.0],
        "Duration of each stop for a connection (stop_duration_s; at least two sample periods, more than plan.rampDuration)";
    RAMP_DURATION = "plan.rampDuration", Real, Parameter, Fixed, "s", R(2.0), [0.0, 86400.0],
        "Duration of each start and stop of the string, a quintic ramp (ramp_duration_s; at least two sample periods, less than the stop and the drilling time per stand)";
    STRING_ROTATION = "plan.stringRotation", Real, Parameter, Fixed, "deg/s", R(0.0), [-720.0, 720.0],
        "Rotation of the tool about its axis, constant (toolface_rate_deg_per_s)";
    TOOLFACE_INDEX = "plan.toolfaceIndex", Real, Parameter, Fixed, "deg", R(0.0), [-360.0, 360.0],
        "Toolface indexing: the string is turned by this angle during every connection, 0 = none (toolface_index_deg)";
    TOOLFACE_INDEX_DURATION = "plan.toolfaceIndexDuration", Real, Parameter, Fixed, "s", R(20.0), [0.0, 86400.0],
        "Duration of each indexing turn, centred in the stop's zero-speed part (toolface_index_duration_s; at least two sample periods, at most plan.connectionDuration - plan.rampDuration)";
    DURATION = "plan.duration", Real, Parameter, Fixed, "s", R(5100.0), [1.0, 1.0e7],
        "Length of the plan (duration_s); stepping past it returns fmi2Discard";

    // ---- outputs: FogMwd's external-mode inputs, over the last communication step ----
    RATE_X = "imu.angularRate[1]", Real, Output, Continuous, "rad/s", NO, [-INF, INF],
        "Ideal body angular rate omega_ib^b, x: the mean over the last communication step (exactly the last sample's mean when the step is one sample)";
    RATE_Y = "imu.angularRate[2]", Real, Output, Continuous, "rad/s", NO, [-INF, INF],
        "Ideal body angular rate, y (the tool axis, down-hole), mean over the last step";
    RATE_Z = "imu.angularRate[3]", Real, Output, Continuous, "rad/s", NO, [-INF, INF],
        "Ideal body angular rate, z (the high side at toolface 0; y is the tool axis), mean over the last step";
    FORCE_X = "imu.specificForce[1]", Real, Output, Continuous, "m/s2", NO, [-INF, INF],
        "Ideal body specific force f^b, x (mean over the last step)";
    FORCE_Y = "imu.specificForce[2]", Real, Output, Continuous, "m/s2", NO, [-INF, INF],
        "Ideal body specific force, y (the tool axis, down-hole), mean over the last step";
    FORCE_Z = "imu.specificForce[3]", Real, Output, Continuous, "m/s2", NO, [-INF, INF],
        "Ideal body specific force, z (the high side at toolface 0; y is the tool axis), mean over the last step";
    TALLY_MD = "tally.md", Real, Output, Continuous, "m", NO, [-INF, INF],
        "Measured depth of the pipe tally: initial.md plus the stands drilled, changed at each connection";
    DRILLING = "drilling", Boolean, Output, Discrete, "", NO, [-INF, INF],
        "The string is moving at the end of the last step";
    ROP = "drilling.rop", Real, Output, Continuous, "m/s", NO, [-INF, INF],
        "The plan's rate of penetration (plan.rateOfPenetration in m/s), as the rig's set point for FogMwd's M4";
    CONNECTION = "connection", Boolean, Output, Discrete, "", NO, [-INF, INF],
        "A pipe connection (survey station) happened in the last step";
    CONNECTIONS = "connections", Integer, Output, Discrete, "", NO, [-INF, INF],
        "Pipe connections so far";
    SAMPLES = "samples", Integer, Output, Discrete, "", NO, [-INF, INF],
        "Samples generated since the start";

    // ---- outputs: the truth at the end of the last step ----
    TRUTH_LATITUDE = "truth.latitude", Real, Output, Continuous, "deg", NO, [-INF, INF], "True latitude";
    TRUTH_LONGITUDE = "truth.longitude", Real, Output, Continuous, "deg", NO, [-INF, INF], "True longitude";
    TRUTH_HEIGHT = "truth.height", Real, Output, Continuous, "m", NO, [-INF, INF], "True height above the WGS-84 ellipsoid";
    TRUTH_VEL_E = "truth.velocity[1]", Real, Output, Continuous, "m/s", NO, [-INF, INF], "True velocity, east";
    TRUTH_VEL_N = "truth.velocity[2]", Real, Output, Continuous, "m/s", NO, [-INF, INF], "True velocity, north";
    TRUTH_VEL_U = "truth.velocity[3]", Real, Output, Continuous, "m/s", NO, [-INF, INF], "True velocity, up";
    TRUTH_INCLINATION = "truth.inclination", Real, Output, Continuous, "deg", NO, [-INF, INF], "True inclination";
    TRUTH_AZIMUTH = "truth.azimuth", Real, Output, Continuous, "deg", NO, [-INF, INF], "True azimuth";
    TRUTH_TOOLFACE = "truth.toolface", Real, Output, Continuous, "deg", NO, [-INF, INF], "True toolface";
    TRUTH_MD = "truth.md", Real, Output, Continuous, "m", NO, [-INF, INF], "True measured depth drilled since the tie-in";
}

const fn unit(name: &'static str, m: i32, s: i32, rad: i32, factor: f64) -> Unit {
    Unit {
        name,
        kg: 0,
        m,
        s,
        rad,
        factor,
    }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Units used by the table (FMI 2.0 §2.2.2): the drilling units at the edges, SI inside.
const UNITS: &[Unit] = &[
    unit("Hz", 0, -1, 0, 1.0),
    unit("s", 0, 1, 0, 1.0),
    unit("m", 1, 0, 0, 1.0),
    unit("m/s", 1, -1, 0, 1.0),
    unit("m/min", 1, -1, 0, 1.0 / 60.0),
    unit("m/s2", 1, -2, 0, 1.0),
    unit("rad/s", 0, -1, 1, 1.0),
    unit("deg", 0, 0, 1, DEG),
    unit("deg/s", 0, -1, 1, DEG),
    unit("deg/30m", -1, 0, 1, DEG / 30.0),
];

/// Log categories (FMI 2.0 §2.2.4), the standard ones of the reference FMUs.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Pipe connections"),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusDiscard", "Calls that return fmi2Discard"),
    ("logStatusError", "Calls that return fmi2Error"),
    ("logStatusFatal", "Calls that return fmi2Fatal"),
    ("logAll", "Every message"),
];

const DESCRIPTION: fmi2::Description = fmi2::Description {
    model_identifier: "DrillModel",
    description: "Drilling model: a drilling plan (rate of penetration, build and turn rates, connections every stand, string rotation, toolface indexing at connections) turned into the bottom-hole assembly's true motion and ideal IMU signals for FogMwd's external inputs",
    generated_from: "drillmodel/src/variables.rs",
    units: UNITS,
    units_without_base: &[],
    log_categories: LOG_CATEGORIES,
    // The paper's standard well at the natural coupling step: one 100 Hz sample per step.
    default_experiment: (0.0, 5100.0, 0.01),
    variables: VARIABLES,
};

/// The GUID: a hash of the variable table's XML (FMI 2.0 §2.2.1).
pub fn guid() -> String {
    fmi2::description::guid(VARIABLES)
}

/// The complete `modelDescription.xml` (FMI 2.0 §2.2).
pub fn model_description() -> String {
    fmi2::description::model_description(&DESCRIPTION)
}

/// The value reference of a variable by name (for tests and tools).
pub fn value_reference(name: &str) -> Option<u32> {
    VARIABLES.iter().find(|v| v.name == name).map(|v| v.vr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_positions_and_names_are_unique() {
        fmi2::description::check_table(&DESCRIPTION).unwrap();
    }

    #[test]
    fn checked_in_model_description_is_the_generated_one() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription.xml");
        let on_disk = std::fs::read_to_string(path).unwrap_or_default();
        let generated = model_description();
        if on_disk != generated && std::env::var_os("FOGMWD_WRITE_MODEL_DESCRIPTION").is_some() {
            std::fs::write(path, &generated).unwrap();
            return;
        }
        assert!(
            on_disk == generated,
            "drillmodel/modelDescription.xml is out of date with drillmodel/src/variables.rs: \
             regenerate it with FOGMWD_WRITE_MODEL_DESCRIPTION=1 cargo test -p fogmwd-drillmodel"
        );
    }

    #[test]
    fn outputs_wire_to_fogmwd_inputs_by_name() {
        // The outputs FogMwd takes as external inputs are spelled as its inputs (the wiring
        // table of examples/coupled/master.py connects them name for name).
        for name in [
            "imu.angularRate[1]",
            "imu.angularRate[2]",
            "imu.angularRate[3]",
            "imu.specificForce[1]",
            "imu.specificForce[2]",
            "imu.specificForce[3]",
            "tally.md",
            "drilling",
            "drilling.rop",
        ] {
            assert!(value_reference(name).is_some(), "{name}");
        }
    }
}
