//! Flags -> commands. Each subcommand parses its flags here and calls the library.

pub mod bench;
pub mod optimise;
pub mod run;
pub mod sweep;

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
    /// Photons/s of the pipeline and scalar engines, 1 vs all threads, side by side.
    Bench(bench::BenchArgs),
    /// Run a scene at each value of one scalar (same seed): sweep.csv, fig7.png, fig8.png.
    Sweep(sweep::SweepArgs),
    /// Find the value of one scalar that makes the central zone white (or a CCT, or xy).
    Optimise(optimise::OptimiseArgs),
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
        Command::Bench(a) => bench::bench(&a),
        Command::Sweep(a) => sweep::sweep(&a),
        Command::Optimise(a) => optimise::optimise(&a),
    };
    match res {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}
