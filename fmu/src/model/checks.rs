//! The bounds and checks of the FMU around the model: the work one `fmi2DoStep` may do, and
//! what a model restored from a saved state must satisfy before it is used.

use super::{Model, Sensor, Source};
use crate::variables::vr;
use fmi2::Values;
use fogmwd::scenario::Trajectory;

/// Slack on the time invariant `time ≈ t0 + samples·dt`, in sample periods (the step logic
/// rounds to 1e-6 of a period; a communication point computed in floating point adds its own).
const TIME_SLACK_PERIODS: f64 = 1e-3;

impl Model {
    /// The samples `doStep(t, h)` would integrate (a frames step consumes one frame).
    pub fn step_cost(&self, t_end: f64) -> f64 {
        match &self.source {
            Source::Frames { .. } => 1.0,
            Source::External { .. } => self.samples_up_to(t_end),
            Source::BuiltIn { trajectory, .. } => {
                // The run ends with the trajectory: at most its remaining samples.
                let left = trajectory.len() as f64 - self.samples as f64;
                self.samples_up_to(t_end).min(left)
            }
        }
    }

    /// Samples from the last integrated one to the last whole one at or before `t_end`.
    fn samples_up_to(&self, t_end: f64) -> f64 {
        let target = ((t_end - self.t0) / self.dt + 1e-6).floor();
        (target - self.samples as f64).max(0.0)
    }

    /// Refuses a step that would integrate more than `step.maxSamples` samples.
    pub fn check_step(&self, t: f64, h: f64, v: &Values) -> Result<(), String> {
        let limit = f64::from(v.i(vr::STEP_MAX_SAMPLES).max(1));
        let n = self.step_cost(t + h);
        if n > limit {
            return Err(format!(
                "communicationStepSize = {h} s would integrate {n:.0} samples at sampleRate = {} Hz, more than step.maxSamples = {limit} (accepted: h up to {} s; take shorter steps, or raise step.maxSamples, at most 1e8)",
                1.0 / self.dt,
                limit * self.dt
            ));
        }
        Ok(())
    }

    /// Checks a model restored from a saved state against the saved values and times: the
    /// sample period from `sampleRate`, the experiment start, the source named by `source`,
    /// `time = t0 + samples·dt` (to the fraction of a sample a step carries over), the built-in
    /// trajectory as its parameters make it with the cursor at the sample count, and the sensor
    /// model ([`fogmwd::sensor::SensorModel::check_restored`]).
    pub fn check_restored(&self, v: &Values, start_time: f64, time: f64) -> Result<(), String> {
        let rate = v.r(vr::SAMPLE_RATE);
        if self.dt.to_bits() != (1.0 / rate).to_bits() {
            return Err(format!(
                "model dt = {:?} s (accepted: 1 / sampleRate = {:?} s)",
                self.dt,
                1.0 / rate
            ));
        }
        if self.t0.to_bits() != start_time.to_bits() {
            return Err(format!(
                "model t0 = {:?} s (accepted: the start time {start_time:?} s)",
                self.t0
            ));
        }
        let source = match self.source {
            Source::External { .. } => 0,
            Source::BuiltIn { .. } => 1,
            Source::Frames { .. } => 2,
        };
        if source != v.i(vr::SOURCE) {
            return Err(format!(
                "model source {source} (accepted: the parameter source = {})",
                v.i(vr::SOURCE)
            ));
        }
        if !matches!(self.source, Source::Frames { .. }) {
            // Frames advance one per step whatever h: their time is the master's.
            let reached = self.time();
            if !(reached.is_finite()
                && (time - reached).abs() <= self.dt * (1.0 + TIME_SLACK_PERIODS))
            {
                return Err(format!(
                    "time = {time:?} s with {} samples integrated from {:?} s at {:?} s each (accepted: t0 + samples * dt = {reached:?} s, to within one sample)",
                    self.samples, self.t0, self.dt
                ));
            }
        }
        if let Source::BuiltIn {
            trajectory,
            cursor,
            tally,
            ..
        } = &self.source
        {
            if let Some(e) = tally.errors() {
                e.check_restored()?;
            }
            let (field, seed) = trajectory.field();
            let rebuilt =
                Trajectory::new(*trajectory.params()).and_then(|t| t.with_field(*field, seed));
            if rebuilt.ok().as_ref() != Some(&**trajectory) {
                return Err("built-in trajectory differs from the one its parameters make".into());
            }
            if cursor.samples_done() as u64 != self.samples
                || cursor.samples_done() > trajectory.len()
            {
                return Err(format!(
                    "trajectory cursor at sample {} with {} samples integrated (accepted: equal, at most the trajectory's {})",
                    cursor.samples_done(),
                    self.samples,
                    trajectory.len()
                ));
            }
        }
        match &self.sensor {
            Sensor::Model(m) => m.check_restored().map_err(|e| format!("sensor model: {e}")),
            Sensor::Ideal | Sensor::Bias(_) => Ok(()),
        }
    }
}
