//! The study as one call: build the grid of methods, trace it on the doubling ladder against
//! the cached reference, and write `study.csv`, `study.json`, `fom.md` and
//! `speed_accuracy.png` / `.svg` into the output directory.

use super::{chart, reference, table, Base, Cell, Figures, Method, MethodSummary, Plan};
use crate::config::Estimator;
use crate::engine::{self, Engine, TraceOptions};
use crate::error::Error;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to study and where its files go.
#[derive(Clone, Debug)]
pub struct StudyRequest {
    /// Scene file (TOML).
    pub config: PathBuf,
    /// `KEY=VALUE` overrides applied to every method.
    pub overrides: Vec<String>,
    /// A small grid for a first look.
    pub quick: bool,
    /// Output directory; `None` is `out/study/<name>` (or `<name>-quick`).
    pub out: Option<PathBuf>,
    /// Transport threads of every run.
    pub threads: usize,
    /// Spectral bin counts to compare; `None` is 16, 32, 64, 128.
    pub bins: Option<Vec<usize>>,
    /// Photons of the ladder's first rung; `None`: 32 000 (quick: 16 000).
    pub base_photons: Option<u64>,
    /// Rungs of the doubling ladder; `None`: 6 (quick: 4).
    pub rungs: Option<usize>,
    /// Photons of the reference run; `None`: 8e6 (quick: 1e6).
    pub reference_photons: Option<u64>,
}

/// The study's results (`study.json`).
#[derive(Serialize)]
pub struct StudyReport {
    /// The scene's name.
    pub scene: String,
    /// The config file.
    pub config: String,
    /// A quick study.
    pub quick: bool,
    /// Methods, ladder and reference.
    pub plan: Plan,
    /// The method ratios are taken against.
    pub baseline: String,
    /// The reference's figures.
    pub reference: Figures,
    /// The reference came from the cache.
    pub reference_cached: bool,
    /// Per-method summaries.
    pub methods: Vec<MethodSummary>,
    /// The highest xy FOM without a significant systematic error.
    pub winner: Option<String>,
    /// Its xy FOM over the baseline's.
    pub winner_fom_xy_ratio: Option<f64>,
    /// poly / mono FOM of xy at each (phase, bins).
    pub poly_over_mono_fom_xy: Vec<(String, f64)>,
    /// Every traced cell.
    pub cells: Vec<Cell>,
    /// Seconds of the whole study.
    pub wall_s: f64,
    /// The FOM table as markdown (`fom.md`).
    #[serde(skip)]
    pub markdown: String,
    /// The output directory.
    #[serde(skip)]
    pub out: PathBuf,
}

/// Run the study `req` describes; `log` receives a line per traced cell and notes.
pub fn run(req: &StudyRequest, log: &mut dyn FnMut(&str)) -> Result<StudyReport, Error> {
    let started = Instant::now();
    let base = Base::load(&req.config, &req.overrides)?;
    let (plan, baseline) = plan_of(req, &base, log)?;
    let out = req.out.clone().unwrap_or_else(|| {
        let suffix = if req.quick { "-quick" } else { "" };
        Path::new("out")
            .join("study")
            .join(format!("{}{suffix}", base.name))
    });
    // every method and the reference must build before anything is traced or written
    for m in &plan.methods {
        base.scene(m, plan.ladder[0], 1)?;
    }
    base.scene(&plan.reference, plan.reference_photons, plan.reference_seed)?;
    // claimed (created, probed, locked) after validation and before the reference is traced
    let _lock = crate::io::outdir::claim(&out, "study.json")?;
    log(&format!(
        "study of {}: {} methods x {} rungs ({}..{} photons), reference {} at {} photons",
        base.name,
        plan.methods.len(),
        plan.ladder.len(),
        plan.ladder[0],
        plan.ladder[plan.ladder.len() - 1],
        plan.reference.label(),
        plan.reference_photons
    ));
    let (reference, cached) = reference::load_or_run(
        &base,
        &plan.reference,
        plan.reference_photons,
        plan.reference_seed,
        plan.threads,
        &out,
    )?;
    log(&format!(
        "reference {}{}: xy = ({:.5} +- {:.5}, {:.5} +- {:.5}), d = {:.4} +- {:.4}, flux {:.4} +- {:.4} lm",
        plan.reference.label(),
        if cached { " (cached)" } else { "" },
        reference.x.value,
        reference.x.std_error,
        reference.y.value,
        reference.y.std_error,
        reference.d.value,
        reference.d.std_error,
        reference.flux_lm.value,
        reference.flux_lm.std_error
    ));
    let cells = trace_cells(&base, &plan, &reference, log)?;
    let summaries = super::summarise_methods(&plan.methods, &cells, &reference, &baseline);
    let win = super::winner(&summaries);
    let report = StudyReport {
        scene: base.name.clone(),
        config: req.config.display().to_string(),
        quick: req.quick,
        baseline: baseline.label(),
        reference_cached: cached,
        winner: win.map(|w| w.method.clone()),
        winner_fom_xy_ratio: win.map(|w| w.fom_xy_ratio),
        poly_over_mono_fom_xy: poly_over_mono(&summaries),
        markdown: table::markdown(&summaries, &baseline.label()),
        wall_s: started.elapsed().as_secs_f64(),
        plan,
        reference,
        methods: summaries,
        cells,
        out,
    };
    write_files(&report)?;
    Ok(report)
}

/// The grid of methods, the ladder, the reference and the baseline of `req`.
fn plan_of(
    req: &StudyRequest,
    base: &Base,
    log: &mut dyn FnMut(&str),
) -> Result<(Plan, Method), Error> {
    let (phases, phase_note) = base.phase_axis();
    if let Some(n) = &phase_note {
        log(&format!("note: {n}"));
    }
    let bins = req.bins.clone().unwrap_or_else(|| vec![16, 32, 64, 128]);
    if bins.is_empty() {
        return Err(Error::input("--bins: need at least one bin count"));
    }
    let (base_n, rungs, ref_n) = if req.quick {
        (16_000, 4, 1_000_000)
    } else {
        (32_000, 6, 8_000_000)
    };
    let base_n = req.base_photons.unwrap_or(base_n);
    let rungs = req.rungs.unwrap_or(rungs);
    if base_n == 0 || rungs == 0 {
        return Err(Error::input(
            "--base-photons and --rungs: need at least one photon and one rung",
        ));
    }
    let ladder = super::ladder(base_n, rungs).ok_or_else(|| {
        Error::input(format!(
            "--rungs {rungs}: {base_n} photons doubled {} times overflows a 64-bit photon \
             count; use fewer rungs or fewer --base-photons",
            rungs - 1
        ))
    })?;
    if req.reference_photons == Some(0) {
        return Err(Error::input(
            "--reference-photons 0: the reference needs at least one photon",
        ));
    }
    let mut methods = Vec::new();
    for &phase in &phases {
        for estimator in [Estimator::Polychromatic, Estimator::Monochromatic] {
            for &b in &bins {
                methods.push(Method {
                    estimator,
                    phase,
                    bins: b,
                });
            }
        }
    }
    let finest = *bins.iter().max().expect("non-empty");
    let plan = Plan {
        methods,
        ladder,
        reference: Method {
            estimator: Estimator::Polychromatic,
            phase: phases[0],
            bins: finest,
        },
        reference_photons: req.reference_photons.unwrap_or(ref_n),
        reference_seed: 1_000_003,
        threads: req.threads,
        phase_note,
    };
    let baseline = Method {
        estimator: Estimator::Polychromatic,
        phase: phases[0],
        bins: if bins.contains(&64) { 64 } else { bins[0] },
    };
    Ok((plan, baseline))
}

/// Trace every method at every rung. Rungs outside, methods inside: load from other
/// processes on a shared machine then falls on every method alike instead of on whichever
/// ran during it.
fn trace_cells(
    base: &Base,
    plan: &Plan,
    reference: &Figures,
    log: &mut dyn FnMut(&str),
) -> Result<Vec<Cell>, Error> {
    let mut cells = Vec::new();
    for (r, &n) in plan.ladder.iter().enumerate() {
        for m in &plan.methods {
            let seed = 1 + r as u64;
            let scene = base.scene(m, n, seed)?;
            let result = engine::trace(&scene, TraceOptions::new(Engine::Pipeline, plan.threads));
            let figures = super::measure(&scene, &result, &base.config)?;
            let errors = super::errors(&figures, reference);
            log(&format!(
                "{:<16} {:>8} photons {:>7.2} s  |dxy| {:.2e}  |dd| {:.2e}  |dF|/F {:.2e}  FOM_xy {:.3e}",
                m.label(),
                n,
                figures.wall_s,
                errors.xy,
                errors.d,
                errors.flux_rel,
                errors.fom_xy
            ));
            cells.push(Cell {
                method: m.label(),
                estimator: m.estimator,
                phase: m.phase,
                bins: m.bins,
                seed,
                figures,
                errors,
            });
        }
    }
    Ok(cells)
}

/// Polychromatic over monochromatic FOM of xy for each phase and bin count in both.
fn poly_over_mono(s: &[MethodSummary]) -> Vec<(String, f64)> {
    s.iter()
        .filter(|p| p.estimator == Estimator::Polychromatic)
        .filter_map(|p| {
            let m = s.iter().find(|m| {
                m.estimator == Estimator::Monochromatic && m.phase == p.phase && m.bins == p.bins
            })?;
            Some((
                format!("{}-{}", p.phase.label(), p.bins),
                p.fom_xy / m.fom_xy,
            ))
        })
        .collect()
}

/// study.csv, fom.md, the chart and study.json (last).
fn write_files(r: &StudyReport) -> Result<(), Error> {
    let out = &r.out;
    crate::io::write_atomic(&out.join("study.csv"), table::csv(&r.cells).as_bytes())?;
    crate::io::write_atomic(&out.join("fom.md"), r.markdown.as_bytes())?;
    let title = format!(
        "{}: error against wall time ({} threads; reference {} at {} photons)",
        r.scene,
        r.plan.threads,
        r.plan.reference.label(),
        r.plan.reference_photons
    );
    chart::write_chart(
        &title,
        &r.cells,
        &out.join("speed_accuracy.png"),
        &out.join("speed_accuracy.svg"),
    )?;
    let json = serde_json::to_vec_pretty(r).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out.join("study.json"), &json)
}
