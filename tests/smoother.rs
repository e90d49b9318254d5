//! Issue 7: M4 and its smoothed definitive survey over a Monte Carlo of 100 seeds — station NEES
//! of the filter and of the smoother against the 95 % χ² interval for their average, and the
//! smoother never worse than the filter at any station (RMS over the seeds). Same realisations as
//! tests/consistency.rs: per-seed constant biases, initial errors from P₀, pipe-tally errors.

use fogmwd::evaluate::NavError;
use fogmwd::montecarlo::{monte_carlo, smoothed_runs, station_nees, RunOptions};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::{SensorErrorParams, SensorModel};
use fogmwd::simulation::{run_method_smoothed_on, MethodRun, Perturbations};
use fogmwd::survey::{FilterTuning, Method};

fn monte_carlo_m4(params: TrajectoryParams, seeds: &[u64]) -> (Vec<MethodRun>, Vec<MethodRun>) {
    let tr = Trajectory::new(params).unwrap();
    let base = SensorErrorParams::paper();
    let tuning = FilterTuning::for_sensor(&base);
    let pipes = tr.connections().len();
    let runs = monte_carlo(
        &tr,
        &[Method::M4],
        &tuning,
        seeds,
        |seed| {
            let mut m = SensorModel::new(base.with_random_constant_biases(seed), seed).unwrap();
            move |s: &fogmwd::sensor::ImuSample| m.apply(s)
        },
        |seed| Perturbations::draw(&tuning, &tr.initial().position, pipes, seed),
        RunOptions {
            history_every: None,
            smooth: true,
        },
        &|| {},
    )
    .unwrap();
    let filter = runs.into_iter().next().unwrap();
    let smoothed = smoothed_runs(&filter).expect("every run smoothed");
    (filter, smoothed)
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = values.collect();
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn m4_and_its_smoother_are_consistent_and_the_smoother_is_never_worse() {
    let seeds: Vec<u64> = (1..=100).collect();
    let (filter, smoothed) = monte_carlo_m4(TrajectoryParams::default(), &seeds);
    let mut outside = Vec::new();
    for (name, runs) in [("M4", &filter), ("M4+smoother", &smoothed)] {
        let nees = station_nees(runs);
        assert_eq!(nees.len(), 14, "{name}");
        let (lo, hi) = (nees[0].lower, nees[0].upper);
        println!("{name}: average station NEES, 95 % interval [{lo:.3}, {hi:.3}]");
        for s in &nees {
            println!(
                "  MD {:>5.1} m: position {:.3}  attitude {:.3}",
                s.md_m, s.position, s.attitude
            );
            for (what, v) in [("position", s.position), ("attitude", s.attitude)] {
                if !(lo..=hi).contains(&v) {
                    outside.push(format!("{name} {what} at MD {} m: {v:.3}", s.md_m));
                }
            }
        }
    }
    // The smoother against the filter, station by station, RMS over the seeds.
    let mut worse = Vec::new();
    for i in 0..14 {
        let f = |runs: &[MethodRun], g: fn(&NavError) -> f64| {
            rms(runs.iter().map(|r| g(&r.stations[i].error)))
        };
        let h: fn(&NavError) -> f64 = |e| e.horizontal_m();
        let v: fn(&NavError) -> f64 = |e| e.vertical_m;
        let a: fn(&NavError) -> f64 = |e| e.azimuth_deg;
        let inc: fn(&NavError) -> f64 = |e| e.inclination_deg;
        println!(
            "MD {:>5.1} m  RMS horizontal filter {:.3} smoother {:.3} m, vertical {:.3} {:.3} m, azimuth {:.4} {:.4} deg",
            filter[0].stations[i].md,
            f(&filter, h),
            f(&smoothed, h),
            f(&filter, v),
            f(&smoothed, v),
            f(&filter, a),
            f(&smoothed, a)
        );
        for (what, g) in [
            ("horizontal", h),
            ("vertical", v),
            ("azimuth", a),
            ("inclination", inc),
        ] {
            // A hair of slack for the last station, where the two are the same estimate.
            if f(&smoothed, g) > f(&filter, g) * (1.0 + 1e-9) + 1e-12 {
                worse.push(format!("{what} at station {}", i + 1));
            }
        }
    }
    assert!(
        worse.is_empty(),
        "smoother worse than the filter: {worse:?}"
    );
    assert!(
        outside.is_empty(),
        "NEES outside the 95 % interval: {outside:?}"
    );
}

#[test]
fn smoothing_an_error_free_run_changes_nothing_that_matters() {
    // Error-free samples, INS at the truth: both must stay at the truth, and the smoothed
    // covariance can only be at or below the filter's at every station.
    let tr = Trajectory::new(TrajectoryParams {
        duration_s: 800.0,
        ..Default::default()
    })
    .unwrap();
    let run = run_method_smoothed_on(
        &tr,
        tr.epochs(),
        Method::M4,
        &FilterTuning::default(),
        |s: &fogmwd::sensor::ImuSample| *s,
        &Perturbations::none(),
        None,
        true,
    )
    .unwrap();
    let s = run.smoothed.as_ref().unwrap();
    println!(
        "error-free: filter {:?}\nsmoother {:?}",
        run.maxima.whole_run, s.maxima.whole_run
    );
    assert!(
        s.maxima.whole_run.horizontal_m < 0.01,
        "{:?}",
        s.maxima.whole_run
    );
    assert!(s.maxima.whole_run.azimuth_deg < 1e-3);
    assert_eq!(s.stations.len(), run.stations.len());
    for (a, b) in s.stations.iter().zip(&run.stations) {
        let d = b.position_covariance - a.position_covariance;
        let min_eig = d.symmetric_eigen().eigenvalues.min();
        assert!(
            min_eig > -1e-9 * b.position_covariance.norm(),
            "MD {}: {min_eig}",
            a.md
        );
    }
}
