//! Flags -> commands. Each subcommand parses its flags here and calls the library.

pub mod mie;
pub mod run;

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
    /// Mie optics of one sphere: x, m, Q_ext, Q_sca, Q_abs, Q_back, g (and the phase
    /// function with --angles).
    Mie(mie::MieArgs),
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
        Command::Mie(a) => mie::run(&a),
    };
    match res {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}
