//! IES LM-63-2019 photometric files of a far field (type C photometry, absolute: lumens
//! per lamp -1, candela as tallied). Vertical angle = polar angle from the LED's +z axis
//! (the photometric nadir: the LED faces down when mounted), horizontal angle = azimuth from
//! +x towards +y. With one horizontal angle the distribution is the rotational average.

use super::far_field::FarField;
use crate::error::Error;
use std::fmt::Write;
use std::path::Path;

/// What the file says about where it came from.
#[derive(Clone, Debug)]
pub struct PhotometryMeta {
    /// [TEST]: the run (seed, photons).
    pub test: String,
    /// [LUMCAT]: the scene's name.
    pub catalogue: String,
    /// [LUMINAIRE]: the scene's description.
    pub luminaire: String,
    /// The detector the file is of.
    pub detector: String,
    /// Radiant power of the sources, W (no electrical power is simulated).
    pub source_power_w: f64,
    /// UTC date of the file, YYYY-MM-DD.
    pub issue_date: String,
    /// Lighting figures of all escaping light, where known (EULUMDAT's lamp record).
    pub cct_k: Option<f64>,
    pub ra: Option<f64>,
    /// Bounding box of the bodies, mm: x, y and z extents (EULUMDAT's dimensions).
    pub size_mm: [f64; 3],
}

/// `v` with `digits` significant digits and no trailing zeros, never in exponent form (not
/// every photometric reader takes exponents).
pub fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".to_string();
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// LM-63 file generation type 1.00010: computer simulation (ray tracing).
const FILE_GENERATION_SIMULATION: &str = "1.00010";

fn push_values(s: &mut String, values: impl Iterator<Item = String>) {
    // at most 10 values a line: LM-63 lines stay under 256 characters
    let v: Vec<String> = values.collect();
    for chunk in v.chunks(10) {
        let _ = writeln!(s, "{}", chunk.join(" "));
    }
}

/// The text of the IES file.
pub fn ies_text(ff: &FarField, meta: &PhotometryMeta) -> String {
    let mut s = String::from("IES:LM-63-2019\n");
    let _ = writeln!(s, "[TEST] {}", meta.test);
    let _ = writeln!(s, "[TESTLAB] fluoray Monte Carlo simulation");
    let _ = writeln!(s, "[ISSUEDATE] {}", meta.issue_date);
    let _ = writeln!(s, "[MANUFAC] fluoray simulation");
    let _ = writeln!(s, "[LUMCAT] {}", meta.catalogue);
    let _ = writeln!(s, "[LUMINAIRE] {}", meta.luminaire);
    let _ = writeln!(
        s,
        "[OTHER] vertical angle from the LED axis (+z); horizontal angle from +x towards +y"
    );
    let _ = writeln!(
        s,
        "[OTHER] input watts = radiant power of the sources (no electrical power simulated)"
    );
    let _ = writeln!(s, "[_FLUORAY_DETECTOR] {}", meta.detector);
    s.push_str("TILT=NONE\n");
    let nv = ff.vertical_angles_deg.len();
    let full_circle = ff.horizontal_angles_deg.len() > 1;
    let nh = if full_circle {
        ff.horizontal_angles_deg.len() + 1
    } else {
        1
    };
    // lamps, lumens per lamp (-1: absolute), multiplier, angles, type C, metres, a point
    let _ = writeln!(s, "1 -1 1.0 {nv} {nh} 1 2 0 0 0");
    let _ = writeln!(
        s,
        "1.0 {FILE_GENERATION_SIMULATION} {}",
        significant(meta.source_power_w, 6)
    );
    push_values(
        &mut s,
        ff.vertical_angles_deg.iter().map(|a| significant(*a, 8)),
    );
    let mut horizontal: Vec<f64> = ff.horizontal_angles_deg.clone();
    if full_circle {
        horizontal.push(360.0);
    }
    push_values(&mut s, horizontal.iter().map(|a| significant(*a, 8)));
    for h in 0..nh {
        // 360 repeats the 0 plane
        let plane = &ff.candela[h % ff.candela.len()];
        push_values(&mut s, plane.iter().map(|c| significant(*c, 6)));
    }
    s
}

/// Write `path` (atomically).
pub fn write_ies(ff: &FarField, meta: &PhotometryMeta, path: &Path) -> Result<(), Error> {
    crate::io::write_atomic(path, ies_text(ff, meta).as_bytes())
}

/// Today's UTC date, YYYY-MM-DD.
pub fn utc_date_today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    civil_date((secs / 86_400) as i64)
}

/// The date `days` after 1970-01-01 (H. Hinnant's days-to-civil algorithm).
fn civil_date(days: i64) -> String {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_without_exponents() {
        assert_eq!(significant(0.000123456789, 6), "0.000123457");
        assert_eq!(significant(1234.5678, 6), "1234.57");
        assert_eq!(significant(5.0, 8), "5");
        assert_eq!(significant(2.5, 8), "2.5");
        assert_eq!(significant(0.1, 6), "0.1");
        assert_eq!(significant(0.0, 6), "0");
        assert_eq!(significant(123456789.0, 6), "123456789");
    }

    #[test]
    fn days_become_civil_dates() {
        assert_eq!(civil_date(0), "1970-01-01");
        assert_eq!(civil_date(11_016), "2000-02-29");
        assert_eq!(civil_date(11_017), "2000-03-01");
        assert_eq!(civil_date(20_803), "2026-12-16");
    }
}
