//! Speed against accuracy (`fluoray study`): a grid of methods (estimator x phase function
//! x spectral bins) on one scene, each traced on a doubling ladder of photon counts. Every
//! cell records its wall time and the error of the central zone's xy and d and of the
//! total luminous flux against a high-count reference (the finest method, run once and
//! cached in the output directory), and its figures of merit FOM = 1 / (se^2 t), se the
//! jackknife standard error of the tallies (`FigureGroups::derived`). Per method the FOM is
//! the geometric mean over the ladder's rungs, and the systematic error is the
//! inverse-variance mean over the rungs minus the reference, with its standard error, so
//! that bias (coarse bins, HG instead of Mie) is told apart from noise.

pub mod chart;
pub mod measure;
pub mod method;
pub mod reference;
pub mod run;
pub mod table;

pub use measure::{errors, measure, Errors, Figures, Value};
pub use method::{Method, Phase};
pub use run::{run, StudyReport, StudyRequest};

use crate::config::{load_config_text, Estimator};
use crate::error::Error;
use crate::scene::{build_scene, Scene};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// What to run.
#[derive(Clone, Debug, Serialize)]
pub struct Plan {
    pub methods: Vec<Method>,
    /// Photon counts of the ladder (doubling).
    pub ladder: Vec<u64>,
    pub reference: Method,
    pub reference_photons: u64,
    pub reference_seed: u64,
    pub threads: usize,
    /// Why the phase axis is what it is (e.g. Mie optics not available in this build).
    pub phase_note: Option<String>,
}

/// The scene file and the user's overrides the methods are applied to.
pub struct Base {
    pub config: PathBuf,
    pub dir: PathBuf,
    pub name: String,
    pub tree: toml::Table,
    pub overrides: Vec<String>,
}

impl Base {
    pub fn load(config: &Path, overrides: &[String]) -> Result<Self, Error> {
        let loaded = crate::config::load_config(config, overrides)?;
        let tree = toml::from_str(&crate::io::read_config_text(config).map_err(Error::input)?)
            .map_err(|e| Error::input(format!("{}: invalid TOML: {e}", config.display())))?;
        Ok(Self {
            config: config.to_path_buf(),
            dir: loaded.dir,
            name: loaded.name,
            tree,
            overrides: overrides.to_vec(),
        })
    }

    /// The scene of `method` at `photons` and `seed`.
    pub fn scene(&self, method: &Method, photons: u64, seed: u64) -> Result<Scene, Error> {
        let mut t = self.tree.clone();
        method.apply(&mut t, photons, seed);
        let text = toml::to_string(&t).map_err(|e| Error::runtime(e.to_string()))?;
        let loaded = load_config_text(&text, &self.config, &self.dir, &self.name, &self.overrides)?;
        build_scene(&loaded)
    }

    /// The phase axis this build and scene support: Mie tables and HG at Mie's g where Mie
    /// optics build, else the config's own phase function (with the reason).
    pub fn phase_axis(&self) -> (Vec<Phase>, Option<String>) {
        let probe = Method {
            estimator: Estimator::Polychromatic,
            phase: Phase::MieTable,
            bins: 16,
        };
        match self.scene(&probe, 1, 1) {
            Ok(_) => (vec![Phase::MieTable, Phase::MieHg], None),
            Err(e) => {
                // the last line of a TOML error says what was refused
                let e = e.to_string();
                let why = e
                    .lines()
                    .map(str::trim)
                    .rfind(|l| !l.is_empty() && *l != ")")
                    .unwrap_or("")
                    .to_string();
                (
                    vec![Phase::Config],
                    Some(format!(
                        "phase axis: the config's own phase function only (Henyey-Greenstein); \
                         Mie tables do not build here ({why})"
                    )),
                )
            }
        }
    }
}

/// The ladder: `rungs` counts doubling from `base`; `None` where a rung's count does not fit
/// a u64 (a plain `base << r` would wrap or lose its high bits silently).
pub fn ladder(base: u64, rungs: usize) -> Option<Vec<u64>> {
    (0..rungs)
        .map(|r| base.checked_mul(1u64.checked_shl(u32::try_from(r).ok()?)?))
        .collect()
}

/// One traced cell.
#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    pub method: String,
    pub estimator: Estimator,
    pub phase: Phase,
    pub bins: usize,
    pub seed: u64,
    pub figures: Figures,
    pub errors: Errors,
}

/// Inverse-variance mean of values with standard errors.
pub fn pooled(v: impl Iterator<Item = Value>) -> Value {
    let (mut sw, mut swv) = (0.0, 0.0);
    for x in v {
        if x.std_error > 0.0 && x.value.is_finite() {
            let w = 1.0 / (x.std_error * x.std_error);
            sw += w;
            swv += w * x.value;
        }
    }
    Value {
        value: swv / sw,
        std_error: 1.0 / sw.sqrt(),
    }
}

/// A systematic difference from the reference: value, standard error, z = value / se.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Bias {
    pub value: f64,
    pub std_error: f64,
    pub z: f64,
}

impl Bias {
    pub fn of(pooled: Value, reference: Value) -> Self {
        let value = pooled.value - reference.value;
        let std_error = pooled.std_error.hypot(reference.std_error);
        Bias {
            value,
            std_error,
            z: value / std_error,
        }
    }

    /// Larger than 3 standard errors: a systematic error, not noise.
    pub fn significant(&self) -> bool {
        self.z.abs() > 3.0
    }
}

/// Per method: figures of merit (geometric mean over rungs) and systematic errors.
#[derive(Clone, Debug, Serialize)]
pub struct MethodSummary {
    pub method: String,
    pub estimator: Estimator,
    pub phase: Phase,
    pub bins: usize,
    pub fom_xy: f64,
    pub fom_d: f64,
    pub fom_flux: f64,
    /// FOMs relative to the baseline method.
    pub fom_xy_ratio: f64,
    pub fom_d_ratio: f64,
    pub fom_flux_ratio: f64,
    pub bias_x: Bias,
    pub bias_y: Bias,
    pub bias_d: Bias,
    /// Relative to the reference flux.
    pub bias_flux_rel: Bias,
    /// Photons per second (mean over rungs).
    pub photons_per_s: f64,
    /// Warning codes of any of its cells.
    pub warnings: Vec<String>,
}

impl MethodSummary {
    pub fn unbiased(&self) -> bool {
        ![self.bias_x, self.bias_y, self.bias_d, self.bias_flux_rel]
            .iter()
            .any(Bias::significant)
    }
}

fn geo_mean(v: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0.0);
    for x in v.filter(|x| x.is_finite() && *x > 0.0) {
        s += x.ln();
        n += 1.0;
    }
    (s / n).exp()
}

/// Summaries of every method, FOM ratios against `baseline`.
pub fn summarise_methods(
    methods: &[Method],
    cells: &[Cell],
    reference: &Figures,
    baseline: &Method,
) -> Vec<MethodSummary> {
    let mut out: Vec<MethodSummary> = methods
        .iter()
        .map(|m| {
            let label = m.label();
            let cs: Vec<&Cell> = cells.iter().filter(|c| c.method == label).collect();
            let flux_rel = |f: &Figures| Value {
                value: f.flux_lm.value / reference.flux_lm.value,
                std_error: f.flux_lm.std_error / reference.flux_lm.value,
            };
            let ref_rel = flux_rel(reference);
            let mut warnings: Vec<String> = cs
                .iter()
                .flat_map(|c| c.figures.warnings.iter().cloned())
                .collect();
            warnings.sort();
            warnings.dedup();
            MethodSummary {
                method: label,
                estimator: m.estimator,
                phase: m.phase,
                bins: m.bins,
                fom_xy: geo_mean(cs.iter().map(|c| c.errors.fom_xy)),
                fom_d: geo_mean(cs.iter().map(|c| c.errors.fom_d)),
                fom_flux: geo_mean(cs.iter().map(|c| c.errors.fom_flux)),
                fom_xy_ratio: f64::NAN,
                fom_d_ratio: f64::NAN,
                fom_flux_ratio: f64::NAN,
                bias_x: Bias::of(pooled(cs.iter().map(|c| c.figures.x)), reference.x),
                bias_y: Bias::of(pooled(cs.iter().map(|c| c.figures.y)), reference.y),
                bias_d: Bias::of(pooled(cs.iter().map(|c| c.figures.d)), reference.d),
                bias_flux_rel: Bias::of(pooled(cs.iter().map(|c| flux_rel(&c.figures))), ref_rel),
                photons_per_s: cs
                    .iter()
                    .map(|c| c.figures.photons as f64 / c.figures.wall_s)
                    .sum::<f64>()
                    / cs.len().max(1) as f64,
                warnings,
            }
        })
        .collect();
    let base = out.iter().find(|s| s.method == baseline.label()).cloned();
    if let Some(b) = base {
        for s in &mut out {
            s.fom_xy_ratio = s.fom_xy / b.fom_xy;
            s.fom_d_ratio = s.fom_d / b.fom_d;
            s.fom_flux_ratio = s.fom_flux / b.fom_flux;
        }
    }
    out
}

/// The method with the highest xy FOM among those without a significant systematic error
/// (and among all, if none is free of one).
pub fn winner(summaries: &[MethodSummary]) -> Option<&MethodSummary> {
    let by_fom = |a: &&MethodSummary, b: &&MethodSummary| a.fom_xy.total_cmp(&b.fom_xy);
    summaries
        .iter()
        .filter(|s| s.unbiased())
        .max_by(by_fom)
        .or_else(|| summaries.iter().max_by(by_fom))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pooled_mean_and_bias() {
        let v = |value, std_error| Value { value, std_error };
        let p = pooled([v(1.0, 1.0), v(3.0, 1.0)].into_iter());
        assert!((p.value - 2.0).abs() < 1e-12 && (p.std_error - 0.5f64.sqrt()).abs() < 1e-12);
        let b = Bias::of(v(1.1, 0.03), v(1.0, 0.04));
        assert!((b.std_error - 0.05).abs() < 1e-12 && (b.z - 2.0).abs() < 1e-9);
        assert!(!b.significant());
        assert_eq!(ladder(1000, 3), Some(vec![1000, 2000, 4000]));
        assert_eq!(ladder(1, 64).unwrap()[63], 1 << 63);
        assert_eq!(ladder(1, 65), None);
        assert_eq!(ladder(3, 64), None);
        assert_eq!(ladder(32_000, 64), None);
    }
}
