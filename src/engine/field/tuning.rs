//! The field states' priors and the robust aiding's levels ([`FieldTuning`]), from the run's
//! declared field effects, and the filter tuning with the field states on.

use crate::error::ParamError;
use crate::scenario::field::FieldParams;
use crate::scenario::{Trajectory, VibrationParams};
use crate::units;
use nalgebra::Vector3;

/// The field states' priors and the robust aiding's levels, from the run's declared field
/// effects ([`FieldTuning::for_field`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FieldTuning {
    /// 1σ of each misalignment angle (rad), a constant of the tool in its collar: no random
    /// walk (the sag, whose share of the tool axis grows with inclination, has its own state).
    pub misalignment_sigma_rad: f64,
    /// 1σ of the BHA's sag at 90° inclination (rad), fixed in the hole's vertical plane
    /// (`sag_sigma_deg`); 0: the sag state stays at 0.
    #[serde(default)]
    pub sag_sigma_rad: f64,
    /// 1σ of the depth scale factor: the scale error and the pipe stretch's share per metre.
    pub scale_sigma: f64,
    /// The minimum-curvature arc's misfit across the hole per stand (m, 1σ): tortuosity.
    pub stand_lateral_sigma_m: f64,
    /// The depth reference error (m, 1σ): the first station's course from the tie-in carries it.
    #[serde(default)]
    pub depth_reference_sigma_m: f64,
    /// An epoch whose specific force departs from its mean by more than this (m/s²) is a shock:
    /// its velocity aiding is skipped.
    pub shock_threshold_m_s2: f64,
    /// 1σ of the FOGs' g-sensitivity left after the DSP's compensation (rad/s per m/s²): of each
    /// gyro's coefficient to the specific force along its own axis (in-phase) and of the six
    /// cross-axis ones (quadrature). Both zero: no g-sensitivity states.
    #[serde(default)]
    pub gyro_g_sigma: [f64; 2],
    /// The epoch-mean velocity aids' displacement noise ([`crate::filter::augmented::DISP`]):
    /// 1σ (m) across the hole (the lateral vibration's displacement) and along it (the rig's
    /// depth misfit, under its rate), 0: off (the aid's noise is white).
    #[serde(default)]
    pub displacement_sigma_m: [f64; 2],
    /// The rig's depth misfit's correlation time (s); the lateral displacement's is taken as
    /// none (its band lies above the epoch rate).
    #[serde(default)]
    pub rig_misfit_time_s: f64,
    /// The lateral vibration's displacement (m, RMS per axis): what `displacement_sigma_m[0]`
    /// takes to model the NHC's noise as its difference (not by default, [`FieldTuning::for_field`]).
    #[serde(default)]
    pub vibration_displacement_m: f64,
    /// The white part of the lateral aid's noise beside the displacement's difference (m/s at
    /// the reference rate): the rotating body axes' share, `ω_r` times the displacement.
    #[serde(default)]
    pub lateral_white_m_s: f64,
}

/// What the field tuning takes of the well besides its field effects: from a trajectory
/// ([`FieldPlan::of`]), or declared where the motion comes from outside (the FMU's external
/// inputs: `plan.totalDepth`, `plan.standLength`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldPlan {
    /// The measured depth drilled from the tie-in to the last station (m): the pipe stretch's
    /// share of the depth scale grows with it.
    pub md_end_m: f64,
    /// The stand length (m): the tortuosity's misfit across the hole per stand.
    pub stand_length_m: f64,
    /// The tool's own vibration model, if it has one (the field levels otherwise).
    pub tool_vibration: Option<VibrationParams>,
}

impl FieldPlan {
    /// The plan of `trajectory`'s well.
    pub fn of(trajectory: &Trajectory) -> Self {
        FieldPlan {
            md_end_m: trajectory.connections().last().map_or(0.0, |c| c.md),
            stand_length_m: trajectory.params().pipe_length_m,
            tool_vibration: trajectory.vibration().copied(),
        }
    }
}

/// The correlation time of the rig's depth misfit (s): the string's elastic stretch follows
/// the weight on bit, which an automatic driller holds over tens of seconds.
pub const RIG_MISFIT_TIME_S: f64 = 30.0;

/// Standard gravity (m/s²), for the field parameters given in g.
const G0: f64 = 9.80665;

impl FieldTuning {
    /// From the field effects the run declares and its well's plan (the deepest measured depth,
    /// the stand length, the tool's vibration).
    pub fn for_field(field: &FieldParams, plan: &FieldPlan) -> Self {
        let md_end = plan.md_end_m;
        // The stretch k·MD·TVD grows by at most 2k·MD per metre of MD (TVD ≤ MD).
        let stretch = 2.0 * field.depth_stretch_sigma_per_m * md_end;
        // A wander of RMS curvature κ and wavelength λ tilts the hole by κλ/2π about its mean:
        // the station's angles sample that tilt, the arc over a stand of length L misses the
        // hole across by L times it.
        let tilt = field.tortuosity_rad_per_m * field.tortuosity_wavelength_m
            / (2.0 * std::f64::consts::PI);
        // Vibration's acceleration in its band (up to 20 Hz): 2π·20 Hz × the RMS velocity; a
        // shock is several times it, and at most a third of the declared shock level.
        let vibration_accel = 2.0
            * std::f64::consts::PI
            * 20.0
            * field.vibration_lateral_m_s.max(field.vibration_rest_m_s);
        let shock = field.shock_axial_g.min(field.shock_lateral_g) * G0;
        // The lateral vibration's displacement: a velocity of RMS σ_v spread evenly over the band
        // f₁–f₂ (the vibration model's tones) has the displacement RMS σ_v/(2π√(f₁f₂))
        // (`VibrationParams::displacement_rms_m`), and the epoch's mean velocity is that
        // displacement's difference over the epoch. In the turning body axes the mean also
        // carries `ω_r × d`, which does not telescope: white.
        let band = plan.tool_vibration.unwrap_or_default();
        let lateral = field.vibration_lateral_m_s.max(band.drilling_lateral_m_s);
        let displacement = band.displacement_rms_m(lateral);
        let rotation = field.rotary_rpm * 2.0 * std::f64::consts::PI / 60.0;
        let shock_threshold = if field.shock_rate_per_h > 0.0 && shock > 0.0 {
            (5.0 * vibration_accel).max(shock / 3.0).max(1.0)
        } else {
            f64::INFINITY
        };
        FieldTuning {
            misalignment_sigma_rad: field.misalignment_sigma_deg.to_radians().max(1e-5),
            sag_sigma_rad: field.sag_sigma_deg.to_radians(),
            scale_sigma: (field.depth_scale_sigma.powi(2) + stretch.powi(2))
                .sqrt()
                .max(1e-6),
            stand_lateral_sigma_m: plan.stand_length_m * tilt,
            depth_reference_sigma_m: field.depth_reference_sigma_m,
            shock_threshold_m_s2: shock_threshold,
            gyro_g_sigma: [
                field.gyro_g_sensitivity_deg_per_h_per_g,
                field.gyro_g_quadrature_deg_per_h_per_g,
            ]
            .map(|g| units::deg_h_to_rad_s(g) / G0 * (1.0 - field.gyro_g_compensation)),
            // Along the hole: the rig's rate integrates to the block's travel, which measures a
            // stand to the tally's error of a stand; the misfit within it (the string's stretch
            // under the weight on bit) is of that size and does not accumulate.
            //
            // Across it the vibration's displacement: the epoch's mean velocity across the hole
            // is that displacement's difference, bounded where a white noise would let the
            // position across the hole walk (the preset over 100 seeds, M4 + smoother: position
            // NEES 12 of 14 stations inside against 4 of 14 with the white NHC, every one of
            // those below; docs/field.md, "The across-hole model by default"). `--field-lateral
            // white` ([`FieldTuning::with_lateral_white`]) takes the white NHC instead.
            displacement_sigma_m: [displacement, field.stand_tally_sigma_m],
            vibration_displacement_m: displacement,
            rig_misfit_time_s: RIG_MISFIT_TIME_S,
            lateral_white_m_s: (rotation * displacement).max(crate::engine::NHC_FLOOR_M_S),
        }
    }

    /// This tuning with the NHC's noise across the hole white, at the declared lateral
    /// vibration's RMS (`displacement_sigma_m[0]` = 0; `--field-lateral white`).
    pub fn with_lateral_white(mut self) -> Self {
        self.displacement_sigma_m[0] = 0.0;
        self
    }

    /// The sag state can move (a sag is declared).
    pub fn sag_state(&self) -> bool {
        self.sag_sigma_rad > 0.0
    }

    /// The displacement states are on (either axis's 1σ is not 0).
    pub fn displacement_states(&self) -> bool {
        self.displacement_sigma_m.iter().any(|s| *s > 0.0)
    }

    /// The displacement's 1σ per body axis (`x`, tool axis, `z`; m) and its correlation over an
    /// epoch of `dt` seconds ([`crate::filter::augmented::Augmented::next_displacement`]).
    pub fn displacement(&self, dt: f64) -> (Vector3<f64>, Vector3<f64>) {
        let [lateral, axial] = self.displacement_sigma_m;
        let phi = if self.rig_misfit_time_s > 0.0 {
            (-dt / self.rig_misfit_time_s).exp()
        } else {
            0.0
        };
        (
            Vector3::new(lateral, axial, lateral),
            Vector3::new(0.0, phi, 0.0),
        )
    }

    /// The g-sensitivity states are on (a g-sensitivity is declared and not all compensated).
    pub fn gyro_g_states(&self) -> bool {
        self.gyro_g_sigma.iter().any(|s| *s > 0.0)
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        use crate::error::{check_positive, check_range};
        check_positive(
            "field.misalignment_sigma_rad",
            self.misalignment_sigma_rad,
            0.1,
            "rad",
        )?;
        check_range("field.sag_sigma_rad", self.sag_sigma_rad, 0.0, 0.1, "rad")?;
        check_positive("field.scale_sigma", self.scale_sigma, 0.1, "")?;
        check_range(
            "field.stand_lateral_sigma_m",
            self.stand_lateral_sigma_m,
            0.0,
            10.0,
            "m",
        )?;
        for (name, sigma) in ["field.gyro_g_sigma[0]", "field.gyro_g_sigma[1]"]
            .into_iter()
            .zip(self.gyro_g_sigma)
        {
            // 10 °/h per g, the field parameters' upper limit.
            check_range(name, sigma, 0.0, 5e-6, "rad/s per m/s²")?;
        }
        for (name, sigma) in [
            "field.displacement_sigma_m[0]",
            "field.displacement_sigma_m[1]",
        ]
        .into_iter()
        .zip(self.displacement_sigma_m)
        {
            check_range(name, sigma, 0.0, 1.0, "m")?;
        }
        check_range(
            "field.rig_misfit_time_s",
            self.rig_misfit_time_s,
            0.0,
            1e4,
            "s",
        )?;
        check_range(
            "field.lateral_white_m_s",
            self.lateral_white_m_s,
            0.0,
            1.0,
            "m/s",
        )?;
        if self.shock_threshold_m_s2.is_nan() || self.shock_threshold_m_s2 <= 0.0 {
            return Err(ParamError::new(
                "field.shock_threshold_m_s2",
                self.shock_threshold_m_s2.to_string(),
                "> 0 m/s² (infinite: no shock gate)",
            ));
        }
        Ok(())
    }
}

impl crate::engine::FilterTuning {
    /// This tuning with the field states on, for the field effects `field` of `trajectory`'s
    /// well: their priors ([`FieldTuning::for_field`]), the NHC and ZUPT noise of the declared
    /// vibration (when it declares any) and the tally's per-stand error.
    pub fn with_field_states(self, field: &FieldParams, trajectory: &Trajectory) -> Self {
        self.with_field_states_for(field, &FieldPlan::of(trajectory))
    }

    /// As [`Self::with_field_states`], for a well known by its plan only (motion from outside).
    pub fn with_field_states_for(mut self, field: &FieldParams, plan: &FieldPlan) -> Self {
        // The declared vibration: the field's levels, or the tool's vibration model. Its full
        // RMS, though the aiding sees the epoch's mean: the mean removes the tones above the
        // epoch rate, but those below it leave means correlated from epoch to epoch, which
        // white noise of the smaller RMS does not describe (with the mean's sinc gain, 0.42 on
        // a 2–20 Hz band, the M4 attitude NEES rose to 4.7 at TD: 11 of 14 stations inside the
        // 95 % interval, 20 seeds; with the full RMS 14 of 14).
        let tool = plan.tool_vibration.unwrap_or_default();
        let lateral = field.vibration_lateral_m_s.max(tool.drilling_lateral_m_s);
        let rest = field.vibration_rest_m_s.max(tool.rest_m_s);
        if lateral > 0.0 {
            self.nhc_sigma_m_s = lateral.max(crate::engine::NHC_FLOOR_M_S);
        }
        if rest > 0.0 {
            self.zupt_sigma_m_s = rest.max(crate::engine::ZUPT_FLOOR_M_S);
        }
        if field.stand_tally_sigma_m > 0.0 {
            self.pipe_tally_sigma_m = field.stand_tally_sigma_m;
        }
        // The FOGs' g-sensitivity is carried by its own states (`FieldTuning::gyro_g_sigma`):
        // the gyro-bias prior and random walk stay the sensor's own.
        self.field = Some(FieldTuning::for_field(field, plan));
        self
    }
}
