//! The engine's contract: bad drilling input is refused with a reason and the solution goes on;
//! long runs keep the covariance healthy.

use fogmwd::evaluate::{NavError, RunMaxima};
use fogmwd::filter::model::{CHAIN, N};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::sensor::{FixedBias, SensorErrorParams, SensorModel};
use fogmwd::simulation::initial_state;
use fogmwd::survey::{DrillingInput, Engine, EngineEvent, FilterTuning, Method};

fn engine(method: Method) -> (Trajectory, Engine) {
    let tr = Trajectory::new(TrajectoryParams {
        duration_s: 700.0,
        ..Default::default()
    })
    .unwrap();
    let init = tr.initial();
    let e = Engine::new(
        initial_state(&init),
        0.0,
        method,
        FilterTuning::default(),
        100.0,
    )
    .unwrap();
    (tr, e)
}

#[test]
fn bad_drilling_input_is_rejected_with_a_reason_and_the_solution_continues() {
    let (tr, mut eng) = engine(Method::M3);
    let bias = FixedBias::paper();
    let mut rejected_reasons = Vec::new();
    let mut last = None;
    for (k, epoch) in tr.epochs().enumerate() {
        let mut imu = bias.apply(&epoch.imu);
        let mut input = DrillingInput {
            drilling: epoch.truth.moving,
            connection_md: epoch.truth.connection.then_some(epoch.truth.md),
            rop_m_s: None,
        };
        match k {
            // A NaN sample, an infinite one, one far out of range.
            1000 => imu.gyro.x = f64::NAN,
            1001 => imu.accel.z = f64::INFINITY,
            1002 => imu.accel.y = 1e6,
            // A tally that goes backwards, and a 1000 m connection.
            2000 => input.connection_md = Some(-5.0),
            2001 => input.connection_md = Some(1000.0),
            _ => {}
        }
        let sol = eng.step(&imu, &input);
        assert!(
            sol.nav.position.latitude.is_finite()
                && sol.nav.velocity.iter().all(|v| v.is_finite())
                && sol.position_sigma_m.iter().all(|v| v.is_finite()),
            "non-finite solution at sample {k}"
        );
        rejected_reasons.extend(eng.take_events());
        last = Some((sol, epoch.truth));
    }
    let counts = eng.counts();
    assert_eq!(counts.samples_rejected, 3, "{rejected_reasons:?}");
    assert_eq!(counts.connections_rejected, 2, "{rejected_reasons:?}");
    let text: Vec<String> = rejected_reasons.iter().map(|e| e.to_string()).collect();
    assert!(
        text.iter()
            .any(|t| t.contains("gyro") && t.contains("not finite")),
        "{text:?}"
    );
    assert!(text.iter().any(|t| t.contains("backwards")), "{text:?}");
    assert!(text.iter().any(|t| t.contains("exceeds")), "{text:?}");
    assert!(matches!(
        rejected_reasons[0],
        EngineEvent::SampleRejected { .. }
    ));
    // The two real connections in 700 s were still taken.
    assert_eq!(eng.stations().len(), 3);
    let (sol, truth) = last.unwrap();
    let err = fogmwd::evaluate::NavError::between(&sol.nav, &truth);
    assert!(err.horizontal_m() < 5.0, "{err:?}");
}

#[test]
fn a_run_ten_times_longer_keeps_the_covariance_symmetric_positive_definite_and_m3_bounded() {
    let params = TrajectoryParams {
        duration_s: 51_000.0,
        // 51,000 s at the standard 2 m/min drills 1420 m; keep the inclination in range.
        build_rate_deg_per_30m: 1.0,
        ..Default::default()
    };
    let tr = Trajectory::new(params).unwrap();
    let mut sensor = SensorModel::new(SensorErrorParams::paper(), 7).unwrap();
    let init = tr.initial();
    let mut eng = Engine::new(
        initial_state(&init),
        0.0,
        Method::M3,
        FilterTuning::default(),
        100.0,
    )
    .unwrap();
    let mut maxima = RunMaxima::default();
    for epoch in tr.epochs() {
        let input = DrillingInput {
            drilling: epoch.truth.moving,
            connection_md: epoch.truth.connection.then_some(epoch.truth.md),
            rop_m_s: None,
        };
        let sol = eng.step(&sensor.apply(&epoch.imu), &input);
        maxima.include(&NavError::between(&sol.nav, &epoch.truth), &epoch.truth);
    }
    let w = maxima.after_first_connection;
    println!("51,000 s M3 (synthetic noise, seed 7) maxima after the first connection: {w:?}");
    assert!(
        w.horizontal_m.is_finite() && w.vertical_m.is_finite(),
        "{w:?}"
    );
    // Bounded: no growth with the run's length beyond the between-station drift.
    assert!(w.horizontal_m < 200.0 && w.inclination_deg < 0.2, "{w:?}");
    let p = eng.covariance();
    assert!(p.iter().all(|v| v.is_finite()));
    assert_eq!(*p, p.transpose(), "P must stay exactly symmetric");
    assert_eq!(p.nrows(), N);
    // The chain's error states are M4's: M3 leaves them at zero, untouched by its updates.
    assert!(p.rows(CHAIN, 3).iter().all(|v| *v == 0.0));
    let used = p.fixed_view::<CHAIN, CHAIN>(0, 0).into_owned();
    let eig = used.symmetric_eigenvalues();
    let min = eig.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(min > 0.0, "smallest eigenvalue {min}");
    assert!(used.cholesky().is_some());
}
