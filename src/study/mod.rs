//! Speed against accuracy (`fluoray study`): a grid of methods (spectral method x phase
//! function x spectral bins) on one scene, each traced on a doubling ladder of photon
//! counts, every rung with several independent seeds. Every cell records its wall time and
//! the error of the central zone's xy and d and of the total luminous flux against a
//! high-count reference (the finest method, run once and cached in the output directory).
//! Per rung (`spread`) the root-mean-square error over the seeds is what the chart shows,
//! and the seeds' spread sigma gives FOM = 1 / (sigma^2 t); per method the FOM is the
//! geometric mean over the rungs, as ratios to the polychromatic and monochromatic
//! baselines, and the systematic error is the inverse-variance mean over every cell minus
//! the reference, with its standard error, so that bias (coarse bins, HG instead of Mie) is
//! told apart from noise.

pub mod chart;
pub mod measure;
pub mod method;
pub mod reference;
pub mod run;
pub mod spread;
pub mod table;

pub use measure::{errors, measure, Errors, Figures, Value};
pub use method::{spectral_axis, Method, Phase, Spectral};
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
    /// Independent seeds per rung.
    pub seeds: usize,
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
            spectral: method::spectral("poly").expect("the polychromatic estimator"),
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
    /// The spectral method's label.
    pub spectral: String,
    pub estimator: Estimator,
    pub phase: Phase,
    pub bins: usize,
    /// Index of the cell's rung on the ladder.
    pub rung: usize,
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
    pub spectral: String,
    pub estimator: Estimator,
    pub phase: Phase,
    pub bins: usize,
    /// 1 / (sigma^2 t) from the seeds' spread, geometric mean over the rungs, 1/s.
    pub fom_xy: f64,
    pub fom_d: f64,
    pub fom_flux: f64,
    /// FOMs over the polychromatic baseline's (xy, d, flux).
    pub over_poly: [f64; 3],
    /// FOMs over the monochromatic baseline's (xy, d, flux).
    pub over_mono: [f64; 3],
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

    fn foms(&self) -> [f64; 3] {
        [self.fom_xy, self.fom_d, self.fom_flux]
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

/// The summary of method `m` from its `cells` and `rungs`.
fn summarise(
    m: &Method,
    cells: &[&Cell],
    rungs: &[&spread::Rung],
    reference: &Figures,
) -> MethodSummary {
    let flux_rel = |f: &Figures| Value {
        value: f.flux_lm.value / reference.flux_lm.value,
        std_error: f.flux_lm.std_error / reference.flux_lm.value,
    };
    let mut warnings: Vec<String> = (cells.iter())
        .flat_map(|c| c.figures.warnings.iter().cloned())
        .collect();
    warnings.sort();
    warnings.dedup();
    let pool = |f: fn(&Figures) -> Value| pooled(cells.iter().map(|c| f(&c.figures)));
    MethodSummary {
        method: m.label(),
        spectral: m.spectral.label.to_string(),
        estimator: m.estimator(),
        phase: m.phase,
        bins: m.bins,
        fom_xy: geo_mean(rungs.iter().map(|r| r.fom_xy)),
        fom_d: geo_mean(rungs.iter().map(|r| r.fom_d)),
        fom_flux: geo_mean(rungs.iter().map(|r| r.fom_flux)),
        over_poly: [f64::NAN; 3],
        over_mono: [f64::NAN; 3],
        bias_x: Bias::of(pool(|f| f.x), reference.x),
        bias_y: Bias::of(pool(|f| f.y), reference.y),
        bias_d: Bias::of(pool(|f| f.d), reference.d),
        bias_flux_rel: Bias::of(
            pooled(cells.iter().map(|c| flux_rel(&c.figures))),
            flux_rel(reference),
        ),
        photons_per_s: mean_of(
            cells
                .iter()
                .map(|c| c.figures.photons as f64 / c.figures.wall_s),
        ),
        warnings,
    }
}

fn mean_of(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n.max(1) as f64
}

/// Summaries of every method, FOM ratios against the `baselines` (polychromatic,
/// monochromatic; a ratio is NaN where its baseline is not in the grid).
pub fn summarise_methods(
    methods: &[Method],
    cells: &[Cell],
    rungs: &[spread::Rung],
    reference: &Figures,
    baselines: [&Method; 2],
) -> Vec<MethodSummary> {
    let mut out: Vec<MethodSummary> = methods
        .iter()
        .map(|m| {
            let label = m.label();
            let cs: Vec<&Cell> = cells.iter().filter(|c| c.method == label).collect();
            let rs: Vec<&spread::Rung> = rungs.iter().filter(|r| r.method == label).collect();
            summarise(m, &cs, &rs, reference)
        })
        .collect();
    let fom_of = |b: &Method| out.iter().find(|s| s.method == b.label()).map(|s| s.foms());
    let (poly, mono) = (fom_of(baselines[0]), fom_of(baselines[1]));
    let ratio = |a: [f64; 3], b: Option<[f64; 3]>| match b {
        Some(b) => [a[0] / b[0], a[1] / b[1], a[2] / b[2]],
        None => [f64::NAN; 3],
    };
    for s in &mut out {
        s.over_poly = ratio(s.foms(), poly);
        s.over_mono = ratio(s.foms(), mono);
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
    fn geometric_mean_skips_what_is_not_a_positive_number() {
        let g = geo_mean([2.0, 8.0, f64::NAN, 0.0, f64::INFINITY].into_iter());
        assert!((g - 4.0).abs() < 1e-12);
        assert!((mean_of([1.0, 2.0, 6.0].into_iter()) - 3.0).abs() < 1e-15);
    }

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
