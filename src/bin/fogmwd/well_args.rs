//! The trajectory generator's parameters as command-line flags (defaults: the paper's well).

use fogmwd::nav::angles::SurveyAngles;
use fogmwd::nav::earth::Position;
use fogmwd::scenario::field::{FieldEffect, FieldParams, Scenario};
use fogmwd::scenario::{Trajectory, TrajectoryParams, VibrationParams};

fn d() -> TrajectoryParams {
    TrajectoryParams::default()
}

/// Where the survey starts: a generated well's first point, a recorded run's tie-in (its
/// reference survey); each flag is checked against its spec (src/scenario/spec.rs).
#[derive(clap::Args, Debug, Clone)]
pub struct StartArgs {
    /// Start (tie-in) latitude (deg)
    #[arg(long, default_value_t = d().start_latitude_deg, allow_hyphen_values = true)]
    pub start_latitude_deg: f64,
    /// Start (tie-in) longitude (deg)
    #[arg(long, default_value_t = d().start_longitude_deg, allow_hyphen_values = true)]
    pub start_longitude_deg: f64,
    /// Start (tie-in) height above the WGS-84 ellipsoid (m)
    #[arg(long, default_value_t = d().start_height_m, allow_hyphen_values = true)]
    pub start_height_m: f64,
    /// Start (tie-in) inclination (deg, 0 = straight down)
    #[arg(long, default_value_t = d().start_inclination_deg)]
    pub start_inclination_deg: f64,
    /// Start (tie-in) azimuth (deg from true north, clockwise)
    #[arg(long, default_value_t = d().start_azimuth_deg)]
    pub start_azimuth_deg: f64,
    /// Start (tie-in) toolface (deg from the high side)
    #[arg(long, default_value_t = d().start_toolface_deg, allow_hyphen_values = true)]
    pub start_toolface_deg: f64,
}

impl StartArgs {
    /// Each value against its spec, the flag named in the error: the generated well's own check,
    /// its other parameters at their defaults.
    pub fn check(&self) -> Result<(), String> {
        self.onto(d()).validate().map_err(flag_error)
    }

    /// `params` starting here.
    pub fn onto(&self, params: TrajectoryParams) -> TrajectoryParams {
        TrajectoryParams {
            start_latitude_deg: self.start_latitude_deg,
            start_longitude_deg: self.start_longitude_deg,
            start_height_m: self.start_height_m,
            start_inclination_deg: self.start_inclination_deg,
            start_azimuth_deg: self.start_azimuth_deg,
            start_toolface_deg: self.start_toolface_deg,
            ..params
        }
    }

    pub fn position(&self) -> Position {
        Position::from_degrees(
            self.start_latitude_deg,
            self.start_longitude_deg,
            self.start_height_m,
        )
    }

    pub fn angles(&self) -> SurveyAngles {
        SurveyAngles::from_degrees(
            self.start_inclination_deg,
            self.start_azimuth_deg,
            self.start_toolface_deg,
        )
    }
}

/// Flags that shape the generated well; each maps to the `TrajectoryParams` field of the same name.
#[derive(clap::Args, Debug, Clone)]
pub struct WellArgs {
    #[command(flatten)]
    pub start: StartArgs,
    /// Build rate (deg per 30 m of measured depth)
    #[arg(long, default_value_t = d().build_rate_deg_per_30m, allow_hyphen_values = true)]
    pub build_rate_deg_per_30m: f64,
    /// Turn rate (deg per 30 m of measured depth)
    #[arg(long, default_value_t = d().turn_rate_deg_per_30m, allow_hyphen_values = true)]
    pub turn_rate_deg_per_30m: f64,
    /// String rotation (deg/s)
    #[arg(long, default_value_t = d().toolface_rate_deg_per_s, allow_hyphen_values = true)]
    pub toolface_rate_deg_per_s: f64,
    /// Toolface indexing: turn the string by this angle during every connection (deg, 0 = none)
    #[arg(long, default_value_t = d().toolface_index_deg, allow_hyphen_values = true)]
    pub toolface_index_deg: f64,
    /// Duration of each indexing turn, centred in the stop (s)
    #[arg(long, default_value_t = d().toolface_index_duration_s, allow_hyphen_values = true)]
    pub toolface_index_duration_s: f64,
    /// Drilling speed along the hole (m/min)
    #[arg(long, default_value_t = d().speed_m_per_min, allow_hyphen_values = true)]
    pub speed_m_per_min: f64,
    /// Pipe length: drilled between stops, one connection per stop (m)
    #[arg(long, default_value_t = d().pipe_length_m, allow_hyphen_values = true)]
    pub pipe_length_m: f64,
    /// Duration of each stop (s)
    #[arg(long, default_value_t = d().stop_duration_s, allow_hyphen_values = true)]
    pub stop_duration_s: f64,
    /// Duration of each speed change (s)
    #[arg(long, default_value_t = d().ramp_duration_s, allow_hyphen_values = true)]
    pub ramp_duration_s: f64,
    /// Length of the run (s)
    #[arg(long, default_value_t = d().duration_s, allow_hyphen_values = true)]
    pub duration_s: f64,
    /// Sensor sample rate (Hz)
    #[arg(long, default_value_t = d().sample_rate_hz, allow_hyphen_values = true)]
    pub sample_rate_hz: f64,
    /// Tool vibration: RMS velocity of each lateral axis while drilling (m/s; default: the
    /// scenario's, 0 in the ideal hole; given, it wins over the scenario's; the filter's NHC
    /// assumes 0.005)
    #[arg(long, allow_hyphen_values = true)]
    pub vibration_drilling_lateral_m_s: Option<f64>,
    /// Tool vibration: RMS velocity of each axis at rest (m/s; default: the scenario's, 0 in
    /// the ideal hole; given, it wins; the ZUPT assumes 0.001)
    #[arg(long, allow_hyphen_values = true)]
    pub vibration_rest_m_s: Option<f64>,
    /// Tool vibration: lowest tone frequency (Hz)
    #[arg(long, default_value_t = VibrationParams::none().band_low_hz, allow_hyphen_values = true)]
    pub vibration_band_low_hz: f64,
    /// Tool vibration: highest tone frequency (Hz, up to a fifth of the sample rate)
    #[arg(long, default_value_t = VibrationParams::none().band_high_hz, allow_hyphen_values = true)]
    pub vibration_band_high_hz: f64,
    /// The hole: ideal (the paper's) | field (every field effect at its typical value,
    /// docs/field.md)
    #[arg(long, default_value = "ideal")]
    pub scenario: String,
    /// With --scenario field: keep only these effects (comma list of depth, misalignment,
    /// tortuosity, vibration, shocks, rotation, sensor-vibration; default all)
    #[arg(long)]
    pub field_effects: Option<String>,
    /// Set one field parameter, NAME=VALUE (repeatable; names and ranges in docs/field.md)
    #[arg(long = "field", value_name = "NAME=VALUE")]
    pub field_settings: Vec<String>,
}

impl WellArgs {
    pub fn params(&self) -> TrajectoryParams {
        self.start.onto(TrajectoryParams {
            build_rate_deg_per_30m: self.build_rate_deg_per_30m,
            turn_rate_deg_per_30m: self.turn_rate_deg_per_30m,
            toolface_rate_deg_per_s: self.toolface_rate_deg_per_s,
            toolface_index_deg: self.toolface_index_deg,
            toolface_index_duration_s: self.toolface_index_duration_s,
            speed_m_per_min: self.speed_m_per_min,
            pipe_length_m: self.pipe_length_m,
            stop_duration_s: self.stop_duration_s,
            ramp_duration_s: self.ramp_duration_s,
            duration_s: self.duration_s,
            sample_rate_hz: self.sample_rate_hz,
            ..d()
        })
    }
}

impl WellArgs {
    /// The generated well; a vibrating tool gets the realisation of `seed` (a Monte Carlo
    /// reseeds it per run).
    pub fn trajectory(&self, seed: u64) -> Result<Trajectory, String> {
        let mut field = self.field()?;
        // An explicit --vibration-* level wins over the scenario's, level by level; the field
        // parameters then carry the levels the tool gets, so the two never disagree.
        field.vibration_lateral_m_s = self
            .vibration_drilling_lateral_m_s
            .unwrap_or(field.vibration_lateral_m_s);
        field.vibration_rest_m_s = self.vibration_rest_m_s.unwrap_or(field.vibration_rest_m_s);
        let vibration = VibrationParams {
            drilling_lateral_m_s: field.vibration_lateral_m_s,
            rest_m_s: field.vibration_rest_m_s,
            band_low_hz: self.vibration_band_low_hz,
            band_high_hz: self.vibration_band_high_hz,
            seed,
        };
        Trajectory::with_vibration(self.params(), vibration)
            .and_then(|tr| tr.with_field(field, seed))
            .map_err(|mut e| {
                e.name = e.name.replace("vibration.", "vibration_");
                flag_error(e)
            })
    }
}

impl WellArgs {
    /// The field effects of `--scenario`, `--field-effects` and `--field NAME=VALUE`.
    pub fn field(&self) -> Result<FieldParams, String> {
        let scenario: Scenario = self.scenario.parse().map_err(flag_error)?;
        let mut params = scenario.params();
        if let Some(list) = &self.field_effects {
            if scenario == Scenario::Ideal {
                return Err("--field-effects needs --scenario field".into());
            }
            params = params.only(&FieldEffect::parse_list(list).map_err(flag_error)?);
        }
        for setting in &self.field_settings {
            let (name, value) = setting
                .split_once('=')
                .ok_or_else(|| format!("--field {setting}: expected NAME=VALUE"))?;
            let value: f64 = value
                .trim()
                .parse()
                .map_err(|_| format!("--field {setting}: `{value}` is not a number"))?;
            params
                .set(name.trim(), value)
                .map_err(|e| format!("{e} [flag --field]"))?;
        }
        Ok(params)
    }
}

/// The filter's answer to a field hole, for the commands that run the filter on a generated well.
#[derive(clap::Args, Debug, Clone)]
pub struct FieldStatesArgs {
    /// The filter's field states (tool-to-hole misalignment, depth scale, FOG g-sensitivity) and
    /// robust aiding (NHC/ZUPT on the epoch's mean velocity, shock gate):
    /// on | off; default on in a field scenario, off in the ideal hole
    #[arg(long, value_name = "on|off")]
    pub field_states: Option<String>,
    /// With the field states, the NHC's noise across the hole: displacement (the difference of
    /// the vibration's bounded displacement, the default; docs/field.md "The aids' noise as a
    /// displacement's difference") | white (the declared lateral vibration's RMS)
    #[arg(long, value_name = "displacement|white")]
    pub field_lateral: Option<String>,
}

impl FieldStatesArgs {
    /// `tuning` with the field states of the trajectory's field hole, if they are on (by
    /// default under `--scenario field`; the `--vibration-*` flags alone do not make a field
    /// hole of the ideal one).
    pub fn apply(
        &self,
        tuning: fogmwd::survey::FilterTuning,
        trajectory: &Trajectory,
        well: &WellArgs,
    ) -> Result<fogmwd::survey::FilterTuning, String> {
        let field = *trajectory.field().0;
        let on = match self.field_states.as_deref() {
            None => well.scenario.parse::<Scenario>().map_err(flag_error)? == Scenario::Field,
            Some("on") => true,
            Some("off") => false,
            Some(other) => {
                return Err(format!(
                    "invalid field_states: {other} (accepted: on or off) [flag --field-states]"
                ))
            }
        };
        let white = match self.field_lateral.as_deref() {
            None | Some("displacement") => false,
            Some("white") => true,
            Some(other) => {
                return Err(format!(
                    "invalid field_lateral: {other} (accepted: displacement or white) [flag --field-lateral]"
                ))
            }
        };
        if !on {
            if let Some(model) = &self.field_lateral {
                return Err(format!(
                    "--field-lateral {model} needs the field states (--field-states on)"
                ));
            }
            return Ok(tuning);
        }
        let mut tuning = tuning.with_field_states(&field, trajectory);
        if white {
            tuning.field = tuning.field.map(|f| f.with_lateral_white());
        }
        Ok(tuning)
    }
}

/// Turns a core parameter error into a message that names the CLI flag too.
pub fn flag_error(e: fogmwd::ParamError) -> String {
    format!("{e} [flag --{}]", e.name.replace('_', "-"))
}
