//! The engine under field effects (docs/algorithms.md, "The estimator under field effects"):
//! the field states ([`crate::filter::augmented`]: tool-to-hole misalignment, the BHA's sag,
//! depth scale, the FOGs' g-sensitivity), the NHC and ZUPT on the filter epoch's mean velocity, and the shock
//! gate. Off
//! ([`FilterTuning::field`] `None`), none of this runs and the engine is the ideal hole's.

mod phi;
mod tuning;

pub use phi::{phi_row_velocity, phi_specific_force, PHI_FORCE_TIME_S};
pub use tuning::{FieldPlan, FieldTuning};

use super::{Engine, EpochAid, StationAid, MCM_ARC_MISFIT_M};
use crate::aiding::field::{
    hole_angles, stand_displacement, stand_sensitivity, FieldEstimate, MisalignedAxialSpeed,
    MisalignedNhc,
};
use crate::aiding::{StationAlongHole, StationPosition, Zupt};
use crate::filter::augmented::{
    Augmented, CrossMat, FieldVec, GCoupling, A, DISP, DISP_PREV, GYRO_G, MIS_X, MIS_Z, SAG, SCALE,
};
use crate::filter::error_state::LocalMetres;
use crate::filter::kalman::{chi2_gate_9999, Kalman};
use crate::filter::model::Transition;
use crate::filter::Observation;
use crate::nav::angles::{hole_direction_enu, SurveyAngles};
use crate::nav::NavState;
use crate::sensor::ImuSample;
use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};

/// What the field filter counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct FieldCounts {
    /// Filter epochs whose velocity aiding the shock gate skipped.
    pub shock_epochs: u64,
}

/// The engine's field-state part.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FieldFilter {
    pub tuning: FieldTuning,
    pub aug: Augmented,
    /// The g-sensitivity's drive of the navigation errors over the epoch so far (summed only
    /// when its states are on).
    #[serde(default)]
    coupling: GCoupling,
    /// Sums over the epoch's samples: navigation-frame and body velocity, and the specific
    /// force's largest departure from the previous epoch's mean.
    sum_v_n: Vector3<f64>,
    sum_v_b: Vector3<f64>,
    samples: usize,
    sum_f_b: Vector3<f64>,
    /// The sum of the epoch's `C_n^b` (summed only with the sag state): the sag's mean direction
    /// in body axes over the epoch.
    #[serde(default)]
    sum_c_nb: Matrix3<f64>,
    mean_f_b: Option<Vector3<f64>>,
    peak_f_dev: f64,
    /// M3: `∂(chain position ENU)/∂a`, the chain's error being `J δa` (the chain is corrected
    /// by `J δâ` at each feedback).
    sensitivity: SMatrix<f64, 3, A>,
    /// The attitude at the last station (the stand's start, for `G`).
    station_nav: NavState,
    /// Stands completed.
    stands: usize,
    pub counts: FieldCounts,
    /// The low-passed kinematic acceleration along the tool axis of
    /// [`FieldFilter::phi_specific_force`] (m/s²); `None` before the first epoch.
    #[serde(default)]
    phi_axial_accel: Option<f64>,
    /// The low-passed axial speed of [`FieldFilter::row_velocity`] (m/s); `None` before the first
    /// epoch.
    #[serde(default)]
    phi_axial_speed: Option<f64>,
}

impl FieldFilter {
    pub fn new(tuning: FieldTuning, initial: &NavState) -> Self {
        let mut sigma = FieldVec::zeros();
        sigma[MIS_X] = tuning.misalignment_sigma_rad;
        sigma[MIS_Z] = tuning.misalignment_sigma_rad;
        sigma[SCALE] = tuning.scale_sigma;
        sigma[SAG] = tuning.sag_sigma_rad;
        let (displacement, _) = tuning.displacement(1.0);
        for i in 0..3 {
            sigma[DISP + i] = displacement[i];
            sigma[DISP_PREV + i] = displacement[i];
        }
        let [in_phase, quadrature] = tuning.gyro_g_sigma;
        for i in 0..3 {
            for j in 0..3 {
                sigma[GYRO_G + 3 * i + j] = if i == j { in_phase } else { quadrature };
            }
        }
        FieldFilter {
            tuning,
            aug: Augmented::new(sigma, FieldVec::zeros()),
            coupling: GCoupling::default(),
            sum_v_n: Vector3::zeros(),
            sum_v_b: Vector3::zeros(),
            samples: 0,
            sum_f_b: Vector3::zeros(),
            sum_c_nb: Matrix3::zeros(),
            mean_f_b: None,
            peak_f_dev: 0.0,
            sensitivity: SMatrix::zeros(),
            station_nav: *initial,
            stands: 0,
            counts: FieldCounts::default(),
            phi_axial_accel: None,
            phi_axial_speed: None,
        }
    }

    /// The specific force `Φ` takes for the epoch whose mean is `f_n` (ENU, m/s²), over `dt`,
    /// with the tool axis `axis_n` (ENU, unit) and the normal gravity `g` (m/s²): gravity, and
    /// of the kinematic acceleration `f_n − g e_U` only its part along the tool axis, through a
    /// first-order low-pass of time constant [`PHI_FORCE_TIME_S`] ([`phi_specific_force`]).
    pub fn phi_specific_force(
        &mut self,
        f_n: &Vector3<f64>,
        dt: f64,
        axis_n: &Vector3<f64>,
        g: f64,
    ) -> Vector3<f64> {
        let (f, axial) = phi_specific_force(f_n, dt, axis_n, g, self.phi_axial_accel);
        self.phi_axial_accel = Some(axial);
        f
    }

    /// The velocity aids' attitude-row velocity for the epoch that ends at `nav`, of length `dt`
    /// ([`phi_row_velocity`]); once per epoch.
    pub fn row_velocity(&mut self, nav: &NavState, dt: f64) -> Vector3<f64> {
        let axis = nav.attitude * Vector3::y();
        let (v, axial) = phi_row_velocity(&nav.velocity, dt, &axis, self.phi_axial_speed);
        self.phi_axial_speed = Some(axial);
        v
    }

    /// The g-sensitivity estimate's share of a gyro reading, `Ĝ f̃` (rad/s), with the reading's
    /// bias-corrected specific force; `None` without the g-sensitivity states.
    pub fn gyro_g_correction(&self, accel: &Vector3<f64>) -> Option<Vector3<f64>> {
        self.tuning
            .gyro_g_states()
            .then(|| self.aug.gyro_g() * accel)
    }

    /// One integrated sample: the INS state after it, its attitude `start` before it, the
    /// corrected sample.
    pub fn sample(&mut self, nav: &NavState, start: &UnitQuaternion<f64>, corrected: &ImuSample) {
        if self.tuning.gyro_g_states() {
            let rotation = |q: &UnitQuaternion<f64>| q.to_rotation_matrix().into_inner();
            let mean = 0.5 * (rotation(start) + rotation(&nav.attitude));
            self.coupling.sample(&mean, &corrected.delta_velocity());
        }
        self.sum_v_n += nav.velocity;
        self.sum_v_b += nav.attitude.inverse_transform_vector(&nav.velocity);
        if self.tuning.sag_state() {
            self.sum_c_nb += nav.attitude.to_rotation_matrix().into_inner().transpose();
        }
        self.samples += 1;
        self.sum_f_b += corrected.accel;
        if let Some(mean) = self.mean_f_b {
            self.peak_f_dev = self.peak_f_dev.max((corrected.accel - mean).norm());
        }
    }

    /// The field states' prediction over the epoch (after `kf`'s own); returns the
    /// g-sensitivity's drive `Γ` of the 21 states, when on (for the smoother's record).
    pub fn predict(&mut self, kf: &mut Kalman, phi: &Transition, dt: f64) -> Option<CrossMat> {
        let gamma = self
            .tuning
            .gyro_g_states()
            .then(|| self.coupling.gamma(phi));
        self.coupling = GCoupling::default();
        self.aug.predict(kf, phi, gamma.as_ref(), dt);
        gamma
    }

    /// The epoch's mean velocity as navigation states: `(n-frame mean, body mean)` (the body
    /// mean expressed through the epoch's last attitude), the epoch's mean body axes from its
    /// last ([`crate::aiding::field::SagDirection::at`]), and whether a shock hit it. Resets
    /// the sums.
    fn close_epoch(&mut self, nav: &NavState) -> (NavState, NavState, Matrix3<f64>, bool) {
        let n = self.samples.max(1) as f64;
        let mean_n = NavState {
            velocity: self.sum_v_n / n,
            ..*nav
        };
        let mean_b = NavState {
            velocity: nav.attitude * (self.sum_v_b / n),
            ..*nav
        };
        let turn = if self.tuning.sag_state() && self.samples > 0 {
            let c_nb = nav.attitude.to_rotation_matrix().into_inner().transpose();
            self.sum_c_nb / n * c_nb.transpose()
        } else {
            Matrix3::identity()
        };
        let shock = self.peak_f_dev > self.tuning.shock_threshold_m_s2;
        let mean_f = self.sum_f_b / n;
        // A shocked epoch's mean is no reference for the next.
        if !shock || self.mean_f_b.is_none() {
            self.mean_f_b = Some(mean_f);
        }
        self.sum_v_n = Vector3::zeros();
        self.sum_v_b = Vector3::zeros();
        self.sum_f_b = Vector3::zeros();
        self.sum_c_nb = Matrix3::zeros();
        self.samples = 0;
        self.peak_f_dev = 0.0;
        (mean_n, mean_b, turn, shock)
    }
}

impl Engine {
    /// The field filter's epoch updates ([`Engine::epoch_updates`] with the field states): the
    /// method's row, on the epoch's mean velocity, skipped in a shock.
    pub(super) fn field_epoch_updates(&mut self, drilling: bool, rop_m_s: Option<f64>) {
        let nav = *self.ins.state();
        let Some(field) = self.field.as_mut() else {
            return;
        };
        let (mean_n, mean_b, turn, shock) = field.close_epoch(&nav);
        // The epoch's displacement noise is drawn whether or not an aid uses it.
        let dt = self.rate_scale.powi(2) / crate::engine::AIDING_REFERENCE_RATE_HZ;
        let displacement = field.tuning.displacement_states();
        if displacement {
            let (sigma, phi) = field.tuning.displacement(dt);
            field.aug.next_displacement(&phi, &sigma);
            if let Some(h) = self.history.as_mut() {
                h.displacement(&phi, &sigma);
            }
        }
        let [lateral_d, axial_d] =
            field
                .tuning
                .displacement_sigma_m
                .map(|s| if s > 0.0 { 1.0 / dt } else { 0.0 });
        let a = field.aug.estimate;
        let row_velocity = Some(field.row_velocity(&nav, dt));
        // The first course runs from the exact tie-in depth to the first tally depth, which
        // carries the depth reference error: its speed would carry `e_ref/T` over the whole next
        // stand, a bias the axial speed's white noise does not describe (M4's along-hole NEES
        // 8.7 at the second station). The rig's rate serves until a course lies between two
        // tally depths.
        let course_speed_ok = field.stands >= 2 || field.tuning.depth_reference_sigma_m == 0.0;
        let aid = if drilling {
            self.method.aiding().drilling
        } else {
            self.method.aiding().stopped
        };
        if shock && aid != EpochAid::None {
            field.counts.shock_epochs += 1;
            return;
        }
        let t = &self.tuning;
        // With the displacement states the lateral noise's white part is what the displacement's
        // difference leaves out.
        let lateral = if lateral_d > 0.0 {
            field.tuning.lateral_white_m_s
        } else {
            t.nhc_sigma_m_s
        } * self.rate_scale;
        let lateral_rate = Vector3::new(lateral_d, 0.0, lateral_d);
        let nhc = |e: &Self| {
            MisalignedNhc {
                sigma_m_s: lateral,
                turn,
                displacement_rate: lateral_rate,
                row_velocity,
            }
            .observe(&mean_b, &e.field_estimate())
        };
        match aid {
            EpochAid::None => {}
            EpochAid::Zupt => {
                let sigma_m_s = t.zupt_sigma_m_s * self.rate_scale;
                let obs = Zupt { sigma_m_s }.observe(&mean_n);
                self.apply_joint(&obs, &SMatrix::zeros(), "ZUPT");
            }
            EpochAid::NonHolonomic => {
                let (obs, h_a) = nhc(self);
                self.apply_joint(&obs, &h_a, "NHC");
            }
            EpochAid::StandSpeed | EpochAid::AxialSpeed => {
                let course = self.chain.stand_drilling_speed.filter(|_| course_speed_ok);
                let (speed, axial, rate) = if aid == EpochAid::StandSpeed {
                    (
                        self.chain.stand_speed,
                        t.pipe_speed_axial_sigma_m_s,
                        lateral_rate,
                    )
                } else if course.is_none() && rop_m_s.is_some() && axial_d > 0.0 {
                    // The rig's rate: its misfit is the depth misfit's difference.
                    let rate = Vector3::new(lateral_d, axial_d, lateral_d);
                    (rop_m_s, crate::engine::NHC_FLOOR_M_S, rate)
                } else {
                    (course.or(rop_m_s), t.axial_speed_sigma_m_s, lateral_rate)
                };
                match speed {
                    Some(speed_m_s) => {
                        let (obs, h_a) = MisalignedAxialSpeed {
                            speed_m_s,
                            lateral_sigma_m_s: lateral,
                            axial_sigma_m_s: axial * self.rate_scale,
                            turn,
                            displacement_rate: rate,
                            row_velocity,
                        }
                        .observe(&mean_b, &a);
                        self.apply_joint(&obs, &h_a, "axial speed");
                    }
                    None if aid == EpochAid::AxialSpeed => {
                        let (obs, h_a) = nhc(self);
                        self.apply_joint(&obs, &h_a, "NHC");
                    }
                    None => {}
                }
            }
        }
    }

    fn field_estimate(&self) -> FieldEstimate {
        self.field
            .as_ref()
            .map_or(FieldEstimate::zeros(), |f| f.aug.estimate)
    }

    /// The hole's survey angles now: the tool's, corrected by the misalignment estimate when the
    /// field states are on.
    pub(super) fn hole_angles_now(&self) -> SurveyAngles {
        let angles = self.solution().angles;
        match &self.field {
            Some(f) => hole_angles(self.ins.state(), &f.aug.estimate, angles.azimuth),
            None => angles,
        }
    }

    /// The tally's course corrected by the depth-scale estimate.
    pub(super) fn field_course(&self, course: f64) -> f64 {
        course / (1.0 + self.field_estimate()[SCALE])
    }

    /// A stand completed with the field states: its displacement's sensitivity `G` to them
    /// enters the chain's error state (M4) or the chain's sensitivity (M3).
    pub(super) fn field_stand(&mut self, course_tally: f64) {
        let nav = *self.ins.state();
        let chain_state = self.method.aiding().chain_state;
        let Some(field) = self.field.as_mut() else {
            return;
        };
        let a = field.aug.estimate;
        let d = stand_displacement(&field.station_nav, &nav, course_tally, &a);
        let g = stand_sensitivity(&field.station_nav, &nav, course_tally, &a, &d);
        field.station_nav = nav;
        let first = field.stands == 0;
        field.stands += 1;
        let reference = if first {
            field.tuning.depth_reference_sigma_m.powi(2)
        } else {
            0.0
        };
        if chain_state {
            field.aug.chain_transition(&mut self.kf, &g);
            self.sigmas = None;
            if let Some(h) = self.history.as_mut() {
                h.field_stand(&g);
            }
            // Tortuosity: the arc misses the hole across it.
            // and the first course carries the depth reference error along it.
            let s2 = field.tuning.stand_lateral_sigma_m.powi(2);
            if s2 > 0.0 || reference > 0.0 {
                let angles = self.hole_angles_now();
                let u = hole_direction_enu(angles.inclination, angles.azimuth);
                let uu = u * u.transpose();
                let q = s2 * (Matrix3::identity() - uu) + reference * uu;
                self.add_chain_noise(&q);
            }
        } else {
            field.sensitivity += g;
        }
    }

    /// The station update of the method's row with the field states.
    pub(super) fn field_station(&mut self, station: crate::nav::earth::Position, sigma_m: f64) {
        let nav = *self.ins.state();
        let Some(field) = self.field.as_ref() else {
            return;
        };
        let lateral = field.tuning.stand_lateral_sigma_m;
        let reference = field.tuning.depth_reference_sigma_m;
        match self.method.aiding().connection {
            StationAid::None => {}
            StationAid::Position => {
                let obs = StationPosition {
                    station,
                    sigma_m: (sigma_m.powi(2) + lateral.powi(2) + reference.powi(2)).sqrt(),
                }
                .observe(&nav);
                // z = p − p_station, the station's error J δa: H_a = −J in (L, λ, h).
                let m = LocalMetres::at(&station);
                let mut h_a = SMatrix::<f64, 3, A>::zeros();
                for j in 0..A {
                    let g = m.to_geodetic(&field.sensitivity.column(j).into_owned());
                    h_a.set_column(j, &(-g));
                }
                self.apply_joint(&obs, &h_a, "MCM station");
            }
            StationAid::AlongHole => {
                let angles = self.hole_angles_now();
                let obs = StationAlongHole {
                    station,
                    axis_enu: hole_direction_enu(angles.inclination, angles.azimuth),
                    sigma_m: MCM_ARC_MISFIT_M,
                }
                .observe(&nav);
                self.apply_joint(&obs, &SMatrix::zeros(), "MCM station (along hole)");
            }
        }
    }

    /// [`Engine::apply`] with the field states: the joint update, gated as the 21-state one.
    pub(super) fn apply_joint<const M: usize>(
        &mut self,
        obs: &Observation<M>,
        h_a: &SMatrix<f64, M, A>,
        kind: &'static str,
    ) {
        let gate = chi2_gate_9999(M) * self.tuning.gate_scale;
        let Some(field) = self.field.as_mut() else {
            return;
        };
        let out = field.aug.update(&mut self.kf, obs, h_a, gate);
        match out.x {
            Some((x, da)) => {
                self.counts.updates_accepted += 1;
                self.gate_watch.accepted();
                self.sigmas = None;
                field.aug.feed_back(&da);
                if !self.method.aiding().chain_state {
                    // M3's chain was built with the old estimate: it moves with it.
                    let shift = field.sensitivity * da;
                    self.chain.correct(&shift);
                }
                self.feed_back(&x);
                if self.history.is_some() {
                    let (nav, estimates) = (*self.ins.state(), self.estimates());
                    if let Some(h) = self.history.as_mut() {
                        h.field_update(obs, h_a, (&x, &da), &nav, &estimates);
                    }
                }
            }
            None => {
                self.counts.updates_rejected += 1;
                let time = self.ins.state().time;
                self.events.push(super::EngineEvent::UpdateRejected {
                    time,
                    kind,
                    nis: out.outcome.nis,
                });
                self.note_rejection(out.outcome.nis, M);
            }
        }
    }

    /// The field states' estimate `[μ̂_x, μ̂_z, ŝ]` and 1σ, when they are on.
    pub fn field_states(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        self.field.as_ref().map(|f| {
            (
                f.aug.estimate.fixed_rows::<3>(0).into_owned(),
                f.aug.sigma().fixed_rows::<3>(0).into_owned(),
            )
        })
    }

    /// The g-sensitivity estimate `Ĝ` and its 1σ (row = gyro, column = specific-force axis,
    /// rad/s per m/s²), when its states are on.
    pub fn field_gyro_g(&self) -> Option<(Matrix3<f64>, Matrix3<f64>)> {
        let f = self.field.as_ref().filter(|f| f.tuning.gyro_g_states())?;
        let sigma = f.aug.sigma();
        Some((
            f.aug.gyro_g(),
            Matrix3::from_fn(|i, j| sigma[GYRO_G + 3 * i + j]),
        ))
    }

    /// The sag estimate `ĝ` and its 1σ (rad at 90° inclination), when the sag state is on.
    pub fn field_sag(&self) -> Option<(f64, f64)> {
        let f = self.field.as_ref().filter(|f| f.tuning.sag_state())?;
        Some((f.aug.estimate[SAG], f.aug.sigma()[SAG]))
    }

    /// The shock gate's count, when the field states are on.
    pub fn field_counts(&self) -> Option<FieldCounts> {
        self.field.as_ref().map(|f| f.counts)
    }
}
