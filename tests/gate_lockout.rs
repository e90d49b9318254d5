//! Recovery from an innovation-gate lockout: the field preset run with the ideal hole's filter
//! (no field states), seed 10, is one whose NHC updates are all rejected from t ≈ 719 s on;
//! without the recovery the M3 solution ran free to 80 km of horizontal error.

use fogmwd::montecarlo::{monte_carlo, RunOptions};
use fogmwd::scenario::field::FieldParams;
use fogmwd::scenario::vibration::VibrationParams;
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::{ImuSample, SensorErrorParams};
use fogmwd::simulation::Perturbations;
use fogmwd::source::SensorSource;
use fogmwd::survey::Method;

#[test]
fn a_locked_out_filter_recovers() {
    let seed = 10;
    let field = FieldParams::field();
    let vibration = VibrationParams {
        drilling_lateral_m_s: field.vibration_lateral_m_s,
        rest_m_s: field.vibration_rest_m_s,
        seed,
        ..VibrationParams::none()
    };
    let tr = Trajectory::with_vibration(TrajectoryParams::default(), vibration)
        .and_then(|t| t.with_field(field, seed))
        .unwrap();
    let source = SensorSource::Synthetic {
        params: SensorErrorParams::paper(),
        random_constant_biases: false,
    };
    // The ideal hole's filter: no field states, no robust aiding.
    let tuning = source.tuning(None).unwrap();
    let rate = tr.params().sample_rate_hz;
    let runs = monte_carlo(
        &tr,
        &[Method::M3, Method::M4],
        &tuning,
        &[seed],
        |seed| {
            let mut sensor = source.sensor(rate, seed).unwrap();
            move |s: &ImuSample| sensor.apply(s)
        },
        |_| Perturbations::none(),
        RunOptions {
            history_every: None,
            smooth: true,
        },
        &|| {},
    )
    .unwrap();
    let m3 = &runs[0][0];
    assert!(m3.counts.gate_lockouts >= 1, "{:?}", m3.counts);
    // Tens of thousands of rejections without the recovery; a few dozen with it.
    assert!(m3.counts.updates_rejected < 500, "{:?}", m3.counts);
    for run in runs.iter().flatten() {
        let filter = run.maxima.whole_run.horizontal_m;
        assert!(
            filter < 20.0,
            "{:?} horizontal maximum {filter} m",
            run.method
        );
        // The smoother replays the recovery's scaling within its epoch.
        let smoothed = run.smoothed.as_ref().unwrap().maxima.whole_run.horizontal_m;
        assert!(smoothed < filter, "{:?} smoothed {smoothed} m", run.method);
    }
}
