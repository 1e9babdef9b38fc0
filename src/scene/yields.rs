//! Fluorescence tables: each yield matrix's file is read once, before the grid exists (its
//! emission range widens the grid), and that text then builds the matrix on the grid.

use super::facts::{ExcitationCoverage, FluorescenceFacts};
use super::field::{fail, positive, FieldError};
use super::spectra::{resolve, SpectralFn};
use crate::config::{DyeConfig, FluorescenceConfig, YieldConfig};
use crate::fluorescence::YieldMatrix;
use crate::spectrum::{SpectralGrid, Tabulated};
use std::path::{Path, PathBuf};

/// A fluorescence table at its dotted path, with its matrix file's text if it has one.
pub struct YieldInput {
    /// Dotted path of the fluorescence table, e.g. `body.cap.phosphor.fluorescence`.
    pub field: String,
    pub config: FluorescenceConfig,
    csv: Option<(PathBuf, String)>,
    /// An emission spectrum (`YieldConfig::Emission`), resolved, with its dotted path.
    emission: Option<(String, SpectralFn)>,
}

impl YieldInput {
    /// Read the table's matrix file (if any) once.
    pub fn read(field: &str, fl: &FluorescenceConfig, dir: &Path) -> Result<Self, FieldError> {
        Self::read_with(field, fl, dir, &format!("{field}.yield_matrix.emission"))
    }

    /// A dye's table (`[body.X.dye]`): its emission spectrum or yield matrix, quantum yield
    /// and anti-Stokes choice, with the dye's own field names in errors.
    pub fn read_dye(field: &str, dye: &DyeConfig, dir: &Path) -> Result<Self, FieldError> {
        let yield_matrix = match (&dye.emission, &dye.yield_matrix) {
            (Some(e), None) => YieldConfig::Emission {
                emission: e.clone(),
            },
            (None, Some(y)) => y.clone(),
            _ => {
                return fail(
                    format!("{field}.emission"),
                    "a dye needs exactly one of emission (a spectrum) and yield_matrix",
                )
            }
        };
        let fl = FluorescenceConfig {
            quantum_yield: dye.quantum_yield,
            yield_matrix,
            allow_anti_stokes: dye.allow_anti_stokes,
        };
        Self::read_with(field, &fl, dir, &format!("{field}.emission"))
    }

    fn read_with(
        field: &str,
        fl: &FluorescenceConfig,
        dir: &Path,
        emission_field: &str,
    ) -> Result<Self, FieldError> {
        let emission = match &fl.yield_matrix {
            YieldConfig::Emission { emission } => Some((
                emission_field.to_string(),
                resolve(emission_field, emission, dir)?,
            )),
            _ => None,
        };
        let csv = match &fl.yield_matrix {
            YieldConfig::Parametric { .. } | YieldConfig::Emission { .. } => None,
            YieldConfig::Csv(path) => {
                let full = dir.join(path);
                let text = crate::io::read_data_text(&full)
                    .map_err(|e| FieldError::new(format!("{field}.yield_matrix"), e))?;
                Some((full, text))
            }
        };
        Ok(Self {
            field: field.to_string(),
            config: fl.clone(),
            csv,
            emission,
        })
    }

    /// Where the emission lies, nm: a parametric band to 1e-4 of its peak (widened by its
    /// peak shift over 100 nm of excitation), or a CSV matrix's emission header.
    pub fn emission_range_nm(&self) -> Option<(f64, f64)> {
        match (&self.config.yield_matrix, &self.csv) {
            (YieldConfig::Parametric { parametric: p }, _) => {
                // exp(-x^2/2) = 1e-4 at x = 4.29 sigma
                let half = 4.29 * p.emission_fwhm_nm / (8.0 * std::f64::consts::LN_2).sqrt();
                let shift = p.peak_shift_per_nm.abs() * 100.0;
                Some((
                    p.emission_peak_nm - half - shift,
                    p.emission_peak_nm + half + shift,
                ))
            }
            (_, Some((_, text))) => YieldMatrix::csv_emission_range(text),
            _ => self
                .emission
                .as_ref()
                .and_then(|(_, f)| f.significant_range()),
        }
    }

    /// The shape of the emission (a parametric band at its peak, a CSV matrix's rows summed
    /// over excitation), for placing the grid; `None` if it cannot be read.
    pub fn emission_shape(&self) -> Option<super::spectra::SpectralFn> {
        use super::spectra::SpectralFn;
        match (&self.config.yield_matrix, &self.csv) {
            (YieldConfig::Parametric { parametric: p }, _) => {
                Some(SpectralFn::Gaussian(crate::config::GaussianBand {
                    peak_nm: p.emission_peak_nm,
                    fwhm_nm: p.emission_fwhm_nm,
                    peak: 1.0,
                }))
            }
            (_, Some((_, text))) => {
                let (nm, sum) = YieldMatrix::csv_summed_emission(text)?;
                Tabulated::new(nm, sum).ok().map(SpectralFn::Table)
            }
            _ => None,
        }
    }

    /// Emission width and excitation coverage, for the diagnostics.
    pub fn facts(&self) -> FluorescenceFacts {
        match (&self.config.yield_matrix, &self.csv) {
            (YieldConfig::Parametric { parametric: p }, _) => FluorescenceFacts {
                emission_fwhm_nm: Some(p.emission_fwhm_nm),
                emission_centre_nm: Some(p.emission_peak_nm),
                excitation: ExcitationCoverage::All,
            },
            (YieldConfig::Emission { .. }, _) => FluorescenceFacts {
                emission_fwhm_nm: self.emission.as_ref().and_then(|(_, f)| f.line_fwhm_nm()),
                emission_centre_nm: self.emission.as_ref().and_then(|(_, f)| f.line_centre_nm()),
                excitation: ExcitationCoverage::All,
            },
            (_, text) => {
                let text = text.as_ref().map_or("", |(_, t)| t);
                let ex = excitation_nm(text);
                let half = summed_emission_half_max_nm(text);
                FluorescenceFacts {
                    emission_fwhm_nm: half.map(|(a, b)| b - a),
                    emission_centre_nm: half.map(|(a, b)| (a + b) / 2.0),
                    excitation: match (ex.first(), ex.last()) {
                        (Some(&a), Some(&b)) => ExcitationCoverage::RangeNm(a, b),
                        _ => ExcitationCoverage::None,
                    },
                }
            }
        }
    }

    /// The photon yield matrix on `grid`.
    pub fn matrix(&self, grid: &SpectralGrid) -> Result<YieldMatrix, FieldError> {
        let (r, fl) = (&self.field, &self.config);
        if !(0.0..=1.0).contains(&fl.quantum_yield) {
            return fail(
                format!("{r}.quantum_yield"),
                format!("= {}: must be in [0, 1]", fl.quantum_yield),
            );
        }
        let m = match (&fl.yield_matrix, &self.csv) {
            (YieldConfig::Parametric { parametric }, _) => {
                positive(
                    &format!("{r}.yield_matrix.parametric.emission_fwhm_nm"),
                    parametric.emission_fwhm_nm,
                )?;
                YieldMatrix::parametric(grid, parametric, fl.quantum_yield)
            }
            (_, Some((full, text))) => YieldMatrix::from_csv_text(
                grid,
                text,
                &full.display().to_string(),
                fl.quantum_yield,
                fl.allow_anti_stokes,
            ),
            (YieldConfig::Emission { .. }, _) => {
                let (f, e) = self
                    .emission
                    .as_ref()
                    .expect("read() resolves the emission");
                emission_on_grid(f, e, grid)?;
                return YieldMatrix::from_emission(
                    grid,
                    &e.bin_power(grid),
                    fl.quantum_yield,
                    fl.allow_anti_stokes,
                )
                .map_err(FieldError::at(f.clone()));
            }
            (YieldConfig::Csv(_), None) => unreachable!("read() keeps every CSV's text"),
        };
        let m = m.map_err(FieldError::at(format!("{r}.yield_matrix")))?;
        // checked after the rows parse, so that a bad row is reported as such
        if let Some((full, text)) = &self.csv {
            if let [only] = excitation_nm(text)[..] {
                return fail(
                    format!("{r}.yield_matrix"),
                    format!(
                        "{}: one excitation row ({only} nm): the matrix is interpolated \
                         between rows, so a single row re-emits nothing; give at least two \
                         rows spanning the absorbing range",
                        full.display()
                    ),
                );
            }
        }
        Ok(m)
    }
}

/// Refuse an emission spectrum of which the grid holds less than half the power: the
/// matrix is renormalised on the grid, so the rest would silently reappear inside it.
pub(crate) fn emission_on_grid(
    field: &str,
    e: &SpectralFn,
    grid: &SpectralGrid,
) -> Result<(), FieldError> {
    let on_grid: f64 = e.bin_power(grid).iter().sum();
    let whole = match e.significant_range() {
        Some((a, b)) => {
            let (lo, hi) = (a.min(grid.lo_nm).max(1.0), b.max(grid.hi_nm));
            let wide = SpectralGrid::new(lo, hi, 512).map_err(FieldError::at(field))?;
            e.bin_power(&wide).iter().sum()
        }
        None => on_grid,
    };
    if !(on_grid >= 0.5 * whole && on_grid > 0.0) {
        return fail(
            field,
            format!(
                "has {:.3} % of its power on the grid {:.1}-{:.1} nm: widen the grid (grid.lo_nm, grid.hi_nm) to hold the emission",
                100.0 * on_grid / whole,
                grid.lo_nm,
                grid.hi_nm
            ),
        );
    }
    Ok(())
}

/// The excitation wavelengths of an excitation-emission CSV's rows (unreadable cells
/// skipped; the matrix's own parser refuses them later).
fn excitation_nm(text: &str) -> Vec<f64> {
    crate::io::csv::Csv::parse(text, "").map_or_else(
        |_| Vec::new(),
        |csv| {
            let rows = csv.rows.iter().skip(1);
            rows.filter_map(|r| csv.number(r, 0).ok()).collect()
        },
    )
}

/// Half-maximum crossings of the summed rows of an excitation-emission CSV, nm.
fn summed_emission_half_max_nm(text: &str) -> Option<(f64, f64)> {
    let (em, sum) = YieldMatrix::csv_summed_emission(text)?;
    let t = Tabulated::new(em, sum).ok()?;
    super::spectra::half_max_nm(&t.nm, &t.value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_summary_sums_rows_and_reads_coverage() {
        let text = "# c\nex,500,510,520,530\n450,0,1,0,0\n460,0,1,0,0\n";
        let (a, b) = summed_emission_half_max_nm(text).unwrap();
        assert!((b - a - 10.0).abs() < 1e-12);
        assert_eq!(YieldMatrix::csv_emission_range(text), Some((500.0, 530.0)));
        let input = YieldInput {
            field: "f".into(),
            config: toml::from_str("yield_matrix = \"m.csv\"").unwrap(),
            csv: Some(("m.csv".into(), text.into())),
            emission: None,
        };
        assert_eq!(input.emission_range_nm(), Some((500.0, 530.0)));
        assert_eq!(
            input.facts().excitation,
            ExcitationCoverage::RangeNm(450.0, 460.0)
        );
    }

    #[test]
    fn a_matrix_with_one_excitation_row_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("one.csv"), "ex,500,510\n450,0.01,0.01\n").unwrap();
        let fl: FluorescenceConfig = toml::from_str("yield_matrix = \"one.csv\"").unwrap();
        let grid = SpectralGrid::new(400.0, 700.0, 30).unwrap();
        let input = YieldInput::read("body.b.phosphor.fluorescence", &fl, dir.path()).unwrap();
        let e = input.matrix(&grid).expect_err("refused");
        assert_eq!(e.field, "body.b.phosphor.fluorescence.yield_matrix");
        assert!(
            e.message.contains("one excitation row (450 nm)"),
            "{}",
            e.message
        );
        std::fs::write(
            dir.path().join("one.csv"),
            "ex,500,510\n450,0.01,0\n460,0.01,0\n",
        )
        .unwrap();
        let input = YieldInput::read("f", &fl, dir.path()).unwrap();
        assert!(input.matrix(&grid).is_ok());
    }
}
