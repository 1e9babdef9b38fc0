//! `fluoray study [CONFIG] [--quick] [--out DIR]`: speed against accuracy on one scene (the
//! LED at volume fraction 0.12 by default). Traces the grid of methods on a doubling ladder
//! of photon counts against a cached high-count reference and writes `study.csv`,
//! `study.json`, `fom.md` and `speed_accuracy.png` / `.svg` (see `crate::study`).

use super::run::{default_threads, trace, Engine};
use crate::config::Estimator;
use crate::error::Error;
use crate::study::{self, chart, reference, table, Base, Cell, Method, Plan};
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// Scene file (default: the bundled LED, volume fraction 0.12).
    #[arg(default_value = "configs/led_white.toml")]
    pub config: PathBuf,
    /// A small grid for a first look (a few minutes on 2 cores).
    #[arg(long)]
    pub quick: bool,
    /// Output directory (default out/study/<config name>, or <name>-quick).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Transport threads of every run (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Override any scalar of the config by its dotted path (applied to every method).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Spectral bin counts to compare.
    #[arg(long, value_delimiter = ',')]
    pub bins: Option<Vec<usize>>,
    /// Photons of the ladder's first rung.
    #[arg(long)]
    pub base_photons: Option<u64>,
    /// Rungs of the doubling ladder.
    #[arg(long)]
    pub rungs: Option<usize>,
    /// Photons of the reference run.
    #[arg(long)]
    pub reference_photons: Option<u64>,
}

#[derive(Serialize)]
struct StudyReport<'a> {
    scene: String,
    config: String,
    quick: bool,
    plan: &'a Plan,
    baseline: String,
    reference: &'a study::Figures,
    reference_cached: bool,
    methods: &'a [study::MethodSummary],
    winner: Option<String>,
    winner_fom_xy_ratio: Option<f64>,
    /// poly / mono FOM of xy at each (phase, bins).
    poly_over_mono_fom_xy: Vec<(String, f64)>,
    cells: &'a [Cell],
    wall_s: f64,
}

/// Polychromatic over monochromatic FOM of xy for each phase and bin count in both.
fn poly_over_mono(s: &[study::MethodSummary]) -> Vec<(String, f64)> {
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

pub fn study(a: &StudyArgs) -> Result<(), Error> {
    let started = Instant::now();
    let threads = match a.threads {
        Some(0) => return Err(Error::input("--threads 0: need at least one thread")),
        Some(t) => t,
        None => default_threads(),
    };
    let base = Base::load(&a.config, &a.set)?;
    let (phases, phase_note) = base.phase_axis();
    if let Some(n) = &phase_note {
        eprintln!("note: {n}");
    }
    let bins = a.bins.clone().unwrap_or_else(|| vec![16, 32, 64, 128]);
    if bins.is_empty() {
        return Err(Error::input("--bins: need at least one bin count"));
    }
    let (base_n, rungs, ref_n) = if a.quick {
        (16_000, 4, 1_000_000)
    } else {
        (32_000, 6, 8_000_000)
    };
    let base_n = a.base_photons.unwrap_or(base_n);
    let rungs = a.rungs.unwrap_or(rungs);
    if base_n == 0 || rungs == 0 {
        return Err(Error::input(
            "--base-photons and --rungs: need at least one photon and one rung",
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
        methods: methods.clone(),
        ladder: study::ladder(base_n, rungs),
        reference: Method {
            estimator: Estimator::Polychromatic,
            phase: phases[0],
            bins: finest,
        },
        reference_photons: a.reference_photons.unwrap_or(ref_n),
        reference_seed: 1_000_003,
        threads,
        phase_note,
    };
    let baseline = Method {
        estimator: Estimator::Polychromatic,
        phase: phases[0],
        bins: if bins.contains(&64) { 64 } else { bins[0] },
    };
    let out = a.out.clone().unwrap_or_else(|| {
        let suffix = if a.quick { "-quick" } else { "" };
        Path::new("out")
            .join("study")
            .join(format!("{}{suffix}", base.name))
    });
    std::fs::create_dir_all(&out)
        .map_err(|e| Error::runtime(format!("{}: cannot create: {e}", out.display())))?;

    // every method must build before anything is traced
    for m in &methods {
        base.scene(m, plan.ladder[0], 1)?;
    }
    eprintln!(
        "study of {}: {} methods x {} rungs ({}..{} photons), reference {} at {} photons",
        base.name,
        methods.len(),
        rungs,
        plan.ladder[0],
        plan.ladder[rungs - 1],
        plan.reference.label(),
        plan.reference_photons
    );
    let (reference, cached) = reference::load_or_run(
        &base,
        &plan.reference,
        plan.reference_photons,
        plan.reference_seed,
        threads,
        &out,
    )?;
    eprintln!(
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
    );
    // rungs outside, methods inside: load from other processes on a shared machine then
    // falls on every method alike instead of on whichever ran during it
    let mut cells = Vec::new();
    for (r, &n) in plan.ladder.iter().enumerate() {
        for m in &methods {
            let seed = 1 + r as u64;
            let scene = base.scene(m, n, seed)?;
            let result = trace(&scene, threads, Engine::Pipeline, false);
            let figures = study::measure(&scene, &result, &base.config)?;
            let errors = study::errors(&figures, &reference);
            eprintln!(
                "{:<16} {:>8} photons {:>7.2} s  |dxy| {:.2e}  |dd| {:.2e}  |dF|/F {:.2e}  FOM_xy {:.3e}",
                m.label(),
                n,
                figures.wall_s,
                errors.xy,
                errors.d,
                errors.flux_rel,
                errors.fom_xy
            );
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
    let summaries = study::summarise_methods(&methods, &cells, &reference, &baseline);
    let win = study::winner(&summaries);
    let md = table::markdown(&summaries, &baseline.label());
    let ratios = poly_over_mono(&summaries);
    let report = StudyReport {
        scene: base.name.clone(),
        config: a.config.display().to_string(),
        quick: a.quick,
        plan: &plan,
        baseline: baseline.label(),
        reference: &reference,
        reference_cached: cached,
        methods: &summaries,
        winner: win.map(|w| w.method.clone()),
        winner_fom_xy_ratio: win.map(|w| w.fom_xy_ratio),
        poly_over_mono_fom_xy: ratios.clone(),
        cells: &cells,
        wall_s: started.elapsed().as_secs_f64(),
    };
    crate::io::write_atomic(&out.join("study.csv"), table::csv(&cells).as_bytes())?;
    crate::io::write_atomic(&out.join("fom.md"), md.as_bytes())?;
    let title = format!(
        "{}: error against wall time ({} threads; reference {} at {} photons)",
        base.name,
        threads,
        plan.reference.label(),
        plan.reference_photons
    );
    chart::write_chart(
        &title,
        &cells,
        &out.join("speed_accuracy.png"),
        &out.join("speed_accuracy.svg"),
    )?;
    let json = serde_json::to_vec_pretty(&report).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out.join("study.json"), &json)?;
    println!("{md}");
    for (k, r) in &ratios {
        println!("poly / mono FOM of xy at {k}: {r:.2}");
    }
    if let Some(w) = win {
        println!(
            "winner (highest xy FOM without a significant systematic error): {}, FOM_xy {:.2} x {}",
            w.method,
            w.fom_xy_ratio,
            baseline.label()
        );
    }
    eprintln!(
        "study done in {:.1} s; outputs in {}",
        report.wall_s,
        out.display()
    );
    Ok(())
}
