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
}
