//! The one shared chi-square goodness-of-fit harness: every sampler test in the crate
//! (Lambertian, isotropic, free path, Henyey-Greenstein, ...) bins its samples, computes the
//! expected counts from an analytic CDF and asks [`chi2_test`] whether the two agree.
//!
//! The procedure follows the sampling tests of Mitsuba (`chi2.py`, W. Jakob) and pbrt-v3
//! (`src/tests/bsdfs.cpp`): pool cells with too few expected counts so the chi-square
//! approximation of Pearson's statistic holds, compute the p-value from the chi-square
//! distribution, and compare it with a Sidak-corrected significance level so that a test
//! function running several chi-square tests keeps its overall false-failure rate at `alpha`.

use std::fmt::Write as _;

/// Outcome of one chi-square goodness-of-fit test.
#[derive(Clone, Debug)]
pub struct Chi2Result {
    /// Pearson's statistic `sum (o - e)^2 / e` over the pooled cells.
    pub statistic: f64,
    /// Degrees of freedom: number of pooled cells minus one (the totals are matched).
    pub dof: usize,
    /// Probability of a statistic at least this large if the samples follow the expected
    /// distribution (upper tail of the chi-square distribution with `dof` degrees of freedom).
    pub p_value: f64,
    /// `p_value` above the Sidak-corrected significance level.
    pub passed: bool,
    /// Printable observed/expected table of the pooled cells, for failure messages.
    pub table: String,
}

/// Pearson chi-square test of `observed` counts against `expected` counts.
///
/// Cells whose expected count is below `min_expected` are pooled with their neighbours: walking
/// the cells in order, adjacent cells are merged into one pooled cell until its expected count
/// reaches `min_expected` (a cell that already reaches it on its own stays alone); a trailing
/// remainder that never reaches it is merged into the last pooled cell. Low cells thus never
/// stand alone, which keeps the chi-square approximation valid (the usual rule is
/// `min_expected = 5`), while long runs of low cells (distribution tails) are still resolved.
///
/// The test passes when `p_value > 1 - (1 - alpha)^(1 / num_tests)` (Sidak correction): if a
/// test function runs `num_tests` independent tests, the chance that any of them fails for a
/// correct sampler is then `alpha`.
///
/// Fewer than two pooled cells (no degree of freedom left), negative or non-finite counts
/// all fail with a NaN p-value; the table says why.
///
/// # Panics
/// If `observed` and `expected` differ in length.
pub fn chi2_test(
    observed: &[f64],
    expected: &[f64],
    min_expected: f64,
    alpha: f64,
    num_tests: usize,
) -> Chi2Result {
    assert_eq!(
        observed.len(),
        expected.len(),
        "chi2_test: observed and expected must have one entry per cell"
    );
    // Sidak: 1 - (1 - alpha)^(1/m), written with ln1p/expm1 to stay accurate for small alpha.
    let threshold = -((-alpha).ln_1p() / num_tests.max(1) as f64).exp_m1();

    let invalid = observed
        .iter()
        .chain(expected)
        .any(|&v| !v.is_finite() || v < 0.0);
    if invalid {
        return Chi2Result {
            statistic: f64::NAN,
            dof: 0,
            p_value: f64::NAN,
            passed: false,
            table: format!(
                "chi-square test FAILED: negative or non-finite counts\nobserved = {observed:?}\nexpected = {expected:?}\n"
            ),
        };
    }

    // Pooled cells as (first index, last index, observed, expected).
    let mut groups: Vec<(usize, usize, f64, f64)> = Vec::new();
    let mut open: Option<(usize, usize, f64, f64)> = None;
    for (i, (&o, &e)) in observed.iter().zip(expected).enumerate() {
        let g = match open {
            Some((first, _, go, ge)) => (first, i, go + o, ge + e),
            None => (i, i, o, e),
        };
        if g.3 >= min_expected {
            groups.push(g);
            open = None;
        } else {
            open = Some(g);
        }
    }
    if let Some((_, last, go, ge)) = open {
        match groups.last_mut() {
            Some(prev) => {
                prev.1 = last;
                prev.2 += go;
                prev.3 += ge;
            }
            None => groups.push((0, last, go, ge)),
        }
    }

    let statistic: f64 = groups.iter().map(|&(_, _, o, e)| pearson_term(o, e)).sum();
    let dof = groups.len().saturating_sub(1);
    let p_value = if dof == 0 {
        f64::NAN
    } else {
        chi2_upper_tail(statistic, dof as f64)
    };
    // NaN compares false, so "no degree of freedom" fails.
    let passed = p_value > threshold;

    let mut table = String::new();
    let _ = writeln!(
        table,
        "chi-square test {}: statistic = {statistic:.4}, dof = {dof}, p = {p_value:.4e}, \
         threshold = {threshold:.4e} (alpha = {alpha}, {num_tests} test(s), Sidak), \
         cells with expected < {min_expected} pooled",
        if passed { "passed" } else { "FAILED" },
    );
    if dof == 0 {
        let _ = writeln!(table, "fewer than two pooled cells: nothing to test");
    }
    let _ = writeln!(
        table,
        "{:>12} {:>14} {:>14} {:>12}",
        "cells", "observed", "expected", "(o-e)^2/e"
    );
    for &(first, last, o, e) in &groups {
        let cells = if first == last {
            format!("{first}")
        } else {
            format!("{first}..={last}")
        };
        let _ = writeln!(
            table,
            "{cells:>12} {o:>14.1} {e:>14.2} {:>12.3}",
            pearson_term(o, e)
        );
    }
    let _ = writeln!(
        table,
        "{:>12} {:>14.1} {:>14.2}",
        "total",
        observed.iter().sum::<f64>(),
        expected.iter().sum::<f64>()
    );

    Chi2Result {
        statistic,
        dof,
        p_value,
        passed,
        table,
    }
}

/// One cell's contribution to Pearson's statistic; a cell expecting nothing but seeing
/// something is infinitely unlikely (it can only survive pooling if all cells expect nothing).
fn pearson_term(o: f64, e: f64) -> f64 {
    if e > 0.0 {
        (o - e) * (o - e) / e
    } else if o > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// Expected counts per bin for `n` samples of a distribution with cumulative distribution
/// function `cdf`: `n * (cdf(edges[i + 1]) - cdf(edges[i]))`.
///
/// `edges` are the increasing bin edges (one more than the bins); they may be infinite as long
/// as `cdf` accepts them. For the totals to match `n`, the edges must span the support.
pub fn histogram_expected_from_cdf(edges: &[f64], cdf: impl Fn(f64) -> f64, n: f64) -> Vec<f64> {
    debug_assert!(edges.windows(2).all(|w| w[0] < w[1]), "edges must increase");
    let c: Vec<f64> = edges.iter().map(|&x| cdf(x)).collect();
    c.windows(2).map(|w| n * (w[1] - w[0])).collect()
}

/// Counts of `samples` in the bins `[edges[i], edges[i + 1])`, the last bin closed on the
/// right so that a sample on the upper boundary of the support (e.g. `cos_theta = 1`) counts.
///
/// Samples outside `[edges[0], edges[last]]` and NaNs are dropped; a sampler that produces
/// them then shows up as an observed total below the expected total in [`chi2_test`].
pub fn histogram(samples: impl Iterator<Item = f64>, edges: &[f64]) -> Vec<f64> {
    debug_assert!(edges.windows(2).all(|w| w[0] < w[1]), "edges must increase");
    let bins = edges.len().saturating_sub(1);
    let mut counts = vec![0.0; bins];
    if bins == 0 {
        return counts;
    }
    let (lo, hi) = (edges[0], edges[bins]);
    for x in samples {
        // `contains` is false for NaN too.
        if !(lo..=hi).contains(&x) {
            continue;
        }
        // First edge strictly above x, minus one, is the bin of x (binary search: edges may be
        // non-uniform, e.g. uniform in a CDF).
        let i = (edges.partition_point(|&e| e <= x) - 1).min(bins - 1);
        counts[i] += 1.0;
    }
    counts
}

/// Upper tail `Q(chi2 | nu) = Q(nu / 2, chi2 / 2)` of the chi-square distribution
/// (Numerical Recipes, 3rd ed., Press et al. 2007, eq. 6.14.38).
pub fn chi2_upper_tail(chi2: f64, dof: f64) -> f64 {
    gamma_q(0.5 * dof, 0.5 * chi2)
}

/// Relative accuracy at which the incomplete-gamma series and continued fraction stop.
const EPS: f64 = f64::EPSILON;
/// Guard against division by zero in the modified Lentz algorithm (NR 3rd ed. §5.2).
const FPMIN: f64 = f64::MIN_POSITIVE / f64::EPSILON;
/// Iteration cap: both expansions converge in O(sqrt(a)) terms; this covers a ~ 1e6.
const MAX_ITER: usize = 100_000;

/// Regularised upper incomplete gamma function `Q(a, x) = Gamma(a, x) / Gamma(a)`, `a > 0`,
/// `x >= 0` (Numerical Recipes, 3rd ed., §6.2, `gammq`): the series for `P` below `x < a + 1`,
/// where it converges fast, and the continued fraction for `Q` above, where the series would
/// need many terms and `1 - P` would cancel.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    // Written to reject NaN as well.
    if a.is_nan() || x.is_nan() || a <= 0.0 || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        1.0
    } else if x < a + 1.0 {
        1.0 - gamma_p_series(a, x)
    } else {
        gamma_q_continued_fraction(a, x)
    }
}

/// Regularised lower incomplete gamma function `P(a, x) = 1 - Q(a, x)`.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    // Written to reject NaN as well.
    if a.is_nan() || x.is_nan() || a <= 0.0 || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        0.0
    } else if x < a + 1.0 {
        gamma_p_series(a, x)
    } else {
        1.0 - gamma_q_continued_fraction(a, x)
    }
}

/// `e^-x x^a / Gamma(a)`, the prefactor shared by the series and the continued fraction.
fn gamma_prefactor(a: f64, x: f64) -> f64 {
    (-x + a * x.ln() - ln_gamma(a)).exp()
}

/// Series `P(a, x) = e^-x x^a / Gamma(a) * sum_n x^n / (a (a+1) ... (a+n))`
/// (NR 3rd ed. eq. 6.2.5, routine `gser`).
fn gamma_p_series(a: f64, x: f64) -> f64 {
    let mut ap = a;
    let mut del = 1.0 / a;
    let mut sum = del;
    for _ in 0..MAX_ITER {
        ap += 1.0;
        del *= x / ap;
        sum += del;
        if del.abs() < sum.abs() * EPS {
            break;
        }
    }
    sum * gamma_prefactor(a, x)
}

/// Continued fraction `Q(a, x) = e^-x x^a / Gamma(a) * 1/(x+1-a- 1(1-a)/(x+3-a- 2(2-a)/(x+5-a- ...)))`
/// evaluated by the modified Lentz method (NR 3rd ed. eq. 6.2.7 and §5.2, routine `gcf`).
fn gamma_q_continued_fraction(a: f64, x: f64) -> f64 {
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / FPMIN;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..MAX_ITER {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = b + an / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() <= EPS {
            break;
        }
    }
    gamma_prefactor(a, x) * h
}

/// `ln Gamma(x)` for `x > 0` by the Lanczos approximation with g = 607/128 and 15 terms
/// (Godfrey's coefficients, as in NR 3rd ed. §6.1 `gammln`): relative error below 1e-15,
/// far finer than any p-value needs.
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 607.0 / 128.0;
    const COF: [f64; 14] = [
        57.156_235_665_862_92,
        -59.597_960_355_475_49,
        14.136_097_974_741_746,
        -0.491_913_816_097_620_2,
        0.339_946_499_848_118_9e-4,
        0.465_236_289_270_485_8e-4,
        -0.983_744_753_048_795_6e-4,
        0.158_088_703_224_912_5e-3,
        -0.210_264_441_724_104_9e-3,
        0.217_439_618_115_212_64e-3,
        -0.164_318_106_536_763_9e-3,
        0.844_182_239_838_527_4e-4,
        -0.261_908_384_015_814_1e-4,
        0.368_991_826_595_316_2e-5,
    ];
    // sqrt(2 pi)
    const SQRT_TWO_PI: f64 = 2.506_628_274_631_000_5;
    let tmp = x + G + 0.5;
    let tmp = (x + 0.5) * tmp.ln() - tmp;
    let mut ser = 0.999_999_999_999_997_1;
    let mut y = x;
    for c in COF {
        y += 1.0;
        ser += c / y;
    }
    tmp + (SQRT_TWO_PI * ser / x).ln()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::BatchRng;

    #[test]
    fn ln_gamma_matches_known_values() {
        // Gamma(1) = Gamma(2) = 1, Gamma(1/2) = sqrt(pi), Gamma(10) = 9!, Gamma(100.5).
        let cases = [
            (1.0, 0.0),
            (2.0, 0.0),
            (0.5, 0.5 * std::f64::consts::PI.ln()),
            (10.0, 362_880.0f64.ln()),
            (3.5, (15.0 / 8.0 * std::f64::consts::PI.sqrt()).ln()),
        ];
        for (x, want) in cases {
            let got = ln_gamma(x);
            assert!(
                (got - want).abs() < 1e-13,
                "lnGamma({x}) = {got}, want {want}"
            );
        }
    }

    #[test]
    fn chi2_p_values_of_known_quantiles() {
        // 95% quantiles of the chi-square distribution (any table, e.g. NIST/SEMATECH
        // e-Handbook §1.3.6.7.4): upper tail is exactly 0.05.
        for (x, dof) in [
            (3.841_458_820_694_124, 1.0),
            (18.307_038_053_275_146, 10.0),
            (124.342_113_404_004_07, 100.0),
        ] {
            let p = chi2_upper_tail(x, dof);
            assert!((p - 0.05).abs() < 1e-9, "Q({x} | {dof}) = {p}");
        }
        // The rounded values of the brief.
        assert!((chi2_upper_tail(3.84, 1.0) - 0.05).abs() < 1e-3);
        assert!((chi2_upper_tail(18.307, 10.0) - 0.05).abs() < 1e-5);
        // Even dof have closed forms: Q(x|2) = e^{-x/2}, Q(x|4) = e^{-x/2} (1 + x/2);
        // covers both the series (x < a + 1) and the continued fraction branches.
        for x in [0.1, 1.0, 2.9, 3.1, 7.0, 30.0, 200.0] {
            let q2 = chi2_upper_tail(x, 2.0);
            let q4 = chi2_upper_tail(x, 4.0);
            let e = (-0.5 * x).exp();
            assert!((q2 - e).abs() <= 1e-14 + 1e-12 * e, "x = {x}: {q2} vs {e}");
            let e4 = e * (1.0 + 0.5 * x);
            assert!(
                (q4 - e4).abs() <= 1e-14 + 1e-12 * e4,
                "x = {x}: {q4} vs {e4}"
            );
            assert!((gamma_p(1.0, 0.5 * x) + q2 - 1.0).abs() < 1e-14);
        }
        assert_eq!(chi2_upper_tail(0.0, 3.0), 1.0);
    }

    #[test]
    fn sidak_threshold_and_pooling() {
        // Two cells with expected 0.5 and 0.5 and one with 10 pool into one cell, etc.
        let expected = [0.5, 0.5, 10.0, 10.0, 0.2, 0.3, 10.0, 4.0, 2.0, 0.5];
        let observed = expected;
        let r = chi2_test(&observed, &expected, 5.0, 0.01, 1);
        // groups: {0,1,2}, {3}, {4,5,6}, {7,8} and the remainder {9} merged into {7,8,9}
        assert_eq!(r.dof, 3, "{}", r.table);
        assert!(r.table.contains("7..=9"), "{}", r.table);
        assert_eq!(r.statistic, 0.0);
        assert!(r.passed && r.p_value == 1.0);
        // Everything below the minimum: no degree of freedom, so it cannot pass.
        let r = chi2_test(&[1.0, 2.0], &[1.0, 2.0], 5.0, 0.01, 1);
        assert!(!r.passed && r.p_value.is_nan());
    }

    #[test]
    fn histogram_bins_and_boundaries() {
        let edges = [0.0, 0.5, 1.0, 2.0];
        let h = histogram(
            [0.0, 0.49, 0.5, 1.5, 2.0, -1.0, 2.5, f64::NAN].into_iter(),
            &edges,
        );
        assert_eq!(h, vec![2.0, 1.0, 2.0]);
        let e = histogram_expected_from_cdf(&edges, |x| (x / 2.0).clamp(0.0, 1.0), 8.0);
        assert_eq!(e, vec![2.0, 2.0, 4.0]);
    }

    #[test]
    fn uniform_samples_pass() {
        let mut rng = BatchRng::from_seed(2024);
        let n = 200_000;
        let edges: Vec<f64> = (0..=50).map(|i| i as f64 / 50.0).collect();
        let obs = histogram((0..n).map(|_| rng.uniform()), &edges);
        let exp = histogram_expected_from_cdf(&edges, |x| x, n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!("uniform: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
        assert_eq!(r.dof, 49);
    }

    #[test]
    fn wrong_densities_fail() {
        let n = 200_000;
        let edges: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
        // A classic sampling bug: cos_theta = u instead of sqrt(u) for a Lambertian lobe,
        // tested against the Lambertian CDF cos^2.
        let mut rng = BatchRng::from_seed(5);
        let obs = histogram((0..n).map(|_| rng.uniform()), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| c * c, n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!(
            "wrong Lambertian: chi2 = {:.0}, dof = {}, p = {:.3e}",
            r.statistic, r.dof, r.p_value
        );
        assert!(!r.passed && r.p_value < 1e-100, "{}", r.table);
        // A subtle one: density 1 + 0.05 (2x - 1) (a 5% tilt) against uniform.
        // Its CDF is x + 0.05 (x^2 - x); sample by inverting it.
        let k = 0.05;
        let mut rng = BatchRng::from_seed(6);
        let obs = histogram(
            (0..n).map(|_| {
                let u = rng.uniform();
                // k x^2 + (1 - k) x - u = 0
                (-(1.0 - k) + ((1.0 - k) * (1.0 - k) + 4.0 * k * u).sqrt()) / (2.0 * k)
            }),
            &edges,
        );
        let exp = histogram_expected_from_cdf(&edges, |x| x, n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!(
            "5% tilt: chi2 = {:.1}, dof = {}, p = {:.3e}",
            r.statistic, r.dof, r.p_value
        );
        assert!(!r.passed, "{}", r.table);
    }
}
