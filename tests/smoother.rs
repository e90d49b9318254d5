//! Issue 7: M4 and its smoothed definitive survey over a Monte Carlo — station NEES of the filter
//! and of the smoother against the 95 % χ² interval for their average, and the smoother against
//! the filter station by station (RMS over the seeds). Same realisations as tests/consistency.rs:
//! per-seed constant biases, initial errors from P₀, pipe-tally errors.

use fogmwd::evaluate::NavError;
use fogmwd::montecarlo::{monte_carlo, smoothed_runs, station_nees, RunOptions};
use fogmwd::scenario::{Trajectory, TrajectoryParams, VibrationParams};
use fogmwd::sensor::{SensorErrorParams, SensorModel};
use fogmwd::simulation::{run_method_smoothed_on, MethodRun, Perturbations};
use fogmwd::survey::{FilterTuning, Method};

fn monte_carlo_m4(
    params: TrajectoryParams,
    tuning: &FilterTuning,
    seeds: &[u64],
) -> (Vec<MethodRun>, Vec<MethodRun>) {
    let tr = Trajectory::new(params).unwrap();
    let base = SensorErrorParams::paper();
    let pipes = tr.connections().len();
    let runs = monte_carlo(
        &tr,
        &[Method::M4],
        tuning,
        seeds,
        |seed| {
            let mut m = SensorModel::new(base.with_random_constant_biases(seed), seed).unwrap();
            move |s: &fogmwd::sensor::ImuSample| m.apply(s)
        },
        |seed| Perturbations::draw(tuning, &tr.initial().position, pipes, seed),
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

/// What one Monte Carlo shows: the stations where the NEES is above the interval, the smallest
/// position NEES (filter, smoother), the stations where the smoothed azimuth is worse beyond the
/// seeds' sampling noise, and the horizontal RMS over all stations (filter, smoother).
struct Findings {
    over: Vec<String>,
    /// Below the interval (conservative), as "name what".
    under: Vec<String>,
    lowest_position_nees: [f64; 2],
    azimuth_worse: Vec<usize>,
    horizontal_rms: [f64; 2],
    /// The largest excess of the smoothed vertical RMS over the filter's at a station (m).
    vertical_excess_m: f64,
}

fn examine(label: &str, filter: &[MethodRun], smoothed: &[MethodRun]) -> Findings {
    let n = filter.len();
    let mut over = Vec::new();
    let mut under = Vec::new();
    let mut lowest_position_nees = [f64::INFINITY; 2];
    for (k, (name, runs)) in [("M4", filter), ("M4+smoother", smoothed)]
        .into_iter()
        .enumerate()
    {
        let nees = station_nees(runs);
        assert_eq!(nees.len(), 14, "{name}");
        let (lo, hi) = (nees[0].lower, nees[0].upper);
        println!("{label}, {name}: average station NEES over {n} seeds, 95 % interval [{lo:.3}, {hi:.3}]");
        for s in &nees {
            println!(
                "  MD {:>5.1} m: position {:.3}  attitude {:.3}",
                s.md_m, s.position, s.attitude
            );
            lowest_position_nees[k] = lowest_position_nees[k].min(s.position);
            for (what, v) in [("position", s.position), ("attitude", s.attitude)] {
                if v > hi || !v.is_finite() {
                    over.push(format!("{name} {what} at MD {} m: {v:.3}", s.md_m));
                }
                if v < lo {
                    under.push(format!("{name} {what} at MD {} m: {v:.3}", s.md_m));
                }
            }
        }
    }
    // The smoother against the filter, station by station, RMS over the seeds.
    let h: fn(&NavError) -> f64 = |e| e.horizontal_m();
    let v: fn(&NavError) -> f64 = |e| e.vertical_m;
    let a: fn(&NavError) -> f64 = |e| e.azimuth_deg;
    let station_rms = |runs: &[MethodRun], i: usize, g: fn(&NavError) -> f64| {
        rms(runs.iter().map(|r| g(&r.stations[i].error)))
    };
    let mut azimuth_worse = Vec::new();
    let mut horizontal_rms = [0.0; 2];
    let mut vertical_excess_m = f64::NEG_INFINITY;
    for i in 0..14 {
        println!(
            "{label}: MD {:>5.1} m  RMS horizontal filter {:.4} smoother {:.4} m, vertical {:.4} {:.4} m, azimuth {:.4} {:.4} deg",
            filter[0].stations[i].md,
            station_rms(filter, i, h),
            station_rms(smoothed, i, h),
            station_rms(filter, i, v),
            station_rms(smoothed, i, v),
            station_rms(filter, i, a),
            station_rms(smoothed, i, a)
        );
        // Worse beyond the seeds' sampling noise: the mean over the seeds of the paired
        // difference of squared errors (smoother − filter) above twice its standard error.
        for (what, g) in [("horizontal", h), ("vertical", v), ("azimuth", a)] {
            let d: Vec<f64> = filter
                .iter()
                .zip(smoothed)
                .map(|(f, s)| g(&s.stations[i].error).powi(2) - g(&f.stations[i].error).powi(2))
                .collect();
            let m = d.iter().sum::<f64>() / n as f64;
            let sd = (d.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt();
            let raw = station_rms(smoothed, i, g) > station_rms(filter, i, g);
            let significant = m > 2.0 * sd / (n as f64).sqrt();
            if raw {
                println!(
                    "{label}: MD {:>5.1} m {what}: smoother worse{}",
                    filter[0].stations[i].md,
                    if significant {
                        ", beyond 2 standard errors"
                    } else {
                        " (within 2 standard errors)"
                    }
                );
            }
            if what == "azimuth" && significant {
                azimuth_worse.push(i + 1);
            }
        }
        horizontal_rms[0] += station_rms(filter, i, h).powi(2) / 14.0;
        horizontal_rms[1] += station_rms(smoothed, i, h).powi(2) / 14.0;
        vertical_excess_m =
            vertical_excess_m.max(station_rms(smoothed, i, v) - station_rms(filter, i, v));
    }
    let horizontal_rms = horizontal_rms.map(f64::sqrt);
    println!(
        "{label}: horizontal RMS over all stations: filter {:.4} m, smoother {:.4} m",
        horizontal_rms[0], horizontal_rms[1]
    );
    Findings {
        over,
        under,
        lowest_position_nees,
        azimuth_worse,
        vertical_excess_m,
        horizontal_rms,
    }
}

#[test]
fn m4_is_never_over_confident_consistent_when_told_its_tool_and_smoothing_improves_azimuth() {
    // 30 seeds keep each Monte Carlo near a minute on two cores; FOGMWD_SEEDS=100 reproduces
    // the closing note's.
    let n: u64 = std::env::var("FOGMWD_SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30);
    let seeds: Vec<u64> = (1..=n).collect();
    let base = SensorErrorParams::paper();
    // The shipped tuning assumes a vibrating tool; the simulated one does not vibrate, and the
    // tuning for that tool (FilterTuning::for_tool) is what the Monte Carlo's physics is.
    let shipped = FilterTuning::for_sensor(&base);
    let matched = FilterTuning::for_tool(&base, &VibrationParams::none());
    let mut lowest = Vec::new();
    for (label, tuning) in [
        ("vibrating-tool tuning", &shipped),
        ("tuned to the simulated tool", &matched),
    ] {
        let (filter, smoothed) = monte_carlo_m4(TrajectoryParams::default(), tuning, &seeds);
        let f = examine(label, &filter, &smoothed);
        assert!(f.over.is_empty(), "{label}: over-confident: {:?}", f.over);
        assert!(
            f.azimuth_worse.is_empty(),
            "{label}: smoothed azimuth worse at stations {:?}",
            f.azimuth_worse
        );
        assert!(f.horizontal_rms[1] < f.horizontal_rms[0], "{label}");
        if tuning == &matched {
            // The vertical at the stations is the tie-in's offset and the tallies' sum, which no
            // later measurement observes: the smoother must leave it as it is. With the chain's
            // error as white station noise it made it up to 0.7 mm worse (30 seeds); as the
            // chain's error state, within 0.1 mm.
            println!(
                "{label}: largest smoothed vertical excess {:.2} mm",
                1e3 * f.vertical_excess_m
            );
            assert!(
                f.vertical_excess_m < 3e-4,
                "{label}: {} m",
                f.vertical_excess_m
            );
        }
        if tuning == &matched {
            // Told the tool it has, filter and smoother are consistent: their NEES inside the
            // interval at every station, position and attitude. (With the filter assuming a bias
            // drift the sensor lacks, the attitude was below it at 10 of 14 stations, the
            // smoother's at all.)
            assert!(f.under.is_empty(), "{label}: conservative: {:?}", f.under);
        }
        lowest.push(f.lowest_position_nees);
    }
    // The vibration noise the shipped tuning assumes is where its position conservatism comes
    // from: told the simulated tool's, the filter's and the smoother's NEES rise towards 3.
    for k in 0..2 {
        assert!(lowest[1][k] > 1.5 * lowest[0][k], "{lowest:?}");
    }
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
