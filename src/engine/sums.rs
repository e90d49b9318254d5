//! The epoch's sums for `Φ` over its samples: the specific force in `n` and the attitude
//! matrix, both through each sample's mean attitude `C̄ = ½(C_start + C_end)`.

use nalgebra::{Matrix3, Vector3};

/// Adds a sample's terms, `Σ C̄ Δv` to `sum_f` and `Σ C̄ Δt` to `sum_c`.
#[inline(always)]
pub(super) fn add_sample_any(
    sum_f: &mut Vector3<f64>,
    sum_c: &mut Matrix3<f64>,
    (c_start, c_end): (&Matrix3<f64>, &Matrix3<f64>),
    dv: &Vector3<f64>,
    dt: f64,
) {
    let c_mean = 0.5 * (c_start + c_end);
    *sum_f += c_mean * dv;
    *sum_c += c_mean * dt;
}

/// [`add_sample_any`] in four-lane operations on the matrices' columns: each entry takes the
/// same IEEE operations in the same order (`C̄ Δv` summed as nalgebra's `gemv`), so the same
/// sums bit for bit (tested).
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn add_sample_avx(
    sum_f: &mut Vector3<f64>,
    sum_c: &mut Matrix3<f64>,
    (c_start, c_end): (&Matrix3<f64>, &Matrix3<f64>),
    dv: &Vector3<f64>,
    dt: f64,
) {
    use crate::nav::lanes::{add, columns, load3, mat_vec, mul, splat, store3, store_columns};
    let (s, e) = (columns(c_start), columns(c_end));
    let half = splat(0.5);
    let mean = [0, 1, 2].map(|k| mul(half, add(s[k], e[k])));
    store3(add(load3(sum_f), mat_vec(&mean, load3(dv))), sum_f);
    let (sums, vdt) = (columns(sum_c), splat(dt));
    store_columns([0, 1, 2].map(|k| add(sums[k], mul(mean[k], vdt))), sum_c);
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn the_avx_sums_are_the_portable_ones_bit_for_bit() {
        assert!(std::is_x86_feature_detected!("avx"), "not tested");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut u = move |a: f64| a * (2.0 * rng.random::<f64>() - 1.0);
        let (mut f_any, mut c_any) = (Vector3::zeros(), Matrix3::zeros());
        let (mut f_avx, mut c_avx) = (f_any, c_any);
        let mut attitude = || {
            let v = Vector3::new(u(3.0), u(3.0), u(3.0));
            UnitQuaternion::from_scaled_axis(v)
                .to_rotation_matrix()
                .into_inner()
        };
        let mut start = attitude();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let mut u = move |a: f64| a * (2.0 * rng.random::<f64>() - 1.0);
        for k in 0..20_000 {
            let end = attitude();
            let mut dv = Vector3::new(u(0.3), u(0.3), 0.098 + u(0.2));
            if k % 13 == 0 {
                dv[k % 3] = 0.0;
            }
            let dt = 0.0125 + u(0.0075);
            add_sample_any(&mut f_any, &mut c_any, (&start, &end), &dv, dt);
            // SAFETY: the CPU has AVX (asserted above).
            unsafe { add_sample_avx(&mut f_avx, &mut c_avx, (&start, &end), &dv, dt) };
            assert_eq!(f_any.map(f64::to_bits), f_avx.map(f64::to_bits), "{k}");
            assert_eq!(c_any.map(f64::to_bits), c_avx.map(f64::to_bits), "{k}");
            if k % 10 == 9 {
                // A new epoch's sums, as the engine's propagation leaves them.
                (f_any, c_any) = (Vector3::zeros(), Matrix3::zeros());
                (f_avx, c_avx) = (f_any, c_any);
            }
            start = end;
        }
    }
}
