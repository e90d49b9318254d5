//! The sag state (issue 21): with the BHA's sag the only field effect, the filter's estimate of
//! the sag at 90° inclination moves from its prior toward the drawn sag, both with every stand
//! slid (the toolface held) and under rotary drilling (the toolface turning, the sag fixed in the
//! hole's vertical plane while the tool's body axes turn under it).
//!
//! The sag is observed only weakly: the tool spins about its own, drooping axis, so the IMU sees
//! no toolface-dependent trace of it, and the NHC-held path and the minimum-curvature chain both
//! take the hole's direction from the same estimate; what remains is the INS's own velocity
//! direction over a stand. Its 1σ at TD is about 0.84 of the prior (seeds 1–8). What the state
//! must do is carry the sag's unknown part coherently into the position's covariance; the test
//! asks that the estimate move toward the truth (its error smaller than the truth's own spread,
//! the error an estimate left at 0 would have) and stay within 3σ of it in every run.

mod common;

use fogmwd::scenario::field::{FieldEffect, FieldParams, Scenario};

/// `(estimate, 1σ, truth)` of the sag at the end of M4's runs of seeds 1..=`runs` (each run
/// draws its own field values from its seed).
fn sag_estimates(
    field: FieldParams,
    runs: u64,
    adjust: impl Fn(&mut fogmwd::survey::FilterTuning),
) -> Vec<[f64; 3]> {
    let seeds: Vec<u64> = (1..=runs).collect();
    common::m4_field_runs(field, runs, adjust)
        .iter()
        .zip(&seeds)
        .map(|(r, seed)| {
            let sag = r.field_states.unwrap().sag.unwrap();
            println!(
                "seed {seed}: sag estimate {:.3e} ± {:.3e}, truth {:.3e}",
                sag[0], sag[1], sag[2]
            );
            sag
        })
        .collect()
}

/// Over the seeds the estimate's error is under the truth's spread (what an estimate left at 0
/// would show: 0.72–0.74 of it, seeds 1–8) and within 3σ of its own 1σ in every run.
fn check_converges(field: FieldParams, adjust: impl Fn(&mut fogmwd::survey::FilterTuning)) {
    let prior = field.sag_sigma_deg.to_radians();
    let sags = sag_estimates(field, 8, adjust);
    let n = sags.len() as f64;
    let rms_error = (sags.iter().map(|s| (s[0] - s[2]).powi(2)).sum::<f64>() / n).sqrt();
    let rms_truth = (sags.iter().map(|s| s[2].powi(2)).sum::<f64>() / n).sqrt();
    println!("RMS error {rms_error:.3e}, RMS truth {rms_truth:.3e}, prior {prior:.3e}");
    assert!(
        rms_error < 0.85 * rms_truth,
        "{rms_error} vs truth {rms_truth}"
    );
    for s in &sags {
        assert!(s[1] < prior, "{s:?}");
        assert!((s[0] - s[2]).abs() < 3.0 * s[1], "{s:?}");
    }
}

fn sag_only(rotation: bool) -> FieldParams {
    let effects: &[FieldEffect] = if rotation {
        &[FieldEffect::Misalignment, FieldEffect::Rotation]
    } else {
        &[FieldEffect::Misalignment]
    };
    let mut field = Scenario::Field.params().only(effects);
    field.misalignment_sigma_deg = 0.0;
    field
}

#[test]
fn the_sag_estimate_converges_with_the_stands_slid() {
    check_converges(sag_only(false), |_| {});
}

#[test]
fn the_sag_estimate_converges_under_rotary_drilling() {
    check_converges(sag_only(true), |_| {});
}

/// With an NHC as tight as a tool that does not vibrate allows (1e-4 m/s, the ZUPT likewise) the
/// sag is learned, not pulled toward 0: M4's axial speed takes the lateral body velocity as the
/// offset times the tool's own axial velocity, not the tally's mean speed, which the ramps leave
/// (with `v̄ m̂`, the same set-up through `simulate --tune-to-tool`, seeds 1–10: the estimates stayed
/// near 0 at a 1σ of 0.21 of the prior, seed 6 15.9σ off).
#[test]
fn a_tight_nhc_learns_the_sag_under_rotary_drilling() {
    let field = Scenario::Field
        .params()
        .only(&[FieldEffect::Misalignment, FieldEffect::Rotation]);
    check_converges(field, |t| {
        t.nhc_sigma_m_s = 1e-4;
        t.zupt_sigma_m_s = 1e-4;
    });
}
