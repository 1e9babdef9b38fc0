//! sweep.csv: one row per swept value, the central zone's colour and the whole output's
//! photometry, with plain header names (units in the names where they have one).

use super::DesignPoint;
use crate::error::Error;
use std::fmt::Write;
use std::path::Path;

/// The header of sweep.csv.
pub const HEADER: &str = "value,r,g,b,d,x,y,cct_k,duv,flux_w,flux_lm,total_x,total_y,total_cct_k,ra,efficiency,d_se,total_duv,ler_lm_per_w,blue_to_converted";

fn opt(v: Option<f64>) -> String {
    v.filter(|v| v.is_finite())
        .map_or_else(|| "nan".into(), |v| format!("{v:.6}"))
}

/// The CSV text.
pub fn sweep_csv(points: &[DesignPoint]) -> String {
    let mut s = format!("{HEADER}\n");
    for p in points {
        let t = p.total.as_ref();
        let cells = [
            format!("{}", p.value),
            format!("{:.6e}", p.rgb[0]),
            format!("{:.6e}", p.rgb[1]),
            format!("{:.6e}", p.rgb[2]),
            opt(p.d),
            opt(p.xy.map(|c| c[0])),
            opt(p.xy.map(|c| c[1])),
            opt(p.cct_k),
            opt(p.duv),
            t.map_or("nan".into(), |t| format!("{:.6e}", t.power_w)),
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
