//! The CSV form of a bispectral matrix, read and written (docs/model.md, "Fluorescent
//! surfaces"): a header `way, in_nm, out_nm_1, out_nm_2, ...` giving the centres of uniform
//! bins, then rows `R, in_nm, m_1, m_2, ...` (reflected) and, for a film, `T, ...`
//! (transmitted), one per incident bin centre, each entry the power fraction of the incident
//! bin sent into that outgoing bin. Onto another grid it is resampled by bin overlap: an
//! incident scene bin takes the overlap-weighted mean of the file's rows (a fraction per
//! unit incident power), an outgoing file bin spreads its power uniformly over its width.

use super::bispectral::Bispectral;
use crate::io::csv::Csv;
use crate::spectrum::SpectralGrid;

/// Overlaps below this (nm) are rounding between edges that coincide.
const EDGE_EPS_NM: f64 = 1e-9;

/// Largest part of an incident bin's power a matrix may send outside the grid.
const OUTSIDE_TOLERANCE: f64 = 1e-9;

/// A matrix on its own bins: centres and `[k * n + j]` arrays.
#[derive(Clone, Debug, PartialEq)]
pub struct BinnedMatrix {
    pub centres_nm: Vec<f64>,
    pub reflected: Vec<f64>,
    pub transmitted: Option<Vec<f64>>,
}

impl BinnedMatrix {
    /// Parse the CSV text; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, String> {
        let csv = Csv::parse(text, origin)?;
        let (header, rows) = csv
            .rows
            .split_first()
            .ok_or_else(|| format!("{origin}: empty; expected a header 'way, in_nm, out nm...'"))?;
        let centres_nm = csv
            .numbers(header, 2)
            .map_err(|e| format!("{e}: the header must be 'way, in_nm, out nm...'"))?;
        let n = centres_nm.len();
        uniform_spacing(&centres_nm).map_err(|e| format!("{}: {e}", csv.at(header)))?;
        let mut reflected = vec![f64::NAN; n * n];
        let mut transmitted = vec![f64::NAN; n * n];
        let mut any_t = false;
        for row in rows {
            let way = row.fields.first().map(String::as_str).unwrap_or("");
            let m = match way {
                "R" => &mut reflected,
                "T" => {
                    any_t = true;
                    &mut transmitted
                }
                _ => {
                    return Err(format!(
                    "{}: the first column must be R (reflected) or T (transmitted), got '{way}'",
                    csv.at(row)
                ))
                }
            };
            let in_nm = csv.number(row, 1)?;
            let k = centres_nm
                .iter()
                .position(|c| (c - in_nm).abs() < 1e-6)
                .ok_or_else(|| {
                    format!(
                        "{}: incident {in_nm} nm is not one of the header's bin centres",
                        csv.at(row)
                    )
                })?;
            let v = csv.numbers(row, 2)?;
            if v.len() != n {
                return Err(format!(
                    "{}: {} values, the header has {n} bins",
                    csv.at(row),
                    v.len()
                ));
            }
            if !m[k * n].is_nan() {
                return Err(format!("{}: incident {in_nm} nm given twice", csv.at(row)));
            }
            m[k * n..(k + 1) * n].copy_from_slice(&v);
        }
        let missing = |m: &[f64], way: &str| -> Result<(), String> {
            match (0..n).find(|&k| m[k * n].is_nan()) {
                Some(k) => Err(format!(
                    "{origin}: no {way} row for incident {} nm (every bin needs one)",
                    centres_nm[k]
                )),
                None => Ok(()),
            }
        };
        missing(&reflected, "R")?;
        if any_t {
            missing(&transmitted, "T")?;
        }
        Ok(Self {
            centres_nm,
            reflected,
            transmitted: any_t.then_some(transmitted),
        })
    }

    /// The CSV text, with `comment` lines (each prefixed `# `) first.
    pub fn to_csv(&self, comment: &[String]) -> String {
        let mut s = String::new();
        for c in comment {
            s.push_str(&format!("# {c}\n"));
        }
        s.push_str("way,in_nm");
        for c in &self.centres_nm {
            s.push_str(&format!(",{c}"));
        }
        s.push('\n');
        let n = self.centres_nm.len();
        let mut rows = |way: &str, m: &[f64]| {
            for k in 0..n {
                s.push_str(&format!("{way},{}", self.centres_nm[k]));
                for x in &m[k * n..(k + 1) * n] {
                    // shortest round-trip form: the file reads back bit for bit
                    s.push_str(&format!(",{x:?}"));
                }
                s.push('\n');
            }
        };
        rows("R", &self.reflected);
        if let Some(t) = &self.transmitted {
            rows("T", t);
        }
        s
    }

    /// Bin edges: midway between centres, the ends half a spacing out.
    fn edges_nm(&self) -> Vec<f64> {
        let c = &self.centres_nm;
        let h = if c.len() > 1 {
            (c[1] - c[0]) / 2.0
        } else {
            0.5
        };
        let mut e: Vec<f64> = c.iter().map(|x| x - h).collect();
        e.push(c[c.len() - 1] + h);
        e
    }

    /// Checked on its own bins (Stokes, totals), then resampled onto `grid`.
    pub fn on_grid(
        &self,
        grid: &SpectralGrid,
        allow_anti_stokes: bool,
    ) -> Result<Bispectral, String> {
        Bispectral::new(
            &self.centres_nm,
            self.reflected.clone(),
            self.transmitted.clone(),
            allow_anti_stokes,
        )?;
        let same_bins = self.centres_nm.len() == grid.bins
            && (0..grid.bins).all(|k| (self.centres_nm[k] - grid.centre_nm(k)).abs() < EDGE_EPS_NM);
        if same_bins {
            return Bispectral::new(
                &grid.centres_nm(),
                self.reflected.clone(),
                self.transmitted.clone(),
                allow_anti_stokes,
            );
        }
        let fe = self.edges_nm();
        let ge = grid.edges_nm();
        let (flo, fhi) = (fe[0], fe[fe.len() - 1]);
        if flo > grid.lo_nm + EDGE_EPS_NM || fhi < grid.hi_nm - EDGE_EPS_NM {
            return Err(format!(
                "its incident bins cover {flo}-{fhi} nm, the grid is {}-{} nm (set grid.lo_nm and grid.hi_nm inside it)",
                grid.lo_nm, grid.hi_nm
            ));
        }
        let n = self.centres_nm.len();
        let nb = grid.bins;
        // share[a][k]: the overlap of file bin a and grid bin k, nm
        let mut share = vec![0.0; n * nb];
        for a in 0..n {
            for k in 0..nb {
                let o = fe[a + 1].min(ge[k + 1]) - fe[a].max(ge[k]);
                if o > EDGE_EPS_NM {
                    share[a * nb + k] = o;
                }
            }
        }
        let resample = |m: &[f64]| -> Result<Vec<f64>, String> {
            let mut out = vec![0.0; nb * nb];
            for k in 0..nb {
                let width = grid.width_nm();
                let mut outside = 0.0;
                for a in (0..n).filter(|&a| share[a * nb + k] > 0.0) {
                    let w_in = share[a * nb + k] / width;
                    for b in 0..n {
                        let p = w_in * m[a * n + b];
                        if p == 0.0 {
                            continue;
                        }
                        let fw = fe[b + 1] - fe[b];
                        let mut placed = 0.0;
                        for j in 0..nb {
                            let f = share[b * nb + j] / fw;
                            out[k * nb + j] += p * f;
                            placed += f;
                        }
                        outside += p * (1.0 - placed);
                    }
                }
                if outside > OUTSIDE_TOLERANCE {
                    return Err(format!(
                        "incident {:.2} nm sends {outside:.3e} of its power outside the grid {}-{} nm (widen grid.lo_nm and grid.hi_nm)",
                        grid.centre_nm(k),
                        grid.lo_nm,
                        grid.hi_nm
                    ));
                }
            }
            Ok(out)
        };
        let r = resample(&self.reflected)?;
        let t = self.transmitted.as_deref().map(resample).transpose()?;
        // resampling moves power by at most half a bin: the Stokes rule was checked above
        Bispectral::new(&grid.centres_nm(), r, t, true)
    }
}

fn uniform_spacing(c: &[f64]) -> Result<(), String> {
    if c.is_empty() {
        return Err("no outgoing wavelengths in the header".into());
    }
    if c.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err("header wavelengths must be positive and finite".into());
    }
    if c.len() > 1 {
        let d = c[1] - c[0];
        if !(d > 0.0) || c.windows(2).any(|w| ((w[1] - w[0]) - d).abs() > 1e-6 * d) {
            return Err("header wavelengths must be the centres of uniform bins, ascending".into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> BinnedMatrix {
        // 4 bins of 10 nm over 400-440 nm: reflect 0.5 in place, transmit 0.25 one bin up
        let c = vec![405.0, 415.0, 425.0, 435.0];
        let mut r = vec![0.0; 16];
        let mut t = vec![0.0; 16];
        for k in 0..4 {
            r[k * 4 + k] = 0.5;
            if k < 3 {
                t[k * 4 + k + 1] = 0.25;
            }
        }
        BinnedMatrix {
            centres_nm: c,
            reflected: r,
            transmitted: Some(t),
        }
    }

    #[test]
    fn round_trips_and_is_exact_on_its_own_grid() {
        let m = sample();
        let text = m.to_csv(&["made by a test".into()]);
        let back = BinnedMatrix::parse(&text, "m.csv").unwrap();
        assert_eq!(back, m);
        let grid = SpectralGrid::new(400.0, 440.0, 4).unwrap();
        let b = back.on_grid(&grid, false).unwrap();
        assert_eq!(b.reflected, m.reflected);
        assert_eq!(b.transmitted, m.transmitted.unwrap());
    }

    #[test]
    fn resampling_conserves_power_and_refuses_what_it_cannot_place() {
        let m = sample();
        // two grid bins per file bin: each half of an incident file bin sees the file's row
        let fine = SpectralGrid::new(400.0, 440.0, 8).unwrap();
        let b = m.on_grid(&fine, false).unwrap();
        for k in 0..8 {
            let r: f64 = b.reflected[k * 8..(k + 1) * 8].iter().sum();
            assert!((r - 0.5).abs() < 1e-12, "bin {k}: {r}");
        }
        // the top file bin transmits nothing; the others 0.25, all inside the grid
        let t_top: f64 = b.transmitted[7 * 8..].iter().sum();
        assert!(t_top.abs() < 1e-15);
        // a grid reaching past the file is refused; so is power sent past the grid's top
        let wide = SpectralGrid::new(390.0, 440.0, 5).unwrap();
        assert!(m.on_grid(&wide, false).unwrap_err().contains("cover"));
        let narrow = SpectralGrid::new(400.0, 420.0, 2).unwrap();
        let e = m.on_grid(&narrow, false).unwrap_err();
        assert!(e.contains("outside the grid"), "{e}");
    }

    #[test]
    fn parse_errors_name_line_and_reason() {
        let bad = "way,in_nm,405,415\nR,405,0.5,0\nX,415,0,0.5\n";
        let e = BinnedMatrix::parse(bad, "f.csv").unwrap_err();
        assert!(
            e.contains("f.csv: line 3") && e.contains("R (reflected)"),
            "{e}"
        );
        let short = "way,in_nm,405,415\nR,405,0.5\nR,415,0,0.5\n";
        assert!(BinnedMatrix::parse(short, "f.csv")
            .unwrap_err()
            .contains("1 values"));
        let missing = "way,in_nm,405,415\nR,405,0.5,0\n";
        assert!(BinnedMatrix::parse(missing, "f.csv")
            .unwrap_err()
            .contains("415"));
        let uneven = "way,in_nm,405,415,430\nR,405,0.5,0,0\n";
        assert!(BinnedMatrix::parse(uneven, "f.csv")
            .unwrap_err()
            .contains("uniform"));
    }
}
