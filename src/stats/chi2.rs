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
    let groups: Vec<(usize, usize, f64, f64)> = pool_cells(
        observed.iter().zip(expected).map(|(&o, &e)| [o, e]),
        min_expected,
    )
    .into_iter()
    .map(|(first, last, [o, e])| (first, last, o, e))
    .collect();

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

/// Cells pooled in order as (first index, last index, column sums), on column 1 (the
/// expected count): adjacent cells merge until the pool expects at least `min_expected`; a
/// trailing remainder that never does joins the last pool (see [`chi2_test`]).
fn pool_cells<const N: usize>(
    cells: impl Iterator<Item = [f64; N]>,
    min_expected: f64,
) -> Vec<(usize, usize, [f64; N])> {
    let add = |a: [f64; N], b: [f64; N]| std::array::from_fn(|c| a[c] + b[c]);
    let mut groups: Vec<(usize, usize, [f64; N])> = Vec::new();
    let mut open: Option<(usize, usize, [f64; N])> = None;
    for (i, v) in cells.enumerate() {
        let g = match open {
            Some((first, _, sums)) => (first, i, add(sums, v)),
            None => (i, i, v),
        };
        if g.2[1] >= min_expected {
            groups.push(g);
            open = None;
        } else {
            open = Some(g);
        }
    }
    if let Some((_, last, sums)) = open {
        match groups.last_mut() {
            Some(prev) => {
                prev.1 = last;
                prev.2 = add(prev.2, sums);
            }
            None => groups.push((0, last, sums)),
        }
    }
    groups
}

/// A histogram of weighted samples: per bin the sum of the weights and of their squares, and
/// the number of samples drawn (inside the bins or not).
#[derive(Clone, Debug, PartialEq)]
pub struct WeightedHistogram {
    pub weight: Vec<f64>,
    pub weight_sq: Vec<f64>,
    pub samples: u64,
}

/// Weighted counts of `(x, w)` samples in the bins of [`histogram`] (same edges rule: the
/// last bin closed, outside samples and NaNs dropped but counted in `samples`).
pub fn weighted_histogram(
    samples: impl Iterator<Item = (f64, f64)>,
    edges: &[f64],
) -> WeightedHistogram {
    let bins = edges.len().saturating_sub(1);
    let mut h = WeightedHistogram {
        weight: vec![0.0; bins],
        weight_sq: vec![0.0; bins],
        samples: 0,
    };
    for (x, w) in samples {
        h.samples += 1;
        if bins == 0 || !(edges[0]..=edges[bins]).contains(&x) {
            continue;
        }
        let i = (edges.partition_point(|&e| e <= x) - 1).min(bins - 1);
        h.weight[i] += w;
        h.weight_sq[i] += w * w;
    }
    h
}

/// Chi-square test of a reweighting sampler: per cell, the sum of weights `O_i` of `n`
/// samples against `E_i = n P_i`, where P is the distribution the weighted samples stand for.
///
/// Pearson's statistic assumes each sample adds 1 to one cell; with weights the cell sums are
/// not multinomial. Their covariance is n (D - m m^T), with D_i = E[w^2 1_i] and
/// m_i = E[w 1_i] = P_i; the statistic is its Mahalanobis form
/// `r^T Sigma^-1 r` (r = O - E) over all pooled cells but one, asymptotically chi-square with
/// (pooled cells - 1) degrees of freedom. n D_i is estimated as d_i = E_i S_i / O_i, with S_i
/// the cell's sum of squared weights: the cell's mean squared weight per unit weight times
/// the weight it should hold. (S_i alone moves with the cell's count, and r^2 / S_i then
/// overstates the statistic, by most of a degree of freedom at a few hundred samples a cell.)
/// By Sherman-Morrison the statistic is
/// `sum r_i^2 / d_i + (sum r_i E_i / d_i)^2 / (n - sum E_i^2 / d_i)`.
/// With unit weights d = E, and it is Pearson's statistic exactly. The left-out cell is the
/// pool expecting most (it keeps the denominator, at least that pool's share of samples,
/// well away from 0).
///
/// Pooling is on `E` as in [`chi2_test`]: for weights of order 1 that is pooling on counts.
/// A cell expecting weight but holding no sample has an infinite statistic; a non-positive
/// denominator (impossible in exact arithmetic) or non-finite input fails with a NaN p-value.
pub fn chi2_test_weighted(
    observed: &WeightedHistogram,
    expected: &[f64],
    min_expected: f64,
    alpha: f64,
    num_tests: usize,
) -> Chi2Result {
    assert_eq!(
        observed.weight.len(),
        expected.len(),
        "chi2_test_weighted: observed and expected must have one entry per cell"
    );
    let threshold = -((-alpha).ln_1p() / num_tests.max(1) as f64).exp_m1();
    let n = observed.samples as f64;
    let fail = |why: String| Chi2Result {
        statistic: f64::NAN,
        dof: 0,
        p_value: f64::NAN,
        passed: false,
        table: format!("weighted chi-square test FAILED: {why}\n"),
    };
    let invalid = observed
        .weight
        .iter()
        .chain(&observed.weight_sq)
        .chain(expected)
        .any(|v| !v.is_finite())
        || observed.weight_sq.iter().chain(expected).any(|&v| v < 0.0);
    if invalid {
        return fail(format!(
            "non-finite weights or negative expected counts\nobserved = {observed:?}\nexpected = {expected:?}"
        ));
    }
    let cells =
        (0..expected.len()).map(|i| [observed.weight[i], expected[i], observed.weight_sq[i]]);
    let groups = pool_cells(cells, min_expected);
    let left_out = groups
        .iter()
        .enumerate()
        .max_by(|a, b| a.1 .2[1].total_cmp(&b.1 .2[1]))
        .map_or(0, |(g, _)| g);
    let (mut quad, mut cross, mut share) = (0.0, 0.0, 0.0);
    for (g, &(_, _, [o, e, s])) in groups.iter().enumerate() {
        if g == left_out {
            continue;
        }
        let r = o - e;
        // E[w^2 1_i] as E_i times the cell's mean squared weight per unit weight
        let d = if o > 0.0 { e * s / o } else { 0.0 };
        if d > 0.0 {
            quad += r * r / d;
            cross += r * e / d;
            share += e * e / d;
        } else if e > 0.0 || o != 0.0 {
            quad = f64::INFINITY;
        }
    }
    let denominator = n - share;
    let dof = groups.len().saturating_sub(1);
    if dof > 0 && denominator <= 0.0 {
        return fail(format!(
            "the cells' covariance is not positive definite (n - sum E^2/S = {denominator:e})"
        ));
    }
    let statistic = quad + cross * cross / denominator;
    let p_value = if dof == 0 {
        f64::NAN
    } else if statistic.is_infinite() {
        0.0
    } else {
        chi2_upper_tail(statistic, dof as f64)
    };
    let passed = p_value > threshold;

    let mut table = String::new();
    let _ = writeln!(
        table,
        "weighted chi-square test {}: statistic = {statistic:.4}, dof = {dof}, p = {p_value:.4e}, \
         threshold = {threshold:.4e} (alpha = {alpha}, {num_tests} test(s), Sidak), \
         {n} samples, cells with expected < {min_expected} pooled",
        if passed { "passed" } else { "FAILED" },
    );
    if dof == 0 {
        let _ = writeln!(table, "fewer than two pooled cells: nothing to test");
    }
    let _ = writeln!(
        table,
        "{:>12} {:>14} {:>14} {:>14} {:>10}",
        "cells", "sum w", "expected", "sum w^2", "z"
    );
    for (g, &(first, last, [o, e, s])) in groups.iter().enumerate() {
        let cells = if first == last {
            format!("{first}")
        } else {
            format!("{first}..={last}")
        };
        let z = (o - e) / (s - e * e / n).max(0.0).sqrt();
        let mark = if g == left_out { " (left out)" } else { "" };
        let _ = writeln!(
            table,
            "{cells:>12} {o:>14.1} {e:>14.2} {s:>14.1} {z:>10.2}{mark}"
        );
    }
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

    #[test]
    fn weighted_statistic_is_pearsons_for_unit_weights() {
        // unit weights: the Mahalanobis form is Pearson's statistic
        let expected = [30.0, 50.0, 70.0, 50.0];
        let observed = [36.0, 44.0, 75.0, 45.0];
        let h = WeightedHistogram {
            weight: observed.to_vec(),
            weight_sq: observed.to_vec(),
            samples: 200,
        };
        let w = chi2_test_weighted(&h, &expected, 5.0, 0.01, 1);
        let p = chi2_test(&observed, &expected, 5.0, 0.01, 1);
        assert_eq!(w.dof, p.dof);
        assert!(
            (w.statistic - p.statistic).abs() < 1e-12 * p.statistic,
            "{} vs {}",
            w.statistic,
            p.statistic
        );
    }

    /// Uniform samples weighted by 2x stand for the density 2x (CDF x^2).
    fn linear_by_weights(
        rng: &mut BatchRng,
        n: usize,
        edges: &[f64],
        scale: f64,
    ) -> WeightedHistogram {
        weighted_histogram(
            (0..n).map(|_| {
                let x = rng.uniform();
                (x, scale * 2.0 * x)
            }),
            edges,
        )
    }

    #[test]
    fn weighted_samples_of_the_right_density_pass() {
        let mut rng = BatchRng::from_seed(31);
        let n = 200_000;
        let edges: Vec<f64> = (0..=50).map(|i| i as f64 / 50.0).collect();
        let h = linear_by_weights(&mut rng, n, &edges, 1.0);
        let exp = histogram_expected_from_cdf(&edges, |x| x * x, n as f64);
        let r = chi2_test_weighted(&h, &exp, 5.0, 0.01, 1);
        println!("weighted 2x: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
        // the first cell expects 8 (pooled with nothing): 50 cells, 49 dof
        assert_eq!(r.dof, 49);
    }

    #[test]
    fn weighted_statistic_follows_its_chi_square() {
        // the mean of the statistic over independent repeats is its dof (chi-square mean),
        // not dof + 1 as it would be if the one constraint were miscounted
        let mut rng = BatchRng::from_seed(32);
        let edges: Vec<f64> = (0..=10).map(|i| i as f64 / 10.0).collect();
        let (reps, n) = (1000, 2000);
        let exp = histogram_expected_from_cdf(&edges, |x| x * x, n as f64);
        let stats: Vec<f64> = (0..reps)
            .map(|_| {
                chi2_test_weighted(
                    &linear_by_weights(&mut rng, n, &edges, 1.0),
                    &exp,
                    5.0,
                    0.01,
                    1,
                )
            })
            .map(|r| {
                assert_eq!(r.dof, 9);
                r.statistic
            })
            .collect();
        let mean = stats.iter().sum::<f64>() / reps as f64;
        let var = stats.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (reps - 1) as f64;
        let se = (var / reps as f64).sqrt();
        println!("mean statistic {mean:.3} +- {se:.3} (dof 9), variance {var:.2} (18)");
        assert!((mean - 9.0).abs() < 4.0 * se, "{mean} +- {se}");
        assert!(
            (mean - 10.0).abs() > 4.0 * se,
            "the test tells dof 9 from 10"
        );
    }

    #[test]
    fn wrong_weighted_densities_fail() {
        let n = 200_000;
        let edges: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
        // a 5% tilt of the density the weights stand for: 2x (1 + k (2x - 1)) / (1 + k/3)
        let k = 0.05;
        let mut rng = BatchRng::from_seed(33);
        let h = linear_by_weights(&mut rng, n, &edges, 1.0);
        let exp = histogram_expected_from_cdf(
            &edges,
            |x| (x * x + k * (4.0 * x * x * x / 3.0 - x * x)) / (1.0 + k / 3.0),
            n as f64,
        );
        let r = chi2_test_weighted(&h, &exp, 5.0, 0.01, 1);
        println!(
            "weighted 5% tilt: chi2 = {:.1}, p = {:.3e}",
            r.statistic, r.p_value
        );
        assert!(!r.passed, "{}", r.table);
        // weights 1% too large everywhere: the right shape, the wrong total, which Pearson's
        // statistic (totals matched) cannot see
        let mut rng = BatchRng::from_seed(34);
        let h = linear_by_weights(&mut rng, n, &edges, 1.01);
        let exp = histogram_expected_from_cdf(&edges, |x| x * x, n as f64);
        let r = chi2_test_weighted(&h, &exp, 5.0, 0.01, 1);
        println!(
            "weights 1% high: chi2 = {:.1}, p = {:.3e}",
            r.statistic, r.p_value
        );
        assert!(!r.passed, "{}", r.table);
        // a cell expecting weight that holds no sample
        let mut h = linear_by_weights(&mut rng, 1000, &edges, 1.0);
        h.weight[20] = 0.0;
        h.weight_sq[20] = 0.0;
        let exp = histogram_expected_from_cdf(&edges, |x| x * x, 1000.0);
        let r = chi2_test_weighted(&h, &exp, 5.0, 0.01, 1);
        assert!(!r.passed && r.p_value == 0.0, "{}", r.table);
    }
}
