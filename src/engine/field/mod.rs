//! The engine under field effects (docs/algorithms.md, "The estimator under field effects"):
//! the field states ([`crate::filter::augmented`]: tool-to-hole misalignment, the BHA's sag,
//! depth scale, the FOGs' g-sensitivity), the NHC and ZUPT on the filter epoch's mean velocity, and the shock
//! gate. Off
//! ([`FilterTuning::field`] `None`), none of this runs and the engine is the ideal hole's.

mod tuning;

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

/// Time constant (s) of the low-pass of the along-hole kinematic acceleration that `Φ`'s
/// velocity–attitude block takes under the field states ([`phi_specific_force`]).
pub const PHI_FORCE_TIME_S: f64 = 1.0;

/// The specific force `Φ`'s velocity–attitude block `−[f^n×]` takes under the field states, for
/// an epoch of mean specific force `f_n` (ENU) and length `dt`, the tool axis `axis_n` (ENU,
/// unit) and the normal gravity `g`; `previous`: the last epoch's low-passed axial acceleration.
/// Returns `g e_U + axis_n a` and the new `a`, the kinematic acceleration along the tool axis
/// through a first-order low-pass of time constant [`PHI_FORCE_TIME_S`] (the ramps' starts and
/// stops).
///
/// Why: the vibration's share of `−[f^n×] φ` moves the velocity error by `−[Δv_vib×] φ`, a
/// difference that telescopes (micrometres per second), but the NHC's noise is the vibration's
/// own velocity, so with it in `Φ` the gain (through `P_vφ`) correlates with the noise it
/// weighs: under string rotation the updates rectify it into a heading drift, and against the
/// across-hole model's tight NHC it reads as heading information the filter does not have
/// (docs/field.md, "The vibration in `Φ`'s force across the hole"). A low-pass of the whole
/// force leaves the tones that the epoch means alias near zero frequency; across the hole the
/// tool does not accelerate but by its vibration and the path's `v²κ` (4e-6 m/s² here), so that
/// part is left out altogether. Gravity is the model's normal gravity at the INS's position.
pub fn phi_specific_force(
    f_n: &Vector3<f64>,
    dt: f64,
    axis_n: &Vector3<f64>,
    g: f64,
    previous: Option<f64>,
) -> (Vector3<f64>, f64) {
    let up = Vector3::new(0.0, 0.0, g);
    let axial = phi_low_pass(previous, axis_n.dot(&(f_n - up)), dt);
    (up + axis_n * axial, axial)
}

/// One epoch of `Φ`'s first-order low-pass ([`PHI_FORCE_TIME_S`]) from `previous` (`None`: the
/// first epoch, which passes `x` as it is) towards `x` over `dt`.
fn phi_low_pass(previous: Option<f64>, x: f64, dt: f64) -> f64 {
    match previous {
        None => x,
        Some(prev) => prev + (x - prev) * (dt / (PHI_FORCE_TIME_S + dt)),
    }
}

/// The velocity the velocity aids' attitude rows `−C_n^b [v×]` take under the field states:
/// the INS's velocity along the tool axis `axis_n` (ENU, unit) through `Φ`'s low-pass, each
/// epoch of length `dt` after [`phi_specific_force`]; `previous` the last epoch's. Returns the
/// velocity and the new low-passed axial speed.
///
/// Why: an attitude error `φ` moves the aids' residual by `[v×] φ` through the body axes and by
/// `−[v×] φ` through the velocity error the INS built integrating the kinematic acceleration by
/// its tilted axes, so that it cancels (an INS that starts from rest and integrates along its
/// own axis keeps its body velocity along it). The model's velocity error carries `−φ ×` the
/// integral of `Φ`'s force, the low-passed axial acceleration, which is the low-passed axial
/// velocity; rows on the INS's whole velocity left `φ × (v − LP v)` (43 % of the speed at the
/// end of a 2 s ramp, decaying over a second) as attitude information the data do not carry:
/// heading and tilt across the tool read from every ramp (docs/field.md, "The ramps in the
/// attitude rows").
pub fn phi_row_velocity(
    velocity_n: &Vector3<f64>,
    dt: f64,
    axis_n: &Vector3<f64>,
    previous: Option<f64>,
) -> (Vector3<f64>, f64) {
    let axial = phi_low_pass(previous, axis_n.dot(velocity_n), dt);
    (axis_n * axial, axial)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phis_force_is_gravity_and_the_low_passed_axial_acceleration() {
        let g = 9.79;
        let up = Vector3::new(0.0, 0.0, g);
        let axis = Vector3::new(0.3, -0.4, -0.5f64.sqrt() * 1.1).normalize();
        let across = axis.cross(&Vector3::x()).normalize();
        let dt = 0.1;
        // A still tool: gravity exactly, whatever the across-hole force does.
        let (f, a) = phi_specific_force(&up, dt, &axis, g, None);
        assert_eq!((f, a), (up, 0.0));
        let mut prev = Some(0.0);
        for k in 0..100 {
            let shake = across * (0.3 * (k as f64 * 1.7).sin());
            let (f, a) = phi_specific_force(&(up + shake), dt, &axis, g, prev);
            assert!((f - up).norm() < 1e-15, "epoch {k}: {}", f - up);
            prev = Some(a);
        }
        // A ramp along the axis passes with the low-pass's first-order lag: after τ, 1 − e⁻¹.
        let accel = 0.017;
        let mut a = 0.0;
        let steps = (PHI_FORCE_TIME_S / dt).round() as usize;
        for _ in 0..steps {
            let f_n = up + axis * accel + across * 0.2;
            let (f, next) = phi_specific_force(&f_n, dt, &axis, g, Some(a));
            a = next;
            assert!(((f - up) - axis * a).norm() < 1e-15);
        }
        let want = 1.0 - (1.0 + dt / PHI_FORCE_TIME_S).powi(-(steps as i32));
        assert!((a / accel - want).abs() < 1e-12, "{} vs {want}", a / accel);
        assert!((a / accel - (1.0 - (-1.0f64).exp())).abs() < 0.03);
    }

    /// An INS that starts from rest and drives a stand's ramps along its own (wrong) axis keeps
    /// its body velocity along that axis: an attitude error moves the NHC's residual by nothing
    /// through the kinematic acceleration. In the model that is the velocity error `Φ`'s force
    /// builds against the rows `−C_n^b [v×] φ`; they cancel with the rows on
    /// [`phi_row_velocity`], and not with the INS's whole velocity.
    #[test]
    fn an_attitude_error_moves_the_nhc_by_nothing_through_the_ramps_with_the_rows_velocity() {
        use crate::filter::model::{navigation_system, ATT, VEL};
        use crate::nav::angles::SurveyAngles;
        use crate::nav::Position;
        let attitude = SurveyAngles::from_degrees(27.0, 170.0, 40.0).q_bn();
        let axis = attitude * Vector3::y();
        let position = Position::from_degrees(35.0, 116.0, -1000.0);
        let g = crate::nav::earth::gravity(position.latitude, position.height);
        let up = Vector3::new(0.0, 0.0, g);
        let phi = Vector3::new(1e-3, -2e-3, 3e-3);
        let dt = 0.1;
        // Rest 1 s, a 2 s ramp to 2 m/min, 10 s of drilling, a 2 s ramp down, rest 3 s.
        let speed = |t: f64| {
            let v = 2.0 / 60.0;
            let ramp = |x: f64| (x / 2.0).clamp(0.0, 1.0);
            v * (ramp(t - 1.0) - ramp(t - 13.0))
        };
        let (mut accel_lp, mut speed_lp) = (None, None);
        let mut dv_kinematic = Vector3::zeros();
        let (mut worst_rows, mut worst_whole) = (0.0f64, 0.0f64);
        for k in 1..=180 {
            let t = k as f64 * dt;
            let velocity = axis * speed(t);
            let f_n = up + axis * ((speed(t) - speed(t - dt)) / dt);
            let (f_phi, a) = phi_specific_force(&f_n, dt, &axis, g, accel_lp);
            accel_lp = Some(a);
            let nav = NavState {
                time: t,
                position,
                velocity,
                attitude,
            };
            // The kinematic share of the velocity error: `Φ`'s block with its force less the
            // block with gravity alone.
            let block = |f: &Vector3<f64>| {
                navigation_system(&nav, f)
                    .0
                    .fixed_view::<3, 3>(VEL, ATT)
                    .into_owned()
            };
            dv_kinematic += (block(&f_phi) - block(&up)) * phi * dt;
            let (row_velocity, u) = phi_row_velocity(&velocity, dt, &axis, speed_lp);
            speed_lp = Some(u);
            let share = |row_velocity: Option<Vector3<f64>>| {
                let (obs, _) = MisalignedNhc {
                    sigma_m_s: 1e-3,
                    turn: Matrix3::identity(),
                    displacement_rate: Vector3::zeros(),
                    row_velocity,
                }
                .observe(&nav, &FieldEstimate::zeros());
                obs.h.fixed_columns::<3>(VEL) * dv_kinematic + obs.h.fixed_columns::<3>(ATT) * phi
            };
            worst_rows = worst_rows.max(share(Some(row_velocity)).norm());
            worst_whole = worst_whole.max(share(None).norm());
        }
        let scale = 2.0 / 60.0 * phi.norm();
        println!(
            "largest share / (v |φ|): rows {:.2e}, whole velocity {:.3}",
            worst_rows / scale,
            worst_whole / scale
        );
        assert!(
            worst_rows < 1e-9 * scale,
            "rows velocity: {}",
            worst_rows / scale
        );
        assert!(
            worst_whole > 0.2 * scale,
            "whole velocity: {}",
            worst_whole / scale
        );
    }
}
