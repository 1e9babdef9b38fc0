//! Exact accumulation. Run tallies add each batch's totals as 128-bit fixed-point integers,
//! so that addition is associative: one run, shards merged in any order, and a run resumed
//! from a checkpoint give bit-identical tallies. The units are fixed by the run (total
//! source power P, photon count N), not by the data, so every shard of a run agrees on them.
//! Resolution is P 2^-100 (about 8e-31 P) for powers, far below any Monte Carlo noise, with
//! 2^27 of headroom above P for importance weights.

use serde::{Deserialize, Serialize};

/// Units (value of one integer step) of each kind of accumulated quantity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FixedScale {
    pub power_w: f64,
    pub power_sq: f64,
    pub photons: f64,
    pub photons_sq: f64,
    pub count: f64,
    pub count_sq: f64,
}

const TWO_M100: f64 = 7.888609052210118e-31; // 2^-100
const TWO_M90: f64 = 8.077935669463161e-28; // 2^-90
const TWO_M20: f64 = 9.5367431640625e-7; // 2^-20

impl FixedScale {
    /// Units for a run of `photons` packets carrying `total_power_w`, with photon rates up to
    /// `max_photon_rate` (photons/s of the whole power at the longest wavelength).
    pub fn for_run(total_power_w: f64, photons: u64, max_photon_rate: f64) -> Self {
        let n = photons.max(1) as f64;
        Self {
            power_w: total_power_w * TWO_M100,
            power_sq: total_power_w * total_power_w / n * TWO_M90,
            photons: max_photon_rate * TWO_M100,
            photons_sq: max_photon_rate * max_photon_rate / n * TWO_M90,
            count: TWO_M20,
            count_sq: TWO_M20,
        }
    }
}

/// `x` in units of `unit`, rounded to nearest (ties away from zero).
#[inline]
pub fn to_fixed(x: f64, unit: f64) -> i128 {
    debug_assert!(x.is_finite(), "tallied a non-finite value");
    round_to_i128(x / unit)
}

/// `v.round() as i128`, without the library calls for the common case: at 2^52 and above
/// an f64 is already an integer, its mantissa shifted by its exponent (the tally's sums
/// mostly live there, at 2^60 to 2^100 units).
#[inline]
fn round_to_i128(v: f64) -> i128 {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let a = v.abs();
    if !(a >= TWO_52) || a >= 8.507_059_173_023_462e37 {
        // small values (and NaN, and 2^126 up to saturation): the plain conversion
        return v.round() as i128;
    }
    let bits = v.to_bits();
    let shift = ((bits >> 52) & 0x7ff) as u32 - 1075;
    let mantissa = ((bits & ((1u64 << 52) - 1)) | (1u64 << 52)) as i128;
    let magnitude = mantissa << shift;
    if v < 0.0 {
        -magnitude
    } else {
        magnitude
    }
}

#[inline]
pub fn from_fixed(v: i128, unit: f64) -> f64 {
    v as f64 * unit
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_are_powers_of_two() {
        assert_eq!(TWO_M100, 2f64.powi(-100));
        assert_eq!(TWO_M90, 2f64.powi(-90));
        assert_eq!(TWO_M20, 2f64.powi(-20));
    }

    #[test]
    fn fast_rounding_matches_the_plain_conversion() {
        let mut rng = crate::rng::BatchRng::from_seed(9);
        let check = |v: f64| assert_eq!(round_to_i128(v), v.round() as i128, "{v:e}");
        for e in -4..130 {
            for _ in 0..200 {
                let v = (1.0 + rng.uniform()) * 2f64.powi(e);
                check(v);
                check(-v);
            }
        }
        for v in [
            0.0,
            0.5,
            1.5,
            2.5,
            -2.5,
            4503599627370495.5,
            4503599627370496.0,
            1e300,
        ] {
            check(v);
            check(-v);
        }
    }

    #[test]
    fn fixed_point_sums_are_associative_and_accurate() {
        let s = FixedScale::for_run(0.03, 1_000_000, 1e17);
        let xs: Vec<f64> = (0..1000)
            .map(|i| 0.03 / 1000.0 * (1.0 + (i as f64).sin()))
            .collect();
        let fwd: i128 = xs.iter().map(|&x| to_fixed(x, s.power_w)).sum();
        let rev: i128 = xs.iter().rev().map(|&x| to_fixed(x, s.power_w)).sum();
        assert_eq!(fwd, rev);
        let exact: f64 = xs.iter().sum();
        assert!((from_fixed(fwd, s.power_w) / exact - 1.0).abs() < 1e-14);
    }
}
