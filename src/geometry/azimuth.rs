//! The sine and cosine of a uniform azimuth `phi = 2 pi u`, `u` in [0, 1) given in turns: the
//! one angle every scattering, emission and diffuse reflection turns by, so it need not go
//! through libm's general `sin_cos` (a call, a Payne-Hanek-capable reduction, ~120
//! instructions).
//!
//! `4u` is exact in binary, so the quadrant `q = round(4u)` and the remainder `r = 4u - q` in
//! [-1/2, 1/2] are exact too; only `x = r pi / 2` (|x| <= pi / 4) is rounded once. On that
//! range short polynomials in `z = x^2`, in the form of fdlibm's `__kernel_sin` and
//! `__kernel_cos` (the cosine's `1 - z/2` with its rounding error carried), give sin and cos;
//! the quadrant swaps and negates them, which is exact. Only `+ - *` are used, no `fma` and no
//! libm, so every x86-64 level (and AVX2 code) gives the same bits.
//!
//! The coefficients are Chebyshev fits (mpmath `chebyfit`, degree 5 in z, 50 digits) of
//! `(sin(x)/x - 1)/z` and `(cos(x) - 1 + z/2)/z^2` on `z` in [0, (pi/4)^2], rounded to
//! double: fit errors 2.0e-17 and 1.3e-18, far below an ulp of the results.

use std::f64::consts::FRAC_PI_2;

/// `(sin x / x - 1) / x^2` on |x| <= pi/4, lowest degree first.
const SIN: [f64; 6] = [
    -0.16666666666666666,
    0.008333333333330948,
    -0.00019841269836758574,
    2.755731610255244e-06,
    -2.5051131845003624e-08,
    1.5918129294866608e-10,
];

/// `(cos x - 1 + x^2/2) / x^4` on |x| <= pi/4, lowest degree first.
const COS: [f64; 6] = [
    0.041666666666666664,
    -0.0013888888888887398,
    2.480158729876569e-05,
    -2.7557317271729793e-07,
    2.08761462684032e-09,
    -1.1382632425521717e-11,
];

/// `1.5 * 2^52`: adding it to a value below 2^51 in magnitude rounds that value to the
/// nearest integer (ties to even), which then sits in the low bits of the sum.
const ROUND_TO_INT: f64 = 6_755_399_441_055_744.0;

/// `(sin(2 pi u), cos(2 pi u))` for `u` in [0, 1) turns, exact at the quarter turns and
/// within 2 ulps elsewhere (1.84 measured over 10^6 draws, see the tests): the one rounding
/// of `x`, in ulps of x's binade, can be nearly two of the sine's when sin x < 1/2 < x.
/// libm's `sin_cos(2 pi u)` is further off near the quarter turns, where the rounding of
/// `2 pi u` itself costs up to 4.4e-16 absolute.
#[inline(always)]
pub fn sin_cos_turns(u: f64) -> (f64, f64) {
    debug_assert!((0.0..1.0).contains(&u), "azimuth {u} turns outside [0, 1)");
    let v = 4.0 * u;
    let shifted = v + ROUND_TO_INT;
    let quadrant = shifted.to_bits();
    let r = v - (shifted - ROUND_TO_INT);
    let (s, c) = sin_cos_quarter(r * FRAC_PI_2);
    // sin(q pi/2 + x) and cos(q pi/2 + x) as s a + c b with a, b in {-1, 0, 1}: exact
    // (a product by 0 or 1 and the sum with a zero), no branch on the coin-toss quadrant
    let [sa, sb, ca, cb] = QUADRANT[(quadrant & 3) as usize];
    (s * sa + c * sb, s * ca + c * cb)
}

/// For quadrant q: `[a, b]` of sin(q pi/2 + x) = a sin x + b cos x, then those of the cosine.
const QUADRANT: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 1.0],
    [0.0, 1.0, -1.0, 0.0],
    [-1.0, 0.0, 0.0, -1.0],
    [0.0, -1.0, 1.0, 0.0],
];

/// `(sin x, cos x)` for |x| <= pi/4 (fdlibm's kernel forms with a zero tail).
#[inline(always)]
fn sin_cos_quarter(x: f64) -> (f64, f64) {
    let z = x * x;
    let ps = SIN[0] + z * (SIN[1] + z * (SIN[2] + z * (SIN[3] + z * (SIN[4] + z * SIN[5]))));
    let pc = COS[0] + z * (COS[1] + z * (COS[2] + z * (COS[3] + z * (COS[4] + z * COS[5]))));
    let sin = x + (x * z) * ps;
    // 1 - z/2 rounded, plus what that rounding lost, plus the rest of the series
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos = w + (((1.0 - w) - hz) + (z * z) * pc);
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::BatchRng;
    use crate::stats::chi2::{chi2_test, histogram, histogram_expected_from_cdf};
    use std::f64::consts::PI;

    /// The low part of pi/2 (pi/2 - FRAC_PI_2).
    const FRAC_PI_2_LO: f64 = 6.123_233_995_736_766e-17;

    /// A double-double `(hi, lo)`: the value hi + lo to about 106 bits.
    type Dd = (f64, f64);

    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }

    fn dd_mul(a: Dd, b: Dd) -> Dd {
        let p = a.0 * b.0;
        let e = a.0.mul_add(b.0, -p) + (a.0 * b.1 + a.1 * b.0);
        two_sum(p, e)
    }

    fn dd_add(a: Dd, b: Dd) -> Dd {
        let (s, e) = two_sum(a.0, b.0);
        two_sum(s, e + a.1 + b.1)
    }

    fn dd_div_f64(a: Dd, d: f64) -> Dd {
        let q = a.0 / d;
        let p = q * d;
        let e = q.mul_add(d, -p);
        two_sum(q, ((a.0 - p) - e + a.1) / d)
    }

    /// The Taylor series `sum_k (-1)^k x^(2k + j) / (2k + j)!` (j = 1: sin, j = 0: cos) in
    /// double-double; 16 terms leave under 1e-35 for |x| <= pi/4.
    fn dd_series(x: Dd, j: u32) -> Dd {
        let z = dd_mul(x, x);
        let mut term = if j == 1 { x } else { (1.0, 0.0) };
        let mut sum = term;
        for k in 1..16u32 {
            let n = 2 * k + j;
            term = dd_div_f64(dd_mul(term, z), -f64::from((n - 1) * n));
            sum = dd_add(sum, term);
        }
        sum
    }

    /// sin and cos of 2 pi u in double-double, independently of libm: the kernel's exact
    /// reduction, x = r pi/2 with pi/2 in two doubles, and the Taylor series.
    fn reference(u: f64) -> [Dd; 2] {
        let v = 4.0 * u;
        let q = v.round_ties_even();
        let x = dd_mul((v - q, 0.0), (FRAC_PI_2, FRAC_PI_2_LO));
        let (s, c) = (dd_series(x, 1), dd_series(x, 0));
        let neg = |(a, b): Dd| (-a, -b);
        match q as i64 % 4 {
            0 => [s, c],
            1 => [c, neg(s)],
            2 => [neg(s), neg(c)],
            _ => [neg(c), s],
        }
    }

    /// Error in ulps of `got` against `value + correction` (the difference `got - value` of
    /// two neighbours is exact), in ulps of `value`'s binade (of the smallest normal for 0).
    fn ulps_corrected(got: f64, (value, correction): Dd) -> f64 {
        let ulp = f64::EPSILON * value.abs().max(f64::MIN_POSITIVE);
        let ulp = f64::from_bits(ulp.to_bits() & 0xfff0_0000_0000_0000);
        ((got - value) - correction).abs() / ulp
    }

    /// 1e6 uniform draws plus the binades next to the quarter turns, where sin or cos is
    /// tiny and its relative error is the most demanding.
    fn test_points() -> Vec<f64> {
        let mut rng = BatchRng::from_seed(8080);
        let mut us: Vec<f64> = (0..1_000_000).map(|_| rng.uniform()).collect();
        for quarter in [0.0, 0.25, 0.5, 0.75, 1.0] {
            for k in 1..200 {
                let d = f64::EPSILON / 2.0 * 1.2f64.powi(k);
                for u in [quarter - d, quarter + d] {
                    if (0.0..1.0).contains(&u) {
                        us.push(u);
                    }
                }
            }
        }
        us.extend((0..=64).map(|k| k as f64 / 64.0).filter(|&u| u < 1.0));
        us
    }

    #[test]
    fn within_two_ulps_of_the_exact_values() {
        let (mut worst_sin, mut worst_cos) = (0.0f64, 0.0f64);
        for u in test_points() {
            let (s, c) = sin_cos_turns(u);
            let [rs, rc] = reference(u);
            worst_sin = worst_sin.max(ulps_corrected(s, rs));
            worst_cos = worst_cos.max(ulps_corrected(c, rc));
        }
        println!("max error: sin {worst_sin:.3} ulp, cos {worst_cos:.3} ulp");
        assert!(
            worst_sin <= 2.0 && worst_cos <= 2.0,
            "{worst_sin} {worst_cos}"
        );
    }

    #[test]
    fn agrees_with_libm_of_the_rounded_angle() {
        // what the samplers used before: sin_cos(2 pi u), whose angle is rounded to an ulp
        // of 2 pi (8.9e-16), so the two agree to that absolute error, not in relative ulps
        let mut worst = 0.0f64;
        for u in test_points() {
            let (s, c) = sin_cos_turns(u);
            let (ls, lc) = (2.0 * PI * u).sin_cos();
            worst = worst.max((s - ls).abs()).max((c - lc).abs());
        }
        println!("max |difference| from libm sin_cos(2 pi u): {worst:.3e}");
        assert!(worst <= 1.0e-15, "{worst:e}");
    }

    #[test]
    fn sine_and_cosine_are_on_the_unit_circle() {
        let mut worst = 0.0f64;
        for u in test_points() {
            let (s, c) = sin_cos_turns(u);
            worst = worst.max((s * s + c * c - 1.0).abs() / f64::EPSILON);
        }
        println!("max |sin^2 + cos^2 - 1|: {worst:.2} ulp of 1");
        assert!(worst <= 2.0, "{worst}");
    }

    #[test]
    fn quarter_turns_are_exact() {
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_turns(0.25), (1.0, 0.0));
        assert_eq!(sin_cos_turns(0.5), (0.0, -1.0));
        assert_eq!(sin_cos_turns(0.75), (-1.0, 0.0));
        // the octants: sin = cos up to sign (the two kernels evaluated at +-pi/4)
        for (k, (ss, cs)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 1.0)]
            .into_iter()
            .enumerate()
        {
            let (s, c) = sin_cos_turns((2 * k + 1) as f64 / 8.0);
            let h = std::f64::consts::FRAC_1_SQRT_2;
            assert!(
                ulps_corrected(s, (ss * h, 0.0)) <= 1.0 && ulps_corrected(c, (cs * h, 0.0)) <= 1.0,
                "{k}: {s} {c}"
            );
        }
        // just below a full turn: a tiny negative sine, not a rounded 2 pi's
        let (s, c) = sin_cos_turns(1.0 - f64::EPSILON / 2.0);
        assert_eq!((s, c), (-PI * f64::EPSILON, 1.0));
    }

    #[test]
    fn sampled_azimuth_is_uniform() {
        let n = 200_000;
        let mut rng = BatchRng::from_seed(9090);
        let phis = (0..n).map(|_| {
            let (s, c) = sin_cos_turns(rng.uniform());
            s.atan2(c).rem_euclid(2.0 * PI)
        });
        let edges: Vec<f64> = (0..=72).map(|i| 2.0 * PI * i as f64 / 72.0).collect();
        let obs = histogram(phis, &edges);
        let exp = histogram_expected_from_cdf(&edges, |p| p / (2.0 * PI), n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!("azimuth: chi2 = {:.1}, p = {:.4}", r.statistic, r.p_value);
        assert!(r.passed, "{}", r.table);
    }
}
