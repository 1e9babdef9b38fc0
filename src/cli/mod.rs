//! Flags -> commands. Each subcommand parses its flags here and calls the library.

// Doc comments here are clap's help text (`out/<config name>`), not rustdoc.
#![allow(rustdoc::invalid_html_tags)]

pub mod bench;
pub mod characterise;
pub mod colour;
pub mod flags;
pub mod merge;
pub mod mie;
pub mod optimise;
pub mod plan;
pub mod report;
pub mod run;
pub mod study;
pub mod sweep;
pub mod validate;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "fluoray",
    version,
    about = "Forward spectral Monte Carlo of light in fluorescent, scattering media"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Trace a scene and write summary.json, the map PNG and CSV spectra.
    Run(run::RunArgs),
    /// Run the validation cases (configs/validation/) and print reference vs measured.
    Validate(validate::ValidateArgs),
    /// Photons/s of the pipeline and scalar engines, 1 vs all threads, side by side.
    Bench(bench::BenchArgs),
    /// Merge shard tallies of one run into one tally file.
    Merge(merge::MergeArgs),
    /// Write summary.json, PNG and CSV from a tally file.
    Report(report::ReportArgs),
    /// Speed against accuracy: a grid of methods against a cached reference.
    Study(study::StudyArgs),
    /// Run a scene at each value of one scalar (same seed): sweep.csv, fig7.png, fig8.png.
    Sweep(sweep::SweepArgs),
    /// Find the value of one scalar that makes the central zone white (or a CCT, or xy).
    Optimise(optimise::OptimiseArgs),
    /// Mie optics of one sphere: x, m, Q_ext, Q_sca, Q_abs, Q_back, g (and the phase
    /// function with --angles).
    Mie(mie::MieArgs),
    /// Size a run to target precision: a pilot, then the photons and shards to submit.
    Plan(plan::PlanArgs),
    /// Colour of a tabulated spectrum: xy, u'v', CCT, Duv, Ra, R9, Rf, Rg, lm/W, ANSI bin.
    Colour(colour::ColourArgs),
    /// Trace a thin film bin by bin and write its bispectral reflectance and transmittance
    /// (the CSV a fluorescent [surface.X.bispectral] reads).
    Characterise(characterise::CharacteriseArgs),
}

/// Parse argv and run; returns the process exit code.
pub fn main_with_args(args: impl IntoIterator<Item = std::ffi::OsString>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let res = match cli.command {
        Command::Run(a) => run::run(&a),
        Command::Validate(a) => validate::validate(&a),
        Command::Bench(a) => bench::bench(&a),
        Command::Merge(a) => merge::merge(&a),
        Command::Report(a) => report::report(&a),
        Command::Study(a) => study::study(&a),
        Command::Sweep(a) => sweep::sweep(&a),
        Command::Optimise(a) => optimise::optimise(&a),
        Command::Mie(a) => mie::run(&a),
        Command::Plan(a) => plan::plan(&a),
        Command::Colour(a) => colour::run(&a),
        Command::Characterise(a) => characterise::characterise(&a),
    };
    match res {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}
