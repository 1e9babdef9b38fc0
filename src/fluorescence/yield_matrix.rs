//! The photon yield matrix `Y[k][j]`: photons emitted in bin j per photon absorbed in bin k
//! (docs/model.md, "The yield matrix"). Built from a CSV excitation-emission matrix or from a parametric
//! Ce:YAG-like model; checked for the Stokes rule and QY <= 1.

use crate::config::ParametricYield;
use crate::io::csv::{Csv, Row};
use crate::spectrum::{SpectralGrid, Tabulated};

#[derive(Clone, Debug)]
pub struct YieldMatrix {
    pub bins: usize,
    /// Y[k * bins + j], photons per photon.
    pub photon_yield: Vec<f64>,
    /// `Y[k][j] * lambda_k / lambda_j`: emitted power in bin j per unit power absorbed in k.
    pub energy_yield: Vec<f64>,
    /// Row sums of `energy_yield`: re-emitted power per unit absorbed power in bin k.
    pub energy_total: Vec<f64>,
    /// Row sums of `photon_yield`: quantum yield QY_k.
    pub quantum_yield: Vec<f64>,
    /// Cumulative photon-yield rows normalised to 1 (monochromatic re-emission sampling).
    pub emission_cdf: Vec<f64>,
}

impl YieldMatrix {
    /// From `Y[k][j]` on the grid; errors name the violated rule.
    pub fn new(
        grid: &SpectralGrid,
        photon_yield: Vec<f64>,
        allow_anti_stokes: bool,
    ) -> Result<Self, String> {
        let nb = grid.bins;
        let lambda = grid.centres_nm();
        let mut energy_yield = vec![0.0; nb * nb];
        let mut energy_total = vec![0.0; nb];
        let mut quantum_yield = vec![0.0; nb];
        let mut emission_cdf = vec![0.0; nb * nb];
        for k in 0..nb {
            let row = &photon_yield[k * nb..(k + 1) * nb];
            let qy: f64 = row.iter().sum();
            if !(qy.is_finite() && row.iter().all(|&y| y >= 0.0)) {
                return Err(format!(
                    "yield at excitation {:.1} nm is negative or not finite",
                    lambda[k]
                ));
            }
            if qy > 1.0 + 1e-9 {
                return Err(format!(
                    "quantum yield {qy:.6} > 1 at excitation {:.1} nm (more photons out than in)",
                    lambda[k]
                ));
            }
            if !allow_anti_stokes {
                if let Some(j) = (0..k).find(|&j| row[j] > 1e-12 * qy.max(1e-300)) {
                    return Err(format!(
                        "anti-Stokes emission: excitation {:.1} nm emits at {:.1} nm (set allow_anti_stokes = true if the material really does)",
                        lambda[k], lambda[j]
                    ));
                }
            }
            quantum_yield[k] = qy;
            let mut acc = 0.0;
            for j in 0..nb {
                let e = row[j] * lambda[k] / lambda[j];
                energy_yield[k * nb + j] = e;
                energy_total[k] += e;
                acc += row[j];
                emission_cdf[k * nb + j] = if qy > 0.0 { acc / qy } else { 0.0 };
            }
        }
        Ok(Self {
            bins: nb,
            photon_yield,
            energy_yield,
            energy_total,
            quantum_yield,
            emission_cdf,
        })
    }

    /// Ce:YAG-like: for excitation at lambda_k, a Gaussian emission band whose peak moves by
    /// `peak_shift_per_nm` per nm of excitation (the paper's Fig. 6), kept on the Stokes side
    /// (bins j >= k), normalised to QY_k = qy * max(0, 1 - drop * (lambda_k - ref)+).
    pub fn parametric(grid: &SpectralGrid, p: &ParametricYield, qy: f64) -> Result<Self, String> {
        let nb = grid.bins;
        let edges = grid.edges_nm();
        let sigma = p.emission_fwhm_nm / (8.0 * std::f64::consts::LN_2).sqrt();
        let mut y = vec![0.0; nb * nb];
        for k in 0..nb {
            let lk = grid.centre_nm(k);
            let peak = p.emission_peak_nm + p.peak_shift_per_nm * (lk - p.reference_excitation_nm);
            let band: Vec<f64> = (0..nb)
                .map(|j| {
                    if j < k {
                        return 0.0;
                    }
                    // midpoint rule on 16 sub-intervals: the band is smooth on a bin
                    let (a, b) = (edges[j], edges[j + 1]);
                    let h = (b - a) / 16.0;
                    (0..16)
                        .map(|s| {
                            let x = a + (s as f64 + 0.5) * h;
                            (-0.5 * ((x - peak) / sigma).powi(2)).exp() * h
                        })
                        .sum()
                })
                .collect();
            let total: f64 = band.iter().sum();
            let qy_k = qy
                * (1.0 - p.yield_drop_per_nm * (lk - p.reference_excitation_nm).max(0.0)).max(0.0);
            if total > 0.0 {
                for j in 0..nb {
                    y[k * nb + j] = qy_k * band[j] / total;
                }
            }
        }
        Self::new(grid, y, false)
    }

    /// Emission wavelengths of a CSV matrix's header row `label, em_nm_1, em_nm_2, ...`.
    fn csv_emission_nm(csv: &Csv, header: &Row) -> Result<Vec<f64>, String> {
        csv.numbers(header, 1)
            .map_err(|e| format!("{e}: header must be 'label, emission nm...'"))
    }

    /// The emission range (first and last header wavelength) of a CSV matrix, to size the
    /// grid before the matrix is read; `None` if the text has no such header.
    pub fn csv_emission_range(text: &str) -> Option<(f64, f64)> {
        let csv = Csv::parse(text, "").ok()?;
        let em = Self::csv_emission_nm(&csv, csv.rows.first()?).ok()?;
        Some((*em.first()?, *em.last()?))
    }

    /// The header wavelengths of a CSV matrix and its rows summed over excitation (the
    /// shape of its emission, for diagnostics); `None` if the text is not such a matrix.
    pub fn csv_summed_emission(text: &str) -> Option<(Vec<f64>, Vec<f64>)> {
        let csv = Csv::parse(text, "").ok()?;
        let (header, data) = csv.rows.split_first()?;
        let em = Self::csv_emission_nm(&csv, header).ok()?;
        let mut sum = vec![0.0; em.len()];
        for row in data {
            for (s, v) in sum.iter_mut().zip(csv.numbers(row, 1).ok()?) {
                *s += v;
            }
        }
        Some((em, sum))
    }

    /// From a CSV matrix (the formats of `crate::io::csv`): first line
    /// `label, em_nm_1, em_nm_2, ...`, then rows
    /// `ex_nm, y_1, y_2, ...` of photon yield per nm of emission. Rows are interpolated in
    /// excitation at bin centres (zero outside the table); emission densities are integrated
    /// over each bin; the result is multiplied by `qy`.
    pub fn from_csv_text(
        grid: &SpectralGrid,
        text: &str,
        origin: &str,
        qy: f64,
        allow_anti_stokes: bool,
    ) -> Result<Self, String> {
        let csv = Csv::parse(text, origin)?;
        let (header, data) = csv
            .rows
            .split_first()
            .ok_or_else(|| format!("{origin}: empty yield matrix"))?;
        let em_nm = Self::csv_emission_nm(&csv, header)?;
        let mut ex_nm = Vec::new();
        let mut rows: Vec<Tabulated> = Vec::new();
        for row in data {
            let ln = row.line;
            let v = csv.numbers(row, 0)?;
            if v.len() != em_nm.len() + 1 {
                return Err(format!(
                    "{origin}: line {ln}: {} values, header has {} emission wavelengths",
                    v.len() - 1,
                    em_nm.len()
                ));
            }
            if !allow_anti_stokes {
                if let Some((e, _)) = em_nm
                    .iter()
                    .zip(&v[1..])
                    .find(|(e, y)| **e < v[0] && **y > 0.0)
                {
                    return Err(format!(
                        "{origin}: line {ln}: anti-Stokes emission at {e} nm for excitation {} nm",
                        v[0]
                    ));
                }
            }
            if let Some(prev) = ex_nm.last() {
                if v[0] <= *prev {
                    return Err(format!(
                        "{origin}: line {ln}: excitation wavelengths must ascend"
                    ));
                }
            }
            let row = Tabulated::new(em_nm.clone(), v[1..].to_vec())
                .map_err(|e| format!("{origin}: line {ln}: {e}"))?;
            let qy_row = qy * row.integral(row.lo_nm(), row.hi_nm());
            if qy_row > 1.0 + 1e-9 {
                return Err(format!(
                    "{origin}: line {ln}: quantum yield {qy_row:.6} > 1 at excitation {} nm (more photons out than in)",
                    v[0]
                ));
            }
            ex_nm.push(v[0]);
            rows.push(row);
        }
        if rows.is_empty() {
            return Err(format!("{origin}: no excitation rows"));
        }
        let nb = grid.bins;
        let edges = grid.edges_nm();
        let mut y = vec![0.0; nb * nb];
        for k in 0..nb {
            let lk = grid.centre_nm(k);
            let last = ex_nm.len() - 1;
            if lk < ex_nm[0] || lk > ex_nm[last] {
                continue; // outside the table: no re-emission, the absorbed power is heat
            }
            let i = ex_nm.partition_point(|&x| x <= lk).clamp(1, last.max(1));
            let (w0, r0, r1) = if last == 0 {
                (1.0, 0, 0)
            } else {
                let t = (lk - ex_nm[i - 1]) / (ex_nm[i] - ex_nm[i - 1]);
                (1.0 - t, i - 1, i)
            };
            for j in 0..nb {
                let a = rows[r0].integral(edges[j], edges[j + 1]);
                let b = rows[r1].integral(edges[j], edges[j + 1]);
                // Stokes at bin level: a bin below the excitation bin gets nothing
                y[k * nb + j] = if j < k && !allow_anti_stokes {
                    0.0
                } else {
                    qy * (w0 * a + (1.0 - w0) * b)
                };
            }
        }
        Self::new(grid, y, allow_anti_stokes).map_err(|e| format!("{origin}: {e}"))
    }

    /// The emission bin for a photon absorbed in bin `k`, by inverse CDF of row k.
    pub fn sample_emission_bin(&self, k: usize, u: f64) -> usize {
        let row = &self.emission_cdf[k * self.bins..(k + 1) * self.bins];
        row.partition_point(|&c| c <= u).min(self.bins - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> SpectralGrid {
        SpectralGrid::new(400.0, 800.0, 40).unwrap()
    }

    fn ceyag() -> ParametricYield {
        ParametricYield {
            emission_peak_nm: 560.0,
            emission_fwhm_nm: 110.0,
            reference_excitation_nm: 450.0,
            peak_shift_per_nm: 0.3,
            yield_drop_per_nm: 0.0,
        }
    }

    #[test]
    fn parametric_obeys_stokes_and_qy() {
        let m = YieldMatrix::parametric(&grid(), &ceyag(), 0.9).unwrap();
        for k in 0..40 {
            assert!((m.quantum_yield[k] - 0.9).abs() < 1e-12 || m.quantum_yield[k] == 0.0);
            assert!(
                m.energy_total[k] <= m.quantum_yield[k] + 1e-12,
                "Stokes loss is a loss"
            );
            for j in 0..k {
                assert_eq!(m.photon_yield[k * 40 + j], 0.0);
            }
        }
    }

    #[test]
    fn peak_moves_red_with_excitation() {
        let m = YieldMatrix::parametric(&grid(), &ceyag(), 1.0).unwrap();
        let mean = |k: usize| -> f64 {
            (0..40)
                .map(|j| m.photon_yield[k * 40 + j] * grid().centre_nm(j))
                .sum::<f64>()
                / m.quantum_yield[k]
        };
        assert!(mean(10) > mean(2));
    }

    #[test]
    fn rejects_anti_stokes_and_qy_above_one() {
        let g = SpectralGrid::new(400.0, 600.0, 2).unwrap();
        assert!(YieldMatrix::new(&g, vec![0.0, 0.5, 0.5, 0.0], false)
            .unwrap_err()
            .contains("anti-Stokes"));
        assert!(YieldMatrix::new(&g, vec![0.6, 0.6, 0.0, 1.0], false)
            .unwrap_err()
            .contains("> 1"));
        let csv = "ex\\em,400,500,600\n450,0.01,0.01,0.0\n";
        assert!(YieldMatrix::from_csv_text(&g, csv, "e.csv", 1.0, false)
            .unwrap_err()
            .contains("anti-Stokes"));
    }

    #[test]
    fn csv_matrix_resamples() {
        let g = SpectralGrid::new(400.0, 600.0, 2).unwrap();
        // excitation 450 nm: flat emission 500-600 nm, 0.008 photons per nm = QY 0.8
        let csv = "# test\nex\\em,500,600\n400,0.008,0.008\n500,0.008,0.008\n";
        let m = YieldMatrix::from_csv_text(&g, csv, "e.csv", 1.0, false).unwrap();
        assert!((m.quantum_yield[0] - 0.8).abs() < 1e-12);
        assert!((m.photon_yield[1] - 0.8).abs() < 1e-12);
        assert_eq!(m.sample_emission_bin(0, 0.3), 1);
    }

    #[test]
    fn csv_matrix_in_other_dialects_reads_alike() {
        let g = SpectralGrid::new(400.0, 600.0, 2).unwrap();
        let plain = "ex\\em,500,600\n400,0.008,0.008\n500,0.008,0.008\n";
        let m = YieldMatrix::from_csv_text(&g, plain, "e.csv", 1.0, false).unwrap();
        for text in [
            "\u{feff}\"ex, em\";500;600\r\n400;0.008;0.008\r\n500;0.008;0.008\r\n",
            "ex\t500\t600\n# a comment\n\n400\t0.008\t0.008\n500\t0.008\t0.008\n",
        ] {
            let o = YieldMatrix::from_csv_text(&g, text, "e.csv", 1.0, false).unwrap();
            assert_eq!(o.photon_yield, m.photon_yield, "{text:?}");
            assert_eq!(YieldMatrix::csv_emission_range(text), Some((500.0, 600.0)));
        }
    }

    #[test]
    fn csv_matrix_errors_name_file_line_and_column() {
        let g = SpectralGrid::new(400.0, 600.0, 2).unwrap();
        let e = YieldMatrix::from_csv_text(&g, "ex,500,x\n", "e.csv", 1.0, false).unwrap_err();
        assert!(
            e.starts_with("e.csv: line 1, column 3:") && e.contains("header"),
            "{e}"
        );
        let bad = "ex,500,600\n# c\n400,0.008,?\n";
        let e = YieldMatrix::from_csv_text(&g, bad, "e.csv", 1.0, false).unwrap_err();
        assert!(
            e.starts_with("e.csv: line 3, column 3: expected a number, got '?'"),
            "{e}"
        );
        let short = "ex,500,600\n400,0.008\n";
        let e = YieldMatrix::from_csv_text(&g, short, "e.csv", 1.0, false).unwrap_err();
        assert!(e.contains("line 2: 1 values, header has 2"), "{e}");
        assert_eq!(YieldMatrix::csv_emission_range("ex\n"), None);
        let (em, sum) = YieldMatrix::csv_summed_emission("ex;500;600\n400;1;2\n500;3;4\n").unwrap();
        assert_eq!((em, sum), (vec![500.0, 600.0], vec![4.0, 6.0]));
    }
}
