//! Filter tuning for a replayed recording: the filter must assume the noise it is fed.

use crate::sensor::{FixedBias, RecordedNoise};
use crate::survey::{FilterTuning, VIBRATING_TOOL_ACCEL_BIAS_RW, VIBRATING_TOOL_GYRO_BIAS_RW};

impl FilterTuning {
    /// Tuning for a recorded-noise replay (paper §4.2: the record's mean removed, `bias` added).
    /// Each axis' white-noise density is taken from the record as `σ·√Δt` of its mean-removed
    /// samples, per axis (the largest sets the scalar density). A record of a
    /// disturbed platform (the PSINS vehicle log in `data/recorded-imu/` is 15–50× noisier than the FOG
    /// prototype) would otherwise make the innovation gate reject every update. The constant
    /// biases' 1σ are `bias`'s magnitudes; the bias-instability states are off; the biases drift
    /// as slow random walks (assumed); everything else
    /// is [`FilterTuning::default`].
    pub fn for_recording(record: &RecordedNoise, bias: &FixedBias) -> Self {
        let mut t = FilterTuning::default();
        let dt = 1.0 / record.sample_rate_hz;
        let sigma = |k: usize| {
            let c = record.column(k);
            let n = c.len().max(1) as f64;
            let mean = c.iter().sum::<f64>() / n;
            (c.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
        };
        // Each axis its own density: the largest sets the scalar, the others are its fractions.
        let axes = |first: usize| -> ([f64; 3], f64) {
            let d = [0, 1, 2].map(|k| sigma(first + k) * dt.sqrt());
            let m = d.iter().cloned().fold(0.0, f64::max);
            (d.map(|x| if m > 0.0 { x / m } else { 1.0 }), m)
        };
        let (gyro_scale, gyro_arw) = axes(0);
        let (accel_scale, accel_vrw) = axes(3);
        t.process.gyro_arw = gyro_arw;
        t.process.accel_vrw = accel_vrw;
        t.process.gyro_axis_scale = gyro_scale;
        t.process.accel_axis_scale = accel_scale;
        // The record's density is all the filter knows of its noise: no separate bias
        // instability (the paper's Gauss–Markov states belong to the paper's FOGs).
        t.process.gyro_gm_sigma = [0.0; 3];
        // A real unit's bias drifts over hours, which a white density does not describe and a
        // short record cannot measure: assumed slow random walks, the vibrating tool's.
        t.process.gyro_bias_rw = VIBRATING_TOOL_GYRO_BIAS_RW;
        t.process.accel_bias_rw = VIBRATING_TOOL_ACCEL_BIAS_RW;
        t.initial.gyro_bias_rad_s = bias.gyro.amax().max(1e-9);
        t.initial.accel_bias_m_s2 = bias.accel.amax().max(1e-6);
        t
    }
}
