//! The Planckian locus tabulated at 1 % steps in T (1000-100000 K), with its slope, and read
//! between the rows by cubic Hermite interpolation in ln T: the CCT search's first estimate
//! costs no evaluation of Planck's law, so only the last digits need the exact locus.

use super::cct::{CCT_MAX_K, CCT_MIN_K};
use super::planck::planckian_uv_with_slope;
use std::sync::OnceLock;

/// One row: ln T, the locus point (u, v) and its slope d(u, v)/d ln T there.
#[derive(Clone, Copy, Debug)]
pub struct LocusRow {
    pub ln_t: f64,
    pub uv: [f64; 2],
    pub slope: [f64; 2],
}

/// The rows, built once (exactly, from Planck's law and the 1 nm CIE 1931 functions).
pub fn locus_table() -> &'static [LocusRow] {
    static TABLE: OnceLock<Vec<LocusRow>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = CCT_MIN_K;
        let mut rows = Vec::new();
        while t < CCT_MAX_K * 1.01 {
            let t_k = t.min(CCT_MAX_K);
            let (uv, slope) = planckian_uv_with_slope(t_k);
            rows.push(LocusRow {
                ln_t: t_k.ln(),
                uv,
                slope,
            });
            t *= 1.01;
        }
        rows
    })
}

/// The locus point and slope at `ln_t` between rows `a` and `b = a + 1` (cubic Hermite in
/// ln T, exact at both rows).
pub fn between(a: &LocusRow, b: &LocusRow, ln_t: f64) -> ([f64; 2], [f64; 2]) {
    let h = b.ln_t - a.ln_t;
    let s = (ln_t - a.ln_t) / h;
    let (s2, s3) = (s * s, s * s * s);
    // the Hermite basis and its derivative in s
    let (h00, h10, h01, h11) = (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        3.0 * s2 - 2.0 * s3,
        s3 - s2,
    );
    let (d00, d10, d01, d11) = (
        6.0 * s2 - 6.0 * s,
        3.0 * s2 - 4.0 * s + 1.0,
        6.0 * s - 6.0 * s2,
        3.0 * s2 - 2.0 * s,
    );
    let mut p = [0.0; 2];
    let mut dp = [0.0; 2];
    for k in 0..2 {
        let (p0, p1, m0, m1) = (a.uv[k], b.uv[k], a.slope[k] * h, b.slope[k] * h);
        p[k] = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
        dp[k] = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;
    }
    (p, dp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_exact_at_the_rows_and_close_between() {
        let table = locus_table();
        let mut worst = (0.0f64, 0.0f64);
        for w in table.windows(2).step_by(7) {
            let (p, dp) = between(&w[0], &w[1], w[0].ln_t);
            assert_eq!(p, w[0].uv);
            for k in 0..2 {
                assert!((dp[k] - w[0].slope[k]).abs() <= 1e-15 * w[0].slope[k].abs().max(1e-3));
            }
            // midway the exact locus
            let mid = 0.5 * (w[0].ln_t + w[1].ln_t);
            let (p, dp) = between(&w[0], &w[1], mid);
            let (pe, dpe) = planckian_uv_with_slope(mid.exp());
            for k in 0..2 {
                worst.0 = worst.0.max((p[k] - pe[k]).abs());
                worst.1 = worst.1.max((dp[k] - dpe[k]).abs());
            }
        }
        println!(
            "largest error midway: point {:.2e}, slope {:.2e}",
            worst.0, worst.1
        );
        // fourth order in a 1 % step (ln 1.01 = 0.00995): measured 1.7e-11 and 6.2e-12
        assert!(worst.0 < 5e-11 && worst.1 < 2e-11, "{worst:?}");
    }
}
