//! The colour quality of a spectrum given as a table (`fluoray colour`): the same figures
//! summary.json gives for a run's light, from a two-column CSV of spectral power density
//! (nm, W/nm or any unit per nm).
//!
//! The table's piecewise-linear interpolant is integrated exactly over 1 nm bins centred on
//! the CIE wavelengths 360, 361, ..., 830 nm, so the colour is that of CIE 15's 1 nm sums;
//! power outside 360-830 nm goes into one bin on each side, which counts for the radiant
//! power (and so the lm/W) but carries no colour.

use super::cmf::BinnedCmf;
use super::metrics::{light_metrics, LightMetrics};
use super::tables::{TABLE_END_NM, TABLE_START_NM};
use crate::error::Error;
use crate::spectrum::Tabulated;
use std::path::Path;

/// Bin edges (nm) for a table spanning `lo_nm`-`hi_nm`: 1 nm bins on the CIE grid, and a
/// bin for whatever lies below 359.5 nm and above 830.5 nm.
fn edges_for(lo_nm: f64, hi_nm: f64) -> Vec<f64> {
    let (first, last) = (TABLE_START_NM - 0.5, TABLE_END_NM + 0.5);
    let mut e = Vec::new();
    if lo_nm < first {
        e.push(lo_nm);
    }
    let n = (last - first) as usize;
    e.extend((0..=n).map(|i| first + i as f64));
    if hi_nm > last {
        e.push(hi_nm);
    }
    e
}

/// Every figure of the spectral power density `table`.
pub fn table_colour(table: &Tabulated) -> LightMetrics {
    let edges = edges_for(table.lo_nm(), table.hi_nm());
    let power: Vec<f64> = edges
        .windows(2)
        .map(|w| table.integral(w[0], w[1]))
        .collect();
    light_metrics(&BinnedCmf::new(&edges), &edges, &power)
}

/// The colour quality of the spectrum in the CSV file at `path` (rows `nm,value`, one
/// header line allowed). A file that cannot be read or parsed, or holds no visible light,
/// is an input error naming the file.
pub fn spectrum_colour(path: &Path) -> Result<LightMetrics, Error> {
    let table = Tabulated::load_csv(path).map_err(Error::input)?;
    let m = table_colour(&table);
    if m.xy.is_none() {
        return Err(Error::input(format!(
            "{}: no power between {TABLE_START_NM} and {TABLE_END_NM} nm: no colour",
            path.display()
        )));
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::tables::illuminant_d65;

    #[test]
    fn d65_as_a_table() {
        let rows = illuminant_d65();
        let t = Tabulated::new(
            rows.iter().map(|r| r.0).collect(),
            rows.iter().map(|r| r.1).collect(),
        )
        .unwrap();
        let m = table_colour(&t);
        let [x, y] = m.xy.unwrap();
        // the 1 nm sums of src/colour/data/README.md, to the difference between the CMFs'
        // means over 1 nm cells and their values at the cells' centres (2e-6)
        assert!(
            (x - 0.312727).abs() < 5e-6 && (y - 0.329023).abs() < 5e-6,
            "{m:?}"
        );
        assert_eq!(m.ansi_bin_k, Some(6500));
        assert!(m.rf.unwrap() > 99.9 && m.ra.unwrap() > 99.5, "{m:?}");
    }

    #[test]
    fn power_outside_the_cie_range_counts_for_lm_per_w_only() {
        // the same visible band, once alone and once with as much power again at 200-301 nm
        let vis = Tabulated::new(vec![499.0, 500.0, 600.0], vec![0.0, 1.0, 1.0]).unwrap();
        let wide = Tabulated::new(
            vec![200.0, 300.0, 301.0, 499.0, 500.0, 600.0],
            vec![1.0, 1.0, 0.0, 0.0, 1.0, 1.0],
        )
        .unwrap();
        let (a, b) = (table_colour(&vis), table_colour(&wide));
        assert!((a.power_w - 100.5).abs() < 1e-9 && (b.power_w - 201.0).abs() < 1e-9);
        assert!((a.flux_lm / b.flux_lm - 1.0).abs() < 1e-12, "{a:?} {b:?}");
        let ratio = b.ler_lm_per_w.unwrap() / a.ler_lm_per_w.unwrap();
        assert!((ratio - 0.5).abs() < 1e-12, "{ratio}");
        assert_eq!(a.xy, b.xy);
    }
}
