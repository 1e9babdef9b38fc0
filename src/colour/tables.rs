//! The embedded CIE reference tables at 1 nm (360-830 nm): parsed once, validated, and handed
//! out as `&'static` slices.
//!
//! The data are compiled into the binary with `include_str!` so that the program never depends
//! on files next to it at run time; validation guards against a truncated or mangled copy.

use crate::io::csv::Csv;
use std::sync::OnceLock;

// Source: CVRL (cvrl.org), CIE 1931 2-degree colour-matching functions, as shipped in the PyPI
// package luxpy 1.12.5 (luxpy/data/cmfs/ciexyz_1931_2.dat). See data/README.md.
const CMF_CSV: &str = include_str!("data/cie1931_2deg_xyz_1nm.csv");
// Source: CIE standard illuminant D65, relative SPD, luxpy 1.12.5 (luxpy/data/spds/).
const D65_CSV: &str = include_str!("data/cie_d65_1nm.csv");
// Source: CIE standard illuminant A, relative SPD, luxpy 1.12.5 (luxpy/data/spds/).
const A_CSV: &str = include_str!("data/cie_a_1nm.csv");

/// First tabulated wavelength (nm) of every embedded table.
pub const TABLE_START_NM: f64 = 360.0;
/// Last tabulated wavelength (nm) of every embedded table.
pub const TABLE_END_NM: f64 = 830.0;
/// Number of rows of every embedded table (360..=830 nm at 1 nm).
pub const TABLE_ROWS: usize = 471;

/// Parses a headerless CSV of `wavelength,v1,..,vN` rows and checks that it is a complete
/// 360-830 nm table at exactly 1 nm with finite values.
///
/// # Panics
/// With a message naming the table if anything is off: the data are compiled in, so a failure
/// means the embedded file itself is corrupt, which no caller can recover from.
fn parse_table<const N: usize>(name: &str, text: &str) -> Vec<(f64, [f64; N])> {
    let corrupt = |why: String| -> ! {
        panic!("embedded CIE table {name} is corrupt: {why}");
    };
    let csv = Csv::parse(text, "").unwrap_or_else(|e| corrupt(e));
    let mut rows = Vec::with_capacity(TABLE_ROWS);
    for row in &csv.rows {
        let n = row.line; // 1-based line number for messages
        match row.fields.len() {
            k if k < N + 1 => corrupt(format!("line {n}: fewer than {} values", N + 1)),
            k if k > N + 1 => corrupt(format!("line {n}: more than {} values", N + 1)),
            _ => {}
        }
        let v = csv.numbers(row, 0).unwrap_or_else(|e| corrupt(e));
        let wl = v[0];
        let vals: [f64; N] = std::array::from_fn(|c| v[c + 1]);
        if !wl.is_finite() || vals.iter().any(|v| !v.is_finite()) {
            corrupt(format!("line {n}: non-finite value"));
        }
        // Exact comparison is fine: the wavelengths are small integers written without
        // fractional digits, so they parse exactly. Demanding exactly 1 nm steps lets the
        // binning code index the table directly.
        let expected = TABLE_START_NM + rows.len() as f64;
        if wl != expected {
            corrupt(format!(
                "line {n}: wavelength {wl} nm, expected {expected} nm"
            ));
        }
        rows.push((wl, vals));
    }
    if rows.len() != TABLE_ROWS {
        corrupt(format!("{} rows, expected {TABLE_ROWS}", rows.len()));
    }
    rows
}

/// Turns a one-column table into `(nm, value)` pairs.
fn parse_spd(name: &str, text: &str) -> Vec<(f64, f64)> {
    parse_table::<1>(name, text)
        .into_iter()
        .map(|(wl, [v])| (wl, v))
        .collect()
}

/// CIE 1931 2-degree colour-matching functions at 1 nm, 360-830 nm:
/// `(wavelength_nm, [xbar, ybar, zbar])`, with ybar(555 nm) = 1.
pub fn cmf_1nm() -> &'static [(f64, [f64; 3])] {
    static CMF: OnceLock<Vec<(f64, [f64; 3])>> = OnceLock::new();
    CMF.get_or_init(|| parse_table::<3>("cie1931_2deg_xyz_1nm.csv", CMF_CSV))
}

/// CIE standard illuminant D65 at 1 nm, 360-830 nm: `(wavelength_nm, relative_power)`.
pub fn illuminant_d65() -> &'static [(f64, f64)] {
    static D65: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    D65.get_or_init(|| parse_spd("cie_d65_1nm.csv", D65_CSV))
}

/// CIE standard illuminant A at 1 nm, 360-830 nm: `(wavelength_nm, relative_power)`.
pub fn illuminant_a() -> &'static [(f64, f64)] {
    static A: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    A.get_or_init(|| parse_spd("cie_a_1nm.csv", A_CSV))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_have_expected_shape() {
        assert_eq!(cmf_1nm().len(), TABLE_ROWS);
        assert_eq!(illuminant_d65().len(), TABLE_ROWS);
        assert_eq!(illuminant_a().len(), TABLE_ROWS);
        assert_eq!(cmf_1nm()[0].0, TABLE_START_NM);
        assert_eq!(cmf_1nm()[TABLE_ROWS - 1].0, TABLE_END_NM);
    }

    #[test]
    fn ybar_peaks_at_one_at_555nm() {
        let (wl, [_, ybar, _]) = cmf_1nm()[555 - 360];
        assert_eq!(wl, 555.0);
        assert_eq!(ybar, 1.0);
        let max = cmf_1nm().iter().map(|r| r.1[1]).fold(0.0, f64::max);
        assert_eq!(max, 1.0);
    }

    #[test]
    fn illuminants_are_normalised_to_100_at_560nm() {
        // Both CIE illuminants are conventionally normalised to 100 at 560 nm.
        assert!((illuminant_d65()[200].1 - 100.0).abs() < 1e-6);
        assert!((illuminant_a()[200].1 - 100.0).abs() < 1e-6);
    }

    #[test]
    #[should_panic(expected = "expected 361 nm")]
    fn gap_in_wavelengths_is_rejected() {
        parse_table::<1>("test", "360,1.0\n362,2.0\n");
    }

    #[test]
    #[should_panic(expected = "rows, expected 471")]
    fn short_table_is_rejected() {
        parse_table::<1>("test", "360,1.0\n361,2.0\n");
    }

    #[test]
    #[should_panic(expected = "non-finite")]
    fn non_finite_value_is_rejected() {
        parse_table::<1>("test", "360,inf\n");
    }

    #[test]
    #[should_panic(expected = "fewer than 4 values")]
    fn missing_column_is_rejected() {
        parse_table::<3>("test", "360,1.0,2.0\n");
    }
}
