//! The embedded CIE tables given at 5 nm: the 14 test-colour samples of CIE 13.3, the
//! daylight basis S0, S1, S2 of CIE 15, and (for tests) the fluorescent illuminants F1-F12.
//! Each is parsed once, checked for 5 nm spacing and finite values, and interpolated linearly
//! to the 1 nm grid (360-830 nm) on which the colour rendering index is computed.

use super::spd::{interpolate, lambda_nm};
use super::tables::TABLE_ROWS;
use crate::io::csv::Csv;
use std::sync::OnceLock;

// Source: CIE 13.3-1995, Table 2 (spectral radiance factors of TCS01-TCS14, 360-830 nm), as
// shipped in the PyPI package luxpy 1.12.5 (luxpy/data/rfls/CIE_13_3_1995_R14.dat).
const TCS_CSV: &str = include_str!("data/cie_13_3_tcs_5nm.csv");
// Source: CIE 15:2004 Table T.2 (S0, S1, S2 of the daylight basis, 300-830 nm), as shipped in
// luxpy 1.12.5 (luxpy/data/spds/S0123_daylight_phase_5nm.csv).
const DAYLIGHT_CSV: &str = include_str!("data/cie_daylight_s012_5nm.csv");
// Source: CIE 15:2004 Table T.6 (relative SPD of F1-F12, 380-780 nm), as shipped in
// luxpy 1.12.5 (luxpy/data/spds/CIE_F_1to12.csv). Used by the tests.
// Source: CIE 224:2017 (and IES TM-30-18) colour evaluation samples CES01-CES99, spectral
// reflectance 380-780 nm at 5 nm, as shipped in the PyPI package colour-science 0.4.7
// (colour/quality/datasets/tcs_cfi2017_5_nm.csv.gz, decompressed, unchanged).
const CES_CSV: &str = include_str!("data/cie224_ces99_5nm.csv");
// Source: CIE 15:2004 Table T.1, CIE 1964 10-degree colour-matching functions, 380-780 nm
// at 5 nm, from colour-science 0.4.7 (MSDS_CMFS["CIE 1964 10 Degree Standard Observer"]).
const CMF10_CSV: &str = include_str!("data/cie1964_10deg_xyz_5nm.csv");
#[cfg(test)]
const F_SERIES_CSV: &str = include_str!("data/cie_f1_f12_5nm.csv");

/// Number of CIE 224:2017 colour evaluation samples.
pub const CES_COUNT: usize = 99;
/// Samples of the 5 nm grid of CIE 224:2017: 380, 385, ..., 780 nm.
pub const CES_ROWS: usize = 81;
/// First wavelength of that grid, nm.
pub const CES_START_NM: f64 = 380.0;

/// Number of CIE 13.3 test-colour samples (TCS01-TCS14; Ra uses the first 8).
pub const TCS_COUNT: usize = 14;

/// Parses `wavelength,v1..vN` rows at exactly 5 nm steps and returns one `(nm, value)`
/// column per value.
///
/// # Panics
/// With the table's name and the line if the embedded data are corrupt.
fn parse_5nm(name: &str, text: &str, columns: usize) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new(); columns];
    let csv = Csv::parse(text, "")
        .unwrap_or_else(|e| panic!("embedded CIE table {name} is corrupt: {e}"));
    for row in &csv.rows {
        let i = row.line as usize - 1;
        let vals = csv
            .numbers(row, 0)
            .unwrap_or_else(|e| panic!("embedded CIE table {name} is corrupt: {e}"));
        assert!(
            vals.len() == columns + 1 && vals.iter().all(|v| v.is_finite()),
            "embedded CIE table {name} is corrupt: line {}: expected {} finite values",
            i + 1,
            columns + 1
        );
        if let Some(&(prev, _)) = out[0].last() {
            assert!(
                vals[0] == prev + 5.0,
                "embedded CIE table {name} is corrupt: line {}: {} nm after {prev} nm",
                i + 1,
                vals[0]
            );
        }
        for (c, col) in out.iter_mut().enumerate() {
            col.push((vals[0], vals[c + 1]));
        }
    }
    out
}

fn to_1nm(col: &[(f64, f64)]) -> Vec<f64> {
    (0..TABLE_ROWS)
        .map(|i| interpolate(col, lambda_nm(i)))
        .collect()
}

/// Spectral radiance factors of TCS01-TCS14 at 1 nm, 360-830 nm.
pub fn tcs_1nm() -> &'static [Vec<f64>] {
    static T: OnceLock<Vec<Vec<f64>>> = OnceLock::new();
    T.get_or_init(|| {
        let cols = parse_5nm("cie_13_3_tcs_5nm.csv", TCS_CSV, TCS_COUNT);
        assert_eq!(cols[0].first().map(|r| r.0), Some(360.0), "TCS from 360 nm");
        assert_eq!(cols[0].last().map(|r| r.0), Some(830.0), "TCS to 830 nm");
        cols.iter().map(|c| to_1nm(c)).collect()
    })
}

/// Daylight basis functions S0, S1, S2 at 1 nm, 360-830 nm.
pub fn daylight_basis_1nm() -> &'static [Vec<f64>] {
    static T: OnceLock<Vec<Vec<f64>>> = OnceLock::new();
    T.get_or_init(|| {
        let cols = parse_5nm("cie_daylight_s012_5nm.csv", DAYLIGHT_CSV, 3);
        assert_eq!(cols[0].last().map(|r| r.0), Some(830.0), "S0-S2 to 830 nm");
        cols.iter().map(|c| to_1nm(c)).collect()
    })
}

/// Parses a 5 nm table that must span exactly 380-780 nm (the CIE 224:2017 grid).
fn cie224_grid(name: &str, text: &str, columns: usize) -> Vec<Vec<f64>> {
    let cols = parse_5nm(name, text, columns);
    assert!(
        cols[0].len() == CES_ROWS && cols[0][0].0 == CES_START_NM,
        "embedded CIE table {name} is corrupt: must span 380-780 nm at 5 nm"
    );
    cols.iter()
        .map(|c| c.iter().map(|r| r.1).collect())
        .collect()
}

/// Spectral reflectance of CES01-CES99 at 380, 385, ..., 780 nm.
pub fn ces_5nm() -> &'static [Vec<f64>] {
    static T: OnceLock<Vec<Vec<f64>>> = OnceLock::new();
    T.get_or_init(|| cie224_grid("cie224_ces99_5nm.csv", CES_CSV, CES_COUNT))
}

/// CIE 1964 10-degree x-bar, y-bar, z-bar at 380, 385, ..., 780 nm.
pub fn cmf10_5nm() -> &'static [[f64; 3]] {
    static T: OnceLock<Vec<[f64; 3]>> = OnceLock::new();
    T.get_or_init(|| {
        let c = cie224_grid("cie1964_10deg_xyz_5nm.csv", CMF10_CSV, 3);
        (0..CES_ROWS).map(|i| [c[0][i], c[1][i], c[2][i]]).collect()
    })
}

/// CIE fluorescent illuminant F`n` (1-12) at 1 nm (zero outside 380-780 nm).
#[cfg(test)]
pub fn f_series_1nm(n: usize) -> Vec<f64> {
    let cols = parse_5nm("cie_f1_f12_5nm.csv", F_SERIES_CSV, 12);
    to_1nm(&cols[n - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_load() {
        assert_eq!(tcs_1nm().len(), 14);
        assert_eq!(tcs_1nm()[0].len(), TABLE_ROWS);
        // TCS01 at 360 nm is 0.116 (CIE 13.3 Table 2).
        assert_eq!(tcs_1nm()[0][0], 0.116);
        // S0 is 100 at 560 nm, S1 and S2 are 0 there (normalisation of the basis).
        let b = daylight_basis_1nm();
        assert_eq!((b[0][200], b[1][200], b[2][200]), (100.0, 0.0, 0.0));
        assert_eq!(f_series_1nm(2)[0], 0.0);
        assert_eq!(ces_5nm().len(), CES_COUNT);
        // CES01 at 380 nm is 0.6359; y-bar_10(555 nm) = 0.99911 (CIE 15 Table T.1).
        assert_eq!(ces_5nm()[0][0], 0.6359);
        assert_eq!(cmf10_5nm()[35][1], 0.99911);
    }

    #[test]
    #[should_panic(expected = "corrupt")]
    fn gap_is_rejected() {
        parse_5nm("t", "360,1\n370,2\n", 1);
    }
}
