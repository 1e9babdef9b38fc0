//! sweep.csv: one row per swept value, the central zone's colour and the whole output's
//! photometry, with plain header names (units in the names where they have one).

use super::DesignPoint;
use crate::error::Error;
use std::fmt::Write;
use std::path::Path;

/// The header of sweep.csv.
pub const HEADER: &str = "value,r,g,b,d,x,y,cct_k,duv,flux_w,flux_lm,total_x,total_y,total_cct_k,ra,efficiency,d_se,total_duv,ler_lm_per_w,blue_to_converted";

/// A value to 6 decimals; an empty field where there is none (no light, one seed) or it is
/// not finite, so the file never holds a literal NaN.
fn opt(v: Option<f64>) -> String {
    v.filter(|v| v.is_finite())
        .map_or_else(String::new, |v| format!("{v:.6}"))
}

/// A value in scientific notation, empty where it is missing or not finite.
fn sci(v: Option<f64>) -> String {
    v.filter(|v| v.is_finite())
        .map_or_else(String::new, |v| format!("{v:.6e}"))
}

/// The CSV text.
pub fn sweep_csv(points: &[DesignPoint]) -> String {
    let mut s = format!("{HEADER}\n");
    for p in points {
        let t = p.total.as_ref();
        let cells = [
            format!("{}", p.value),
            sci(Some(p.rgb[0])),
            sci(Some(p.rgb[1])),
            sci(Some(p.rgb[2])),
            opt(p.d),
            opt(p.xy.map(|c| c[0])),
            opt(p.xy.map(|c| c[1])),
            opt(p.cct_k),
            opt(p.duv),
            sci(t.map(|t| t.power_w)),
            opt(t.map(|t| t.flux_lm)),
            opt(t.and_then(|t| t.xy).map(|c| c[0])),
            opt(t.and_then(|t| t.xy).map(|c| c[1])),
            opt(t.and_then(|t| t.cct_k)),
            opt(t.and_then(|t| t.ra)),
            opt(p.efficiency),
            opt(p.d_std_error),
            opt(t.and_then(|t| t.duv)),
            opt(t.and_then(|t| t.ler_lm_per_w)),
            opt(t.and_then(|t| t.blue_to_converted)),
        ];
        let _ = writeln!(s, "{}", cells.join(","));
    }
    s
}

/// Write sweep.csv atomically.
pub fn write_sweep_csv(points: &[DesignPoint], path: &Path) -> Result<(), Error> {
    crate::io::write_atomic(path, sweep_csv(points).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_values_are_empty_fields_not_nan() {
        // a point with no light in the central zone and no total: every optional is missing
        let p = DesignPoint {
            value: 0.5,
            photons: 10,
            seed: 1,
            rgb: [f64::NAN, 0.0, 1.0],
            d: None,
            d_std_error: Some(f64::NAN),
            xy: None,
            uv_prime: None,
            cct_k: None,
            duv: None,
            total: None,
            efficiency: Some(0.25),
            build_s: 0.0,
            trace_s: 0.0,
        };
        let text = sweep_csv(&[p]);
        let row = text.lines().nth(1).unwrap();
        assert!(!row.to_ascii_lowercase().contains("nan"), "{row}");
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), HEADER.split(',').count());
        assert_eq!(cells[0], "0.5");
        assert_eq!(cells[1], "");
        assert_eq!(cells[2], "0.000000e0");
        assert_eq!(cells[15], "0.250000");
        assert_eq!(cells[16], "");
    }
}
