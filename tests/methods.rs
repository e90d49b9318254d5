//! The methods on the paper's setup: what the physics says must hold, and determinism.

use fogmwd::montecarlo::{monte_carlo, RunOptions};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::{ImuSample, SensorErrorParams, SensorModel};
use fogmwd::simulation::{run_method, Perturbations};
use fogmwd::survey::{FilterTuning, Method};

fn sensor(seed: u64) -> impl FnMut(&ImuSample) -> ImuSample {
    let mut m = SensorModel::new(SensorErrorParams::paper(), seed).unwrap();
    move |s: &ImuSample| m.apply(s)
}

#[test]
fn m3_beats_m1_and_m2_after_the_first_connection_and_keeps_the_tilt_bounded() {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    let tuning = FilterTuning::default();
    let methods = [Method::M1, Method::M2, Method::M3];
    let seeds = [1, 2, 3, 4];
    let runs = monte_carlo(
        &tr,
        &methods,
        &tuning,
        &seeds,
        sensor,
        |_| Perturbations::none(),
        RunOptions::default(),
        &|| {},
    )
    .unwrap();
    for (i, seed) in seeds.iter().enumerate() {
        let h = |m: usize| runs[m][i].maxima.after_first_connection.horizontal_m;
        println!(
            "seed {seed}: after the first connection H  M1 {:.2}  M2 {:.2}  M3 {:.2} m",
            h(0),
            h(1),
            h(2)
        );
        assert!(h(2) < h(0) && h(2) < h(1), "seed {seed}");
        let m3 = runs[2][i].maxima.whole_run;
        // Gravity and the NHC bound the tilt; nothing observes the heading (docs/discussion.md).
        assert!(
            m3.inclination_deg < 0.05 && m3.toolface_deg < 0.1,
            "seed {seed}: {m3:?}"
        );
        assert_eq!(runs[2][i].counts.updates_rejected, 0, "seed {seed}");
    }
}

#[test]
fn the_same_seed_gives_bit_identical_runs_in_parallel_and_alone() {
    let tr = Trajectory::new(TrajectoryParams {
        duration_s: 700.0,
        ..Default::default()
    })
    .unwrap();
    let tuning = FilterTuning::default();
    let parallel = monte_carlo(
        &tr,
        &[Method::M3],
        &tuning,
        &[5, 6, 7],
        sensor,
        |_| Perturbations::none(),
        RunOptions {
            history_every: Some(50),
            smooth: false,
        },
        &|| {},
    )
    .unwrap();
    for (i, seed) in [5u64, 6, 7].iter().enumerate() {
        let alone = run_method(&tr, Method::M3, &tuning, sensor(*seed), Some(50)).unwrap();
        assert_eq!(alone, parallel[0][i], "seed {seed}");
    }
    assert_ne!(parallel[0][0], parallel[0][1]);
}

#[test]
fn the_azimuth_maximum_is_placed_at_its_first_sample() {
    // Every sample in the history: the sample `azimuth_max_at` names holds the maximum, and no
    // sample before it reaches it.
    let tr = Trajectory::new(TrajectoryParams {
        duration_s: 700.0,
        ..Default::default()
    })
    .unwrap();
    let run = run_method(
        &tr,
        Method::M4,
        &FilterTuning::default(),
        sensor(3),
        Some(1),
    )
    .unwrap();
    let max = run.maxima.whole_run.azimuth_deg;
    let at = run.azimuth_max_at;
    assert!(max > 0.0);
    let k = run
        .history
        .iter()
        .position(|h| h.time == at.time_s)
        .expect("a sample's time");
    assert_eq!(run.history[k].md, at.md_m);
    assert_eq!(run.history[k].error.azimuth_deg.abs(), max);
    assert!(run.history[..k]
        .iter()
        .all(|h| h.error.azimuth_deg.abs() < max));
    assert!(run.history.iter().all(|h| h.error.azimuth_deg.abs() <= max));
}
