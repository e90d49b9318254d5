//! Filter consistency over a Monte Carlo of 100 seeds (issue 4): the average NEES of position and
//! attitude at the pipe-connection stations against the two-sided 95 % χ² interval. Each seed
//! also draws the INS's initial error from P₀ and the pipe tally's errors (`Perturbations::draw`).
//!
//! The constant biases are drawn per seed (`with_random_constant_biases`): a consistency check
//! needs the filter's own assumption, biases as random constants of the tuned 1σ. With the paper's
//! one fixed bias vector for every seed the bias error is the same in every run and the average
//! NEES measures that one vector, not the filter.

use fogmwd::montecarlo::{monte_carlo, station_nees, RunOptions};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::{SensorErrorParams, SensorModel};
use fogmwd::simulation::Perturbations;
use fogmwd::survey::{FilterTuning, Method};

#[test]
fn m3_station_nees_over_100_seeds_is_never_above_the_95_percent_interval() {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    let base = SensorErrorParams::paper();
    let tuning = FilterTuning::for_sensor(&base);
    let seeds: Vec<u64> = (1..=100).collect();
    let runs = monte_carlo(
        &tr,
        &[Method::M3],
        &tuning,
        &seeds,
        |seed| {
            let mut m = SensorModel::new(base.with_random_constant_biases(seed), seed).unwrap();
            move |s: &fogmwd::sensor::ImuSample| m.apply(s)
        },
        |seed| Perturbations::draw(&tuning, &tr.initial().position, 14, seed),
        RunOptions::default(),
        &|| {},
    )
    .unwrap();
    let nees = station_nees(&runs[0]);
    let (lo, hi) = (nees[0].lower, nees[0].upper);
    println!("95 % interval for the average of 100 NEES (3 dof): [{lo:.3}, {hi:.3}]");
    for s in &nees {
        println!(
            "MD {:>5.1} m: position {:.3}  attitude {:.3}",
            s.md_m, s.position, s.attitude
        );
    }
    let inside = |v: f64| (lo..=hi).contains(&v);
    let pos_in = nees.iter().filter(|s| inside(s.position)).count();
    let att_in = nees.iter().filter(|s| inside(s.attitude)).count();
    println!(
        "inside: position {pos_in}/{n}, attitude {att_in}/{n}",
        n = nees.len()
    );
    assert_eq!(nees.len(), 14);
    // What the name promises: never over-confident (conservative is allowed; see the README).
    let over: Vec<_> = nees
        .iter()
        .filter(|s| s.position > hi || s.attitude > hi || !s.position.is_finite())
        .map(|s| s.md_m)
        .collect();
    assert!(over.is_empty(), "NEES above {hi:.3} at MD {over:?}");
}
