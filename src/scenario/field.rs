//! Field effects: what a real hole, a real drill string and a real pipe tally add to the ideal
//! well (docs/field.md). Each effect is a group of documented parameters with its typical field
//! value; [`FieldParams::ideal`] (every magnitude 0) is the paper's ideal hole, [`FieldParams::field`]
//! is the `--scenario field` preset, and [`FieldParams::only`] keeps the chosen effects of a
//! preset (the degradation table's "each effect alone").
//!
//! The magnitudes are 1σ of quantities drawn once per run from the run's seed (systematic terms)
//! or per stand (random terms), after the industry's gyro-MWD error budget (ISCWSA / OWSG
//! `GYRO-MWD`, whose term names are cited beside each parameter), unless the parameter says it is
//! a deterministic level.

use super::spec::ParamSpec;
use crate::error::ParamError;
use std::fmt;
use std::str::FromStr;

/// Random streams of the field effects' draws, all of the trajectory's field seed (the sensor
/// model's and the simulation's streams are below 0x100, [`crate::sensor`]): one per drawn
/// quantity, so switching one effect on never changes what another draws.
pub(crate) mod stream {
    pub const DEPTH_REFERENCE: u64 = 0x210;
    pub const DEPTH_SCALE: u64 = 0x211;
    pub const DEPTH_STRETCH: u64 = 0x212;
    pub const STAND_TALLY: u64 = 0x213;
    /// Accelerometer rectification coefficients (three axes).
    pub const ACCEL_VRE: u64 = 0x220;
    /// FOG g-sensitivity: in-phase (three) and quadrature (six) coefficients.
    pub const GYRO_G: u64 = 0x221;
    pub const GYRO_G_QUADRATURE: u64 = 0x222;
    /// Shock arrivals: one stream per time slot, this plus the slot's index.
    pub const SHOCK_SLOTS: u64 = 0x2_0000_0000;
}

/// One field effect: a group of parameters switched on and off together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FieldEffect {
    /// The rig's depth against the true along-hole depth: scale, stretch, reference, per stand.
    Depth,
    /// The tool axis against the hole axis: two constant angles and the BHA's sag.
    Misalignment,
    /// The hole wanders between stations: the minimum-curvature arc is not the hole.
    Tortuosity,
    /// Drilling vibration at field levels (the [`super::vibration`] model's levels).
    Vibration,
    /// Axial and lateral shocks while drilling.
    Shocks,
    /// Rotary drilling (string rotation) for some stands, sliding for the others.
    Rotation,
    /// The sensors' response to vibration: accelerometer rectification, FOG g-sensitivity.
    SensorVibration,
}

impl FieldEffect {
    pub const ALL: [FieldEffect; 7] = [
        FieldEffect::Depth,
        FieldEffect::Misalignment,
        FieldEffect::Tortuosity,
        FieldEffect::Vibration,
        FieldEffect::Shocks,
        FieldEffect::Rotation,
        FieldEffect::SensorVibration,
    ];

    /// The name in `--field-effects` lists and tables.
    pub const fn name(self) -> &'static str {
        match self {
            FieldEffect::Depth => "depth",
            FieldEffect::Misalignment => "misalignment",
            FieldEffect::Tortuosity => "tortuosity",
            FieldEffect::Vibration => "vibration",
            FieldEffect::Shocks => "shocks",
            FieldEffect::Rotation => "rotation",
            FieldEffect::SensorVibration => "sensor-vibration",
        }
    }

    pub fn names() -> String {
        FieldEffect::ALL.map(FieldEffect::name).join(", ")
    }

    /// Parses a comma-separated list (`depth,misalignment`; `all` for every effect).
    pub fn parse_list(s: &str) -> Result<Vec<FieldEffect>, ParamError> {
        if s.trim() == "all" {
            return Ok(FieldEffect::ALL.to_vec());
        }
        let mut out = Vec::new();
        for item in s.split(',').map(str::trim).filter(|x| !x.is_empty()) {
            let e: FieldEffect = item.parse()?;
            if !out.contains(&e) {
                out.push(e);
            }
        }
        out.sort();
        Ok(out)
    }
}

impl fmt::Display for FieldEffect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for FieldEffect {
    type Err = ParamError;
    fn from_str(s: &str) -> Result<Self, ParamError> {
        FieldEffect::ALL
            .into_iter()
            .find(|e| e.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                ParamError::new(
                    "field_effects",
                    s,
                    format!("one of {} (or all)", FieldEffect::names()),
                )
            })
    }
}

/// One field parameter: its spec (name, unit, range; `default` is the ideal hole's value), its
/// value in the field preset, and the effect it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSpec {
    pub spec: ParamSpec,
    pub field_value: f64,
    pub effect: FieldEffect,
}

const fn field_spec(
    effect: FieldEffect,
    field: &'static str,
    name: &'static str,
    unit: &'static str,
    [min, max]: [f64; 2],
    field_value: f64,
    description: &'static str,
) -> FieldSpec {
    FieldSpec {
        spec: ParamSpec {
            field,
            name,
            unit,
            min,
            max,
            default: 0.0,
            description,
        },
        field_value,
        effect,
    }
}

macro_rules! field_params {
    ($($konst:ident . $member:ident = $effect:ident, $unit:literal, [$min:expr, $max:expr], $value:expr, $name:literal, $desc:literal;)*) => {
        $(pub const $konst: FieldSpec = field_spec(
            FieldEffect::$effect, stringify!($member), $name, $unit, [$min, $max], $value, $desc,
        );)*

        /// Every field parameter, in declaration order.
        pub const SPECS: &[FieldSpec] = &[$($konst),*];

        /// The field effects' magnitudes; units are in the names. [`Default`] is the ideal hole.
        #[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct FieldParams {
            $(pub $member: f64,)*
        }

        impl FieldParams {
            /// Every magnitude 0: the paper's ideal hole.
            pub const fn ideal() -> Self {
                FieldParams { $($member: 0.0,)* }
            }

            /// The `--scenario field` preset: every effect at its typical field value.
            pub const fn field() -> Self {
                FieldParams { $($member: $konst.field_value,)* }
            }

            /// Each parameter with its spec and value.
            pub fn values(&self) -> [(FieldSpec, f64); SPECS.len()] {
                [$(($konst, self.$member)),*]
            }

            fn value_mut(&mut self, field: &str) -> Option<&mut f64> {
                match field {
                    $(stringify!($member) => Some(&mut self.$member),)*
                    _ => None,
                }
            }
        }
    };
}

// The values: OWSG GYRO-MWD term (1σ) where one exists, else the cited typical level.
field_params! {
    DEPTH_SCALE.depth_scale_sigma = Depth, "1", [0.0, 0.01], 5.6e-4, "field.depth.scaleSigma",
        "Depth scale factor error, 1 sigma, drawn per run (OWSG DSFS 5.6e-4): the tally's MD is (1 + s) times the true MD";
    DEPTH_STRETCH.depth_stretch_sigma_per_m = Depth, "1/m", [0.0, 1e-5], 2.5e-7, "field.depth.stretchSigma",
        "Pipe stretch and thermal elongation, 1 sigma, drawn per run (OWSG DSTG 2.5e-7 /m): a depth error of k x MD x TVD";
    DEPTH_REFERENCE.depth_reference_sigma_m = Depth, "m", [0.0, 5.0], 0.35, "field.depth.referenceSigma",
        "Depth reference error, 1 sigma, drawn per run (OWSG DRFR 0.35 m): every tally depth offset by the same amount";
    STAND_TALLY.stand_tally_sigma_m = Depth, "m", [0.0, 0.5], 0.01, "field.depth.standSigma",
        "Measurement error of each stand in the tally, 1 sigma, drawn per stand (a steel tape on a stand: about 1 cm)";
    MISALIGNMENT.misalignment_sigma_deg = Misalignment, "deg", [0.0, 2.0], 0.1, "field.misalignment.sigma",
        "Tool-to-hole misalignment, 1 sigma of each of two constant angles, drawn per run (OWSG XYM1, XYM2 0.1 deg)";
    SAG.sag_sigma_deg = Misalignment, "deg", [0.0, 2.0], 0.2, "field.misalignment.sagSigma",
        "BHA sag at 90 deg inclination, 1 sigma, drawn per run (OWSG SAGE 0.2 deg): the tool axis droops below the hole axis, growing with inclination";
    TORTUOSITY.tortuosity_rad_per_m = Tortuosity, "rad/m", [0.0, 0.01], 5.73e-4, "field.tortuosity.curvature",
        "RMS curvature of the hole's wander about the planned arc between stations (OWSG XCL tortuosity 0.000573 rad/m, 1 deg per 100 ft)";
    TORTUOSITY_WAVELENGTH.tortuosity_wavelength_m = Tortuosity, "m", [0.0, 100.0], 5.0, "field.tortuosity.wavelength",
        "Typical wavelength of the wander along the hole (spiralling holes: a few metres)";
    VIBRATION_LATERAL.vibration_lateral_m_s = Vibration, "m/s", [0.0, 1.0], 0.005, "field.vibration.lateral",
        "RMS lateral velocity of the tool while drilling (the filter's NHC noise level)";
    VIBRATION_REST.vibration_rest_m_s = Vibration, "m/s", [0.0, 1.0], 0.001, "field.vibration.rest",
        "RMS velocity of the tool at rest: mud pumps, a string never quite still (the ZUPT's noise level)";
    SHOCK_RATE.shock_rate_per_h = Shocks, "1/h", [0.0, 3600.0], 30.0, "field.shocks.rate",
        "Mean rate of shocks while drilling (Poisson)";
    SHOCK_AXIAL.shock_axial_g = Shocks, "g", [0.0, 100.0], 5.0, "field.shocks.axial",
        "Peak axial acceleration of a shock, 1 sigma";
    SHOCK_LATERAL.shock_lateral_g = Shocks, "g", [0.0, 100.0], 10.0, "field.shocks.lateral",
        "Peak lateral acceleration of a shock, 1 sigma";
    ROTARY_SPEED.rotary_rpm = Rotation, "rpm", [0.0, 300.0], 80.0, "field.rotation.rpm",
        "String rotation while rotary drilling (60 to 120 rpm is typical)";
    SLIDING_FRACTION.sliding_fraction = Rotation, "1", [0.0, 1.0], 0.5, "field.rotation.slidingFraction",
        "Fraction of the stands drilled sliding (no string rotation); the others are rotated";
    ACCEL_VRE.accel_vre_ug_per_g2 = SensorVibration, "ug/g2", [0.0, 1000.0], 20.0, "field.sensor.accelVre",
        "Accelerometer vibration rectification coefficient, 1 sigma per axis (quartz pendulous accelerometers: tens of ug/g2)";
    GYRO_G_SENSITIVITY.gyro_g_sensitivity_deg_per_h_per_g = SensorVibration, "deg/h/g", [0.0, 10.0], 0.4, "field.sensor.gyroG",
        "FOG g-sensitivity (mass unbalance), in-phase part: 1 sigma of each gyro's coefficient to the specific force along its own axis, drawn per run (OWSG GXY-G1 0.4 deg/h per g)";
    GYRO_G_QUADRATURE.gyro_g_quadrature_deg_per_h_per_g = SensorVibration, "deg/h/g", [0.0, 10.0], 1.0, "field.sensor.gyroGQuadrature",
        "FOG g-sensitivity, quadrature part: 1 sigma of each of the six cross-axis coefficients, drawn per run (OWSG GXY-G4 1.0 deg/h per g)";
    GYRO_G_COMPENSATION.gyro_g_compensation = SensorVibration, "1", [0.0, 1.0], 0.0, "field.sensor.gyroGCompensation",
        "Fraction of the FOG g-sensitivity the DSP removes with a calibrated coefficient from the measured specific force (0 = none, the preset: OWSG's figures are a calibrated tool's residual; 0.9 = a coefficient known to 10 %)";
}

impl Default for FieldParams {
    fn default() -> Self {
        Self::ideal()
    }
}

impl FieldParams {
    /// This preset with only `effects` kept (the others' magnitudes 0).
    pub fn only(&self, effects: &[FieldEffect]) -> Self {
        let mut out = *self;
        for (spec, _) in self.values() {
            if !effects.contains(&spec.effect) {
                *out.value_mut(spec.spec.field).expect("own field") = 0.0;
            }
        }
        out
    }

    /// The effects with any non-zero magnitude.
    pub fn effects(&self) -> Vec<FieldEffect> {
        let mut out: Vec<FieldEffect> = self
            .values()
            .iter()
            .filter(|(_, v)| *v != 0.0)
            .map(|(s, _)| s.effect)
            .collect();
        out.dedup();
        out
    }

    pub fn is_ideal(&self) -> bool {
        *self == Self::ideal()
    }

    /// Sets one parameter by its core name (`depth_scale_sigma`), checked against its range.
    pub fn set(&mut self, field: &str, value: f64) -> Result<(), ParamError> {
        let spec = SPECS
            .iter()
            .find(|s| s.spec.field == field)
            .ok_or_else(|| {
                let names: Vec<_> = SPECS.iter().map(|s| s.spec.field).collect();
                ParamError::new("field", field, format!("one of {}", names.join(", ")))
            })?;
        spec.spec.check(value)?;
        *self.value_mut(field).expect("own field") = value;
        Ok(())
    }

    /// Every magnitude in its range; the error names the first offender.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (spec, value) in self.values() {
            spec.spec.check(value)?;
        }
        Ok(())
    }
}

/// Which hole the run is in: the CLI's `--scenario` and the FMU's `scenario`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Scenario {
    /// The paper's ideal hole (no field effects).
    Ideal,
    /// Every field effect at its typical value ([`FieldParams::field`]).
    Field,
}

impl Scenario {
    pub const ALL: [Scenario; 2] = [Scenario::Ideal, Scenario::Field];

    pub const fn name(self) -> &'static str {
        match self {
            Scenario::Ideal => "ideal",
            Scenario::Field => "field",
        }
    }

    pub const fn params(self) -> FieldParams {
        match self {
            Scenario::Ideal => FieldParams::ideal(),
            Scenario::Field => FieldParams::field(),
        }
    }
}

impl FromStr for Scenario {
    type Err = ParamError;
    fn from_str(s: &str) -> Result<Self, ParamError> {
        Scenario::ALL
            .into_iter()
            .find(|x| x.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| ParamError::new("scenario", s, "one of ideal, field"))
    }
}

/// The table of every field parameter (docs/field.md, "The field preset"): its names, unit,
/// range, preset value and source, from the specs.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| effect | parameter (`--field`) | FMU parameter | unit | range | preset | what it is, and its source |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for s in SPECS {
        let p = &s.spec;
        out += &format!(
            "| {} | `{}` | `{}` | {} | {} to {} | {} | {} |\n",
            s.effect, p.field, p.name, p.unit, p.min, p.max, s.field_value, p.description
        );
    }
    out
}

/// The FMUs' `scenario` parameter: its items in code order (name, description).
pub const FMU_SCENARIOS: [(&str, &str); 3] = [
    ("Ideal", "The paper's ideal hole: every field magnitude 0"),
    (
        "Field",
        "Every field effect at its preset value (fogmwd --scenario field)",
    ),
    (
        "Custom",
        "The field.* parameters' values (they start at the preset's)",
    ),
];

/// The field parameters of the FMUs' scenario `code`; Custom takes `custom(i)`, the value of
/// `SPECS[i]`'s FMU parameter. The error names the FMU parameter and its range.
pub fn fmu_params(code: i32, custom: impl Fn(usize) -> f64) -> Result<FieldParams, ParamError> {
    match code {
        0 => Ok(FieldParams::ideal()),
        1 => Ok(FieldParams::field()),
        2 => {
            let mut p = FieldParams::ideal();
            for (i, s) in SPECS.iter().enumerate() {
                p.set(s.spec.field, custom(i)).map_err(|mut e| {
                    e.name = s.spec.name.to_string();
                    e
                })?;
            }
            Ok(p)
        }
        _ => Err(ParamError::new(
            "scenario",
            code,
            "0 (Ideal), 1 (Field) or 2 (Custom)",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_preset_is_in_range_and_every_effect_has_a_parameter() {
        FieldParams::field().validate().unwrap();
        assert_eq!(FieldParams::field().effects(), FieldEffect::ALL.to_vec());
        assert!(FieldParams::ideal().effects().is_empty());
        assert!(FieldParams::default().is_ideal());
    }

    #[test]
    fn only_keeps_the_chosen_effects() {
        let p = FieldParams::field().only(&[FieldEffect::Depth]);
        assert_eq!(p.effects(), vec![FieldEffect::Depth]);
        assert_eq!(p.depth_scale_sigma, 5.6e-4);
        assert_eq!(p.misalignment_sigma_deg, 0.0);
    }

    /// docs/field.md carries the specs' table as [`markdown_table`] makes it.
    #[test]
    fn the_docs_table_is_the_specs() {
        let doc = include_str!("../../docs/field.md");
        let table = markdown_table();
        assert!(
            doc.contains(&table),
            "docs/field.md: put this table in:\n{table}"
        );
    }

    #[test]
    fn fmu_scenarios_give_their_parameters_and_name_bad_values() {
        let preset = |i: usize| SPECS[i].field_value;
        assert!(fmu_params(0, preset).unwrap().is_ideal());
        assert_eq!(fmu_params(1, |_| f64::NAN).unwrap(), FieldParams::field());
        assert_eq!(fmu_params(2, preset).unwrap(), FieldParams::field());
        let e = fmu_params(2, |i| if i == 10 { -1.0 } else { 0.0 }).unwrap_err();
        assert!(e.to_string().contains("field.shocks.rate"), "{e}");
        assert!(fmu_params(3, preset).is_err());
    }

    #[test]
    fn lists_and_settings_are_checked() {
        assert_eq!(
            FieldEffect::parse_list("shocks, depth,depth").unwrap(),
            vec![FieldEffect::Depth, FieldEffect::Shocks]
        );
        assert_eq!(FieldEffect::parse_list("all").unwrap().len(), 7);
        let e = FieldEffect::parse_list("depth,wobble").unwrap_err();
        assert!(e.to_string().contains("field_effects"), "{e}");
        let mut p = FieldParams::ideal();
        p.set("rotary_rpm", 100.0).unwrap();
        assert_eq!(p.rotary_rpm, 100.0);
        assert!(p.set("rotary_rpm", 1000.0).is_err());
        assert!(p.set("wobble", 1.0).is_err());
        assert_eq!("FIELD".parse::<Scenario>().unwrap(), Scenario::Field);
    }
}
