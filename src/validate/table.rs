//! The validation table as text: case, estimator, quantity, reference, measured, standard
//! error, z, pass; then the rule and source of every failed row.

use super::SuiteResult;
use std::fmt::Write;

fn num(v: f64) -> String {
    if v.is_nan() {
        "-".into()
    } else if v == 0.0 || (1e-3..1e4).contains(&v.abs()) {
        format!("{v:.6}")
    } else {
        format!("{v:.4e}")
    }
}

/// Render the suite's table (fixed-width columns, one row per check).
pub fn render(s: &SuiteResult) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<24} {:<12} {:<34} {:>12} {:>12} {:>11} {:>7}  pass",
        "case", "estimator", "quantity", "reference", "measured", "std.err", "z"
    );
    for c in &s.cases {
        for k in &c.checks {
            let z = match k.z {
                Some(z) if z.is_finite() => format!("{z:+.2}"),
                Some(_) => "nan".into(),
                None if k.source.starts_with("skipped") => "skip".into(),
                None => "exact".into(),
            };
            let _ = writeln!(
                out,
                "{:<24} {:<12} {:<34} {:>12} {:>12} {:>11} {:>7}  {}",
                k.case,
                k.estimator,
                k.quantity,
                num(k.reference),
                num(k.measured),
                num(k.std_error),
                z,
                if k.pass { "yes" } else { "NO" }
            );
        }
    }
    let _ = writeln!(
        out,
        "{} checks in {} cases, {} failed, {:.1} s",
        s.checks,
        s.cases.len(),
        s.failed,
        s.wall_s
    );
    for c in &s.cases {
        for k in c.checks.iter().filter(|k| !k.pass) {
            let _ = writeln!(
                out,
                "FAILED {} / {} / {}: rule {}; {}",
                k.case, k.estimator, k.quantity, k.rule, k.source
            );
        }
    }
    out
}
