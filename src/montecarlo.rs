//! Monte Carlo over noise seeds: every (seed, method) run in parallel (rayon), each seeded
//! independently so the results do not depend on scheduling; and the statistics reported
//! (median, 95th percentile, station NEES against its χ² interval).

use crate::evaluate::{MaxErrors, RunMaxima};
use crate::scenario::Trajectory;
use crate::sensor::ImuSample;
use crate::simulation::{run_method_smoothed_on, MethodRun, Perturbations, RunError, StationCheck};
use crate::survey::{FilterTuning, Method};
use nalgebra::Vector3;
use rayon::prelude::*;

/// Longest well (samples) a Monte Carlo generates once for all its runs (the standard 5100 s
/// well has 510,000): beyond it each run streams its own.
pub const SHARED_EPOCHS_MAX: usize = 600_000;

/// What each run keeps besides its maxima and stations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunOptions {
    /// Record every N-th sample for plots.
    pub history_every: Option<usize>,
    /// Also smooth every aided method's run ([`MethodRun::smoothed`]).
    pub smooth: bool,
}

/// Runs `methods × seeds`; `make_sensor(seed)` builds the sample corruptor of one realisation
/// (the same seed gives every method the same sensor errors) and `perturb(seed)` its initial and
/// tally errors. Results are indexed `[method][seed]` in the given orders. `progress` is called
/// once per finished run.
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo<S>(
    trajectory: &Trajectory,
    methods: &[Method],
    tuning: &FilterTuning,
    seeds: &[u64],
    make_sensor: impl Fn(u64) -> S + Sync,
    perturb: impl Fn(u64) -> Perturbations + Sync,
    options: RunOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<MethodRun>>, RunError>
where
    S: FnMut(&ImuSample) -> ImuSample,
{
    // A well of up to SHARED_EPOCHS_MAX samples is generated once and shared by all runs (about
    // 200 bytes a sample); a longer one, or a vibrating tool's or a field hole's (different in every
    // realisation), is streamed by each run as its engine consumes it, so memory does not grow
    // with the run's length.
    let shared: Option<Vec<_>> = (!trajectory.epochs_depend_on_seed()
        && trajectory.len() <= SHARED_EPOCHS_MAX
        && methods.len() * seeds.len() > 1)
        .then(|| trajectory.epochs().collect());
    let jobs: Vec<(usize, u64)> = (0..methods.len())
        .flat_map(|m| seeds.iter().map(move |&s| (m, s)))
        .collect();
    let runs: Result<Vec<MethodRun>, RunError> = jobs
        .par_iter()
        .map(|&(m, seed)| {
            let own = trajectory.with_vibration_seed(seed);
            let epochs: Box<dyn Iterator<Item = _>> = match &shared {
                Some(epochs) => Box::new(epochs.iter().copied()),
                None => Box::new(own.epochs()),
            };
            let r = run_method_smoothed_on(
                &own,
                epochs,
                methods[m],
                tuning,
                make_sensor(seed),
                &perturb(seed),
                options.history_every,
                options.smooth && methods[m] != Method::Ins,
            );
            progress();
            r
        })
        .collect();
    let runs = runs?;
    let mut out: Vec<Vec<MethodRun>> = methods.iter().map(|_| Vec::new()).collect();
    for ((m, _), run) in jobs.iter().zip(runs) {
        out[*m].push(run);
    }
    Ok(out)
}

/// Percentile by linear interpolation between order statistics (numpy's default method), so
/// external tools reproduce it exactly. `q` in [0, 1]. NaN sorts last.
pub fn percentile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let pos = q * (v.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}

fn percentile_of(maxima: &[MaxErrors], q: f64) -> MaxErrors {
    let p = |f: fn(&MaxErrors) -> f64| percentile(&maxima.iter().map(f).collect::<Vec<_>>(), q);
    MaxErrors {
        inclination_deg: p(|m| m.inclination_deg),
        toolface_deg: p(|m| m.toolface_deg),
        azimuth_deg: p(|m| m.azimuth_deg),
        east_m: p(|m| m.east_m),
        north_m: p(|m| m.north_m),
        vertical_m: p(|m| m.vertical_m),
        horizontal_m: p(|m| m.horizontal_m),
        velocity_m_s: p(|m| m.velocity_m_s),
    }
}

/// The smoothed side of runs made with [`RunOptions::smooth`], as runs of their own (maxima,
/// final error, stations), so the same statistics apply; `None` if a run was not smoothed.
pub fn smoothed_runs(runs: &[MethodRun]) -> Option<Vec<MethodRun>> {
    runs.iter()
        .map(|r| {
            r.smoothed.as_ref().map(|s| MethodRun {
                method: r.method,
                maxima: s.maxima,
                final_error: s.final_error,
                stations: s.stations.clone(),
                history: Vec::new(),
                counts: r.counts,
                smoothed: None,
                field_states: r.field_states,
                azimuth_max_at: s.azimuth_max_at,
            })
        })
        .collect()
}

/// Per-field percentile of run maxima (whole run and after the first connection).
pub fn maxima_percentile(runs: &[MethodRun], q: f64) -> RunMaxima {
    let whole: Vec<MaxErrors> = runs.iter().map(|r| r.maxima.whole_run).collect();
    let after: Vec<MaxErrors> = runs
        .iter()
        .map(|r| r.maxima.after_first_connection)
        .collect();
    RunMaxima::from_parts(percentile_of(&whole, q), percentile_of(&after, q))
}

/// Average NEES at one station over the runs, with its two-sided 95 % χ² interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StationNees {
    pub md_m: f64,
    pub position: f64,
    pub attitude: f64,
    /// Bounds for the average of `runs` NEES values of 3 degrees of freedom.
    pub lower: f64,
    pub upper: f64,
}

/// Standard normal quantile (Acklam's rational approximation, |error| < 1.2e-9).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        let r = (-2.0 * q.ln()).sqrt();
        (((((C[0] * r + C[1]) * r + C[2]) * r + C[3]) * r + C[4]) * r + C[5])
            / ((((D[0] * r + D[1]) * r + D[2]) * r + D[3]) * r + 1.0)
    };
    if p < 0.02425 {
        tail(p)
    } else if p > 1.0 - 0.02425 {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// χ² quantile with `k` degrees of freedom (Wilson–Hilferty, 1931): relative error below 1e-3
/// for the `k ≥ 30` it is used with here (3 degrees of freedom × at least 10 runs).
pub fn chi2_quantile(k: f64, p: f64) -> f64 {
    let z = normal_quantile(p);
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

/// Station-by-station average NEES of position and attitude over the runs of one method.
pub fn station_nees(runs: &[MethodRun]) -> Vec<StationNees> {
    let n = runs.len() as f64;
    let stations = runs.iter().map(|r| r.stations.len()).min().unwrap_or(0);
    let lower = chi2_quantile(3.0 * n, 0.025) / n;
    let upper = chi2_quantile(3.0 * n, 0.975) / n;
    (0..stations)
        .map(|i| StationNees {
            md_m: runs[0].stations[i].md,
            position: runs
                .iter()
                .map(|r| r.stations[i].nees_position)
                .sum::<f64>()
                / n,
            attitude: runs
                .iter()
                .map(|r| r.stations[i].nees_attitude)
                .sum::<f64>()
                / n,
            lower,
            upper,
        })
        .collect()
}

/// One station's position error over the runs split into the hole frame of the truth's hole
/// (along the hole, high side, lateral; [`crate::nav::angles::hole_frame_enu`]): the RMS error and
/// the root of the mean variance (the filter's mean 1σ) per axis (m), and the mean error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StationAxes {
    pub md_m: f64,
    pub rms_error_m: [f64; 3],
    pub mean_sigma_m: [f64; 3],
    pub mean_error_m: [f64; 3],
}

/// One station's statistics over the runs, per axis ([`per_axis`]).
struct AxisStatistics {
    md: f64,
    rms: [f64; 3],
    sigma: [f64; 3],
    mean: [f64; 3],
}

/// Per station of `runs` (the fewest any run has): its MD, and the RMS error, the root of the
/// mean variance and the mean error per axis of what `axes` gives each run's station (its error
/// and the variances of it).
fn per_axis(
    runs: &[MethodRun],
    axes: impl Fn(&StationCheck) -> (Vector3<f64>, Vector3<f64>),
) -> Vec<AxisStatistics> {
    let n = runs.len() as f64;
    let stations = runs.iter().map(|r| r.stations.len()).min().unwrap_or(0);
    (0..stations)
        .map(|i| {
            let (mut e2, mut s2, mut mean) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            for r in runs {
                let (e, variance) = axes(&r.stations[i]);
                for k in 0..3 {
                    e2[k] += e[k] * e[k];
                    s2[k] += variance[k];
                    mean[k] += e[k];
                }
            }
            AxisStatistics {
                md: runs[0].stations[i].md,
                rms: e2.map(|v| (v / n).sqrt()),
                sigma: s2.map(|v| (v / n).sqrt()),
                mean: mean.map(|v| v / n),
            }
        })
        .collect()
}

/// [`StationAxes`] at each station of `runs` (one method's).
pub fn station_hole_axes(runs: &[MethodRun]) -> Vec<StationAxes> {
    use crate::filter::error_state::LocalMetres;
    use nalgebra::Matrix3;
    per_axis(runs, |s| {
        let t = LocalMetres::at(&s.truth.position).matrix();
        let (p, q) = (&s.nav.position, &s.truth.position);
        let e = t * Vector3::new(
            p.latitude - q.latitude,
            p.longitude - q.longitude,
            p.height - q.height,
        );
        let cov = t * s.position_covariance * t.transpose();
        let [high, lateral, along] =
            crate::nav::angles::hole_frame_enu(s.truth.hole.inclination, s.truth.hole.azimuth);
        let axes = Matrix3::from_rows(&[along.transpose(), high.transpose(), lateral.transpose()]);
        (axes * e, (axes * cov * axes.transpose()).diagonal())
    })
    .into_iter()
    .map(|a| StationAxes {
        md_m: a.md,
        rms_error_m: a.rms,
        mean_sigma_m: a.sigma,
        mean_error_m: a.mean,
    })
    .collect()
}

/// One station's attitude error over the runs, per axis of the misalignment `φ` (east, north,
/// up: the tilts and the heading, [`crate::simulation::StationCheck::attitude_covariance`]): the
/// RMS error, the root of the mean variance (the filter's mean 1σ) and the mean error (°). The
/// attitude NEES sums the three; this says which of them departs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StationAttitudeAxes {
    pub md_m: f64,
    pub rms_error_deg: [f64; 3],
    pub mean_sigma_deg: [f64; 3],
    pub mean_error_deg: [f64; 3],
}

/// [`StationAttitudeAxes`] at each station of `runs` (one method's).
pub fn station_attitude_axes(runs: &[MethodRun]) -> Vec<StationAttitudeAxes> {
    per_axis(runs, |s| {
        (s.attitude_error(), s.attitude_covariance.diagonal())
    })
    .into_iter()
    .map(|a| StationAttitudeAxes {
        md_m: a.md,
        rms_error_deg: a.rms.map(f64::to_degrees),
        mean_sigma_deg: a.sigma.map(f64::to_degrees),
        mean_error_deg: a.mean.map(f64::to_degrees),
    })
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_interpolates_like_numpy() {
        let v = [5.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(percentile(&v, 0.5), 3.0);
        assert!((percentile(&v, 0.95) - 4.8).abs() < 1e-12);
        assert_eq!(percentile(&[1.0, 2.0], 0.5), 1.5);
    }

    /// A run of one station at MD 10 m on a hole running east at 90° inclination, its estimate
    /// at `position` with `attitude` and the covariances given (filter units).
    fn one_station_run(
        position: crate::nav::earth::Position,
        attitude: nalgebra::UnitQuaternion<f64>,
        position_covariance: nalgebra::Matrix3<f64>,
        attitude_covariance: nalgebra::Matrix3<f64>,
    ) -> MethodRun {
        use crate::evaluate::NavError;
        use crate::nav::angles::SurveyAngles;
        use crate::nav::NavState;
        use crate::scenario::TruthSample;
        use crate::simulation::StationCheck;
        use nalgebra::Vector3;
        let hole = SurveyAngles::from_degrees(90.0, 90.0, 0.0);
        let truth = TruthSample {
            time: 100.0,
            position: truth_position(),
            velocity: Vector3::zeros(),
            angles: hole,
            hole,
            md: 10.0,
            moving: false,
            connection: true,
        };
        MethodRun {
            method: Method::M4,
            maxima: RunMaxima::default(),
            final_error: NavError::default(),
            stations: vec![StationCheck {
                time: 100.0,
                md: 10.0,
                nav: NavState {
                    time: 100.0,
                    position,
                    velocity: Vector3::zeros(),
                    attitude,
                },
                angles: hole,
                position_covariance,
                attitude_covariance,
                error: NavError::default(),
                truth,
                nees_position: 0.0,
                nees_attitude: 0.0,
            }],
            history: Vec::new(),
            counts: Default::default(),
            smoothed: None,
            field_states: None,
            azimuth_max_at: Default::default(),
        }
    }

    /// The truth's position of [`one_station_run`].
    fn truth_position() -> crate::nav::earth::Position {
        crate::nav::earth::Position::from_degrees(35.0, 116.0, -1000.0)
    }

    /// Two runs, one station each, on a hole running east at 90° inclination, so the hole frame
    /// is along = east, high side = up, lateral = south: the errors and covariances given in ENU
    /// metres (through the station's geodetic units) come back split by hand.
    #[test]
    fn station_hole_axes_splits_errors_and_covariances_into_the_hole_frame() {
        use crate::filter::error_state::LocalMetres;
        use crate::nav::angles::SurveyAngles;
        use crate::nav::earth::Position;
        use nalgebra::{Matrix3, Vector3};
        let truth_position = truth_position();
        let m = LocalMetres::at(&truth_position);
        let attitude = SurveyAngles::from_degrees(90.0, 90.0, 0.0).q_bn();
        let run = |error_enu: Vector3<f64>, cov_enu: Matrix3<f64>| {
            let d = m.to_geodetic(&error_enu);
            let position = Position {
                latitude: truth_position.latitude + d.x,
                longitude: truth_position.longitude + d.y,
                height: truth_position.height + d.z,
            };
            let t = m.matrix().try_inverse().unwrap();
            one_station_run(
                position,
                attitude,
                t * cov_enu * t.transpose(),
                Matrix3::identity(),
            )
        };
        // ENU errors (m) and covariances (m²); the second run's has an east–up correlation,
        // which the hole frame's diagonal leaves out.
        let runs = [
            run(
                Vector3::new(0.3, -0.2, 0.1),
                Matrix3::from_diagonal(&Vector3::new(0.04, 0.09, 0.01)),
            ),
            run(
                Vector3::new(-0.1, 0.4, 0.3),
                Matrix3::new(0.02, 0.0, 0.005, 0.0, 0.03, 0.0, 0.005, 0.0, 0.05),
            ),
        ];
        let axes = station_hole_axes(&runs);
        assert_eq!(axes.len(), 1);
        let a = &axes[0];
        assert_eq!(a.md_m, 10.0);
        // Along = east (0.3, −0.1), high side = up (0.1, 0.3), lateral = −north (0.2, −0.4).
        let rms = |x: f64, y: f64| ((x * x + y * y) / 2.0).sqrt();
        let want_rms = [rms(0.3, -0.1), rms(0.1, 0.3), rms(0.2, -0.4)];
        let want_sigma = [
            ((0.04 + 0.02) / 2.0f64).sqrt(),
            ((0.01 + 0.05) / 2.0f64).sqrt(),
            ((0.09 + 0.03) / 2.0f64).sqrt(),
        ];
        let want_mean = [0.1, 0.2, -0.1];
        for k in 0..3 {
            assert!((a.rms_error_m[k] - want_rms[k]).abs() < 1e-9, "{k}: {a:?}");
            assert!(
                (a.mean_sigma_m[k] - want_sigma[k]).abs() < 1e-9,
                "{k}: {a:?}"
            );
            assert!(
                (a.mean_error_m[k] - want_mean[k]).abs() < 1e-9,
                "{k}: {a:?}"
            );
        }
    }

    /// Two runs whose estimates are turned from the truth by known small rotations about east,
    /// north and up: the per-axis RMS, mean 1σ and mean come back in degrees.
    #[test]
    fn station_attitude_axes_splits_the_misalignment_by_axis() {
        use crate::nav::angles::SurveyAngles;
        use nalgebra::{Matrix3, UnitQuaternion, Vector3};
        let truth = SurveyAngles::from_degrees(90.0, 90.0, 0.0).q_bn();
        // φ = −log(q̂ q⁻¹) (rad), so the estimate is exp(−φ) q.
        let run = |phi_deg: Vector3<f64>, sigma_deg: Vector3<f64>| {
            let phi = phi_deg.map(f64::to_radians);
            let cov = Matrix3::from_diagonal(&sigma_deg.map(|s| s.to_radians().powi(2)));
            let attitude = UnitQuaternion::from_scaled_axis(-phi) * truth;
            one_station_run(truth_position(), attitude, Matrix3::identity(), cov)
        };
        let runs = [
            run(
                Vector3::new(0.01, -0.02, 0.3),
                Vector3::new(0.01, 0.02, 0.2),
            ),
            run(
                Vector3::new(0.03, 0.02, -0.1),
                Vector3::new(0.03, 0.04, 0.4),
            ),
        ];
        let axes = station_attitude_axes(&runs);
        assert_eq!(axes.len(), 1);
        let a = &axes[0];
        assert_eq!(a.md_m, 10.0);
        let rms = |x: f64, y: f64| ((x * x + y * y) / 2.0).sqrt();
        let want_rms = [rms(0.01, 0.03), rms(-0.02, 0.02), rms(0.3, -0.1)];
        let want_sigma = [rms(0.01, 0.03), rms(0.02, 0.04), rms(0.2, 0.4)];
        let want_mean = [0.02, 0.0, 0.1];
        for k in 0..3 {
            assert!(
                (a.rms_error_deg[k] - want_rms[k]).abs() < 1e-9,
                "{k}: {a:?}"
            );
            assert!(
                (a.mean_sigma_deg[k] - want_sigma[k]).abs() < 1e-9,
                "{k}: {a:?}"
            );
            assert!(
                (a.mean_error_deg[k] - want_mean[k]).abs() < 1e-9,
                "{k}: {a:?}"
            );
        }
    }

    #[test]
    fn chi2_quantiles_match_the_exact_values() {
        // Exact values by bisection of the regularised incomplete gamma function.
        for (k, p, exact) in [
            (30.0, 0.975, 46.979_242),
            (30.0, 0.025, 16.790_772),
            (300.0, 0.975, 349.874_469),
            (300.0, 0.025, 253.912_323),
        ] {
            let q = chi2_quantile(k, p);
            assert!(
                (q - exact).abs() < 1e-3 * exact,
                "k {k} p {p}: {q} vs {exact}"
            );
        }
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
    }
}
