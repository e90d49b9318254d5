//! The telemetry budget: the survey as the MWD system sends it uphole, inclination, azimuth and
//! toolface quantised to a stated number of bits (mud-pulse telemetry carries a few bits per
//! second, so every bit of a survey costs rig time). Inclination spans `[0, 180]` with both ends
//! representable, `LSB = 180/(2^b − 1)`; azimuth and toolface are circular, `LSB = 360/2^b`, the
//! raw value taken modulo `2^b`. The largest quantisation error is `LSB/2`, its RMS over
//! uniformly spread angles `LSB/√12`.

use super::{CanError, Signal};

/// Bits for inclination, azimuth and toolface, and for the station counter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct BitBudget {
    pub inclination_bits: u32,
    pub azimuth_bits: u32,
    pub toolface_bits: u32,
    pub station_bits: u32,
}

impl Default for BitBudget {
    /// The `UPHOLE_SURVEY` message of the DBC: 48 bits for I/A/T, the allocation
    /// [`allocate`] gives 48 bits on the standard well's real-time M3 stations (`fogmwd can
    /// --budget`; quantisation RMS at most 0.17 of the median 1σ, which it grows by ≤ 1.4 %),
    /// and 8 for the station: 56 bits in all.
    fn default() -> Self {
        BitBudget {
            inclination_bits: 18,
            azimuth_bits: 13,
            toolface_bits: 17,
            station_bits: 8,
        }
    }
}

/// One angle's quantiser.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantiser {
    pub bits: u32,
    /// Lowest value (raw 0).
    pub offset_deg: f64,
    pub lsb_deg: f64,
    /// Azimuth and toolface wrap; inclination does not.
    pub circular: bool,
}

impl Quantiser {
    pub fn raw(&self, name: &str, value_deg: f64) -> Result<u64, CanError> {
        let r = ((value_deg - self.offset_deg) / self.lsb_deg).round();
        let n = 1u64 << self.bits;
        let (lo, hi) = if self.circular {
            (-180.0, 360.0)
        } else {
            (0.0, 180.0)
        };
        if !r.is_finite()
            || value_deg < lo
            || value_deg > hi + if self.circular { 0.0 } else { 1e-9 }
        {
            return Err(CanError::Value {
                signal: format!("UPHOLE_SURVEY.{name}"),
                value: value_deg,
                minimum: lo,
                maximum: hi,
            });
        }
        Ok(if self.circular {
            (r as i64).rem_euclid(n as i64) as u64
        } else {
            (r as u64).min(n - 1)
        })
    }

    pub fn value_deg(&self, raw: u64) -> f64 {
        raw as f64 * self.lsb_deg + self.offset_deg
    }

    /// The signed error of sending `value_deg` (circular angles compared on the circle).
    pub fn error_deg(&self, value_deg: f64) -> Result<f64, CanError> {
        let back = self.value_deg(self.raw("angle", value_deg)?);
        let d = back - value_deg;
        Ok(if self.circular {
            (d + 180.0).rem_euclid(360.0) - 180.0
        } else {
            d
        })
    }
}

impl BitBudget {
    pub fn angle_bits(&self) -> u32 {
        self.inclination_bits + self.azimuth_bits + self.toolface_bits
    }

    /// Checks each angle has 4 to 24 bits and the station 0 to 8, all within 64.
    pub fn validate(&self) -> Result<(), CanError> {
        for (name, b, lo, hi) in [
            ("inclination bits", self.inclination_bits, 4, 24),
            ("azimuth bits", self.azimuth_bits, 4, 24),
            ("toolface bits", self.toolface_bits, 4, 24),
            ("station bits", self.station_bits, 0, 8),
        ] {
            if !(lo..=hi).contains(&b) {
                return Err(CanError::Segment {
                    what: name,
                    got: b as u64,
                    accepted: format!("{lo} to {hi}"),
                });
            }
        }
        Ok(())
    }

    pub fn quantisers(&self) -> [Quantiser; 3] {
        [
            Quantiser {
                bits: self.inclination_bits,
                offset_deg: 0.0,
                lsb_deg: 180.0 / ((1u64 << self.inclination_bits) - 1) as f64,
                circular: false,
            },
            Quantiser {
                bits: self.azimuth_bits,
                offset_deg: 0.0,
                lsb_deg: 360.0 / (1u64 << self.azimuth_bits) as f64,
                circular: true,
            },
            Quantiser {
                bits: self.toolface_bits,
                offset_deg: -180.0,
                lsb_deg: 360.0 / (1u64 << self.toolface_bits) as f64,
                circular: true,
            },
        ]
    }

    /// The `UPHOLE_SURVEY` signals for this budget, packed from bit 0.
    pub fn signals(&self) -> Vec<Signal> {
        let q = self.quantisers();
        let mut start = 0;
        let mut out = Vec::new();
        for (k, (name, comment)) in [
            (
                "Inclination",
                "Inclination, 0 to 180 deg, both ends representable",
            ),
            ("Azimuth", "Azimuth, circular: raw modulo 2^bits"),
            (
                "Toolface",
                "Toolface from -180 deg, circular: raw modulo 2^bits",
            ),
        ]
        .into_iter()
        .enumerate()
        {
            let max = q[k].value_deg((1u64 << q[k].bits) - 1);
            out.push(Signal {
                name,
                start_bit: start,
                length: q[k].bits,
                signed: false,
                scale: q[k].lsb_deg,
                offset: q[k].offset_deg,
                minimum: q[k].offset_deg,
                maximum: max,
                unit: "deg",
                comment,
            });
            start += q[k].bits;
        }
        if self.station_bits > 0 {
            out.push(super::messages::count(
                "Station",
                start,
                self.station_bits,
                "Station counter, modulo 2^bits",
            ));
        }
        out
    }
}

/// The quantised uphole survey: raw inclination, azimuth, toolface, station.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UpholeSurvey {
    pub raw: [u64; 3],
    pub station: u64,
}

impl UpholeSurvey {
    pub fn quantise(
        budget: &BitBudget,
        i: f64,
        a: f64,
        t: f64,
        station: u64,
    ) -> Result<Self, CanError> {
        let q = budget.quantisers();
        Ok(UpholeSurvey {
            raw: [
                q[0].raw("Inclination", i)?,
                q[1].raw("Azimuth", a)?,
                q[2].raw("Toolface", t)?,
            ],
            station: station % (1u64 << budget.station_bits),
        })
    }

    /// Packs the message (8 bytes, little-endian from bit 0).
    pub fn encode(&self, budget: &BitBudget) -> Result<Vec<u8>, CanError> {
        budget.validate()?;
        let q = budget.quantisers();
        let mut word: u64 = 0;
        let mut shift = 0;
        for (raw, quantiser) in self.raw.iter().zip(&q) {
            word |= raw << shift;
            shift += quantiser.bits;
        }
        if budget.station_bits > 0 {
            word |= self.station << shift;
        }
        Ok(word.to_le_bytes().to_vec())
    }

    pub fn decode(budget: &BitBudget, data: &[u8]) -> Result<Self, CanError> {
        budget.validate()?;
        let bytes: [u8; 8] = data.try_into().map_err(|_| CanError::Length {
            message: "UPHOLE_SURVEY",
            got: data.len(),
            expected: 8,
        })?;
        let word = u64::from_le_bytes(bytes);
        let q = budget.quantisers();
        let mut shift = 0;
        let raw = std::array::from_fn(|k| {
            let v = (word >> shift) & ((1u64 << q[k].bits) - 1);
            shift += q[k].bits;
            v
        });
        let station = if budget.station_bits > 0 {
            (word >> shift) & ((1u64 << budget.station_bits) - 1)
        } else {
            0
        };
        Ok(UpholeSurvey { raw, station })
    }

    /// Inclination, azimuth, toolface (deg) as received uphole.
    pub fn angles_deg(&self, budget: &BitBudget) -> [f64; 3] {
        let q = budget.quantisers();
        std::array::from_fn(|k| q[k].value_deg(self.raw[k]))
    }
}

/// Allocates `total` bits to inclination, azimuth and toolface one at a time, each to the angle
/// whose quantisation RMS (`LSB/√12`) is the largest fraction of its 1σ `sigma_deg`, so that the
/// worst of the three ratios is as small as the budget allows (4 bits each at least).
pub fn allocate(total: u32, sigma_deg: [f64; 3], station_bits: u32) -> BitBudget {
    let mut bits = [4u32; 3];
    let ranges = [180.0, 360.0, 360.0];
    let ratio = |k: usize, b: u32| ranges[k] / (1u64 << b) as f64 / 12f64.sqrt() / sigma_deg[k];
    while bits.iter().sum::<u32>() < total {
        let k = (0..3)
            .filter(|&k| bits[k] < 24)
            .max_by(|&a, &b| ratio(a, bits[a]).total_cmp(&ratio(b, bits[b])))
            .expect("below 72 bits an angle has room");
        bits[k] += 1;
    }
    BitBudget {
        inclination_bits: bits[0],
        azimuth_bits: bits[1],
        toolface_bits: bits[2],
        station_bits,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantisation_errors_stay_within_half_an_lsb_and_the_circle_wraps() {
        let b = BitBudget::default();
        let q = b.quantisers();
        for (k, quantiser) in q.iter().enumerate() {
            let (lo, hi) = if k == 0 {
                (0.0, 180.0)
            } else {
                (-180.0, 360.0)
            };
            for n in 0..=2000 {
                let v = lo + (hi - lo) * n as f64 / 2000.0;
                let e = quantiser.error_deg(v).unwrap();
                assert!(e.abs() <= 0.5 * quantiser.lsb_deg + 1e-12, "{k} {v} {e}");
            }
        }
        let up = UpholeSurvey::quantise(&b, 180.0, 360.0 - 1e-9, 180.0, 257).unwrap();
        assert_eq!(up.raw[0], (1 << 18) - 1);
        assert_eq!(up.raw[1], 0);
        assert_eq!(up.raw[2], 0, "+180 and -180 are one toolface");
        let back = UpholeSurvey::decode(&b, &up.encode(&b).unwrap()).unwrap();
        assert_eq!((back, back.station), (up, 1));
        assert_eq!(b.angle_bits(), 48);
    }

    #[test]
    fn bad_values_and_budgets_are_refused_by_name() {
        let b = BitBudget::default();
        let e = UpholeSurvey::quantise(&b, 190.0, 0.0, 0.0, 0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("UPHOLE_SURVEY.Inclination: value 190"), "{e}");
        assert!(UpholeSurvey::quantise(&b, 10.0, f64::NAN, 0.0, 0).is_err());
        let bad = BitBudget {
            azimuth_bits: 30,
            ..b
        };
        let e = UpholeSurvey::decode(&bad, &[0; 8]).unwrap_err().to_string();
        assert!(e.contains("azimuth bits 30 (accepted: 4 to 24)"), "{e}");
        assert!(UpholeSurvey::decode(&b, &[0; 6]).is_err());
    }

    #[test]
    fn the_allocation_gives_bits_where_the_survey_is_best() {
        // A survey ten times better in inclination than in azimuth gets ~3.3 more bits there
        // (less one: inclination's range is half the circle).
        let b = allocate(40, [0.01, 0.1, 0.1], 8);
        assert_eq!(b.angle_bits(), 40);
        assert!(b.inclination_bits >= b.azimuth_bits + 2, "{b:?}");
    }
}
