//! Random streams tied to photons, not batches or threads: photon i of a run draws from
//! stream f(seed, i), so its whole history, and so the tally, does not depend on the
//! engine, the batch size, the thread count or the sharding (docs/model.md, random numbers).

/// One photon's random stream: xoshiro256++ (Blackman and Vigna 2018, the reference
/// xoshiro256plusplus.c) seeded with four splitmix64 outputs from splitmix64 of the
/// (seed, photon) pair. The state is held here rather than in `rand_xoshiro` so seeding is
/// four inline finalisers instead of a byte-buffer round trip; the stream is bit for bit
/// that of `rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64` (tested below).
#[derive(Clone, Debug)]
pub struct BatchRng {
    s: [u64; 4],
}

/// splitmix64's increment (the golden ratio in 64 bits).
const SPLITMIX_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// splitmix64 finaliser (Steele, Lea and Flood 2014): decorrelates nearby seeds.
#[inline(always)]
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(SPLITMIX_GAMMA);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl BatchRng {
    /// The stream of photon `photon` (its index in the run) of a run seeded with `seed`.
    #[inline]
    pub fn for_photon(seed: u64, photon: u64) -> Self {
        let mixed =
            splitmix64(splitmix64(seed) ^ splitmix64(photon.wrapping_add(0x5851_F42D_4C95_7F2D)));
        Self::from_splitmix(mixed)
    }

    /// The state as the first four outputs of a splitmix64 generator started at `x`
    /// (splitmix64's own seeding of xoshiro; the outputs are distinct, so never all zero).
    #[inline(always)]
    fn from_splitmix(x: u64) -> Self {
        let g = SPLITMIX_GAMMA;
        Self {
            s: [
                splitmix64(x),
                splitmix64(x.wrapping_add(g)),
                splitmix64(x.wrapping_add(g.wrapping_mul(2))),
                splitmix64(x.wrapping_add(g.wrapping_mul(3))),
            ],
        }
    }

    /// A stream from a plain seed (tests, one-off sampling).
    pub fn from_seed(seed: u64) -> Self {
        Self::for_photon(seed, u64::MAX)
    }

    /// Uniform in [0, 1) with 53 random bits.
    #[inline(always)]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in (0, 1]: safe for `-ln(u)`.
    #[inline(always)]
    pub fn uniform_open0(&mut self) -> f64 {
        1.0 - self.uniform()
    }

    /// A unit-mean exponential variate, `-ln(u)` in law: Marsaglia and Tsang's ziggurat
    /// (`rand_distr::Exp1`, 256 layers). Nearly every draw costs one 64-bit output, a table
    /// look-up and a comparison, where `-ln(u)` costs a logarithm; the rare draws outside a
    /// layer's rectangle take further outputs from the same stream.
    #[inline(always)]
    pub fn exponential(&mut self) -> f64 {
        use rand_distr::Distribution;
        rand_distr::Exp1.sample(self)
    }

    /// Raw 64 random bits: one xoshiro256++ step.
    #[inline(always)]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let out = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }
}

/// The stream as a `rand_core` generator, so `rand_distr`'s samplers can draw from it.
impl rand_core::RngCore for BatchRng {
    #[inline(always)]
    fn next_u32(&mut self) -> u32 {
        (BatchRng::next_u64(self) >> 32) as u32
    }

    #[inline(always)]
    fn next_u64(&mut self) -> u64 {
        BatchRng::next_u64(self)
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        rand_core::impls::fill_bytes_via_next(self, dst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_photon_and_repeat_by_seed() {
        let mut a = BatchRng::for_photon(1, 0);
        let mut b = BatchRng::for_photon(1, 1);
        let mut c = BatchRng::for_photon(1, 0);
        let (x, y, z) = (a.next_u64(), b.next_u64(), c.next_u64());
        assert_ne!(x, y);
        assert_eq!(x, z);
    }

    #[test]
    fn stream_is_rand_xoshiro_seeded_by_splitmix() {
        use rand_core::{RngCore, SeedableRng};
        for (seed, photon) in [(0, 0), (1, 0), (7, 12345), (u64::MAX, 3), (42, u64::MAX)] {
            let mixed = splitmix64(
                splitmix64(seed) ^ splitmix64(u64::wrapping_add(photon, 0x5851_F42D_4C95_7F2D)),
            );
            let mut want = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(mixed);
            let mut got = BatchRng::for_photon(seed, photon);
            for _ in 0..1000 {
                assert_eq!(got.next_u64(), want.next_u64());
            }
        }
    }

    #[test]
    fn uniform_in_unit_interval_with_mean_half() {
        let mut r = BatchRng::from_seed(7);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        let mean = sum / n as f64;
        // standard error of the mean of U(0,1) is sqrt(1/12/n)
        let z = (mean - 0.5) / (1.0 / 12.0 / n as f64).sqrt();
        assert!(z.abs() < 4.0, "z = {z}");
    }

    #[test]
    fn exponential_is_unit_exponential_into_the_ziggurat_tail() {
        use crate::stats::chi2::{chi2_test, histogram, histogram_expected_from_cdf};
        // 2e6 draws, 120 bins of 0.1 out to 12 (past the ziggurat's base layer at 7.70,
        // whose tail has its own sampler) and one bin to infinity
        let n = 2_000_000;
        let mut r = BatchRng::from_seed(2024);
        let x: Vec<f64> = (0..n).map(|_| r.exponential()).collect();
        assert!(x.iter().all(|v| v.is_finite() && *v >= 0.0));
        let mut edges: Vec<f64> = (0..=120).map(|k| k as f64 * 0.1).collect();
        edges.push(f64::INFINITY);
        let obs = histogram(x.iter().copied(), &edges);
        let exp = histogram_expected_from_cdf(&edges, |v| -(-v).exp_m1(), n as f64);
        let t = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        assert!(t.passed, "{}", t.table);
        // the tail beyond the base layer, by itself: its count against exp(-7.7) n
        let tail = x.iter().filter(|v| **v > 7.7).count() as f64;
        let want = (-7.7f64).exp() * n as f64;
        assert!(
            (tail - want).abs() < 4.0 * want.sqrt(),
            "tail {tail} vs {want}"
        );
        // unit mean within 4 standard errors (the standard deviation equals the mean)
        let mean = x.iter().sum::<f64>() / n as f64;
        assert!((mean - 1.0).abs() < 4.0 / (n as f64).sqrt(), "mean {mean}");
    }

    #[test]
    fn exponential_takes_its_bits_from_the_stream() {
        // the same stream gives the same variates, and a stream one step ahead others
        let (mut a, mut b) = (BatchRng::from_seed(5), BatchRng::from_seed(5));
        let mut c = BatchRng::from_seed(5);
        c.next_u64();
        for _ in 0..1000 {
            let (x, y, z) = (a.exponential(), b.exponential(), c.exponential());
            assert_eq!(x.to_bits(), y.to_bits());
            assert_ne!(x.to_bits(), z.to_bits());
        }
    }
}
