//! A refractive index as written -> n per bin of the grid, checked: finite and at least 1 in
//! every bin, a table covering the grid, no Sellmeier pole inside it. Analytic formulas are
//! taken at each bin's centre, a table is averaged over each bin.

use super::field::{fail, refractive_index, FieldError};
use crate::config::{CauchyIndex, RefractiveIndexConfig, SellmeierIndex};
use crate::optics::dispersion::{cauchy_index, sellmeier_index};
use crate::spectrum::{bin_averages, SpectralGrid, Tabulated};
use std::path::Path;

/// The index per bin of the config field `field` (`dir`: the config's directory).
pub fn index_per_bin(
    field: &str,
    cfg: &RefractiveIndexConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Vec<f64>, FieldError> {
    let centres = grid.centres_nm();
    let (n, what) = match cfg {
        RefractiveIndexConfig::Constant(n) => {
            return Ok(vec![refractive_index(field, *n)?; grid.bins]);
        }
        RefractiveIndexConfig::Cauchy { cauchy } => {
            (cauchy_bins(field, cauchy, &centres)?, "cauchy")
        }
        RefractiveIndexConfig::Sellmeier { sellmeier } => {
            (sellmeier_bins(field, sellmeier, grid)?, "sellmeier")
        }
        RefractiveIndexConfig::Csv(file) => {
            let path = dir.join(file);
            let table = Tabulated::load_csv(&path).map_err(FieldError::at(field))?;
            let n = bin_averages(&table, grid)
                .map_err(|e| FieldError::new(field, format!("{}: {e}", path.display())))?;
            let n = every_bin_at_least_one(field, &path.display().to_string(), n, &centres)?;
            return Ok(n);
        }
    };
    every_bin_at_least_one(field, what, n, &centres)
}

fn cauchy_bins(field: &str, c: &CauchyIndex, centres: &[f64]) -> Result<Vec<f64>, FieldError> {
    if ![c.a, c.b_nm2, c.c_nm4].iter().all(|v| v.is_finite()) {
        return fail(
            format!("{field}.cauchy"),
            format!(
                "a = {}, b_nm2 = {}, c_nm4 = {}: must be finite",
                c.a, c.b_nm2, c.c_nm4
            ),
        );
    }
    Ok(centres
        .iter()
        .map(|&l| cauchy_index(c.a, c.b_nm2, c.c_nm4, l))
        .collect())
}

fn sellmeier_bins(
    field: &str,
    s: &SellmeierIndex,
    grid: &SpectralGrid,
) -> Result<Vec<f64>, FieldError> {
    let f = format!("{field}.sellmeier");
    if s.b.is_empty() || s.b.len() > 3 || s.b.len() != s.c_um2.len() {
        return fail(
            f,
            format!(
                "b has {} terms and c_um2 {}: give 1 to 3 terms, as many of each",
                s.b.len(),
                s.c_um2.len()
            ),
        );
    }
    if !s.b.iter().all(|v| v.is_finite()) || !s.c_um2.iter().all(|c| c.is_finite() && *c >= 0.0) {
        return fail(
            f,
            format!(
                "b = {:?}, c_um2 = {:?}: b must be finite, c_um2 finite and >= 0",
                s.b, s.c_um2
            ),
        );
    }
    for (i, c) in s.c_um2.iter().enumerate() {
        // the term's resonance: n is unbounded at lambda^2 = c and undefined beside it
        let pole_nm = c.sqrt() * 1e3;
        if pole_nm >= grid.lo_nm && pole_nm <= grid.hi_nm {
            return fail(
                format!("{f}.c_um2"),
                format!(
                    "term {} has its pole at {pole_nm:.1} nm (c = {c} um^2), inside the \
                     spectral grid {}-{} nm: the formula does not hold across a resonance",
                    i + 1,
                    grid.lo_nm,
                    grid.hi_nm
                ),
            );
        }
    }
    Ok(grid
        .centres_nm()
        .iter()
        .map(|&l| sellmeier_index(&s.b, &s.c_um2, l))
        .collect())
}

/// `n` if every bin's index is finite and at least 1; else a refusal naming the bin.
fn every_bin_at_least_one(
    field: &str,
    what: &str,
    n: Vec<f64>,
    centres: &[f64],
) -> Result<Vec<f64>, FieldError> {
    match n.iter().position(|v| !(v.is_finite() && *v >= 1.0)) {
        None => Ok(n),
        Some(k) => fail(
            field,
            format!(
                "{what} gives n = {} at {:.1} nm (bin {k}): a refractive index must be finite \
                 and >= 1 in every bin",
                n[k], centres[k]
            ),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> SpectralGrid {
        SpectralGrid::new(400.0, 700.0, 6).unwrap()
    }

    fn at(cfg: RefractiveIndexConfig) -> Result<Vec<f64>, FieldError> {
        index_per_bin("body.p.refractive_index", &cfg, &grid(), Path::new("."))
    }

    #[test]
    fn formulas_are_taken_at_the_bin_centres() {
        let n = at(RefractiveIndexConfig::Cauchy {
            cauchy: CauchyIndex {
                a: 1.5,
                b_nm2: 4200.0,
                c_nm4: 0.0,
            },
        })
        .unwrap();
        assert_eq!(n[0], 1.5 + 4200.0 / (425.0 * 425.0));
        assert!(
            n.windows(2).all(|w| w[1] < w[0]),
            "normal dispersion: {n:?}"
        );
        assert_eq!(at(1.4.into()).unwrap(), vec![1.4; 6]);
    }

    #[test]
    fn refusals_name_the_field_and_the_reason() {
        let e = at(RefractiveIndexConfig::Cauchy {
            cauchy: CauchyIndex {
                a: 0.9,
                b_nm2: 1.0e4,
                c_nm4: 0.0,
            },
        })
        .unwrap_err();
        assert_eq!(e.field, "body.p.refractive_index");
        assert!(
            e.message.contains("cauchy gives n = 0.955"),
            "{}",
            e.message
        );
        assert!(e.message.contains("at 425.0 nm (bin 0)"), "{}", e.message);
        // a pole at 500 nm (c = 0.25 um^2) inside 400-700 nm
        let pole = SellmeierIndex {
            b: vec![1.0],
            c_um2: vec![0.25],
        };
        let e = at(RefractiveIndexConfig::Sellmeier { sellmeier: pole }).unwrap_err();
        assert_eq!(e.field, "body.p.refractive_index.sellmeier.c_um2");
        assert!(e.message.contains("pole at 500.0 nm"), "{}", e.message);
        let short = SellmeierIndex {
            b: vec![1.0, 0.2],
            c_um2: vec![0.01],
        };
        let e = at(RefractiveIndexConfig::Sellmeier { sellmeier: short }).unwrap_err();
        assert!(
            e.message.contains("b has 2 terms and c_um2 1"),
            "{}",
            e.message
        );
        assert!(at(0.5.into()).unwrap_err().message.contains("must be >= 1"));
    }

    #[test]
    fn a_table_must_cover_the_grid_and_stay_at_least_one() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("short.csv"), "nm,n\n450,1.5\n700,1.49\n").unwrap();
        std::fs::write(dir.path().join("low.csv"), "nm,n\n400,1.2\n700,0.8\n").unwrap();
        std::fs::write(dir.path().join("ok.csv"), "nm,n\n400,1.6\n700,1.3\n").unwrap();
        let read = |f: &str| {
            index_per_bin(
                "world.refractive_index",
                &RefractiveIndexConfig::Csv(f.into()),
                &grid(),
                dir.path(),
            )
        };
        let e = read("short.csv").unwrap_err();
        assert!(
            e.message.contains("short.csv: covers 450-700 nm"),
            "{}",
            e.message
        );
        let e = read("low.csv").unwrap_err();
        assert!(
            e.message.contains("low.csv gives n = 0.966"),
            "{}",
            e.message
        );
        // the bin average of a straight line is its value at the centre
        let n = read("ok.csv").unwrap();
        assert!(
            (n[0] - 1.575).abs() < 1e-12 && (n[5] - 1.325).abs() < 1e-12,
            "{n:?}"
        );
    }
}
