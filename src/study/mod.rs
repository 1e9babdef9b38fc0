//! Speed against accuracy (`fluoray study`): a grid of methods (spectral method x phase
//! function x spectral bins) on one scene, each traced on a doubling ladder of photon
//! counts, every rung with several independent seeds. Every cell records its wall time and
//! the error of the scene's figures (`figure::select`: the central zone's xy and d and the
//! total luminous flux where there is a colour zone; a slab's reflectance, transmittance and
//! their colour) against a high-count reference (the finest method, run once and cached in
//! the output directory).
//! Per rung (`spread`) the root-mean-square error over the seeds is what the chart shows,
//! and the seeds' spread sigma gives FOM = 1 / (sigma^2 t); per method the FOM is the
//! geometric mean over the rungs, as ratios to the polychromatic and monochromatic
//! baselines, and the systematic error is the inverse-variance mean over every cell minus
//! the reference, with its standard error, so that bias (coarse bins, HG instead of Mie) is
//! told apart from noise.

pub mod chart;
pub mod figure;
pub mod measure;
pub mod method;
pub mod reference;
pub mod run;
pub mod spread;
pub mod table;

pub use figure::{FigureSpec, Quantity};
pub use measure::{errors, measure, Errors, Figures, Measured, Value};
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
    /// What is measured of every run (chosen from the reference scene's detectors).
    pub figures: Vec<FigureSpec>,
}

/// The scene file and the user's overrides the methods are applied to.
pub struct Base {
    pub config: PathBuf,
    pub dir: PathBuf,
    pub name: String,
    pub tree: toml::Table,
    pub overrides: Vec<String>,
    /// The config's own bin count (with overrides), if it sets one.
    pub grid_bins: Option<usize>,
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
            grid_bins: loaded.config.grid.as_ref().and_then(|g| g.bins),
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

    /// Whether a body holds phosphor grains (the Mie phase axis applies to them only).
    pub fn has_grains(&self) -> bool {
        (self.tree.get("body").and_then(|b| b.as_table()))
            .is_some_and(|bodies| bodies.values().any(|b| b.get("phosphor").is_some()))
    }

    /// The phase axis this build and scene support: Mie tables and HG at Mie's g where the
    /// scene has grains and Mie optics build, else the config's own phase function (with
    /// the reason).
    pub fn phase_axis(&self) -> (Vec<Phase>, Option<String>) {
        if !self.has_grains() {
            let why = "phase axis: the config's own phase function only; no body has \
                       [phosphor] grains, so Mie tables and HG at Mie's g do not apply";
            return (vec![Phase::Config], Some(why.into()));
        }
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
    /// Per figure: 1 / (sigma^2 t) from the seeds' spread, geometric mean over the rungs, 1/s.
    pub fom: Vec<f64>,
    /// Per figure: FOM over the polychromatic baseline's.
    pub over_poly: Vec<f64>,
    /// Per figure: FOM over the monochromatic baseline's.
    pub over_mono: Vec<f64>,
    /// Per figure and component: the pooled value minus the reference's (relative to it
    /// where the figure is relative).
    pub bias: Vec<Vec<Bias>>,
    /// Photons per second (mean over rungs).
    pub photons_per_s: f64,
    /// Warning codes of any of its cells.
    pub warnings: Vec<String>,
}

impl MethodSummary {
    /// No component of figure `i` differs significantly from the reference.
    pub fn unbiased_in(&self, i: usize) -> bool {
        !self.bias[i].iter().any(Bias::significant)
    }

    pub fn unbiased(&self) -> bool {
        (0..self.bias.len()).all(|i| self.unbiased_in(i))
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

/// The systematic errors of `cells` in figure `i`, per component.
fn biases(cells: &[&Cell], reference: &Figures, i: usize, k: f64) -> Vec<Bias> {
    let over = |v: Value| Value {
        value: v.value / k,
        std_error: v.std_error / k,
    };
    (reference.values[i].components.iter().enumerate())
        .map(|(c, r)| {
            let pool = pooled(
                cells
                    .iter()
                    .map(|cell| over(cell.figures.values[i].components[c])),
            );
            Bias::of(pool, over(*r))
        })
        .collect()
}

/// The summary of method `m` from its `cells` and `rungs`.
fn summarise(
    m: &Method,
    cells: &[&Cell],
    rungs: &[&spread::Rung],
    reference: &Figures,
    specs: &[FigureSpec],
) -> MethodSummary {
    let mut warnings: Vec<String> = (cells.iter())
        .flat_map(|c| c.figures.warnings.iter().cloned())
        .collect();
    warnings.sort();
    warnings.dedup();
    let n = specs.len();
    MethodSummary {
        method: m.label(),
        spectral: m.spectral.label.to_string(),
        estimator: m.estimator(),
        phase: m.phase,
        bins: m.bins,
        fom: (0..n)
            .map(|i| geo_mean(rungs.iter().map(|r| r.fom[i])))
            .collect(),
        over_poly: vec![f64::NAN; n],
        over_mono: vec![f64::NAN; n],
        bias: (specs.iter().enumerate())
            .map(|(i, s)| biases(cells, reference, i, measure::scale(s, &reference.values[i])))
            .collect(),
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
    specs: &[FigureSpec],
    baselines: [&Method; 2],
) -> Vec<MethodSummary> {
    let mut out: Vec<MethodSummary> = methods
        .iter()
        .map(|m| {
            let label = m.label();
            let cs: Vec<&Cell> = cells.iter().filter(|c| c.method == label).collect();
            let rs: Vec<&spread::Rung> = rungs.iter().filter(|r| r.method == label).collect();
            summarise(m, &cs, &rs, reference, specs)
        })
        .collect();
    let fom_of = |b: &Method| (out.iter().find(|s| s.method == b.label())).map(|s| s.fom.clone());
    let (poly, mono) = (fom_of(baselines[0]), fom_of(baselines[1]));
    let ratio = |a: &[f64], b: &Option<Vec<f64>>| match b {
        Some(b) => a.iter().zip(b).map(|(a, b)| a / b).collect(),
        None => vec![f64::NAN; a.len()],
    };
    for s in &mut out {
        s.over_poly = ratio(&s.fom, &poly);
        s.over_mono = ratio(&s.fom, &mono);
    }
    out
}

/// The best method for one figure.
#[derive(Clone, Debug, Serialize)]
pub struct Winner {
    pub figure: String,
    pub method: String,
    pub fom: f64,
    pub over_poly: f64,
    pub over_mono: f64,
    /// Which methods it was chosen among.
    pub among: Candidates,
}

/// The methods a winner is chosen among: those without a significant systematic error in
/// any figure (a model error such as HG for Mie shows in some figures and hides in the
/// noise of others); failing any, those without one in this figure; failing that, all.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Candidates {
    UnbiasedEverywhere,
    UnbiasedInThisFigure,
    All,
}

/// Per figure, the method with the highest FOM among the `Candidates`.
pub fn winners(summaries: &[MethodSummary], specs: &[FigureSpec]) -> Vec<Winner> {
    let mut out = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        // a FOM that is not a number (no spread) never wins
        let key = |s: &MethodSummary| {
            if s.fom[i].is_nan() {
                f64::NEG_INFINITY
            } else {
                s.fom[i]
            }
        };
        let by_fom = |a: &&MethodSummary, b: &&MethodSummary| key(a).total_cmp(&key(b));
        let among = |c: Candidates| {
            let keep = |s: &&MethodSummary| match c {
                Candidates::UnbiasedEverywhere => s.unbiased(),
                Candidates::UnbiasedInThisFigure => s.unbiased_in(i),
                Candidates::All => true,
            };
            summaries.iter().filter(keep).max_by(by_fom).map(|w| (w, c))
        };
        let best = among(Candidates::UnbiasedEverywhere)
            .or_else(|| among(Candidates::UnbiasedInThisFigure))
            .or_else(|| among(Candidates::All));
        let Some((w, among)) = best else {
            continue;
        };
        out.push(Winner {
            figure: spec.key.clone(),
            method: w.method.clone(),
            fom: w.fom[i],
            over_poly: w.over_poly[i],
            over_mono: w.over_mono[i],
            among,
        });
    }
    out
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

    /// A cell of a slab study (figures Rd and xy_r) of `method` at `photons`.
    fn slab_cell(method: &Method, photons: u64, rd: f64, x: f64, wall_s: f64) -> Cell {
        let v = |value| Value {
            value,
            std_error: 0.001,
        };
        let figures = Figures {
            values: vec![
                Measured {
                    key: "Rd".into(),
                    components: vec![v(rd)],
                },
                Measured {
                    key: "xy_r".into(),
                    components: vec![v(x), v(0.4)],
                },
            ],
            photons,
            wall_s,
            warnings: vec![],
        };
        Cell {
            method: method.label(),
            spectral: method.spectral.label.into(),
            estimator: method.estimator(),
            phase: method.phase,
            bins: method.bins,
            rung: 0,
            seed: 1,
            errors: errors(&figures, &figures, &slab_specs()),
            figures,
        }
    }

    fn slab_specs() -> Vec<FigureSpec> {
        let spec = |key: &str, quantity| FigureSpec {
            key: key.into(),
            title: key.into(),
            quantity,
        };
        let figure = "reflect.diffuse".to_string();
        vec![
            spec(
                "Rd",
                Quantity::PowerFraction {
                    figure: figure.clone(),
                },
            ),
            spec("xy_r", Quantity::Chromaticity { figure }),
        ]
    }

    #[test]
    fn slab_foms_ratios_and_winners_of_fixed_cells() {
        let at = |label| Method {
            spectral: method::spectral(label).unwrap(),
            phase: Phase::Config,
            bins: 1,
        };
        let (poly, mono) = (at("poly"), at("mono"));
        let reference = slab_cell(&poly, 1, 0.1, 0.3, 1.0).figures;
        // poly: Rd 0.10 +- 0.01 (seeds 0.09, 0.11: variance 2e-4), x exact, 1 s a run;
        // mono: Rd spread 0.02 (variance 8e-4) in 0.5 s, x biased +0.05 on every seed
        let cells = vec![
            slab_cell(&poly, 100, 0.09, 0.30, 1.0),
            slab_cell(&poly, 100, 0.11, 0.30, 1.0),
            slab_cell(&mono, 100, 0.08, 0.35, 0.5),
            slab_cell(&mono, 100, 0.12, 0.35, 0.5),
        ];
        let specs = slab_specs();
        let rungs = spread::rungs(&cells, &reference, &specs);
        let s = summarise_methods(
            &[poly, mono],
            &cells,
            &rungs,
            &reference,
            &specs,
            [&poly, &mono],
        );
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
        assert!(close(s[0].fom[0], 1.0 / (2e-4 * 1.0)));
        assert!(close(s[1].fom[0], 1.0 / (8e-4 * 0.5)));
        // FOM_poly / FOM_mono = 5000 / 2500
        assert!(close(s[0].over_mono[0], 2.0) && close(s[1].over_poly[0], 0.5));
        assert_eq!(s[0].over_poly[0], 1.0);
        // x: no spread at all, so no finite FOM (NaN ratios, not a zero division's inf)
        assert!(s[0].fom[1].is_nan());
        // mono's x is 0.05 off, about 40 standard errors: biased in xy_r only
        assert!(s[1].bias[1][0].significant() && !s[1].bias[1][1].significant());
        assert!(s[1].unbiased_in(0) && !s[1].unbiased_in(1) && !s[1].unbiased());
        let w = winners(&s, &specs);
        assert_eq!(
            (w[0].figure.as_str(), w[0].method.as_str()),
            ("Rd", "poly-hg-1")
        );
        assert!(w[0].among == Candidates::UnbiasedEverywhere && close(w[0].over_mono, 2.0));
        // mono, biased in xy_r, does not win Rd even where poly has no Rd FOM...
        let mut t = s.clone();
        t[0].fom[0] = f64::NAN;
        assert_eq!(winners(&t, &specs)[0].method, "poly-hg-1");
        // ...unless no method is unbiased everywhere
        t[0].bias[0][0].z = 5.0;
        let w = winners(&t, &specs);
        assert_eq!(
            (w[0].method.as_str(), w[0].among),
            ("mono-hg-1", Candidates::UnbiasedInThisFigure)
        );
    }
}
