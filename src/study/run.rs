//! The study as one call: build the grid of methods, trace it on the doubling ladder against
//! the cached reference, and write `study.csv`, `rungs.csv`, `study.json`, `fom.md` and
//! `speed_accuracy.png` / `.svg` into the output directory.

use super::method::spectral;
use super::spread::{rungs, Rung};
use super::{chart, reference, table, Base, Cell, Figures, Method, MethodSummary, Plan};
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
    /// Spectral bin counts to compare; `None` is 16, 32, 64, 128 (quick: 32, 64).
    pub bins: Option<Vec<usize>>,
    /// Photons of the ladder's first rung; `None`: 16 000 (quick: 4 000).
    pub base_photons: Option<u64>,
    /// Rungs of the doubling ladder; `None`: 5 (quick: 4).
    pub rungs: Option<usize>,
    /// Independent seeds per rung (at least 2); `None`: 8.
    pub seeds: Option<usize>,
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
    /// The methods ratios are taken against: polychromatic, monochromatic.
    pub baselines: [String; 2],
    /// The reference's figures.
    pub reference: Figures,
    /// The reference came from the cache.
    pub reference_cached: bool,
    /// Per-method summaries.
    pub methods: Vec<MethodSummary>,
    /// The highest xy FOM without a significant systematic error.
    pub winner: Option<String>,
    /// Its xy FOM over the polychromatic baseline's.
    pub winner_fom_xy_ratio: Option<f64>,
    /// poly / mono FOM of xy at each (phase, bins).
    pub poly_over_mono_fom_xy: Vec<(String, f64)>,
    /// Every (method, rung) over its seeds: RMS error, spread, FOM.
    pub rungs: Vec<Rung>,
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
    let (plan, baselines) = plan_of(req, &base, log)?;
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
        "study of {}: {} methods x {} rungs x {} seeds ({}..{} photons), reference {} at {} photons",
        base.name,
        plan.methods.len(),
        plan.ladder.len(),
        plan.seeds,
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
    let rungs = rungs(&cells, &reference);
    let summaries = super::summarise_methods(
        &plan.methods,
        &cells,
        &rungs,
        &reference,
        [&baselines[0], &baselines[1]],
    );
    let win = super::winner(&summaries);
    let baselines = baselines.map(|b| b.label());
    let report = StudyReport {
        scene: base.name.clone(),
        config: req.config.display().to_string(),
        quick: req.quick,
        reference_cached: cached,
        winner: win.map(|w| w.method.clone()),
        winner_fom_xy_ratio: win.map(|w| w.over_poly[0]),
        poly_over_mono_fom_xy: poly_over_mono(&summaries),
        markdown: table::markdown(&summaries, &baselines),
        baselines,
        wall_s: started.elapsed().as_secs_f64(),
        plan,
        reference,
        methods: summaries,
        rungs,
        cells,
        out,
    };
    write_files(&report)?;
    Ok(report)
}

/// The grid of methods, the ladder, the reference and the two baselines of `req`.
fn plan_of(
    req: &StudyRequest,
    base: &Base,
    log: &mut dyn FnMut(&str),
) -> Result<(Plan, [Method; 2]), Error> {
    let (phases, phase_note) = base.phase_axis();
    if let Some(n) = &phase_note {
        log(&format!("note: {n}"));
    }
    let default_bins = if req.quick {
        vec![32, 64]
    } else {
        vec![16, 32, 64, 128]
    };
    let bins = req.bins.clone().unwrap_or(default_bins);
    if bins.is_empty() {
        return Err(Error::input("--bins: need at least one bin count"));
    }
    let (base_n, rungs, ref_n) = if req.quick {
        (4_000, 4, 1_000_000)
    } else {
        (16_000, 5, 8_000_000)
    };
    let seeds = req.seeds.unwrap_or(8);
    if seeds < 2 {
        return Err(Error::input(format!(
            "--seeds {seeds}: a root-mean-square error and a spread need at least 2 seeds per rung"
        )));
    }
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
        for spectral in super::spectral_axis() {
            for &b in &bins {
                methods.push(Method {
                    spectral,
                    phase,
                    bins: b,
                });
            }
        }
    }
    let finest = *bins.iter().max().expect("non-empty");
    let poly = spectral("poly").expect("the polychromatic estimator");
    let mono = spectral("mono").expect("the monochromatic estimator");
    let plan = Plan {
        methods,
        ladder,
        reference: Method {
            spectral: poly,
            phase: phases[0],
            bins: finest,
        },
        reference_photons: req.reference_photons.unwrap_or(ref_n),
        reference_seed: 1_000_003,
        seeds,
        threads: req.threads,
        phase_note,
    };
    // today's estimators at the config's usual 64 bins
    let at = |spectral| Method {
        spectral,
        phase: phases[0],
        bins: if bins.contains(&64) { 64 } else { bins[0] },
    };
    Ok((plan, [at(poly), at(mono)]))
}

/// Trace every method at every rung with every seed. Rungs and seeds outside, methods
/// inside: load from other processes on a shared machine then falls on every method alike
/// instead of on whichever ran during it. Seeds 1.. never meet the reference's.
fn trace_cells(
    base: &Base,
    plan: &Plan,
    reference: &Figures,
    log: &mut dyn FnMut(&str),
) -> Result<Vec<Cell>, Error> {
    let mut cells = Vec::new();
    for (r, &n) in plan.ladder.iter().enumerate() {
        for k in 0..plan.seeds {
            let seed = 1 + (r * plan.seeds + k) as u64;
            for m in &plan.methods {
                cells.push(trace_cell(base, plan, m, (r, n, seed), reference)?);
            }
        }
        let done = &cells[cells.len() - plan.seeds * plan.methods.len()..];
        for rung in rungs(done, reference) {
            log(&format!(
                "{:<16} {:>8} photons x {} seeds {:>7.2} s  rms |dxy| {:.2e}  |dd| {:.2e}  |dF|/F {:.2e}  FOM_xy {:.3e}",
                rung.method, n, rung.seeds, rung.wall_s, rung.rms_xy, rung.rms_d, rung.rms_flux_rel, rung.fom_xy
            ));
        }
    }
    Ok(cells)
}

/// One cell: method `m` at rung `r` of `n` photons with `seed`.
fn trace_cell(
    base: &Base,
    plan: &Plan,
    m: &Method,
    (r, n, seed): (usize, u64, u64),
    reference: &Figures,
) -> Result<Cell, Error> {
    let scene = base.scene(m, n, seed)?;
    let result = engine::trace(&scene, TraceOptions::new(Engine::Pipeline, plan.threads));
    let figures = super::measure(&scene, &result, &base.config)?;
    let errors = super::errors(&figures, reference);
    Ok(Cell {
        method: m.label(),
        spectral: m.spectral.label.to_string(),
        estimator: m.estimator(),
        phase: m.phase,
        bins: m.bins,
        rung: r,
        seed,
        figures,
        errors,
    })
}

/// Polychromatic over monochromatic FOM of xy for each phase and bin count in both.
fn poly_over_mono(s: &[MethodSummary]) -> Vec<(String, f64)> {
    s.iter()
        .filter(|p| p.spectral == "poly")
        .filter_map(|p| {
            let m = s
                .iter()
                .find(|m| m.spectral == "mono" && m.phase == p.phase && m.bins == p.bins)?;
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
    crate::io::write_atomic(
        &out.join("rungs.csv"),
        table::rungs_csv(&r.rungs).as_bytes(),
    )?;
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
        &r.rungs,
        &r.methods,
        &out.join("speed_accuracy.png"),
        &out.join("speed_accuracy.svg"),
    )?;
    let json = serde_json::to_vec_pretty(r).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out.join("study.json"), &json)
}
