//! What the field-hole integration tests share: M4 over a set of seeds in a field hole, each seed
//! drawing its own field values, constant biases and initial error (`--consistency`).

use fogmwd::montecarlo::{monte_carlo, RunOptions};
use fogmwd::scenario::field::FieldParams;
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::SensorErrorParams;
use fogmwd::simulation::MethodRun;
use fogmwd::simulation::Perturbations;
use fogmwd::source::SensorSource;
use fogmwd::survey::Method;

/// M4's runs of seeds 1..=`runs` on the standard well with `field`, the field states on, the
/// filter's tuning changed by `adjust` after the field states' own.
pub fn m4_field_runs(
    field: FieldParams,
    runs: u64,
    adjust: impl Fn(&mut fogmwd::survey::FilterTuning),
) -> Vec<MethodRun> {
    let tr = Trajectory::new(TrajectoryParams::default())
        .unwrap()
        .with_field(field, 1)
        .unwrap();
    let source = SensorSource::Synthetic {
        params: SensorErrorParams::paper(),
        random_constant_biases: true,
    };
    let mut tuning = source.tuning(None).unwrap().with_field_states(&field, &tr);
    adjust(&mut tuning);
    let rate = tr.params().sample_rate_hz;
    let seeds: Vec<u64> = (1..=runs).collect();
    let mut by_method = monte_carlo(
        &tr,
        &[Method::M4],
        &tuning,
        &seeds,
        |seed| {
            let mut sensor = source.sensor(rate, seed).unwrap();
            move |s: &fogmwd::sensor::ImuSample| sensor.apply(s)
        },
        |seed| Perturbations::for_run(&tuning, &tr, seed),
        RunOptions::default(),
        &|| {},
    )
    .unwrap();
    by_method.swap_remove(0)
}
