//! The rig's depth against the true along-hole depth: the field effect `depth` (docs/field.md,
//! "Depth"). The tally the engine reads at the `k`-th connection, with `MD` and `TVD` the true
//! measured and vertical depths drilled from the tie-in (the section alone, as the ISCWSA
//! comparison of the same well counts them), is
//!
//! `MD + e_ref + s·MD + k_st·MD·TVD + Σ_{j ≤ k} e_j`
//!
//! with the reference error `e_ref`, the scale error `s` and the stretch coefficient `k_st` drawn
//! once per run and the stand errors `e_j` once per stand (a tally is the sum of the stands'
//! measured lengths, so their errors add up), each from its own random stream of the
//! trajectory's field seed ([`super::field::stream`]). The truth stays the true MD.

use super::field::{stream, FieldParams};
use crate::sensor::process::NormalStream;

/// One run's draws of the depth errors (see the module docs).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct DepthErrors {
    /// The per-run terms, drawn.
    pub reference_m: f64,
    pub scale: f64,
    pub stretch_per_m: f64,
    stand_sigma_m: f64,
    seed: u64,
    /// Stand errors drawn so far (the stand stream's position) and their sum.
    stands: NormalStream,
    stands_drawn: usize,
    stand_sum_m: f64,
}

impl DepthErrors {
    /// The draws of `field`'s depth magnitudes from `seed`; `None` when they are all 0 (the
    /// tally is then exact, and no arithmetic touches it).
    pub fn draw(field: &FieldParams, seed: u64) -> Option<Self> {
        let sigmas = [
            field.depth_reference_sigma_m,
            field.depth_scale_sigma,
            field.depth_stretch_sigma_per_m,
            field.stand_tally_sigma_m,
        ];
        if sigmas.iter().all(|s| *s == 0.0) {
            return None;
        }
        let once = |id: u64, sigma: f64| sigma * NormalStream::new(seed, id).draw();
        Some(DepthErrors {
            reference_m: once(stream::DEPTH_REFERENCE, field.depth_reference_sigma_m),
            scale: once(stream::DEPTH_SCALE, field.depth_scale_sigma),
            stretch_per_m: once(stream::DEPTH_STRETCH, field.depth_stretch_sigma_per_m),
            stand_sigma_m: field.stand_tally_sigma_m,
            seed,
            stands: NormalStream::new(seed, stream::STAND_TALLY),
            stands_drawn: 0,
            stand_sum_m: 0.0,
        })
    }

    /// Checks a restored tally (FMU state): its stand stream's position.
    pub fn check_restored(&self) -> Result<(), String> {
        self.stands.check_restored()
    }

    /// The error of stand `k` (1-based) alone.
    pub fn stand_error_m(&self, k: usize) -> f64 {
        let mut s = NormalStream::new(self.seed, stream::STAND_TALLY);
        let mut e = 0.0;
        for _ in 0..k {
            e = self.stand_sigma_m * s.draw();
        }
        e
    }

    /// The sum of the errors of stands `1..=k`.
    fn stand_sum(&mut self, k: usize) -> f64 {
        if k < self.stands_drawn {
            // Asked for an earlier stand than last time: start the stream again.
            self.stands = NormalStream::new(self.seed, stream::STAND_TALLY);
            self.stands_drawn = 0;
            self.stand_sum_m = 0.0;
        }
        while self.stands_drawn < k {
            self.stand_sum_m += self.stand_sigma_m * self.stands.draw();
            self.stands_drawn += 1;
        }
        self.stand_sum_m
    }

    /// The tally's error at the `k`-th connection (1-based), at the true depths `md`, `tvd` (m,
    /// from the tie-in).
    pub fn error_m(&mut self, k: usize, md: f64, tvd: f64) -> f64 {
        self.reference_m + self.scale * md + self.stretch_per_m * md * tvd + self.stand_sum(k)
    }

    /// `d(tally)/d(MD)` between connections at the true depths `md`, `tvd` and the inclination's
    /// cosine `cos_inc` (`dTVD/dMD`): the factor on the rig's measured rate of penetration.
    pub fn rate_factor(&self, md: f64, tvd: f64, cos_inc: f64) -> f64 {
        1.0 + self.scale + self.stretch_per_m * (tvd + md * cos_inc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::field::FieldEffect;

    fn depth_only() -> FieldParams {
        FieldParams::field().only(&[FieldEffect::Depth])
    }

    #[test]
    fn ideal_draws_nothing() {
        assert!(DepthErrors::draw(&FieldParams::ideal(), 3).is_none());
        assert!(DepthErrors::draw(&FieldParams::field().only(&[FieldEffect::Shocks]), 3).is_none());
    }

    /// Over many seeds each term has its 1σ and the four are uncorrelated (own streams).
    #[test]
    fn the_drawn_terms_have_their_sigmas_and_own_streams() {
        let p = depth_only();
        let n = 4000;
        let draws: Vec<[f64; 4]> = (0..n)
            .map(|seed| {
                let d = DepthErrors::draw(&p, seed).unwrap();
                [
                    d.reference_m / p.depth_reference_sigma_m,
                    d.scale / p.depth_scale_sigma,
                    d.stretch_per_m / p.depth_stretch_sigma_per_m,
                    d.stand_error_m(3) / p.stand_tally_sigma_m,
                ]
            })
            .collect();
        let mean = |j: usize| draws.iter().map(|d| d[j]).sum::<f64>() / n as f64;
        // 1σ of a sample mean of 4000 unit normals: 0.016; of a sample variance: 0.022.
        for j in 0..4 {
            let m = mean(j);
            let var = draws.iter().map(|d| (d[j] - m).powi(2)).sum::<f64>() / (n - 1) as f64;
            assert!(m.abs() < 0.07, "term {j}: mean {m}");
            assert!((var - 1.0).abs() < 0.1, "term {j}: variance {var}");
            for k in 0..j {
                let c = draws.iter().map(|d| d[j] * d[k]).sum::<f64>() / n as f64;
                assert!(c.abs() < 0.07, "terms {k} and {j}: correlation {c}");
            }
        }
        // Stand errors are independent from stand to stand as well.
        let d = DepthErrors::draw(&p, 11).unwrap();
        let stands: Vec<f64> = (1..=2000).map(|k| d.stand_error_m(k)).collect();
        let lag1 = stands.windows(2).map(|w| w[0] * w[1]).sum::<f64>()
            / (stands.len() - 1) as f64
            / p.stand_tally_sigma_m.powi(2);
        assert!(lag1.abs() < 0.08, "lag-1 correlation {lag1}");
    }

    /// The error is exactly the drawn terms, the stand errors summed up to the connection, in
    /// any order of asking.
    #[test]
    fn the_error_is_exactly_the_drawn_terms() {
        let mut d = DepthErrors::draw(&depth_only(), 5).unwrap();
        let (md, tvd) = (37.5, 31.25);
        let sum3: f64 = (1..=3).map(|k| d.stand_error_m(k)).sum();
        let want = d.reference_m + d.scale * md + d.stretch_per_m * md * tvd + sum3;
        assert_eq!(d.error_m(3, md, tvd), want);
        let sum5 = sum3 + d.stand_error_m(4) + d.stand_error_m(5);
        assert!((d.error_m(5, md, tvd) - (want - sum3 + sum5)).abs() < 1e-15);
        assert_eq!(
            d.error_m(3, md, tvd),
            want,
            "asked again after a later stand"
        );
        assert_eq!(d.rate_factor(0.0, 0.0, 1.0), 1.0 + d.scale);
    }
}
