//! The free-flight attenuation of a packet's bins (docs/model.md, "Free flight and the
//! polychromatic reweighting"): one exponential per bin, in lanes like the other per-bin
//! kernels (`spectrum::kernels`), with a branch-free exp and a shorter series for the small
//! exponents of near-grey extinction; the AVX2 and baseline builds give bit-identical results.

#[cfg(target_arch = "x86_64")]
use super::kernels::has_avx2;
use super::kernels::{lanes, reduce, LANES};

/// Free-flight reweighting of a packet (docs/model.md, "Free flight and the polychromatic reweighting"), in place:
/// s_k <- s_k exp(-(mu_k - mu_bar) step) (times mu_k / mu_bar at a collision); returns the
/// new sum of s. Vectorised with the branch-free `exp_lanes`.
#[inline]
pub fn attenuate(s: &mut [f64], mu: &[f64], mu_bar: f64, step: f64, collided: bool) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU was checked for AVX2 just above.
        return unsafe { attenuate_avx2(s, mu, mu_bar, step, collided) };
    }
    attenuate_lanes(s, mu, mu_bar, step, collided)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn attenuate_avx2(s: &mut [f64], mu: &[f64], mu_bar: f64, step: f64, collided: bool) -> f64 {
    attenuate_lanes(s, mu, mu_bar, step, collided)
}

#[inline(always)]
fn attenuate_lanes(s: &mut [f64], mu: &[f64], mu_bar: f64, step: f64, collided: bool) -> f64 {
    let n = s.len();
    let mu = &mu[..n];
    // the collision factor mu_k / mu_bar, or 1, without a branch per bin
    let (mul, add) = if collided {
        (1.0 / mu_bar, 0.0)
    } else {
        (0.0, 1.0)
    };
    let mut acc = [0.0; LANES];
    let full = n - n % LANES;
    let (sh, st) = s.split_at_mut(full);
    for (vs, vm) in sh.chunks_exact_mut(LANES).zip(mu.chunks_exact(LANES)) {
        let vm = lanes(vm);
        let mut x = [0.0; LANES];
        for l in 0..LANES {
            x[l] = -(vm[l] - mu_bar) * step;
        }
        // near-grey extinction gives small exponents: the short series when all 8 allow it
        let mut long = false;
        for v in x {
            long |= !(v.abs() <= SHORT_EXP_MAX);
        }
        let e = if long {
            exp_lanes(x)
        } else {
            exp_short_lanes(x)
        };
        for l in 0..LANES {
            vs[l] *= e[l] * (vm[l] * mul + add);
            acc[l] += vs[l];
        }
    }
    let mut tail = 0.0;
    for (v, &m) in st.iter_mut().zip(&mu[full..]) {
        *v *= exp_scalar(-(m - mu_bar) * step) * (m * mul + add);
        tail += *v;
    }
    reduce(acc, tail)
}

// exp by Cody-Waite reduction x = n ln2 + r, |r| <= ln2 / 2, and the Taylor series of e^r to
// r^13 (truncation error below 4e-18 relative); 2^n built from the exponent bits. About
// 1 ulp over [-708, 709]; below -708 it returns e^-708 (about 3e-308) instead of 0.
const LOG2E: f64 = std::f64::consts::LOG2_E;
// fdlibm's split of ln 2: a high part with 32 trailing zero bits (n * LN2_HI is exact) and the rest
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52: adding it rounds to an integer
const INV_FACT: [f64; 14] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362880.0,
    1.0 / 3628800.0,
    1.0 / 39916800.0,
    1.0 / 479001600.0,
    1.0 / 6227020800.0,
];

#[inline(always)]
fn exp_scalar(x: f64) -> f64 {
    let x = x.clamp(-708.0, 709.0);
    let t = x * LOG2E + SHIFT;
    let n = t - SHIFT;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = INV_FACT[13];
    for c in INV_FACT[..13].iter().rev() {
        p = p * r + c;
    }
    let ni = t.to_bits().wrapping_sub(SHIFT.to_bits());
    p * f64::from_bits(ni.wrapping_add(1023) << 52)
}

// For |x| <= 1/8 the Taylor series to x^10 needs no range reduction: its truncation error
// is below (1/8)^11 / 11! e^(1/8) = 3.3e-18 relative, so the result is within 2 ulp
// (4.5e-16 relative, tested against libm) like the full `exp_scalar`, but with 10 instead of
// 13 Horner steps and no reduction or exponent assembly.
const SHORT_EXP_MAX: f64 = 0.125;

#[inline(always)]
fn exp_short(x: f64) -> f64 {
    let mut p = INV_FACT[10];
    for c in INV_FACT[..10].iter().rev() {
        p = p * x + c;
    }
    p
}

#[inline(always)]
fn exp_short_lanes(x: [f64; LANES]) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for l in 0..LANES {
        out[l] = exp_short(x[l]);
    }
    out
}

#[inline(always)]
fn exp_lanes(x: [f64; LANES]) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for l in 0..LANES {
        out[l] = exp_scalar(x[l]);
    }
    out
}

#[cfg(test)]
mod exp_tests {
    use super::*;

    #[test]
    fn exp_is_within_two_ulp_of_libm() {
        let mut rng = crate::rng::BatchRng::from_seed(9);
        for _ in 0..200_000 {
            let x = (rng.uniform() - 0.5) * 1400.0;
            let (a, b) = (exp_scalar(x), x.exp());
            assert!(((a - b) / b).abs() < 4.5e-16, "exp({x}) = {a} vs {b}");
        }
        for x in [0.0, 1.0, -1.0, 1e-300, -708.0, 709.0] {
            assert!(((exp_scalar(x) - f64::exp(x)) / f64::exp(x)).abs() < 4.5e-16);
        }
    }

    #[test]
    fn short_exp_is_within_two_ulp_of_libm_on_its_range() {
        let mut rng = crate::rng::BatchRng::from_seed(10);
        let mut worst = 0.0f64;
        for i in 0..400_000 {
            let x = match i {
                0 => SHORT_EXP_MAX,
                1 => -SHORT_EXP_MAX,
                2 => 0.0,
                _ => (2.0 * rng.uniform() - 1.0) * SHORT_EXP_MAX,
            };
            let (a, b) = (exp_short(x), x.exp());
            worst = worst.max(((a - b) / b).abs());
        }
        println!("short exp: max relative error {worst:e} over [-1/8, 1/8]");
        assert!(worst < 4.5e-16, "{worst:e}");
    }

    #[test]
    fn attenuation_matches_the_plain_loop_on_every_path() {
        let mu: Vec<f64> = (0..67).map(|k| 2.0 + (k as f64 * 0.3).sin()).collect();
        // step 0.37: exponents up to 0.7 (full exp); step 0.01: all below 1/8 (short one);
        // step 0.1: chunks of either
        for (collided, step) in [(false, 0.37), (true, 0.37), (false, 0.01), (true, 0.1)] {
            let mut a: Vec<f64> = (0..67).map(|k| 1.0 / (1.0 + k as f64)).collect();
            let mut b = a.clone();
            let mut c = a.clone();
            let s1 = attenuate(&mut a, &mu, 2.1, step, collided);
            let s2 = attenuate_lanes(&mut c, &mu, 2.1, step, collided);
            assert_eq!(s1, s2, "bit-identical on every path");
            assert_eq!(a, c);
            let mut s3 = 0.0;
            for (v, &m) in b.iter_mut().zip(&mu) {
                *v *= (-(m - 2.1) * step).exp() * if collided { m / 2.1 } else { 1.0 };
                s3 += *v;
            }
            assert!(((s1 - s3) / s3).abs() < 1e-14);
        }
    }
}
