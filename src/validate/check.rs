//! One validation check: a measured value against its reference under a tolerance rule,
//! with the z-score that decides statistical checks.

use crate::config::Tolerance;
use serde::Serialize;

/// A row of the validation table.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    pub case: String,
    /// The estimator(s) that produced `measured` (and `reference`, for comparisons).
    pub estimator: String,
    pub quantity: String,
    /// NaN (printed `-`, null in JSON) for rows that summarise many values.
    pub reference: f64,
    pub reference_std_error: f64,
    pub measured: f64,
    pub std_error: f64,
    /// (measured - reference) / combined standard error; for a group, its largest |z|
    /// (signed). None for exact checks.
    pub z: Option<f64>,
    /// The rule applied, in words.
    pub rule: String,
    pub pass: bool,
    /// Where the reference comes from, or what a group row summarises.
    pub source: String,
}

/// z = (m - r) / sqrt(se^2 + se_r^2); NaN when the combined error is not positive.
pub fn z_score(measured: f64, se: f64, reference: f64, reference_se: f64) -> f64 {
    let s = (se * se + reference_se * reference_se).sqrt();
    if s > 0.0 {
        (measured - reference) / s
    } else {
        f64::NAN
    }
}

/// Apply `rule`; returns (z, rule text, pass).
pub fn judge(
    measured: f64,
    se: f64,
    reference: f64,
    reference_se: f64,
    rule: Tolerance,
) -> (Option<f64>, String, bool) {
    match rule {
        Tolerance::Z { max_abs_z } => {
            let z = z_score(measured, se, reference, reference_se);
            // NaN (no error estimate) fails: a statistical check needs an error bar
            (Some(z), format!("|z| <= {max_abs_z}"), z.abs() <= max_abs_z)
        }
        Tolerance::Exact { max_rel_error } => {
            let rel = if reference != 0.0 {
                (measured / reference - 1.0).abs()
            } else {
                measured.abs()
            };
            (
                None,
                format!("rel. error {rel:.1e} <= {max_rel_error:.0e}"),
                rel <= max_rel_error,
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_rule_and_exact_rule() {
        let (z, _, pass) = judge(1.1, 0.03, 1.0, 0.04, Tolerance::Z { max_abs_z: 4.0 });
        assert!((z.unwrap() - 2.0).abs() < 1e-12 && pass);
        let (_, _, pass) = judge(1.3, 0.03, 1.0, 0.04, Tolerance::Z { max_abs_z: 4.0 });
        assert!(!pass);
        // no error bar: a statistical check cannot pass
        let (_, _, pass) = judge(1.0, 0.0, 1.0, 0.0, Tolerance::Z { max_abs_z: 4.0 });
        assert!(!pass);
        let exact = Tolerance::Exact {
            max_rel_error: 1e-12,
        };
        assert!(judge(0.5 * (1.0 + 1e-14), 0.0, 0.5, 0.0, exact).2);
        assert!(!judge(0.5 * (1.0 + 1e-9), 0.0, 0.5, 0.0, exact).2);
    }
}
