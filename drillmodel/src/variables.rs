//! DrillModel's variable table (the one source of truth; `drillmodel/modelDescription.xml` is
//! generated from it and a test compares the checked-in file).
//!
//! The parameters are a drilling plan, each one a field of the core's
//! `fogmwd::scenario::TrajectoryParams`, declared from the core's parameter specs
//! (`fogmwd::scenario::spec`: name, unit, range, default, description), as FogMwd declares the
//! ones it shares (`initial.*`, `sampleRate`, `plan.standLength`, `plan.duration`), so a master
//! sets one plan on both under the same names. The outputs named as FogMwd's external-mode inputs (`imu.*`, `tally.md`, `drilling.*`)
//! wire to them name for name.

use fmi2::description::units;
use fmi2::{variables, EnumItem, Enumeration, Start, Unit};
use fogmwd::scenario::field as F;
use fogmwd::scenario::spec as P;

const INF: f64 = f64::INFINITY;

use Start::{Integer as I, None as NO};

variables! {
    // ---- parameters: the tie-in (as FogMwd's) and the plan, from the core's specs ----
    SAMPLE_RATE = spec P::SAMPLE_RATE, Parameter, Fixed;
    INITIAL_LATITUDE = spec P::START_LATITUDE, Parameter, Fixed;
    INITIAL_LONGITUDE = spec P::START_LONGITUDE, Parameter, Fixed;
    INITIAL_HEIGHT = spec P::START_HEIGHT, Parameter, Fixed;
    INITIAL_INCLINATION = spec P::START_INCLINATION, Parameter, Fixed;
    INITIAL_AZIMUTH = spec P::START_AZIMUTH, Parameter, Fixed;
    INITIAL_TOOLFACE = spec P::START_TOOLFACE, Parameter, Fixed;
    INITIAL_MD = spec P::TIE_IN_MD, Parameter, Fixed;
    BUILD_RATE = spec P::BUILD_RATE, Parameter, Fixed;
    TURN_RATE = spec P::TURN_RATE, Parameter, Fixed;
    RATE_OF_PENETRATION = spec P::RATE_OF_PENETRATION, Parameter, Fixed;
    STAND_LENGTH = spec P::STAND_LENGTH, Parameter, Fixed;
    CONNECTION_DURATION = spec P::CONNECTION_DURATION, Parameter, Fixed;
    RAMP_DURATION = spec P::RAMP_DURATION, Parameter, Fixed;
    STRING_ROTATION = spec P::STRING_ROTATION, Parameter, Fixed;
    TOOLFACE_INDEX = spec P::TOOLFACE_INDEX, Parameter, Fixed;
    TOOLFACE_INDEX_DURATION = spec P::TOOLFACE_INDEX_DURATION, Parameter, Fixed;
    DURATION = spec P::DURATION, Parameter, Fixed;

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
    DRILLING = "drilling.active", Boolean, Output, Discrete, "", NO, [-INF, INF],
        "The string is moving at the end of the last step (named drilling before version 0.2.0: a name may not be both a variable and the parent of drilling.rop)";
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
    // Appended, so that the value references above stay what they were.
    // ---- the field hole (docs/field.md): the scenario and every field parameter ----
    SCENARIO = "scenario", Integer, Parameter, Fixed, "", I(0), [0.0, 2.0],
        "The hole: an item of the Scenario type (Ideal, Field = the preset of fogmwd --scenario field, Custom = the field.* values); FogMwd draws it from sensor.seed (as fogmwd simulate --seed), DrillModel from field.seed";
    FIELD_SEED = "field.seed", Integer, Parameter, Fixed, "", I(1), [0.0, 2147483647.0],
        "Seed of the field effects' draws (FogMwd's built-in trajectory draws them from its sensor.seed)";
    FIELD_DEPTH_SCALE = field F::DEPTH_SCALE, Parameter, Fixed;
    FIELD_DEPTH_STRETCH = field F::DEPTH_STRETCH, Parameter, Fixed;
    FIELD_DEPTH_REFERENCE = field F::DEPTH_REFERENCE, Parameter, Fixed;
    FIELD_STAND_TALLY = field F::STAND_TALLY, Parameter, Fixed;
    FIELD_MISALIGNMENT = field F::MISALIGNMENT, Parameter, Fixed;
    FIELD_SAG = field F::SAG, Parameter, Fixed;
    FIELD_TORTUOSITY = field F::TORTUOSITY, Parameter, Fixed;
    FIELD_TORTUOSITY_WAVELENGTH = field F::TORTUOSITY_WAVELENGTH, Parameter, Fixed;
    FIELD_VIBRATION_LATERAL = field F::VIBRATION_LATERAL, Parameter, Fixed;
    FIELD_VIBRATION_REST = field F::VIBRATION_REST, Parameter, Fixed;
    FIELD_SHOCK_RATE = field F::SHOCK_RATE, Parameter, Fixed;
    FIELD_SHOCK_AXIAL = field F::SHOCK_AXIAL, Parameter, Fixed;
    FIELD_SHOCK_LATERAL = field F::SHOCK_LATERAL, Parameter, Fixed;
    FIELD_ROTARY_SPEED = field F::ROTARY_SPEED, Parameter, Fixed;
    FIELD_SLIDING_FRACTION = field F::SLIDING_FRACTION, Parameter, Fixed;
    FIELD_ACCEL_VRE = field F::ACCEL_VRE, Parameter, Fixed;
    FIELD_GYRO_G_SENSITIVITY = field F::GYRO_G_SENSITIVITY, Parameter, Fixed;
    FIELD_GYRO_G_QUADRATURE = field F::GYRO_G_QUADRATURE, Parameter, Fixed;
    FIELD_GYRO_G_COMPENSATION = field F::GYRO_G_COMPENSATION, Parameter, Fixed;
    // ---- outputs: the vibration FogMwd's sensors respond to (its external-mode inputs) ----
    VIBRATION_MS_X = "imu.vibrationMeanSquare[1]", Real, Output, Continuous, "m2/s4", NO, [-INF, INF],
        "Mean square of the vibratory acceleration (the vibration's tones and the shocks) along body x, the mean over the last step's samples of each sample's: what a pendulous accelerometer rectifies";
    VIBRATION_MS_Y = "imu.vibrationMeanSquare[2]", Real, Output, Continuous, "m2/s4", NO, [-INF, INF],
        "Mean square of the vibratory acceleration along body y (the tool axis), mean over the last step";
    VIBRATION_MS_Z = "imu.vibrationMeanSquare[3]", Real, Output, Continuous, "m2/s4", NO, [-INF, INF],
        "Mean square of the vibratory acceleration along body z, mean over the last step";
}

/// The `Scenario` enumeration's items: the core's FMU scenarios, in code order.
const SCENARIO_ITEMS: [EnumItem; 3] = {
    let s = F::FMU_SCENARIOS;
    [
        EnumItem {
            name: s[0].0,
            description: s[0].1,
        },
        EnumItem {
            name: s[1].0,
            description: s[1].1,
        },
        EnumItem {
            name: s[2].0,
            description: s[2].1,
        },
    ]
};

/// The `Scenario` type of the `scenario` parameter.
const SCENARIO_TYPE: Enumeration = Enumeration {
    type_name: "Scenario",
    description: "Which hole the built-in trajectory drills (docs/field.md)",
    variable: "scenario",
    items: &SCENARIO_ITEMS,
};

/// Units used by the table (FMI 2.0 §2.2.2): the drilling units at the edges, SI inside.
const UNITS: &[Unit] = &[
    units::ONE,
    units::HZ,
    units::S,
    units::M,
    units::M_PER_S,
    units::M_PER_MIN,
    units::M_PER_S2,
    units::M2_PER_S4,
    units::RAD_PER_S,
    units::DEG,
    units::DEG_PER_S,
    units::DEG_PER_30M,
    units::PER_M,
    units::RAD_PER_M,
    units::PER_H,
    units::G,
    units::RPM,
    units::UG_PER_G2,
    units::DEG_PER_H_PER_G,
];

pub const DESCRIPTION: fmi2::Description = fmi2::Description {
    model_identifier: "DrillModel",
    description: "Drilling model: a drilling plan (rate of penetration, build and turn rates, connections every stand, string rotation, toolface indexing at connections) turned into the bottom-hole assembly's true motion and ideal IMU signals for FogMwd's external inputs",
    generated_from: "drillmodel/src/variables.rs",
    units: UNITS,
    units_without_base: &[],
    log_categories: &fmi2::description::log_categories("Pipe connections"),
    // The paper's standard well at the natural coupling step: one 100 Hz sample per step.
    default_experiment: (0.0, 5100.0, 0.01),
    variables: VARIABLES,
    enumerations: &[SCENARIO_TYPE],
    checked_in: "modelDescription.xml",
};

/// The GUID: a hash of the variable table's XML (FMI 2.0 §2.2.1).
pub fn guid() -> String {
    fmi2::description::guid(&DESCRIPTION)
}

/// The complete `modelDescription.xml` (FMI 2.0 §2.2).
pub fn model_description() -> String {
    fmi2::description::model_description(&DESCRIPTION)
}

/// The value reference of a variable by name (for tests and tools).
pub fn value_reference(name: &str) -> Option<u32> {
    VARIABLES.iter().find(|v| v.name == name).map(|v| v.vr)
}

fmi2::description_tests!(DESCRIPTION);

#[cfg(test)]
mod tests {
    use super::*;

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
            "drilling.active",
            "drilling.rop",
            "imu.vibrationMeanSquare[1]",
            "imu.vibrationMeanSquare[2]",
            "imu.vibrationMeanSquare[3]",
        ] {
            assert!(value_reference(name).is_some(), "{name}");
        }
    }
}
