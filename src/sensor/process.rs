//! Seeded random processes of the sensor model: white noise and first-order Gauss–Markov.
//!
//! Every process draws from its own ChaCha8 stream (`seed`, stream id), so switching a process
//! on or off, or adding a sensor, never changes the numbers any other process sees. ChaCha gives
//! the same stream on every platform and crate version, hence bit-identical runs for one seed.

use rand::rand_core::Infallible;
use rand::{Rng, RngExt, SeedableRng, TryRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::ziggurat::{fast_normal, first_tests};

/// Draws generated per refill of a [`NormalStream`]: filling a block in a tight loop is about
/// twice as fast as drawing one number at a time through several interleaved generators.
const NORMAL_BLOCK: usize = super::ziggurat::BLOCK;

/// A standard-normal source on one ChaCha8 stream of `seed`. The numbers are those of
/// `rng.sample(StandardNormal)` in order; the block buffer changes only the speed.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct NormalStream {
    rng: ChaCha8Rng,
    /// The draws as `f64` bytes.
    #[serde(with = "block_serde")]
    block: [[u8; 8]; NORMAL_BLOCK],
    next: usize,
    /// The generator's words of the block being refilled (kept to spare zeroing a buffer at
    /// every refill; not part of the state).
    #[serde(skip, default = "no_words")]
    words: [[u8; 8]; NORMAL_BLOCK],
}

fn no_words() -> [[u8; 8]; NORMAL_BLOCK] {
    [[0; 8]; NORMAL_BLOCK]
}

impl NormalStream {
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        NormalStream {
            rng,
            block: [[0; 8]; NORMAL_BLOCK],
            next: NORMAL_BLOCK,
            words: no_words(),
        }
    }

    /// One draw from N(0, 1).
    #[inline]
    pub fn draw(&mut self) -> f64 {
        // The position kept in a register: known below the block's length after the refill,
        // without reading it back.
        let mut i = self.next;
        if i >= NORMAL_BLOCK {
            self.refill();
            i = 0;
        }
        self.next = i + 1;
        f64::from_ne_bytes(self.block[i])
    }

    /// Checks a restored stream (FMU state): the read position inside its block.
    pub fn check_restored(&self) -> Result<(), String> {
        if self.next > NORMAL_BLOCK {
            return Err(format!(
                "normal stream position {} (accepted: 0 to {NORMAL_BLOCK})",
                self.next
            ));
        }
        Ok(())
    }

    #[inline(never)]
    fn refill(&mut self) {
        // A ziggurat draw takes one 64-bit word, rarely more (rejections), never less: a block
        // takes at least NORMAL_BLOCK words, so they are copied out in one call, and the few
        // extra words come from the generator where the copy ended. The words, their order and
        // the generator's position after the block are those of drawing one by one.
        let raw = &mut self.words;
        self.rng.fill_bytes(raw.as_flattened_mut());
        // The first test depends on the word alone: every word's, at once, its draw in the
        // word's own slot. The draws up to the first word that does not pass are in place.
        let block = &mut self.block;
        let passed = first_tests(raw, block);
        let mut slot = passed.trailing_ones() as usize;
        if slot < NORMAL_BLOCK {
            let mut words = Words {
                words: raw,
                next: slot,
                rng: &mut self.rng,
            };
            loop {
                // The next word did not pass, or is beyond the copied ones: the whole way.
                let w = words.next_u64();
                let x = match fast_normal(w) {
                    Some(x) => x,
                    None => Replay {
                        first: Some(w),
                        rest: &mut words,
                    }
                    .sample(StandardNormal),
                };
                block[slot] = x.to_ne_bytes();
                slot += 1;
                // The passing words after it: their draws, in their own slots at or after
                // `slot`, moved down to it.
                let next = words.next;
                let n = match next < NORMAL_BLOCK {
                    true => (passed >> next).trailing_ones() as usize,
                    false => 0,
                };
                let n = n.min(NORMAL_BLOCK - slot);
                block.copy_within(next..next + n, slot);
                slot += n;
                words.next += n;
                if slot == NORMAL_BLOCK {
                    break;
                }
            }
        }
        self.next = 0;
    }
}

/// A word the ziggurat's fast path turned down, given again, then the words after it: what
/// `rand_distr` reads when it draws from that word on (see [`super::ziggurat`]).
struct Replay<'a, 'b> {
    first: Option<u64>,
    rest: &'a mut Words<'b>,
}

impl TryRng for Replay<'_, '_> {
    type Error = Infallible;

    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        match self.first.take() {
            Some(w) => Ok(w),
            None => self.rest.try_next_u64(),
        }
    }

    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        self.try_next_u64().map(|w| w as u32)
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        fill_by_words(self, dst)
    }
}

/// `dst` from whole 64-bit words, little-endian (the generator's own layout), for the two
/// adaptors below, which deal in whole words only.
fn fill_by_words(
    rng: &mut impl TryRng<Error = Infallible>,
    dst: &mut [u8],
) -> Result<(), Infallible> {
    for chunk in dst.chunks_mut(8) {
        let w = rng.try_next_u64()?.to_le_bytes();
        chunk.copy_from_slice(&w[..chunk.len()]);
    }
    Ok(())
}

/// The 64-bit words of one block, read ahead, then the generator itself (see
/// `NormalStream::refill`). A ChaCha 64-bit word is two consecutive 32-bit words, low first,
/// which is also how `fill_bytes` lays them out, so the words are the generator's `next_u64`s.
struct Words<'a> {
    words: &'a [[u8; 8]; NORMAL_BLOCK],
    next: usize,
    rng: &'a mut ChaCha8Rng,
}

impl TryRng for Words<'_> {
    type Error = Infallible;

    #[inline(always)]
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        Ok(match self.words.get(self.next) {
            Some(&w) => {
                self.next += 1;
                u64::from_le_bytes(w)
            }
            None => self.rng.next_u64(),
        })
    }

    // The normal distribution reads whole 64-bit words only; these two keep the trait whole
    // (a half word would not follow the generator's order, hence the full word; also below).
    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        self.try_next_u64().map(|w| w as u32)
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        fill_by_words(self, dst)
    }
}

/// serde has no impls for arrays longer than 32: the block goes as a sequence.
mod block_serde {
    use super::NORMAL_BLOCK;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// The draws as numbers (the block holds their bytes).
    pub fn serialize<S: Serializer>(b: &[[u8; 8]; NORMAL_BLOCK], s: S) -> Result<S::Ok, S::Error> {
        b.map(f64::from_ne_bytes).as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<[[u8; 8]; NORMAL_BLOCK], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        let n = v.len();
        let draws: [f64; NORMAL_BLOCK] = v
            .try_into()
            .map_err(|_| serde::de::Error::invalid_length(n, &"a block of NORMAL_BLOCK draws"))?;
        Ok(draws.map(f64::to_ne_bytes))
    }
}

/// First-order Gauss–Markov process `ẋ = −x/T + w`, stationary 1σ `sigma`, discretised exactly:
/// `x_k = a·x_{k−1} + σ·√(1 − a²)·w_k`, `a = e^{−Δt/T}` (Gelb, *Applied Optimal Estimation*,
/// §3.8; Maybeck vol. 1 §4.9). The first value is drawn from the stationary distribution, so the
/// process is stationary from the first sample.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct GaussMarkov {
    sigma: f64,
    correlation_time_s: f64,
    state: f64,
    // Coefficients for the last Δt, recomputed only when Δt changes.
    dt_s: f64,
    a: f64,
    drive: f64,
    noise: NormalStream,
}

impl GaussMarkov {
    pub fn new(sigma: f64, correlation_time_s: f64, mut noise: NormalStream) -> Self {
        let state = sigma * noise.draw();
        GaussMarkov {
            sigma,
            correlation_time_s,
            state,
            dt_s: f64::NAN,
            a: 1.0,
            drive: 0.0,
            noise,
        }
    }

    /// Checks a restored process (FMU state): its stream ([`NormalStream::check_restored`]).
    pub fn check_restored(&self) -> Result<(), String> {
        self.noise.check_restored()
    }

    /// Current value.
    #[inline]
    pub fn value(&self) -> f64 {
        self.state
    }

    /// Whether the process runs: a zero σ draws nothing and is zero.
    pub fn is_on(&self) -> bool {
        self.sigma != 0.0
    }

    /// Advances by `dt_s` and returns the new value.
    #[inline]
    pub fn step(&mut self, dt_s: f64) -> f64 {
        if self.sigma == 0.0 {
            return 0.0;
        }
        self.set_interval(dt_s);
        self.advance()
    }

    /// The coefficients for steps of `dt_s`, recomputed only when it changes (for
    /// [`GaussMarkov::advance`]).
    pub fn set_interval(&mut self, dt_s: f64) {
        if dt_s != self.dt_s {
            self.dt_s = dt_s;
            self.a = (-dt_s / self.correlation_time_s).exp();
            self.drive = self.sigma * (1.0 - self.a * self.a).max(0.0).sqrt();
        }
    }

    /// One step of the interval last set ([`GaussMarkov::set_interval`]) of a process that is
    /// on ([`GaussMarkov::is_on`]); returns the new value. [`GaussMarkov::step`] is the two.
    #[inline]
    pub fn advance(&mut self) -> f64 {
        self.state = self.a * self.state + self.drive * self.noise.draw();
        self.state
    }
}

/// Band-limited white rate noise with density `n` (unit·√s): the mean over an interval `Δt` has
/// 1σ `n/√Δt`, so that its Allan deviation is `n/√τ` (IEEE Std 952-1997, Annex C, angle random
/// walk; the same for velocity random walk).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct WhiteNoise {
    density_per_sqrt_s: f64,
    noise: NormalStream,
}

impl WhiteNoise {
    pub fn new(density_per_sqrt_s: f64, noise: NormalStream) -> Self {
        WhiteNoise {
            density_per_sqrt_s,
            noise,
        }
    }

    /// Checks a restored process (FMU state): its stream ([`NormalStream::check_restored`]).
    pub fn check_restored(&self) -> Result<(), String> {
        self.noise.check_restored()
    }

    /// Whether the process runs: a zero density draws nothing and is zero.
    pub fn is_on(&self) -> bool {
        self.density_per_sqrt_s != 0.0
    }

    /// 1σ of the interval mean over `dt_s`, `inv_sqrt_dt` = `1/√dt_s` (for
    /// [`WhiteNoise::sample_with`]).
    pub fn sigma(&self, inv_sqrt_dt: f64) -> f64 {
        self.density_per_sqrt_s * inv_sqrt_dt
    }

    /// One interval mean over `dt_s`; `inv_sqrt_dt` = `1/√dt_s`, precomputed by the caller.
    #[inline]
    pub fn sample(&mut self, inv_sqrt_dt: f64) -> f64 {
        if self.density_per_sqrt_s == 0.0 {
            return 0.0;
        }
        self.sample_with(self.sigma(inv_sqrt_dt))
    }

    /// One interval mean of 1σ `sigma` ([`WhiteNoise::sigma`]) of a process that is on.
    #[inline]
    pub fn sample_with(&mut self, sigma: f64) -> f64 {
        sigma * self.noise.draw()
    }
}

/// Random walk `ẋ = w` with density `k` (unit/√s), from zero: `x_k = x_{k−1} + k·√Δt·w_k`, so
/// its Allan deviation is `k·√(τ/3)` (IEEE Std 952-1997, Annex C, rate random walk).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct RandomWalk {
    density_per_sqrt_s: f64,
    state: f64,
    noise: NormalStream,
}

impl RandomWalk {
    pub fn new(density_per_sqrt_s: f64, noise: NormalStream) -> Self {
        RandomWalk {
            density_per_sqrt_s,
            state: 0.0,
            noise,
        }
    }

    /// Checks a restored process (FMU state): its stream ([`NormalStream::check_restored`]).
    pub fn check_restored(&self) -> Result<(), String> {
        self.noise.check_restored()
    }

    /// Whether the process runs: a zero density draws nothing and stays where it is.
    pub fn is_on(&self) -> bool {
        self.density_per_sqrt_s != 0.0
    }

    /// Current value.
    #[inline]
    pub fn value(&self) -> f64 {
        self.state
    }

    /// 1σ of one step over an interval whose square root is `sqrt_dt_s` (for
    /// [`RandomWalk::advance`]).
    pub fn step_sigma(&self, sqrt_dt_s: f64) -> f64 {
        self.density_per_sqrt_s * sqrt_dt_s
    }

    /// Advances by an interval whose square root is `sqrt_dt_s` and returns the new value. A
    /// zero density draws nothing (the stream stays where it was).
    #[inline]
    pub fn step(&mut self, sqrt_dt_s: f64) -> f64 {
        if self.density_per_sqrt_s != 0.0 {
            self.advance(self.step_sigma(sqrt_dt_s));
        }
        self.state
    }

    /// One step of 1σ `step_sigma` ([`RandomWalk::step_sigma`]) of a process that is on;
    /// returns the new value.
    #[inline]
    pub fn advance(&mut self, step_sigma: f64) -> f64 {
        self.state += step_sigma * self.noise.draw();
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block refill gives the draws of `rng.sample(StandardNormal)` one by one, bit for bit,
    /// and leaves the generator where they leave it. 100 000 draws per stream take the
    /// ziggurat's wedge and tail branches (their extra words) about 1 500 times.
    #[test]
    fn blocks_are_the_one_by_one_draws() {
        for (seed, stream) in [(1, 0x10), (7, 0x21), (12345, 0x90)] {
            let mut blocks = NormalStream::new(seed, stream);
            let mut one = ChaCha8Rng::seed_from_u64(seed);
            one.set_stream(stream);
            for i in 0..100_000 {
                let want: f64 = one.sample(StandardNormal);
                assert_eq!(blocks.draw().to_bits(), want.to_bits(), "draw {i}");
                if blocks.next == NORMAL_BLOCK {
                    assert_eq!(blocks.rng.get_word_pos(), one.get_word_pos(), "draw {i}");
                }
            }
            // More words than draws: the rejections' extra words were taken and checked.
            assert!(one.get_word_pos() > 2 * 100_000 + 2 * 600);
        }
    }
}
