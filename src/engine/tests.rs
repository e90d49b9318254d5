//! Unit tests of the engine's own parts (the integration tests drive whole runs).

use super::*;
use crate::filter::model::{CHAIN, VEL};
use crate::nav::angles::SurveyAngles;
use crate::nav::earth::Position;

fn at_rest() -> NavState {
    NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::zeros(),
        attitude: SurveyAngles::from_degrees(20.0, 180.0, 0.0).q_bn(),
    }
}

#[test]
fn the_chain_starts_with_the_tie_ins_position_error() {
    let init = at_rest();
    let t = LocalMetres::at(&init.position).matrix();
    for method in [Method::M3, Method::M4] {
        let e = Engine::new(init, 0.0, method, FilterTuning::default(), 100.0).unwrap();
        let p = e.covariance();
        let pp = p.fixed_view::<3, 3>(POS, POS).into_owned();
        let chain = p.fixed_view::<3, 3>(CHAIN, CHAIN).into_owned();
        let cross = p.fixed_view::<3, 3>(CHAIN, POS).into_owned();
        if method.aiding().chain_state {
            // One shared error: the chain's block is the position block in metres and the
            // two are fully correlated.
            assert!((chain - t * pp * t.transpose()).abs().max() == 0.0);
            assert!((cross - t * pp).abs().max() == 0.0);
            let sigma = FilterTuning::default().initial.position_m;
            assert!(
                (chain.diagonal() - Vector3::repeat(sigma * sigma))
                    .abs()
                    .max()
                    < 1e-9
            );
        } else {
            assert_eq!(chain, Matrix3::zeros());
            assert_eq!(cross, Matrix3::zeros());
        }
    }
}

#[test]
fn the_covariance_is_propagated_once_per_filter_epoch() {
    let init = at_rest();
    let mut e = Engine::new(init, 0.0, Method::Ins, FilterTuning::default(), 100.0).unwrap();
    let c_nb = SurveyAngles::from_degrees(20.0, 180.0, 0.0).c_nb();
    let loc = crate::nav::earth::Local::at(init.position.latitude, init.position.height);
    let sample = |k: usize| ImuSample {
        time: k as f64 * 0.01,
        dt: 0.01,
        gyro: c_nb * loc.earth_rate(),
        accel: c_nb * Vector3::new(0.0, 0.0, loc.g),
    };
    let p0 = *e.covariance();
    let input = DrillingInput::default();
    for k in 1..10 {
        e.step(&sample(k), &input);
        assert_eq!(
            *e.covariance(),
            p0,
            "sample {k}: propagated before the epoch"
        );
    }
    let sigma_before = e.solution().position_sigma_m;
    e.step(&sample(10), &input);
    assert!(e.covariance()[(VEL, VEL)] > p0[(VEL, VEL)]);
    // The 1σ outputs follow the epoch's covariance, not the one before it.
    assert_ne!(e.solution().position_sigma_m, sigma_before);
}

/// Under string rotation the sensor errors couple into the navigation errors through the epoch's
/// `∫C_b^n dt`: the engine's trapezoid sum over 9 samples of an 80 rpm string equals the closed
/// form `C₀ ∫₀ᵀ exp(ωt y×) dt`, and the end's `C_b^n T` (what `Φ` used before) does not.
#[test]
fn the_epochs_mean_attitude_is_the_integral_under_rotation() {
    let init = at_rest();
    let mut e = Engine::new(init, 0.0, Method::Ins, FilterTuning::default(), 100.0).unwrap();
    let w = 480f64.to_radians();
    let loc = crate::nav::earth::Local::at(init.position.latitude, init.position.height);
    let c0 = init.attitude.to_rotation_matrix().into_inner();
    let input = DrillingInput::default();
    for k in 1..10 {
        let sample = ImuSample {
            time: k as f64 * 0.01,
            dt: 0.01,
            gyro: Vector3::new(0.0, w, 0.0),
            accel: Vector3::new(0.0, 0.0, loc.g),
        };
        e.step(&sample, &input);
    }
    let t = e.pending_dt;
    assert_eq!(e.pending, 9);
    let y = Vector3::y().cross_matrix();
    let exact = c0
        * (Matrix3::identity() * t
            + y * ((1.0 - (w * t).cos()) / w)
            + y * y * (t - (w * t).sin() / w));
    let mean_err = (e.sum_c_bn_dt - exact).abs().max() / t;
    // The trapezoid's error per sample, (ω dt)²/12 ≈ 6e-4 of the rotating part (Earth rate adds
    // about 1e-5 over the epoch).
    assert!(mean_err < 1e-3, "mean attitude off by {mean_err}");
    let end = e.ins.state().attitude.to_rotation_matrix().into_inner() * t;
    let end_err = (end - exact).abs().max() / t;
    assert!(end_err > 0.3, "the end's attitude off by only {end_err}");
}

#[test]
fn advance_leaves_the_engine_as_step_does_through_the_vertical() {
    // A tool turning from 2° inclination through the vertical and back (the azimuth hint is
    // read there), with a connection on the way: `advance` with the angles asked for only now
    // and then gives `step`'s solutions, and the saved hint is the same number.
    let init = NavState {
        attitude: SurveyAngles::from_degrees(2.0, 40.0, 10.0).q_bn(),
        ..at_rest()
    };
    let loc = crate::nav::earth::Local::at(init.position.latitude, init.position.height);
    let sample = |k: usize| {
        let c_nb = SurveyAngles::from_degrees(2.0 - 0.01 * k as f64, 40.0, 10.0).c_nb();
        ImuSample {
            time: k as f64 * 0.01,
            dt: 0.01,
            gyro: c_nb * loc.earth_rate() + Vector3::new(-0.01f64.to_radians() / 0.01, 0.0, 0.0),
            accel: c_nb * Vector3::new(0.0, 0.0, loc.g),
        }
    };
    let mut stepped = Engine::new(init, 0.0, Method::M3, FilterTuning::default(), 100.0).unwrap();
    let mut advanced = stepped.clone();
    for k in 1..400 {
        let input = DrillingInput {
            drilling: true,
            connection_md: (k == 250).then_some(9.0),
            rop_m_s: Some(0.01),
        };
        let s = stepped.step(&sample(k), &input);
        advanced.advance(&sample(k), &input);
        if k % 7 == 0 || (190..210).contains(&k) {
            assert_eq!(advanced.solution(), s, "sample {k}");
            assert_eq!(advanced.angles(), s.angles);
            assert_eq!(*advanced.nav(), s.nav);
        }
    }
    assert_eq!(advanced.stations(), stepped.stations());
    let saved = |e: &Engine| serde_json::to_value(e).unwrap()["azimuth_hint"].clone();
    assert_eq!(saved(&advanced), saved(&stepped));
}

#[test]
fn the_avx_build_of_advance_leaves_the_engine_as_the_portable_one() {
    // A tool at 30° with small sensor errors, NHC updates and a connection: the engine after
    // each sample, its navigation state and covariance bit for bit.
    let init = NavState {
        attitude: SurveyAngles::from_degrees(30.0, 120.0, 0.0).q_bn(),
        ..at_rest()
    };
    let loc = crate::nav::earth::Local::at(init.position.latitude, init.position.height);
    let sample = |k: usize| {
        let c_nb = SurveyAngles::from_degrees(30.0, 120.0, 0.0).c_nb();
        ImuSample {
            time: k as f64 * 0.01,
            dt: 0.01,
            gyro: c_nb * loc.earth_rate() + Vector3::new(1e-7, 0.0, 2e-7 * (k % 5) as f64),
            accel: c_nb * Vector3::new(0.0, 0.0, loc.g) + Vector3::new(2e-4, -1e-4, 0.0),
        }
    };
    let mut fast = Engine::new(init, 0.0, Method::M3, FilterTuning::default(), 100.0).unwrap();
    let mut portable = fast.clone();
    for k in 1..300 {
        let input = DrillingInput {
            drilling: true,
            connection_md: (k == 150).then_some(9.0),
            rop_m_s: Some(0.01),
        };
        fast.advance(&sample(k), &input);
        portable.advance_any::<false>(&sample(k), &input);
        assert_eq!(
            fast.covariance().as_slice(),
            portable.covariance().as_slice(),
            "{k}"
        );
        assert_eq!(*fast.nav(), *portable.nav(), "{k}");
    }
    assert!(fast.counts().updates_accepted > 0);
    assert_eq!(fast.stations(), portable.stations());
}
