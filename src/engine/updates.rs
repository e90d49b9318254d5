//! The epoch's aiding updates of [`Engine`] and the closed-loop feedback of their estimates.

use super::{DrillingInput, Engine, EngineEvent, EpochAid};
use crate::aiding::{NonHolonomic, PipeSpeed, Zupt};
use crate::filter::error_state::ErrorState;
use crate::filter::kalman::chi2_gate_9999;
use crate::filter::{model, Observation};

impl Engine {
    /// The method's updates at a filter epoch ([`Aiding`]: drilling or stopped).
    pub(super) fn epoch_updates(&mut self, input: &DrillingInput) {
        if self.field.is_some() {
            self.field_epoch_updates(input.drilling, input.rop_m_s);
            return;
        }
        let nav = *self.ins.state();
        let t = &self.tuning;
        let lateral = t.nhc_sigma_m_s * self.rate_scale;
        let aid = if input.drilling {
            self.method.aiding().drilling
        } else {
            self.method.aiding().stopped
        };
        match aid {
            EpochAid::None => {}
            EpochAid::Zupt => {
                let sigma_m_s = t.zupt_sigma_m_s * self.rate_scale;
                self.apply(&Zupt { sigma_m_s }.observe(&nav), "ZUPT");
            }
            EpochAid::NonHolonomic => {
                let obs = NonHolonomic { sigma_m_s: lateral }.observe(&nav);
                self.apply(&obs, "NHC");
            }
            EpochAid::StandSpeed => {
                if let Some(speed_m_s) = self.chain.stand_speed {
                    let obs = PipeSpeed {
                        speed_m_s,
                        lateral_sigma_m_s: lateral,
                        axial_sigma_m_s: t.pipe_speed_axial_sigma_m_s * self.rate_scale,
                    }
                    .observe(&nav);
                    self.apply(&obs, "pipe speed");
                }
            }
            EpochAid::AxialSpeed => {
                if let Some(speed_m_s) = self.chain.stand_drilling_speed.or(input.rop_m_s) {
                    let obs = PipeSpeed {
                        speed_m_s,
                        lateral_sigma_m_s: lateral,
                        axial_sigma_m_s: t.axial_speed_sigma_m_s * self.rate_scale,
                    }
                    .observe(&nav);
                    self.apply(&obs, "axial speed");
                } else {
                    let obs = NonHolonomic { sigma_m_s: lateral }.observe(&nav);
                    self.apply(&obs, "NHC");
                }
            }
        }
    }

    pub(super) fn apply<const M: usize>(&mut self, obs: &Observation<M>, kind: &'static str) {
        let gate = chi2_gate_9999(M) * self.tuning.gate_scale;
        // Borrowed from the returned pair, not moved out of it (copies of the 21 states).
        let result = self.kf.update(obs, gate);
        let (outcome, x) = (&result.0, &result.1);
        match x {
            Some(x) => {
                self.counts.updates_accepted += 1;
                self.gate_watch.accepted();
                self.sigmas = None;
                self.feed_back(x);
                if self.history.is_some() {
                    let (nav, estimates) = (*self.ins.state(), self.estimates());
                    if let Some(h) = self.history.as_mut() {
                        h.update(obs, x, &nav, &estimates);
                    }
                }
            }
            None => {
                self.counts.updates_rejected += 1;
                let time = self.ins.state().time;
                self.events.push(EngineEvent::UpdateRejected {
                    time,
                    kind,
                    nis: outcome.nis,
                });
                self.note_rejection(outcome.nis, M);
            }
        }
    }

    /// Closed-loop correction with the error definitions of [`crate::filter::model`].
    pub(super) fn feed_back(&mut self, x: &model::StateVec) {
        let e = ErrorState(*x);
        let mut estimates = self.estimates();
        e.remove_from(self.ins.state_mut(), &mut estimates);
        self.accel_bias = estimates.accel;
        self.gyro_bias = estimates.gyro;
        self.gyro_gm = estimates.gyro_gm;
        // The chain's error (a state of the chain-state methods only) leaves its last station.
        if self.method.aiding().chain_state {
            self.chain.correct(&e.chain());
        }
    }
}
