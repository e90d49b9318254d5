//! Pipe connections: the survey stations the engine takes by minimum curvature from the tally,
//! and the aiding the method's row asks for at each ([`StationAid`]): M3's station position,
//! M4's along-hole position against the chain's error state.

use super::{angle_var, guard, Engine, EngineEvent, StationAid};
use crate::aiding::{StationAlongHole, StationPosition};
use crate::filter::error_state::LocalMetres;
use crate::filter::model::{StateMat, ATT, CHAIN, POS};
use crate::nav::angles::{hole_direction_enu, SurveyAngles};
use crate::nav::earth::Position;
use nalgebra::Matrix3;

/// A survey station the engine has taken (M3's MCM chain, and what `survey` reports).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StationRecord {
    pub time: f64,
    pub md: f64,
    pub angles: SurveyAngles,
    /// The minimum-curvature position of the station (M4: corrected by the estimate of the
    /// chain's error after the station's update).
    pub mcm_position: Position,
}

/// The minimum-curvature arc's misfit to the hole along it over one stand (m, 1σ): the tally
/// measures the hole's length, so along the hole this is second order in the hole's departure
/// from a circular arc. The chain's accumulated errors are its state, not this.
pub(super) const MCM_ARC_MISFIT_M: f64 = 1e-3;

/// `P₀`'s chain block: the chain starts at the tie-in the INS starts from, so its error is the
/// INS's initial position error (in ENU metres).
pub(super) fn chain_starts_at_the_tie_in(p0: &mut StateMat, tie_in: &Position) {
    let t = LocalMetres::at(tie_in).matrix();
    let pp = p0.fixed_view::<3, 3>(POS, POS).into_owned();
    let cross = t * pp;
    p0.fixed_view_mut::<3, 3>(CHAIN, POS).copy_from(&cross);
    p0.fixed_view_mut::<3, 3>(POS, CHAIN)
        .copy_from(&cross.transpose());
    p0.fixed_view_mut::<3, 3>(CHAIN, CHAIN)
        .copy_from(&(t * pp * t.transpose()));
}

impl Engine {
    /// A pipe connection: checks the tally, takes the station by minimum curvature, and aids
    /// as the method's row says ([`StationAid`]).
    pub(super) fn connection(&mut self, md: f64) {
        let now = self.ins.state().time;
        let last = *self.stations.last().expect("the tie-in is always present");
        let sign = if self.tripping_out { -1.0 } else { 1.0 };
        if let Some(reason) = guard::connection_fault(md, last.md, sign) {
            self.counts.connections_rejected += 1;
            self.events.push(EngineEvent::ConnectionRejected {
                time: now,
                md,
                reason,
            });
            return;
        }
        let tally_course = md - last.md;
        self.propagate();
        let angles = self.hole_angles_now();
        let course = self.field_course(tally_course);
        let station = self
            .chain
            .next_station(&last.angles, &angles, course, now - last.time);
        if self.method.aiding().chain_state {
            let q = self.chain.stand_noise(
                &last.angles,
                &angles,
                course,
                self.tuning.pipe_tally_sigma_m,
                self.tuning.process.gyro_arw,
                angle_var(&self.kf.p),
            );
            self.add_chain_noise(&q);
        }
        if self.field.is_some() {
            self.field_stand(tally_course);
        }
        self.chain.end_stand();
        let p = &self.kf.p;
        let mean_inc = 0.5 * (last.angles.inclination + angles.inclination);
        let angle_sigma = (0.5 * (p[(ATT, ATT)] + p[(ATT + 1, ATT + 1)])
            + mean_inc.sin().powi(2) * p[(ATT + 2, ATT + 2)])
            .sqrt();
        let sigma_m = self
            .chain
            .station_sigma(course, self.tuning.pipe_tally_sigma_m, angle_sigma);
        match self.method.aiding().connection {
            _ if self.field.is_some() => self.field_station(station, sigma_m),
            StationAid::None => {}
            StationAid::Position => {
                let obs = StationPosition { station, sigma_m }.observe(self.ins.state());
                self.apply(&obs, "MCM station");
            }
            StationAid::AlongHole => {
                // Along the hole the chain and the INS agree but for the chain's error state
                // (the tallies and the angle errors the INS's path does not share) and the
                // arc's misfit to the hole over the stand.
                let obs = StationAlongHole {
                    station,
                    axis_enu: hole_direction_enu(angles.inclination, angles.azimuth),
                    sigma_m: MCM_ARC_MISFIT_M,
                }
                .observe(self.ins.state());
                self.apply(&obs, "MCM station (along hole)");
            }
        }
        let angles = self.hole_angles_now();
        self.stations.push(StationRecord {
            time: now,
            md,
            angles,
            mcm_position: self.chain.chain,
        });
    }

    /// Process noise `q` (ENU, m²) on the chain's error state at a connection. The epoch record
    /// for the smoother gets it as part of this epoch's prediction: the connection's own
    /// propagation has just opened that record, and no update has touched it yet.
    pub(super) fn add_chain_noise(&mut self, q: &Matrix3<f64>) {
        let mut block = self.kf.p.fixed_view_mut::<3, 3>(CHAIN, CHAIN);
        block += q;
        self.sigmas = None;
        if let Some(h) = self.history.as_mut() {
            h.chain_noise(q);
        }
    }
}
