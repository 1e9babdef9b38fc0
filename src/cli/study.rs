//! `fluoray study [CONFIG] [--quick] [--out DIR]`: flags -> `study::run` -> the FOM table.
//! Speed against accuracy on one scene (the LED at volume fraction 0.12 by default; any
//! scene, its figures chosen from its detectors): traces the grid of methods on a doubling
//! ladder of photon counts against a cached high-count reference and writes `study.csv`,
//! `rungs.csv`, `study.json`, `fom.md` and `speed_accuracy.png` / `.svg` (see `crate::study`).

use super::flags::{config_or_bundled, threads_of};
use crate::error::Error;
use crate::study::StudyRequest;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// Scene file (default: the bundled LED, volume fraction 0.12, configs/led_white.toml of the
    /// source tree this binary was built from, else of the current directory).
    pub config: Option<PathBuf>,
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
    /// Independent seeds per rung (RMS error and spread over them; at least 2) [default: 8].
    #[arg(long)]
    pub seeds: Option<usize>,
}

pub fn study(a: &StudyArgs) -> Result<(), Error> {
    let req = StudyRequest {
        threads: threads_of(a.threads)?,
        config: config_or_bundled(a.config.as_deref())?,
        overrides: a.set.clone(),
        quick: a.quick,
        out: a.out.clone(),
        bins: a.bins.clone(),
        base_photons: a.base_photons,
        rungs: a.rungs,
        reference_photons: a.reference_photons,
        seeds: a.seeds,
    };
    let report = crate::study::run(&req, &mut |line| eprintln!("{line}"))?;
    println!("{}", report.markdown);
    let keys: Vec<&str> = report.plan.figures.iter().map(|f| f.key.as_str()).collect();
    for (k, r) in &report.poly_over_mono {
        let r: Vec<String> = (keys.iter().zip(r))
            .map(|(k, r)| format!("{k} {r:.2}"))
            .collect();
        println!("poly / mono FOM at {k}: {}", r.join(", "));
    }
    for w in &report.winners {
        println!(
            "winner for {} (highest FOM without a significant systematic error in any figure): {}, FOM {:.2} x {}, {:.2} x {}",
            w.figure, w.method, w.over_poly, report.baselines[0], w.over_mono, report.baselines[1]
        );
    }
    eprintln!(
        "study done in {:.1} s; outputs in {}",
        report.wall_s,
        report.out.display()
    );
    Ok(())
}
