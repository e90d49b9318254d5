//! Four-lane operations of the strapdown's AVX build ([`super::strapdown_avx`]): a 3-vector in
//! lanes 0–2 of an `__m256d`, lane 3 zero; a quaternion's coordinates `[i, j, k, w]` in lanes
//! 0–3. Each function is nalgebra's operation with the same IEEE operations per component in
//! the same order (no fused multiply-add), so the same values bit for bit; a vector is one
//! register, and an operation on it one instruction instead of three.
//!
//! # Safety
//! Every function needs AVX (its `target_feature`); the loads and stores take references and
//! touch only the lanes inside the referenced value.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::arch::x86_64::*;

pub(crate) type V = __m256d;

/// Lanes 0–2: the mask of a 3-vector's loads and stores (nothing past the vector is read or
/// written).
#[inline]
#[target_feature(enable = "avx")]
unsafe fn lanes012() -> __m256i {
    _mm256_set_epi64x(0, -1, -1, -1)
}

/// A 3-vector, lane 3 zero.
#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn load3(v: &Vector3<f64>) -> V {
    _mm256_maskload_pd(v.as_ptr(), lanes012())
}

/// Lanes 0–2 into a 3-vector.
#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn store3(x: V, v: &mut Vector3<f64>) {
    _mm256_maskstore_pd(v.as_mut_ptr(), lanes012(), x);
}

/// Lanes 0–2 as a 3-vector.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn vector3(x: V) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    store3(x, &mut v);
    v
}

/// A quaternion's coordinates.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn load4(q: &UnitQuaternion<f64>) -> V {
    _mm256_loadu_pd(q.coords.as_ptr())
}

/// The four lanes as a unit quaternion's coordinates (as `new_unchecked`: no normalization).
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn store4(x: V, q: &mut UnitQuaternion<f64>) {
    _mm256_storeu_pd(q.as_mut_unchecked().coords.as_mut_ptr(), x);
}

/// The lanes' values.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn lanes(x: V) -> [f64; 4] {
    std::mem::transmute::<V, [f64; 4]>(x)
}

/// `[x, y, z, 0]`.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn v3(x: f64, y: f64, z: f64) -> V {
    _mm256_set_pd(0.0, z, y, x)
}

#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn splat(x: f64) -> V {
    _mm256_set1_pd(x)
}

#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn zero() -> V {
    _mm256_setzero_pd()
}

#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn add(a: V, b: V) -> V {
    _mm256_add_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn sub(a: V, b: V) -> V {
    _mm256_sub_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn mul(a: V, b: V) -> V {
    _mm256_mul_pd(a, b)
}

#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn div(a: V, b: V) -> V {
    _mm256_div_pd(a, b)
}

/// `−a` (the sign bits flipped, as the scalar negation does).
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn neg(a: V) -> V {
    _mm256_xor_pd(a, splat(-0.0))
}

/// `[a₂, a₀, a₁, a₃]`: the cyclic permutation of a 3-vector's components.
#[inline]
#[target_feature(enable = "avx")]
unsafe fn zxy(a: V) -> V {
    // [a₂, a₃, a₀, a₁], then lanes 0 and 2 from it, 1 and 3 from `a`.
    let t = _mm256_permute2f128_pd::<0x01>(a, a);
    _mm256_shuffle_pd::<0b1100>(t, a)
}

/// `a × b` (nalgebra's `cross`: `[a_y b_z − a_z b_y, a_z b_x − a_x b_z, a_x b_y − a_y b_x]`).
/// `zxy(a) b − a zxy(b)` holds components 1, 2, 0 of the product, each the same two products
/// subtracted in the same order; `zxy` puts them in place. Lane 3 stays zero.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn cross(a: V, b: V) -> V {
    zxy(sub(mul(zxy(a), b), mul(a, zxy(b))))
}

/// Lane 0 (1, 2, 3) in every lane.
#[inline]
#[target_feature(enable = "avx")]
unsafe fn lane0(a: V) -> V {
    let d = _mm256_movedup_pd(a);
    _mm256_permute2f128_pd::<0x00>(d, d)
}

#[inline]
#[target_feature(enable = "avx")]
unsafe fn lane1(a: V) -> V {
    let d = _mm256_permute_pd::<0b1111>(a);
    _mm256_permute2f128_pd::<0x00>(d, d)
}

#[inline]
#[target_feature(enable = "avx")]
unsafe fn lane2(a: V) -> V {
    let d = _mm256_movedup_pd(a);
    _mm256_permute2f128_pd::<0x11>(d, d)
}

#[inline]
#[target_feature(enable = "avx")]
unsafe fn lane3(a: V) -> V {
    let d = _mm256_permute_pd::<0b1111>(a);
    _mm256_permute2f128_pd::<0x11>(d, d)
}

/// A 3 × 3 matrix's columns.
#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn columns(m: &Matrix3<f64>) -> [V; 3] {
    let p = m.as_ptr();
    [
        _mm256_maskload_pd(p, lanes012()),
        _mm256_maskload_pd(p.add(3), lanes012()),
        _mm256_maskload_pd(p.add(6), lanes012()),
    ]
}

/// Three columns into a 3 × 3 matrix (lanes 0–2 of each).
#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn store_columns(c: [V; 3], m: &mut Matrix3<f64>) {
    let p = m.as_mut_ptr();
    _mm256_maskstore_pd(p, lanes012(), c[0]);
    _mm256_maskstore_pd(p.add(3), lanes012(), c[1]);
    _mm256_maskstore_pd(p.add(6), lanes012(), c[2]);
}

/// `M x` as nalgebra's `gemv` sums it: `(m₀ x₀ + m₁ x₁) + m₂ x₂` over the columns `mⱼ`.
#[inline]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn mat_vec(m: &[V; 3], x: V) -> V {
    add(
        add(mul(m[0], lane0(x)), mul(m[1], lane1(x))),
        mul(m[2], lane2(x)),
    )
}

/// `s r` for quaternion coordinates (nalgebra's `Quaternion` product). Component `c` of the
/// product is `s_w r_c ± s_i r_· ± s_j r_· ± s_k r_·`, summed left to right: the four terms
/// are `s_w r`, `s_i [r_w, −r_k, r_j, −r_i]`, `s_j [r_k, r_w, −r_i, −r_j]` and
/// `s_k [−r_j, r_i, r_w, −r_k]` (a product by a negated factor is the negated product, and
/// adding it is the subtraction).
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn quaternion_product(s: V, r: V) -> V {
    let halves = _mm256_permute2f128_pd::<0x01>(r, r); // [r_k, r_w, r_i, r_j]
    let t_i = _mm256_xor_pd(
        _mm256_permute_pd::<0b0101>(halves),
        _mm256_set_pd(-0.0, 0.0, -0.0, 0.0),
    );
    let t_j = _mm256_xor_pd(halves, _mm256_set_pd(-0.0, -0.0, 0.0, 0.0));
    let t_k = _mm256_xor_pd(
        _mm256_permute_pd::<0b0101>(r),
        _mm256_set_pd(-0.0, 0.0, 0.0, -0.0),
    );
    add(
        add(
            add(mul(lane3(s), r), mul(lane0(s), t_i)),
            mul(lane1(s), t_j),
        ),
        mul(lane2(s), t_k),
    )
}

/// `q / |q|` (nalgebra's `renormalize`): `|q|² = (q_i² + q_k²) + (q_j² + q_w²)`, as its
/// four-vector dot product pairs them.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn normalized(q: V) -> V {
    let sq = mul(q, q);
    let pairs = _mm_add_pd(_mm256_castpd256_pd128(sq), _mm256_extractf128_pd::<1>(sq));
    let n2 = _mm_cvtsd_f64(pairs) + _mm_cvtsd_f64(_mm_unpackhi_pd(pairs, pairs));
    div(q, splat(n2.sqrt()))
}

/// `[|a|², |b|²]` of two 3-vectors (nalgebra's `norm_squared`: `(x² + y²) + z²`; lane 3 is
/// not read).
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn norms_squared(a: V, b: V) -> __m128d {
    let (sa, sb) = (mul(a, a), mul(b, b));
    let xs_zs = _mm256_shuffle_pd::<0b0000>(sa, sb); // [a_x², b_x², a_z², b_z²]
    let ys = _mm256_shuffle_pd::<0b0011>(sa, sb); // [a_y², b_y², …]
    let xy = _mm_add_pd(_mm256_castpd256_pd128(xs_zs), _mm256_castpd256_pd128(ys));
    _mm_add_pd(xy, _mm256_extractf128_pd::<1>(xs_zs))
}

/// `[cos(θ₁/2), sin(θ₁/2)/θ₁, cos(θ₂/2), sin(θ₂/2)/θ₂]` from `[θ₁², θ₂²]`:
/// [`half_angle_series`](super::strapdown::half_angle_series) of both, its operations lane by
/// lane (the cosine's in lanes 0 and 2, the sine's in 1 and 3).
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn half_angle_series(t2: __m128d) -> V {
    let x2 = _mm_mul_pd(t2, _mm_set1_pd(0.25));
    let x = _mm256_insertf128_pd::<1>(
        _mm256_castpd128_pd256(_mm_unpacklo_pd(x2, x2)),
        _mm_unpackhi_pd(x2, x2),
    );
    let one = splat(1.0);
    let pair = |c: f64, s: f64| _mm256_set_pd(s, c, s, c);
    let l4 = sub(one, div(x, pair(90.0, 72.0)));
    let l3 = sub(one, mul(div(x, pair(56.0, 42.0)), l4));
    let l2 = sub(one, mul(div(x, pair(30.0, 20.0)), l3));
    let l1 = sub(one, mul(div(x, pair(12.0, 6.0)), l2));
    // `1 − (x · 0.5) l₁` and `0.5 l₁`.
    let p = mul(
        _mm256_blend_pd::<0b1010>(mul(x, splat(0.5)), splat(0.5)),
        l1,
    );
    _mm256_blend_pd::<0b1010>(sub(one, p), p)
}

/// The rotation `[s v_x, s v_y, s v_z, c]` of `v` from its pair `(c, s)` in `cs` (the first
/// pair with `PAIR = 0x00`, the second with `0x11`; lane 3 of `v` is not read).
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn rotation_from_series<const PAIR: i32>(v: V, cs: V) -> V {
    let pair = _mm256_permute2f128_pd::<PAIR>(cs, cs); // [c, s, c, s]
    let sssc = _mm256_permute_pd::<0b0111>(pair);
    mul(_mm256_blend_pd::<0b1000>(v, splat(1.0)), sssc)
}
