//! The study as one call: build the grid of methods, trace it on the doubling ladder against
//! the cached reference, and write `study.csv`, `rungs.csv`, `study.json`, `fom.md` and
//! `speed_accuracy.png` / `.svg` into the output directory.

use super::method::spectral;
use super::spread::{rungs, Rung};
use super::{chart, figure, reference, table, Base, Cell, Figures, Method, MethodSummary, Plan};
use super::{FigureSpec, Winner};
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
    /// Per figure: the highest FOM without a significant systematic error in it.
    pub winners: Vec<Winner>,
    /// poly / mono FOM of every figure at each (phase, bins).
    pub poly_over_mono: Vec<(String, Vec<f64>)>,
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
    let (mut plan, baselines) = plan_of(req, &base, log)?;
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
    let probe = base.scene(&plan.reference, plan.reference_photons, plan.reference_seed)?;
    let selection = figure::select(&probe);
    for n in &selection.notes {
        log(&format!("note: {n}"));
    }
    plan.figures = selection.figures;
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
        &plan.figures,
    )?;
    log(&format!(
        "reference {}{}: {}",
        plan.reference.label(),
        if cached { " (cached)" } else { "" },
        describe(&plan.figures, &reference)
    ));
    let cells = trace_cells(&base, &plan, &reference, log)?;
    let rungs = rungs(&cells, &reference, &plan.figures);
    let summaries = super::summarise_methods(
        &plan.methods,
        &cells,
        &rungs,
        &reference,
        &plan.figures,
        [&baselines[0], &baselines[1]],
    );
    let winners = super::winners(&summaries, &plan.figures);
    let baselines = baselines.map(|b| b.label());
    let report = StudyReport {
        scene: base.name.clone(),
        config: req.config.display().to_string(),
        quick: req.quick,
        reference_cached: cached,
        poly_over_mono: poly_over_mono(&summaries),
        markdown: table::markdown(&plan.figures, &summaries, &winners, &baselines),
        winners,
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
    let bins = bins_axis(bins, base.grid_bins, log);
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
        figures: Vec::new(),
    };
    // today's estimators at the config's usual 64 bins
    let at = |spectral| Method {
        spectral,
        phase: phases[0],
        bins: if bins.contains(&64) { 64 } else { bins[0] },
    };
    Ok((plan, [at(poly), at(mono)]))
}

/// The bin axis on this scene: a one-bin (grey) grid keeps its one bin, since more bins
/// would resolve no spectrum and only cost time.
fn bins_axis(bins: Vec<usize>, grid_bins: Option<usize>, log: &mut dyn FnMut(&str)) -> Vec<usize> {
    if grid_bins != Some(1) || bins == [1] {
        return bins;
    }
    log(&format!(
        "note: bin axis: 1 only; the config's grid has one bin (grey), so {bins:?} bins \
         would resolve no spectrum"
    ));
    vec![1]
}

/// The figures of `f` with their standard errors, for the log.
fn describe(specs: &[FigureSpec], f: &Figures) -> String {
    let mut parts = Vec::new();
    for (spec, m) in specs.iter().zip(&f.values) {
        let c: Vec<String> = (m.components.iter())
            .map(|v| format!("{:.5} +- {:.5}", v.value, v.std_error))
            .collect();
        parts.push(match c.len() {
            1 => format!("{} = {}", spec.key, c[0]),
            _ => format!("{} = ({})", spec.key, c.join(", ")),
        });
    }
    parts.join(", ")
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
        for rung in rungs(done, reference, &plan.figures) {
            let rms: Vec<String> = (plan.figures.iter().zip(&rung.rms))
                .map(|(s, e)| format!("rms {} {e:.2e}", s.key))
                .collect();
            log(&format!(
                "{:<18} {:>8} photons x {} seeds {:>7.3} s  {}  FOM_{} {:.3e}",
                rung.method,
                n,
                rung.seeds,
                rung.wall_s,
                rms.join("  "),
                plan.figures[0].key,
                rung.fom[0]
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
    let figures = super::measure(&scene, &result, &base.config, &plan.figures)?;
    let errors = super::errors(&figures, reference, &plan.figures);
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

/// Polychromatic over monochromatic FOM of every figure for each phase and bin count in both.
fn poly_over_mono(s: &[MethodSummary]) -> Vec<(String, Vec<f64>)> {
    s.iter()
        .filter(|p| p.spectral == "poly")
        .filter_map(|p| {
            let m = s
                .iter()
                .find(|m| m.spectral == "mono" && m.phase == p.phase && m.bins == p.bins)?;
            let r = p.fom.iter().zip(&m.fom).map(|(a, b)| a / b).collect();
            Some((format!("{}-{}", p.phase.label(), p.bins), r))
        })
        .collect()
}

/// study.csv, fom.md, the chart and study.json (last).
fn write_files(r: &StudyReport) -> Result<(), Error> {
    let out = &r.out;
    let specs = &r.plan.figures;
    crate::io::write_atomic(
        &out.join("study.csv"),
        table::csv(specs, &r.cells).as_bytes(),
    )?;
    crate::io::write_atomic(
        &out.join("rungs.csv"),
        table::rungs_csv(specs, &r.rungs).as_bytes(),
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
        specs,
        &r.rungs,
        &r.methods,
        &out.join("speed_accuracy.png"),
        &out.join("speed_accuracy.svg"),
    )?;
    let json = serde_json::to_vec_pretty(r).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out.join("study.json"), &json)
}
